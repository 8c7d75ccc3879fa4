#include "talus/sweep/sweep_spec.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "talus/config/case_file.hpp"
#include "talus/io/toml_reader.hpp"

namespace talus::sweep {

namespace {

// One-line TOML text of a value, as --set parses it.
std::string inline_toml(const toml::node& n) {
  if (const toml::table* t = n.as_table()) {
    std::string out = "{";
    bool first = true;
    for (auto&& [k, v] : *t) {
      out += fmt::format("{}{} = {}", first ? " " : ", ", k.str(), inline_toml(v));
      first = false;
    }
    return out + " }";
  }
  if (const toml::array* a = n.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + inline_toml((*a)[i]);
    return out + "]";
  }
  if (n.is_floating_point()) {
    std::string t = fmt::format("{:.12g}", *n.value<double>());
    if (t.find_first_of(".eni") == std::string::npos) t += ".0";  // stays a float
    return t;
  }
  std::ostringstream s;
  n.visit([&](auto&& v) { s << v; });  // integers, strings (quoted), booleans, dates
  return s.str();
}

std::string label_of(const toml::node& n) {
  if (n.is_string()) return *n.value<std::string>();
  if (n.is_number()) return fmt::format("{:.10g}", *n.value<double>());
  return inline_toml(n);
}

}  // namespace

SweepSpec load_sweep(const std::filesystem::path& file) {
  SweepSpec spec;
  spec.file = file;
  const std::string name = file.string();
  toml::table root_table = io::parse_toml_text(io::read_text_file(name), name);
  io::TableReader root(root_table, "", name);
  const std::filesystem::path base = root.string("base");
  spec.base = std::filesystem::absolute(base.is_absolute() ? base : file.parent_path() / base);
  if (!std::filesystem::exists(spec.base))
    root.fail("base", fmt::format("no case file at {}", spec.base.string()));
  const std::string mode = root.string_or("mode", "grid");
  if (mode != "grid" && mode != "zip")
    root.fail("mode", fmt::format("must be \"grid\" or \"zip\", got \"{}\"", mode));
  spec.zip = mode == "zip";
  spec.replicates = static_cast<int>(root.integer_or("replicates", 1));
  if (spec.replicates < 1) root.fail("replicates", "must be >= 1");
  spec.seed = root.integer_or("seed", 1);

  for (io::TableReader& a : root.tables("axes")) {
    Axis axis;
    axis.key = a.string("key");
    const bool listed = a.has("values"), ranged = a.has("from") || a.has("to") || a.has("step");
    if (listed && ranged) a.fail("values", "give either values = [...] or from, to and step");
    if (!ranged) {
      const toml::array* arr = a.node("values").as_array();
      if (!arr || arr->empty()) a.fail("values", "must be a non-empty array");
      for (const toml::node& v : *arr) {
        axis.values.push_back(inline_toml(v));
        axis.labels.push_back(label_of(v));
        if (v.is_number()) axis.numeric.push_back(*v.value<double>());
      }
    } else {
      const double from = a.number("from"), to = a.number("to"), step = a.number("step");
      if (!(step > 0.0) || !(to >= from)) a.fail("step", "needs step > 0 and to >= from");
      const auto n = static_cast<long>(std::floor((to - from) / step + 1e-9)) + 1;
      if (n > 10000) a.fail("step", "more than 10000 values");
      for (long k = 0; k < n; ++k) {
        const double v = from + static_cast<double>(k) * step;
        axis.values.push_back(fmt::format("{:.10g}", v));
        axis.labels.push_back(fmt::format("{:.10g}", v));
        axis.numeric.push_back(v);
      }
    }
    if (axis.numeric.size() != axis.values.size()) axis.numeric.clear();
    if (a.has("labels")) {
      axis.labels = a.string_list("labels");
      if (axis.labels.size() != axis.values.size()) a.fail("labels", "needs one label per value");
    }
    a.finish();
    spec.axes.push_back(std::move(axis));
  }
  if (spec.axes.empty()) root.fail("axes", "a sweep needs at least one [[axes]] entry");
  if (spec.zip) {
    for (const Axis& a : spec.axes) {
      if (a.values.size() != spec.axes.front().values.size())
        root.fail("mode", fmt::format("zip needs axes of equal length: '{}' has {}, '{}' has {}",
                                      spec.axes.front().key, spec.axes.front().values.size(), a.key,
                                      a.values.size()));
    }
  }

  // The seed key: as given, or the base case's fill or inflow seed.
  const config::Case base_case = config::load_case(spec.base.string());
  const std::string default_key = base_case.chute && base_case.chute->fill     ? "fill.seed"
                                  : base_case.chute && base_case.chute->inflow ? "inflow.seed"
                                                                               : "";
  spec.seed_key = root.string_or("seed_key", default_key);
  if (spec.replicates > 1 && spec.seed_key.empty())
    root.fail("seed_key", "replicates differ by their seed: name the case key that holds it");
  root.finish();

  return spec;
}

std::size_t point_count(const SweepSpec& spec) {
  if (spec.zip) return spec.axes.front().values.size();
  std::size_t n = 1;
  for (const Axis& a : spec.axes) n *= a.values.size();
  return n;
}

std::vector<RunSpec> expand(const SweepSpec& spec) {
  std::vector<RunSpec> runs;
  const std::size_t points = point_count(spec);
  for (std::size_t p = 0; p < points; ++p) {
    std::vector<std::size_t> idx(spec.axes.size());
    std::size_t rest = p;
    // Grid: the last axis varies fastest.
    for (std::size_t a = spec.axes.size(); a-- > 0;) {
      if (spec.zip) {
        idx[a] = p;
      } else {
        idx[a] = rest % spec.axes[a].values.size();
        rest /= spec.axes[a].values.size();
      }
    }
    for (int r = 0; r < spec.replicates; ++r) {
      RunSpec run;
      run.name = fmt::format("p{:03d}_r{}", p, r);
      run.point = p;
      run.replicate = r;
      run.seed = spec.seed + r;
      run.value_index = idx;
      for (std::size_t a = 0; a < spec.axes.size(); ++a)
        run.overrides.push_back(spec.axes[a].key + "=" + spec.axes[a].values[idx[a]]);
      if (!spec.seed_key.empty())
        run.overrides.push_back(fmt::format("{}={}", spec.seed_key, run.seed));
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

}  // namespace talus::sweep
