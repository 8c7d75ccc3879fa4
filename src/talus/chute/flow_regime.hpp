#pragma once
// The flow's regime where it is monitored (PHYSICS.md section 8): depth, packing, speed, the
// Froude number Fr = u / sqrt(g h cos theta) and an inertial number, so that a run says at
// once whether its flow is dense or dilute, sub- or supercritical.
//
// From a section monitor's samples: the mean, weighted by the slab's bead count, over the
// samples from `from` on that hold at least a twentieth of the most the slab ever held (the
// passing flow, not its first or last few beads). Fr and I are of those means. The inertial
// number is the depth-averaged estimate of a Bagnold profile: a mean shear rate of
// 5 u / (3 h) (the surface moves 5/3 as fast as the mean, the base not at all), the pressure
// at mid-depth phi rho_p g cos(theta) h / 2, and the slab's mean bead diameter d:
// I = (5 u / 3 h) d / sqrt(phi g cos(theta) h / 2). The fields (coarse-grained profiles) give
// the local one.

#include <array>
#include <cstddef>
#include <string>

#include "talus/chute/section_monitor.hpp"
#include "talus/geometry/chute.hpp"

namespace talus::chute {

struct FlowRegime {
  std::string where;      // "midpoint", "exit" or "bed"
  double position = 0.0;  // s of the slab's centre, m
  std::size_t samples = 0;
  double depth = 0.0;  // m; these five no data (NaN) without samples
  double packing = 0.0;
  double speed = 0.0;  // m/s
  double froude = 0.0;
  double inertial = 0.0;
  // Dense (packing 0.5 or more: a flow in lasting contact) rather than dilute.
  bool dense() const { return packing >= 0.5; }
};

FlowRegime flow_regime(const SectionMonitor& m, const geometry::Chute& chute, std::string where,
                       double from = 0.0);

// The flow's depth split in thirds, as the paper's bins would see it (1 the bottom): phi per
// third and the segregation intensity S against phi_bar (PHYSICS.md section 5), read in a
// monitor's slab.
struct LayerSplit {
  std::size_t samples = 0;  // averaged over; 0: none (the rest no data)
  double time = 0.0;        // s since the release, of the sample or of the last one averaged
  double travelled = 0.0;   // m the flow's mean speed had carried it by then
  std::array<double, 3> phi{};
  std::array<double, 3> volume{};  // m^3 of solids
  double segregation_intensity = 0.0;
};

// At the first sample by which the slab's mean speed has carried the flow `distance` metres
// (what a bead sees running down a chute that long); no samples when it never got so far.
LayerSplit layers_after(const SectionMonitor& m, double distance, double phi_bar);
// The mean over the samples from `from` on (a steady state).
LayerSplit layers_over(const SectionMonitor& m, double from, double phi_bar);

// The slab a regime is read in, interval 0.01 s: 20 mm at the midpoint and just before the
// exit of a finite chute, the whole period of a periodic one.
MonitorSpec regime_slab(const geometry::Chute& chute, const std::string& where);

}  // namespace talus::chute
