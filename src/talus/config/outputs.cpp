#include "talus/config/outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "talus/config/case_file.hpp"
#include "talus/output/fields_writer.hpp"
#include "talus/output/segregation_writer.hpp"
#include "talus/output/trajectory_writer.hpp"
#include "talus/output/vtk_writer.hpp"
#include "talus/output/wall_load_writer.hpp"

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
    spec.moving.push_back(!s.fixed);
    if (s.fixed) continue;  // glued beads neither rise nor sink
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

// [output.walls]: walls.csv, each wall's force and torque over time.
Factory read_walls(io::TableReader& t, const Case& c) {
  const double interval = t.number_or("interval", 0.01);
  if (!(interval > 0.0)) t.fail("interval", fmt::format("must be > 0 s, got {}", interval));
  std::vector<std::string> names;
  for (std::size_t w = 0; w < c.walls.size(); ++w) {
    // Column names: the wall's name, made unique by its number where two share one.
    std::string n = c.walls[w].name;
    for (char& ch : n) ch = (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_') ? ch : '_';
    const bool shared = std::count_if(c.walls.begin(), c.walls.end(), [&](const geometry::Wall& o) {
                          return o.name == c.walls[w].name;
                        }) > 1;
    names.push_back(shared ? fmt::format("{}{}", n, w) : n);
  }
  return [interval, names](const OutputPlace& at) {
    return std::make_unique<output::WallLoadWriter>(at.dir, interval, names);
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
    {"walls", read_walls},
};

}  // namespace

void add_default_outputs(Case& c) {
  auto asked = [&c](std::string_view name) {
    return std::any_of(c.outputs.begin(), c.outputs.end(),
                       [name](const Output& o) { return o.name == name; });
  };
  const auto moving = std::count_if(c.species.begin(), c.species.end(),
                                    [](const state::Species& s) { return !s.fixed; });
  toml::table empty;
  if (!asked("segregation") && moving >= 2) {
    io::TableReader defaults(empty, "output.segregation", c.file);
    c.outputs.push_back({"segregation", read_segregation(defaults, c)});
  }
  // The walls' loads for a case of walls of its own (a chute's are the chute's).
  if (!asked("walls") && !c.walls.empty() && !c.chute) {
    io::TableReader defaults(empty, "output.walls", c.file);
    c.outputs.push_back({"walls", read_walls(defaults, c)});
  }
}

namespace {

// A [[fields]] entry's region: its s range within the chute (default all of it) and its t
// range (default: a flat base's whole width, periodic; a map the whole section; a profile
// the middle half of the rim's half width, where the wall is nearly level).
void read_fields_region(io::TableReader& f, const chute::ChuteCase& cc, output::FieldsSpec& spec) {
  const geometry::ChuteSpec& ch = cc.chute;
  const double rim = ch.section->half_width(ch.section->depth());
  spec.s_lo = 0.0;
  spec.s_hi = ch.length;
  spec.t_lo = ch.section->is_flat() ? -rim : (spec.map ? -rim : -0.25 * rim);
  spec.t_hi = -spec.t_lo;
  spec.t_periodic = ch.section->is_flat();
  auto region = f.table("region");
  if (!region) return;
  const auto range = [&](std::string_view key, double lo, double hi, double& a, double& b) {
    const std::vector<double> v = region->number_list(key);
    if (v.size() != 2 || !(v[0] < v[1]) || v[0] < lo || v[1] > hi)
      region->fail(key,
                   fmt::format("give [from, to] within [{:.6g}, {:.6g}] m, from < to", lo, hi));
    a = v[0];
    b = v[1];
  };
  if (region->has("s")) range("s", 0.0, ch.length, spec.s_lo, spec.s_hi);
  if (region->has("t")) {
    range("t", -rim, rim, spec.t_lo, spec.t_hi);
    spec.t_periodic = false;  // a strip of the width, not the period
  }
  region->finish();
}

}  // namespace

void read_fields(io::TableReader& root, Case& c) {
  std::vector<std::string> names;
  for (io::TableReader& f : root.tables("fields")) {
    output::FieldsSpec spec;
    spec.name = f.string("name");
    if (spec.name.empty() || spec.name.size() > 40 ||
        !std::all_of(spec.name.begin(), spec.name.end(), [](char ch) {
          return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
        }))
      f.fail("name", "1 to 40 letters, digits, '_' or '-' (it names fields_<name>.csv)");
    if (std::find(names.begin(), names.end(), spec.name) != names.end())
      f.fail("name", fmt::format("'{}' names two [[fields]]", spec.name));
    names.push_back(spec.name);
    if (!c.chute)
      f.fail("name",
             "[[fields]] are resolved in a chute's frame (s, t, n): the case needs [chute]");
    if (c.chute->by_bead())
      f.fail("name",
             "[[fields]] resolve phi and the mean diameter by species, not yet bead by bead: "
             "not with collection.cut_size or a size distribution");
    const std::vector<std::string> axes =
        f.has("axes") ? f.string_list("axes") : std::vector<std::string>{"n"};
    if (axes != std::vector<std::string>{"n"} && axes != std::vector<std::string>{"t", "n"})
      f.fail("axes", "give [\"n\"] (a depth profile) or [\"t\", \"n\"] (a cross-section map)");
    spec.map = axes.size() == 2;
    double d_max = 0.0;
    for (std::size_t k = 0; k < c.species.size(); ++k) {
      const state::Species& sp = c.species[k];
      spec.labels.push_back(state::species_label(sp, c.table.materials()[sp.material].name));
      spec.diameters.push_back(sp.diameter);
      d_max = std::max(d_max, sp.diameter);
    }
    spec.small = c.chute->small_species;
    std::string shape = "gaussian";
    spec.kernel.width = 0.5 * d_max;
    if (auto k = f.table("kernel")) {
      shape = k->string_or("shape", shape);
      if (shape != "gaussian" && shape != "lucy")
        k->fail("shape", fmt::format("'{}': give \"gaussian\" or \"lucy\"", shape));
      spec.kernel.width = k->number_or("width", spec.kernel.width);
      if (!(spec.kernel.width > 0.0)) k->fail("width", "must be > 0 m");
      k->finish();
    }
    spec.kernel.shape =
        shape == "lucy" ? measure::KernelShape::kLucy : measure::KernelShape::kGaussian;
    spec.spacing = f.number_or("spacing", 0.5 * spec.kernel.width);
    if (!(spec.spacing > 0.0 && spec.spacing <= spec.kernel.width))
      f.fail("spacing", fmt::format("must be > 0 and at most the kernel width ({:.6g} m), so that "
                                    "the kernel is resolved",
                                    spec.kernel.width));
    spec.start = f.number_or("start", 0.0);
    if (!(spec.start >= 0.0)) f.fail("start", "must be >= 0 s (after the release)");
    spec.interval = f.number_or("interval", 0.01);
    if (!(spec.interval >= c.settings.time_step))
      f.fail("interval", "must be at least one time step");
    read_fields_region(f, *c.chute, spec);
    spec.s_period = c.chute->chute.periodic ? c.chute->chute.length : 0.0;
    spec.base = c.chute->chute.base;
    f.finish();
    c.outputs.push_back({"fields-" + spec.name, [spec](const OutputPlace& at) {
                           return std::make_unique<output::FieldsWriter>(at.dir, spec);
                         }});
  }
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
