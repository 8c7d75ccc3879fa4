#include "talus/config/outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "talus/config/case_file.hpp"
#include "talus/output/segregation_writer.hpp"
#include "talus/output/trajectory_writer.hpp"
#include "talus/output/vtk_writer.hpp"

namespace talus::config {

namespace {

using Factory = decltype(Output::make);

// [output.trajectory]: trajectory.csv, the history of chosen particles.
Factory read_trajectory(io::TableReader& t, const Case& c) {
  std::vector<std::uint32_t> ids;
  const bool all = t.has("particles") && t.node("particles").is_string();
  if (all && t.string("particles") != "all")
    t.fail("particles", "give a list of particle ids or \"all\"");
  for (std::int64_t id : all ? std::vector<std::int64_t>{} : t.integer_list("particles")) {
    if (id < 0 || static_cast<std::size_t>(id) >= c.particles.size())
      t.fail("particles",
             fmt::format("no particle with id {} (the case defines {})", id, c.particles.size()));
    ids.push_back(static_cast<std::uint32_t>(id));
  }
  const std::int64_t every = t.integer_or("every", 1);
  if (every < 1) t.fail("every", "must be >= 1 step");
  return [ids, all, every](const OutputPlace& at) {
    return std::make_unique<output::TrajectoryWriter>(
        at.dir / "trajectory.csv", all ? std::nullopt : std::optional(ids), every, at.resuming);
  };
}

// [output.vtk]: VTK snapshots of the particles for ParaView.
Factory read_vtk(io::TableReader& t, const Case&) {
  const std::int64_t every = t.integer_or("every", 1000);
  if (every < 1) t.fail("every", "must be >= 1 step");
  const std::string format = t.string_or("format", "binary");
  if (format != "binary" && format != "ascii")
    t.fail("format", fmt::format("'{}': give \"binary\" (the default) or \"ascii\"", format));
  const output::VtkFormat f =
      format == "ascii" ? output::VtkFormat::kAscii : output::VtkFormat::kBinary;
  return [every, f](const OutputPlace& at) {
    return std::make_unique<output::VtkWriter>(at.dir, every, f);
  };
}

// [output.segregation]: segregation.csv and energy.csv, the species' mean heights, their
// separation, Lacey's index and the kinetic energy over time.
Factory read_segregation(io::TableReader& t, const Case& c) {
  output::SegregationSpec spec;
  spec.interval = t.number_or("interval", 0.01);
  if (!(spec.interval > 0.0))
    t.fail("interval", fmt::format("must be > 0 s, got {}", spec.interval));
  double d_max = 0.0, d_min = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < c.species.size(); ++k) {
    const state::Species& s = c.species[k];
    spec.labels.push_back(state::species_label(s, c.table.materials()[s.material].name));
    d_max = std::max(d_max, s.diameter);
    if (s.diameter < d_min) {
      d_min = s.diameter;
      spec.focus = static_cast<std::uint16_t>(k);
    }
  }
  // Cells of a few large beads: enough beads each for a mix to show, small enough to see layers.
  spec.cell = t.number_or("cell", 3.0 * d_max);
  if (!(spec.cell > 0.0)) t.fail("cell", fmt::format("must be > 0 m, got {}", spec.cell));
  return [spec](const OutputPlace& at) {
    output::SegregationSpec s = spec;
    s.height = at.height;
    return std::make_unique<output::SegregationWriter>(at.dir, s);
  };
}

struct Entry {
  std::string_view name;
  Factory (*read)(io::TableReader&, const Case&);
};

// The outputs, by the name of their table.
constexpr Entry kOutputs[] = {
    {"trajectory", read_trajectory},
    {"vtk", read_vtk},
    {"segregation", read_segregation},
};

}  // namespace

void add_default_outputs(Case& c) {
  const bool asked = std::any_of(c.outputs.begin(), c.outputs.end(),
                                 [](const Output& o) { return o.name == "segregation"; });
  if (asked || c.species.size() < 2) return;
  toml::table empty;
  io::TableReader defaults(empty, "output.segregation", c.file);
  c.outputs.push_back({"segregation", read_segregation(defaults, c)});
}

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
