#pragma once
// The walls' loads over time (walls.csv): every `interval` seconds, each wall's force from the
// particles touching it (the sum of the reactions of its contacts, N) and their torque about
// its pivot (a turning wall's axis point, else the origin, N m), from the contacts the last
// step's forces came from. Kept in memory and written whole at the end; checkpointed with its
// rows; the last row goes into summary.json.

#include <filesystem>
#include <string>
#include <vector>

#include "talus/core/vec3.hpp"
#include "talus/engine/observer.hpp"

namespace talus::output {

struct WallLoad {
  core::Vec3 force;   // on the wall, N
  core::Vec3 torque;  // on the wall about `about`, N m
  core::Vec3 about;   // m
};

// Each wall's load now (removed walls: none); in a split run, summed over the ranks (every
// rank must ask at the same step).
std::vector<WallLoad> wall_loads(const engine::Simulation& sim);

struct WallLoadRow {
  double time = 0.0;
  std::vector<WallLoad> walls;
};

class WallLoadWriter : public engine::Observer {
 public:
  WallLoadWriter(std::filesystem::path dir, double interval, std::vector<std::string> names);
  std::string name() const override { return "walls"; }
  void restart_at(double time) override;
  void observe(const engine::Simulation& sim) override;
  void finish(const engine::Simulation& sim) override;
  void save(core::ArchiveWriter& out) const override;
  void restore(core::ArchiveReader& in) override;

  const std::vector<WallLoadRow>& rows() const { return rows_; }
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::filesystem::path dir_;
  std::vector<std::string> names_;
  std::vector<WallLoadRow> rows_;
};

}  // namespace talus::output
