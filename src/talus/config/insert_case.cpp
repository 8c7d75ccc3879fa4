// [[insert]], [[outlets]] and [[sensors]]: beads put in anywhere, taken out and counted.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "talus/config/case_readers.hpp"
#include "talus/core/error.hpp"
#include "talus/output/sensor_writer.hpp"

namespace talus::config {

namespace {

using core::Vec3;

double positive(io::TableReader& r, std::string_view key, std::string_view unit) {
  const double v = r.number(key);
  if (!(v > 0.0 && std::isfinite(v))) r.fail(key, fmt::format("must be > 0 {}, got {}", unit, v));
  return v;
}

Vec3 unit_vector(io::TableReader& r, std::string_view key) {
  const Vec3 v = r.vec3(key);
  const double n = core::norm(v);
  if (!(n > 0.0 && std::isfinite(n))) r.fail(key, "must be a non-zero vector");
  return v / n;
}

// 1 to 40 letters, digits, '_' or '-', unique among `names`.
std::string read_name(io::TableReader& r, std::string_view fallback,
                      std::vector<std::string>& names, std::string_view what) {
  const std::string name = r.string_or("name", fallback);
  if (name.empty() || name.size() > 40 || !std::all_of(name.begin(), name.end(), [](char ch) {
        return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-';
      }))
    r.fail("name", fmt::format("1 to 40 letters, digits, '_' or '-' (it names {})", what));
  if (std::find(names.begin(), names.end(), name) != names.end())
    r.fail("name", fmt::format("'{}' is given twice", name));
  names.push_back(name);
  return name;
}

// A range [a, b] with a < b at `key`.
std::pair<double, double> read_range(io::TableReader& r, std::string_view key) {
  const std::vector<double> v = r.number_list(key);
  if (v.size() != 2 || !(v[0] < v[1]) || !std::isfinite(v[0]) || !std::isfinite(v[1]))
    r.fail(key, "must be [from, to] (m) with from < to");
  return {v[0], v[1]};
}

// A chute's section as a region: { type = "section", s = [from, to], n = [low, high] } (n
// optional, from the base to the rim), inside the chute.
insert::Shape read_section(io::TableReader& r, const geometry::ChuteSpec& chute) {
  const auto [s0, s1] = read_range(r, "s");
  if (s0 < 0.0 || s1 > chute.length)
    r.fail("s", fmt::format("must lie in the chute, in [0, {}] m", chute.length));
  const double depth = chute.section->depth();
  std::pair<double, double> n{0.0, depth};
  if (r.has("n")) n = read_range(r, "n");
  if (n.first < 0.0 || (std::isfinite(depth) && n.second > depth))
    r.fail("n", fmt::format("must lie between the base and the rim, in [0, {}] m", depth));
  if (!std::isfinite(n.second))
    r.fail("n", "a flat section has no rim: give n = [low, high] (m above the base)");
  return insert::Shape::chute_section(chute.section, chute.base, s0, s1, n.first, n.second);
}

// A region table: { type = "box", lo, hi } or { type = "cylinder", start, end, radius }; in a
// chute case also { type = "section", s, n }; with `plane` allowed, { type = "plane", point,
// normal } sets *plane instead.
insert::Shape read_shape(io::TableReader& r, bool plane_allowed, insert::OutletSpec* plane,
                         const geometry::ChuteSpec* chute = nullptr) {
  const std::string type = r.string("type");
  insert::Shape s;
  if (type == "box") {
    const Vec3 lo = r.vec3("lo"), hi = r.vec3("hi");
    for (int a = 0; a < 3; ++a) {
      if (!(hi[a] > lo[a]))
        r.fail("hi", fmt::format("must exceed lo along {} ({} <= {})", "xyz"[a], hi[a], lo[a]));
    }
    s = insert::Shape::box(lo, hi);
  } else if (type == "cylinder") {
    const Vec3 a = r.vec3("start"), b = r.vec3("end");
    if (!(core::norm(b - a) > 0.0)) r.fail("end", "must differ from start");
    s = insert::Shape::cylinder(a, b, positive(r, "radius", "m"));
  } else if (type == "section" && chute) {
    s = read_section(r, *chute);
  } else if (type == "plane" && plane_allowed) {
    plane->plane = true;
    plane->point = r.vec3("point");
    plane->normal = unit_vector(r, "normal");
  } else {
    r.fail("type",
           fmt::format("unknown region '{}'; allowed: box, cylinder{}{}", type,
                       chute ? ", section (of the chute)" : "",
                       plane_allowed ? ", plane (beads beyond it, on its normal's side)" : ""));
  }
  r.finish();
  return s;
}

std::vector<insert::InsertSpecies> read_insert_species(io::TableReader& r, Case& c,
                                                       const std::vector<state::Material>& mats) {
  std::vector<io::TableReader> entries = r.tables("species");
  if (entries.empty())
    r.fail("species",
           "required: a list of { material, diameter (or distribution = ...), mass_fraction }");
  std::vector<insert::InsertSpecies> out;
  double sum = 0.0;
  for (io::TableReader& e : entries) {
    insert::InsertSpecies s;
    s.material = material_index(e, "material", mats);
    s.density = mats[s.material].density;
    s.sizes = read_sizes(e);
    s.fraction =
        entries.size() == 1 ? e.number_or("mass_fraction", 1.0) : e.number("mass_fraction");
    if (!(s.fraction > 0.0 && s.fraction <= 1.0))
      e.fail("mass_fraction", fmt::format("must be in (0, 1], got {}", s.fraction));
    sum += s.fraction;
    if (s.sizes.is_single()) {
      s.species = species_index(c.species, s.material, s.sizes.max());
    } else {
      c.species.push_back({s.material, s.sizes.max(), false, s.sizes.min()});
      s.species = static_cast<std::uint16_t>(c.species.size() - 1);
    }
    for (const auto& other : out) {
      if (other.species == s.species)
        e.fail("diameter", "this species (material and diameter) is listed twice");
    }
    e.finish();
    out.push_back(std::move(s));
  }
  if (std::fabs(sum - 1.0) > 1e-6)
    r.fail("species", fmt::format("the mass_fractions add up to {:.6g}, not 1", sum));
  return out;
}

insert::InsertSpec read_insert(io::TableReader& r, Case& c, const std::vector<state::Material>& m,
                               std::size_t index) {
  using Amount = insert::InsertSpec::Amount;
  insert::InsertSpec s;
  s.key = r.path();
  s.line = r.line();
  std::optional<io::TableReader> region = r.table("region");
  if (!region)
    r.fail(
        "region",
        fmt::format("required: {{ type = \"box\", lo, hi }} or {{ type = \"cylinder\", "
                    "start, end, radius }}{}",
                    c.chute ? " or { type = \"section\", s = [from, to], n = [low, high] }" : ""));
  s.region = read_shape(*region, false, nullptr, c.chute ? &c.chute->chute : nullptr);
  const int amounts = r.has("count") + r.has("mass") + r.has("volume_fraction") + r.has("rate");
  if (amounts == 0 || (amounts > 1 && !(amounts == 2 && r.has("rate") && r.has("mass"))))
    r.fail("count",
           "give one of count, mass (kg), volume_fraction (of the region) or rate "
           "(kg/s, with stop or mass)");
  if (r.has("rate")) {
    s.amount = Amount::kRate;
    s.target = positive(r, "rate", "kg/s");
  } else if (r.has("count")) {
    s.amount = Amount::kCount;
    const std::int64_t n = r.integer_or("count", 0);
    if (n < 1) r.fail("count", fmt::format("must be a whole number >= 1, got {}", n));
    s.target = static_cast<double>(n);
  } else if (r.has("mass")) {
    s.amount = Amount::kMass;
    s.target = positive(r, "mass", "kg");
  } else {
    s.amount = Amount::kVolumeFraction;
    s.target = r.number("volume_fraction");
    if (!(s.target > 0.0 && s.target <= 0.5))
      r.fail("volume_fraction",
             fmt::format("must be in (0, 0.5] (a random fill jams near 0.3 to 0.35; a denser bed "
                         "comes from settling), got {}",
                         s.target));
  }
  s.start = r.number_or("start", 0.0);
  if (!(s.start >= 0.0 && std::isfinite(s.start)))
    r.fail("start", fmt::format("must be >= 0 s, got {}", s.start));
  if (s.amount == Amount::kRate) {
    if (r.has("mass") == r.has("stop"))
      r.fail("stop", r.has("stop") ? "give stop (s) or the mass (kg) the rate inserts, not both"
                                   : "a rate needs its end: give stop (s) or the mass (kg) it "
                                     "inserts");
    s.stop = r.has("stop") ? r.number("stop") : s.start + positive(r, "mass", "kg") / s.target;
    if (!(s.stop > s.start && std::isfinite(s.stop)))
      r.fail("stop", fmt::format("must be after start ({} s), got {}", s.start, s.stop));
    s.interval = r.number_or("interval", s.interval);
    if (!(s.interval >= c.settings.time_step && std::isfinite(s.interval)))
      r.fail("interval", fmt::format("must be at least one time step ({} s), got {}",
                                     c.settings.time_step, s.interval));
  }
  s.velocity = r.vec3_or("velocity", {});
  const std::int64_t seed = r.integer_or("seed", static_cast<std::int64_t>(index) + 1);
  if (seed < 0) r.fail("seed", "must be >= 0");
  s.seed = static_cast<std::uint64_t>(seed);
  s.species = read_insert_species(r, c, m);
  r.finish();
  return s;
}

}  // namespace

insert::SizeDistribution read_sizes(io::TableReader& e) {
  using insert::SizeDistribution;
  if (!e.has("distribution")) return SizeDistribution::single(positive(e, "diameter", "m"));
  const std::string kind = e.string("distribution");
  const std::string basis_name = e.string_or("basis", "mass");
  if (basis_name != "mass" && basis_name != "number")
    e.fail("basis", fmt::format("'{}': give \"mass\" (the default: a sieve's or a laser "
                                "sizer's volume shares) or \"number\"",
                                basis_name));
  const auto basis =
      basis_name == "mass" ? SizeDistribution::Basis::kMass : SizeDistribution::Basis::kNumber;
  try {
    if (kind == "lognormal") {
      const double median = positive(e, "median", "m");
      const double gsd = e.number("geometric_sd");
      if (!(gsd > 1.0 && std::isfinite(gsd)))
        e.fail("geometric_sd", fmt::format("must be > 1 (the ratio d84/d50), got {}", gsd));
      const double lo = e.number_or("min", median / (gsd * gsd * gsd));
      const double hi = e.number_or("max", median * gsd * gsd * gsd);
      return SizeDistribution::lognormal(median, gsd, lo, hi, basis);
    }
    if (kind == "normal") {
      const double mean = positive(e, "mean", "m");
      const double sd = positive(e, "sd", "m");
      const double lo = e.number_or("min", std::max(mean - 3.0 * sd, 0.1 * mean));
      const double hi = e.number_or("max", mean + 3.0 * sd);
      return SizeDistribution::normal(mean, sd, lo, hi, basis);
    }
    if (kind == "uniform")
      return SizeDistribution::uniform(e.number("min"), e.number("max"), basis);
    if (kind == "table") {
      if (e.has("basis") && basis_name != "mass")
        e.fail("basis", "a sieve table gives the share of the mass below each size");
      return SizeDistribution::table(e.pair_list("sieve"));
    }
  } catch (const std::invalid_argument& err) {
    e.fail(kind == "table" ? "sieve" : "distribution", err.what());
  }
  e.fail(
      "distribution",
      fmt::format("unknown distribution '{}'; allowed: lognormal, normal, uniform, table", kind));
}

void read_inserts(io::TableReader& root, Case& c, const std::vector<state::Material>& materials) {
  std::vector<io::TableReader> entries = root.tables("insert");
  for (std::size_t k = 0; k < entries.size(); ++k)
    c.inserts.push_back(read_insert(entries[k], c, materials, k));
}

void read_outlets(io::TableReader& root, Case& c) {
  std::vector<std::string> names;
  std::vector<io::TableReader> entries = root.tables("outlets");
  if (!entries.empty() && c.chute)
    entries.front().fail("region", "a chute takes its beads out at its exit (s = length)");
  for (std::size_t k = 0; k < entries.size(); ++k) {
    io::TableReader& r = entries[k];
    insert::OutletSpec o;
    o.name = read_name(r, fmt::format("outlet_{}", k + 1), names, "the outlet in summary.json");
    std::optional<io::TableReader> region = r.table("region");
    if (!region)
      r.fail("region",
             "required: { type = \"box\", lo, hi }, { type = \"cylinder\", start, end, "
             "radius } or { type = \"plane\", point, normal }");
    o.shape = read_shape(*region, true, &o);
    r.finish();
    c.outlets.push_back(o);
  }
}

void read_sensors(io::TableReader& root, Case& c) {
  std::vector<std::string> names;
  std::vector<output::SensorSpec> sensors;
  double interval = 0.0;
  for (io::TableReader& r : root.tables("sensors")) {
    output::SensorSpec s;
    s.name = read_name(r, fmt::format("sensor_{}", sensors.size() + 1), names,
                       "its columns in sensors.csv");
    s.point = r.vec3("point");
    s.normal = unit_vector(r, "normal");
    s.radius = r.number_or("radius", 0.0);
    if (!(s.radius >= 0.0 && std::isfinite(s.radius)))
      r.fail("radius", fmt::format("must be >= 0 m (0: the whole plane), got {}", s.radius));
    const double every = r.number_or("interval", c.end_time / 200.0);
    if (!(every >= c.settings.time_step))
      r.fail("interval", fmt::format("must be at least one time step ({} s), got {}",
                                     c.settings.time_step, every));
    interval = interval > 0.0 ? std::min(interval, every) : every;
    r.finish();
    sensors.push_back(s);
  }
  if (sensors.empty()) return;
  std::vector<std::string> labels;
  for (const state::Species& sp : c.species)
    labels.push_back(state::species_label(sp, c.table.materials()[sp.material].name));
  c.outputs.push_back({"sensors", [=](const OutputPlace& at) {
                         return std::make_unique<output::SensorWriter>(at.dir, interval, sensors,
                                                                       labels);
                       }});
}

}  // namespace talus::config
