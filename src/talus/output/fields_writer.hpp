#pragma once
// Coarse-grained fields of a chute flow ([[fields]], PHYSICS.md section 8): every `interval`
// seconds from `start` on, the moving beads and their contacts are spread over a grid in the
// chute frame by a kernel (measure/coarse_grain.hpp), and the sums are averaged over the
// samples; at the end fields_<name>.csv gives, per node, the packing, density, velocity,
// granular temperature, stress (kinetic plus contact, wall and glued-bead contacts
// included), pressure, shear rate, inertial number and friction, and per species its packing
// and velocity and the small species' share phi.
//
// A depth profile resolves n (the height above the section's lowest point) and integrates over
// the region's s range and a strip of t; a cross-section map resolves t and n and integrates
// over s. Glued beads are the boundary, like the walls: they carry no mass into the fields,
// and a contact with one is a wall contact, its branch from the contact point to the moving
// bead's centre. Kinetic stress is taken about the time-averaged velocity at the node.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "talus/core/vec3.hpp"
#include "talus/engine/observer.hpp"
#include "talus/geometry/base_profile.hpp"
#include "talus/measure/coarse_grain.hpp"

namespace talus::output {

struct FieldsSpec {
  std::string name;      // fields_<name>.csv
  bool map = false;      // axes ["t", "n"]; else a profile over n
  double spacing = 0.0;  // m between nodes
  measure::Kernel kernel;
  double start = 0.0;             // s after the time origin (a chute's release)
  double interval = 0.01;         // s
  double s_lo = 0.0, s_hi = 0.0;  // the region along s, m
  double s_period = 0.0;          // > 0: s is periodic (positions are wrapped into it)
  double t_lo = 0.0, t_hi = 0.0;  // a profile's strip across t; a map's t extent
  bool t_periodic = false;        // a flat periodic base: t wraps with the period t_hi - t_lo
  std::shared_ptr<const geometry::BaseProfile> base;
  std::vector<std::string> labels;  // per species
  std::vector<double> diameters;    // per species, m
  std::uint16_t small = 0;          // the species phi is the share of
};

class FieldsWriter : public engine::Observer {
 public:
  FieldsWriter(std::filesystem::path dir, FieldsSpec spec);
  std::string name() const override { return "fields-" + spec_.name; }
  void restart_at(double time) override;
  void observe(const engine::Simulation& sim) override;
  void finish(const engine::Simulation& sim) override;
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;

  // The averaged sums, per node (n-major: node = kn * t_count + kt), as written.
  struct Node {
    double t = 0.0, n = 0.0;
    double mass = 0.0, volume = 0.0;  // per m^3
    core::Vec3 momentum;
    double kinetic[6] = {};  // sum of m v v W: ss tt nn sn st tn
    double contact[6] = {};  // the contact stress
    std::vector<double> species_mass, species_volume;
    std::vector<core::Vec3> species_momentum;
  };
  std::vector<Node> nodes() const;
  std::size_t samples() const { return samples_; }
  // The volume a node stands for: spacing per resolved axis times the extent integrated over.
  double node_volume() const;
  std::string csv() const;

 private:
  struct Point {
    double s, t, n;
  };
  Point frame(const core::Vec3& x) const;
  bool in_region(const Point& p) const;
  void grow_to(double n_top);
  void spread(const Point& p, const double* values, std::size_t first, std::size_t count);
  std::size_t stride() const { return kBase + 5 * spec_.labels.size(); }

  static constexpr std::size_t kBase = 17;  // mass, volume, momentum 3, kinetic 6, contact 6
  std::filesystem::path dir_;
  FieldsSpec spec_;
  measure::GridAxis t_axis_, n_axis_;
  double area_ = 0.0;         // m^2 (a profile) or m (a map) the fields are per
  std::vector<double> sums_;  // stride() per node
  std::size_t samples_ = 0;
  std::vector<measure::NodeWeight> wt_, wn_;
};

}  // namespace talus::output
