#include "talus/config/outputs.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <string_view>
#include <vector>

#include "talus/config/case_file.hpp"
#include "talus/output/trajectory_writer.hpp"
#include "talus/output/vtk_writer.hpp"

namespace talus::config {

namespace {

using Factory = decltype(Output::make);

// [output.trajectory]: trajectory.csv, the history of chosen particles.
Factory read_trajectory(io::TableReader& t, const Case& c) {
  std::vector<std::uint32_t> ids;
  for (std::int64_t id : t.integer_list("particles")) {
    if (id < 0 || static_cast<std::size_t>(id) >= c.particles.size())
      t.fail("particles",
             fmt::format("no particle with id {} (the case defines {})", id, c.particles.size()));
    ids.push_back(static_cast<std::uint32_t>(id));
  }
  const std::int64_t every = t.integer_or("every", 1);
  if (every < 1) t.fail("every", "must be >= 1 step");
  return [ids, every](const OutputPlace& at) {
    return std::make_unique<output::TrajectoryWriter>(at.dir / "trajectory.csv", ids, every,
                                                      at.resuming);
  };
}

// [output.vtk]: VTK snapshots of the particles for ParaView.
Factory read_vtk(io::TableReader& t, const Case&) {
  const std::int64_t every = t.integer_or("every", 1000);
  if (every < 1) t.fail("every", "must be >= 1 step");
  return
      [every](const OutputPlace& at) { return std::make_unique<output::VtkWriter>(at.dir, every); };
}

struct Entry {
  std::string_view name;
  Factory (*read)(io::TableReader&, const Case&);
};

// The outputs, by the name of their table.
constexpr Entry kOutputs[] = {
    {"trajectory", read_trajectory},
    {"vtk", read_vtk},
};

}  // namespace

void read_outputs(io::TableReader& output, Case& c) {
  for (const Entry& e : kOutputs) {
    if (auto t = output.table(e.name)) {
      c.outputs.push_back({std::string(e.name), e.read(*t, c)});
      t->finish();
    }
  }
  output.finish();
}

}  // namespace talus::config
