#include "talus/run/summary.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <sstream>

#include "talus/core/version.hpp"
#include "talus/measure/segregation.hpp"
#include "talus/output/segregation_writer.hpp"
#include "talus/output/sensor_writer.hpp"
#include "talus/output/wall_load_writer.hpp"

namespace talus::run {

namespace {
std::int64_t peak_memory_kb() {
  rusage use{};
  getrusage(RUSAGE_SELF, &use);
  return use.ru_maxrss;  // kilobytes on Linux
}
}  // namespace

void add_writer_summaries(toml::table& summary, std::span<engine::Observer* const> writers) {
  for (const engine::Observer* o : writers) {
    if (const auto* sensors = dynamic_cast<const output::SensorWriter*>(o)) {
      toml::array list;
      const std::size_t n = sensors->labels().size();
      const auto net_mass = sensors->mass();
      const auto net_count = sensors->count();
      const auto first = sensors->first(), last = sensors->last();
      for (std::size_t s = 0; s < sensors->sensors().size(); ++s) {
        toml::table mass, count;
        double total = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
          mass.insert(sensors->labels()[k], net_mass[s * n + k]);
          count.insert(sensors->labels()[k], net_count[s * n + k]);
          total += net_mass[s * n + k];
        }
        const double span = last[s] - first[s];
        list.push_back(toml::table{{"name", sensors->sensors()[s].name},
                                   {"net_mass", mass},
                                   {"net_count", count},
                                   {"first_crossing", first[s]},
                                   {"last_crossing", last[s]},
                                   {"mean_rate", span > 0.0 ? total / span : 0.0}});
      }
      summary.insert_or_assign("sensors", list);
      continue;
    }
    if (const auto* loads = dynamic_cast<const output::WallLoadWriter*>(o)) {
      if (loads->rows().empty()) continue;
      auto vec = [](const core::Vec3& v) { return toml::array{v.x, v.y, v.z}; };
      toml::array walls;
      const output::WallLoadRow& last = loads->rows().back();
      for (std::size_t w = 0; w < last.walls.size(); ++w) {
        walls.push_back(toml::table{{"name", loads->names()[w]},
                                    {"force", vec(last.walls[w].force)},
                                    {"torque", vec(last.walls[w].torque)},
                                    {"torque_about", vec(last.walls[w].about)}});
      }
      summary.insert_or_assign("wall_loads", toml::table{{"time", last.time}, {"walls", walls}});
      continue;
    }
    const auto* w = dynamic_cast<const output::SegregationWriter*>(o);
    if (!w || w->rows().empty()) continue;
    const output::SegregationRow& last = w->rows().back();
    toml::table com;
    for (std::size_t k = 0; k < last.mean_height.size(); ++k)
      if (w->moving()[k]) com.insert(w->labels()[k], last.mean_height[k]);
    summary.insert_or_assign("segregation", toml::table{{"time", last.time},
                                                        {"mean_height", com},
                                                        {"separation", last.separation},
                                                        {"lacey", last.lacey}});
    std::vector<double> t, e;
    for (const output::SegregationRow& r : w->rows()) {
      t.push_back(r.time);
      e.push_back(r.translational + r.rotational);
    }
    const measure::Level level = measure::level_over_end(t, e);
    summary.insert_or_assign("energy", toml::table{{"time", last.time},
                                                   {"translational", last.translational},
                                                   {"rotational", last.rotational},
                                                   {"steady", level.steady},
                                                   {"change_over_last_fifth", level.change}});
  }
}

toml::table make_summary(const config::Case& c, const RunFacts& f) {
  toml::table phases;
  for (std::size_t k = 0; k < engine::kPhaseNames.size(); ++k)
    phases.insert(engine::kPhaseNames[k], f.phase_times.seconds(static_cast<engine::Phase>(k)));

  const config::TimingReport timing = config::analyse_timing(c);
  double dt_over_rayleigh = 0.0;
  for (const auto& s : timing.species)
    dt_over_rayleigh = std::max(dt_over_rayleigh, c.settings.time_step / s.rayleigh_time);

  toml::array warnings;
  for (const auto& w : c.warnings) warnings.push_back(w);

  return toml::table{
      {"talus_version", std::string(core::kVersion)},
      {"case_file", c.file},
      {"case", c.resolved},
      {"steps", static_cast<std::int64_t>(f.run.steps)},
      {"simulated_time", f.simulated_time},
      {"wall_time", f.run.wall_time},
      {"threads", f.threads},
      {"particle_steps", f.run.particle_steps},
      {"particle_steps_per_second", f.run.particle_steps_per_second()},
      {"particle_count", toml::table{{"initial", static_cast<std::int64_t>(c.particles.size())},
                                     {"final", static_cast<std::int64_t>(f.final_particles)}}},
      {"contacts_at_end", static_cast<std::int64_t>(f.contacts_at_end)},
      {"listed_pairs_at_end", static_cast<std::int64_t>(f.listed_pairs_at_end)},
      {"max_overlap_ratio", f.max_overlap_ratio},
      {"dt_over_rayleigh_time", dt_over_rayleigh},
      {"neighbor_builds", static_cast<std::int64_t>(f.neighbor_builds)},
      {"peak_memory_kb", peak_memory_kb()},
      {"phase_seconds", phases},
      {"warnings", warnings},
  };
}

std::string to_json(const toml::table& t) {
  // NaN and the infinities written bare (not as the strings "NaN" and "Infinity", which a
  // reader would take for text), then as null, JSON's value for no number: outside a string
  // no other token begins with N, I or -I.
  std::ostringstream s;
  const auto flags =
      toml::json_formatter::default_flags & ~toml::format_flags::quote_infinities_and_nans;
  s << toml::json_formatter{t, flags} << "\n";
  const std::string text = s.str();
  std::string out;
  out.reserve(text.size());
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size()) {
        out += text[++i];
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') in_string = true;
    std::size_t skip = 0;
    for (const std::string_view token : {"NaN", "Infinity", "-Infinity"}) {
      if (text.compare(i, token.size(), token) == 0) skip = token.size();
    }
    if (skip) {
      out += "null";
      i += skip - 1;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace talus::run
