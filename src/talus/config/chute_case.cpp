#include "talus/config/chute_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "talus/config/case_readers.hpp"
#include "talus/core/constants.hpp"
#include "talus/geometry/mesh_section.hpp"

namespace talus::config {

namespace {

double positive(io::TableReader& r, std::string_view key) {
  const double v = r.number(key);
  if (!(v > 0.0)) r.fail(key, fmt::format("must be > 0, got {}", v));
  return v;
}

double half_angle(io::TableReader& r) {
  const double a = r.number("half_angle_deg");
  if (!(a >= 0.0 && a < 90.0))
    r.fail("half_angle_deg", fmt::format("must be in [0, 90) degrees, got {}", a));
  return a;
}

std::shared_ptr<const geometry::CrossSection> read_section(io::TableReader& r) {
  const std::string shape = r.string("shape");
  std::shared_ptr<const geometry::CrossSection> s;
  if (shape == "semicircle") {
    s = std::make_shared<geometry::CrossSection>(
        geometry::CrossSection::semicircle(positive(r, "radius")));
  } else if (shape == "rectangle") {
    const double w = positive(r, "width");
    s = std::make_shared<geometry::CrossSection>(
        geometry::CrossSection::rectangle(w, positive(r, "height")));
  } else if (shape == "v") {
    const double a = half_angle(r);
    if (a == 0.0) r.fail("half_angle_deg", "a V needs an opening: > 0 degrees");
    s = std::make_shared<geometry::CrossSection>(
        geometry::CrossSection::vee(a, positive(r, "height")));
  } else if (shape == "trapezoid") {
    const double b = positive(r, "base_width");
    const double a = half_angle(r);
    s = std::make_shared<geometry::CrossSection>(
        geometry::CrossSection::trapezoid(b, a, positive(r, "height")));
  } else if (shape == "flat") {
    s = std::make_shared<geometry::CrossSection>(
        geometry::CrossSection::flat(positive(r, "width")));
  } else {
    r.fail("shape", fmt::format("unknown cross-section '{}'; allowed: semicircle, rectangle, v, "
                                "trapezoid, flat (periodic chutes)",
                                shape));
  }
  r.finish();
  return s;
}

std::shared_ptr<const geometry::BaseProfile> read_base(io::TableReader& r, double length) {
  const std::string profile = r.string_or("profile", "straight");
  std::shared_ptr<const geometry::BaseProfile> b;
  if (profile == "straight") {
    b = std::make_shared<geometry::BaseProfile>(geometry::BaseProfile::straight());
  } else if (profile == "arc") {
    const double radius = positive(r, "radius");
    if (radius <= 0.5 * length)
      r.fail("radius",
             fmt::format("an arc through both ends of a {} m chute needs a radius above {} m",
                         length, 0.5 * length));
    const std::string curv = r.string("curvature");
    if (curv != "concave" && curv != "convex")
      r.fail("curvature", fmt::format("must be \"concave\" or \"convex\", got \"{}\"", curv));
    b = std::make_shared<geometry::BaseProfile>(
        geometry::BaseProfile::arc(radius, curv == "concave", length));
  } else if (profile == "polyline") {
    const std::vector<std::pair<double, double>> pts = r.pair_list("points");  // [s, elevation]
    if (pts.size() < 2) r.fail("points", "needs at least two [s, elevation] points");
    for (std::size_t k = 1; k < pts.size(); ++k) {
      if (!(pts[k].first > pts[k - 1].first)) r.fail("points", "the s values must increase");
    }
    if (pts.front().first > 0.0 || pts.back().first < length)
      r.fail("points", fmt::format("must cover the chute, s from 0 to {} m", length));
    b = std::make_shared<geometry::BaseProfile>(geometry::BaseProfile::polyline(pts));
  } else {
    r.fail("profile",
           fmt::format("unknown base profile '{}'; allowed: straight, arc, polyline", profile));
  }
  r.finish();
  return b;
}

std::vector<insert::MixSpecies> read_mix(io::TableReader& parent, std::string_view fraction_key,
                                         Case& c, const std::vector<state::Material>& materials) {
  std::vector<insert::MixSpecies> mix;
  std::vector<io::TableReader> entries = parent.tables("species");
  if (entries.empty())
    parent.fail("species",
                fmt::format("required: a list of {{ material, diameter, {} }}", fraction_key));
  double sum = 0.0;
  for (io::TableReader& e : entries) {
    insert::MixSpecies m;
    m.material = material_index(e, "material", materials);
    const insert::SizeDistribution sizes = read_sizes(e);
    m.diameter = sizes.max();
    if (!sizes.is_single()) m.sizes = std::make_shared<const insert::SizeDistribution>(sizes);
    m.fraction = e.number(fraction_key);
    if (!(m.fraction > 0.0 && m.fraction <= 1.0))
      e.fail(fraction_key, fmt::format("must be in (0, 1], got {}", m.fraction));
    m.density = materials[m.material].density;
    if (m.sizes) {
      c.species.push_back({m.material, sizes.max(), false, sizes.min()});
      m.species = static_cast<std::uint16_t>(c.species.size() - 1);
    } else {
      m.species = species_index(c.species, m.material, m.diameter);
    }
    for (const auto& other : mix) {
      if (other.species == m.species)
        e.fail("diameter", "this species (material and diameter) is listed twice");
    }
    sum += m.fraction;
    e.finish();
    mix.push_back(m);
  }
  if (std::fabs(sum - 1.0) > 1e-6)
    parent.fail("species", fmt::format("the {}s add up to {:.6g}, not 1", fraction_key, sum));
  return mix;
}

// [chute]'s own keys: length, inclination, cross-section, base, material, gate, gravity.
geometry::ChuteSpec read_chute_spec(io::TableReader& ch,
                                    const std::vector<state::Material>& materials, Case& c) {
  geometry::ChuteSpec spec;
  spec.length = positive(ch, "length");
  spec.inclination_deg = ch.number("inclination_deg");
  if (!(spec.inclination_deg > -90.0 && spec.inclination_deg < 90.0))
    ch.fail("inclination_deg",
            fmt::format("must be in (-90, 90) degrees, got {}", spec.inclination_deg));
  std::optional<io::TableReader> mesh = ch.table("mesh");
  auto section = ch.table("cross_section");
  if (mesh && section)
    ch.fail("mesh",
            "the mesh replaces the cross-section: give chute.mesh or "
            "chute.cross_section, not both");
  if (mesh && ch.has("base"))
    ch.fail("mesh", "the mesh replaces the base profile too: leave chute.base out");
  if (!section && !mesh)
    ch.fail("cross_section",
            "required: { shape = \"semicircle\", radius = 0.075 } or another shape (or a "
            "chute.mesh)");
  if (section) spec.section = read_section(*section);
  if (auto base = ch.table("base")) {
    spec.base = read_base(*base, spec.length);
  } else {
    spec.base = std::make_shared<geometry::BaseProfile>(geometry::BaseProfile::straight());
  }
  spec.material = material_index(ch, "material", materials);
  spec.periodic = ch.boolean_or("periodic", false);
  if (spec.periodic && ch.has("gate"))
    ch.fail("gate",
            "a periodic chute has no gate (and no ends): the flow starts at t = 0 from "
            "the placed fill; leave gate out");
  spec.gate = spec.periodic ? 0.0 : ch.number_or("gate", 0.0);
  if (spec.gate != 0.0 && !(spec.gate > 0.0 && spec.gate < spec.length))
    ch.fail("gate",
            fmt::format("must lie inside the chute, in (0, {}) m, got {}", spec.length, spec.gate));
  if (mesh) {
    if (spec.periodic)
      ch.fail("mesh",
              "a periodic chute of a mesh is not supported: give a "
              "cross_section");
    spec.mesh = read_mesh(*mesh, c);
    mesh->finish();
    // The fill, the fill fraction, the bins and the monitors take the section at the gate.
    const double at = spec.gate > 0.0 ? spec.gate : 0.5 * spec.length;
    try {
      spec.section =
          std::make_shared<geometry::CrossSection>(geometry::mesh_section(*spec.mesh, at));
    } catch (const std::invalid_argument& e) {
      ch.fail("mesh", fmt::format("{}: {}", mesh->string("file"), e.what()));
    }
  }
  spec.gravity = ch.number_or("gravity", 9.81);
  if (!(spec.gravity >= 0.0)) ch.fail("gravity", "must be >= 0 m/s^2");
  if (spec.section->is_flat() && !spec.periodic)
    section->fail(
        "shape", "a flat cross-section is the base of a periodic chute: set chute.periodic = true");
  if (spec.periodic && !spec.base->is_straight())
    ch.fail("base", "a periodic chute's base must be straight (the period repeats it)");
  return spec;
}

chute::RoughnessSpec read_roughness(io::TableReader& rough, const geometry::ChuteSpec& spec,
                                    Case& c, const std::vector<state::Material>& materials) {
  chute::RoughnessSpec r;
  r.diameter = positive(rough, "diameter");
  r.coverage = rough.number("coverage");
  if (!(r.coverage >= 0.0 && r.coverage < 1.0))
    rough.fail("coverage", fmt::format("must be in [0, 1) (0: smooth), got {}", r.coverage));
  const std::string pattern = rough.string_or("pattern", "random");
  if (pattern != "random" && pattern != "regular")
    rough.fail("pattern", fmt::format("must be \"random\" or \"regular\", got \"{}\"", pattern));
  r.regular = pattern == "regular";
  r.material = rough.has("material") ? material_index(rough, "material", materials) : spec.material;
  r.seed = static_cast<std::uint64_t>(rough.integer_or("seed", 1));
  if (r.regular && std::sqrt(core::kPi / (4.0 * r.coverage)) < 1.0)
    rough.fail("coverage", fmt::format("a regular grid reaches at most {:.3f}", core::kPi / 4.0));
  if (!r.regular && r.coverage > 0.5)
    rough.fail("coverage",
               "random placement jams near 0.547: at most 0.5 (or pattern = \"regular\")");
  if (r.coverage > 0.0) r.species = species_index(c.species, r.material, r.diameter, true);
  rough.finish();
  return r;
}

chute::FillSpec read_fill(io::TableReader& fill, const geometry::ChuteSpec& spec, Case& c,
                          const std::vector<state::Material>& materials) {
  const bool periodic = spec.periodic;
  const geometry::CrossSection& section = *spec.section;
  chute::FillSpec f;
  const int given =
      fill.has("fraction") + fill.has("mass") + fill.has("count") + (periodic && fill.has("depth"));
  if (given != 1)
    fill.fail("fraction", periodic ? "give exactly one of fraction, depth (m), mass (kg) or count"
                                   : "give exactly one of fraction, mass (kg) or count");
  if (fill.has("fraction") && periodic && section.is_flat())
    fill.fail("fraction",
              "a flat section has no depth to fill a fraction of: give depth (m), mass or count");
  if (fill.has("depth")) {
    f.mode = chute::FillSpec::Mode::kDepth;
    f.target = positive(fill, "depth");
  } else if (fill.has("fraction")) {
    f.mode = chute::FillSpec::Mode::kFraction;
    f.target = fill.number("fraction");
    if (!(f.target > 0.0 && f.target <= 1.0))
      fill.fail("fraction", fmt::format("must be in (0, 1], got {}", f.target));
  } else if (fill.has("mass")) {
    f.mode = chute::FillSpec::Mode::kMass;
    f.target = positive(fill, "mass");
  } else {
    f.mode = chute::FillSpec::Mode::kCount;
    const std::int64_t n = fill.integer_or("count", 0);
    if (n < 1) fill.fail("count", "must be >= 1");
    f.target = static_cast<double>(n);
  }
  f.mix = read_mix(fill, "volume_fraction", c, materials);
  f.seed = static_cast<std::uint64_t>(fill.integer_or("seed", 1));
  if (periodic && fill.has("tolerance"))
    fill.fail("tolerance", "a periodic fill is placed once, not refilled to a tolerance");
  if (!periodic) f.tolerance = fill.number_or("tolerance", f.tolerance);
  if (!(f.tolerance > 0.0)) fill.fail("tolerance", "must be > 0");
  // Behind a gate the fill always settles; a periodic one flows from the placed state unless
  // [fill.settle] asks for settling first.
  f.settle = !periodic || fill.has("settle");
  if (auto settle = fill.table("settle")) {
    // A fixed settling time, when given, replaces the rest criterion.
    if (settle->has("time")) f.settle_time = positive(*settle, "time");
    f.rest_speed = settle->number_or("rest_speed", f.rest_speed);
    f.max_settle_time = settle->number_or("max_time", f.max_settle_time);
    if (!(f.rest_speed > 0.0)) settle->fail("rest_speed", "must be > 0 m/s");
    if (!(f.max_settle_time > 0.0)) settle->fail("max_time", "must be > 0 s");
    settle->finish();
  }
  fill.finish();
  return f;
}

chute::InflowSpec read_inflow(io::TableReader& inflow, const geometry::ChuteSpec& spec, Case& c,
                              const std::vector<state::Material>& materials) {
  chute::InflowSpec in;
  in.position = inflow.number("position");
  if (!(in.position >= 0.0 && in.position < spec.length))
    inflow.fail("position", fmt::format("must lie in the chute, in [0, {}) m", spec.length));
  in.rate = positive(inflow, "rate");
  const bool by_mass = inflow.has("mass"), by_time = inflow.has("duration");
  if (by_mass == by_time) inflow.fail("duration", "give exactly one of duration (s) or mass (kg)");
  in.duration = by_time ? positive(inflow, "duration") : positive(inflow, "mass") / in.rate;
  in.mix = read_mix(inflow, "mass_fraction", c, materials);
  in.seed = static_cast<std::uint64_t>(inflow.integer_or("seed", 1));
  inflow.finish();
  return in;
}

chute::CollectionSpec read_collection(io::TableReader& col) {
  chute::CollectionSpec s;
  const std::string method = col.string_or("method", "ballistic");
  if (method != "ballistic" && method != "layers")
    col.fail("method", fmt::format("must be \"ballistic\" or \"layers\", got \"{}\"", method));
  s.method = method == "layers" ? chute::CollectionSpec::Method::kLayers
                                : chute::CollectionSpec::Method::kBallistic;
  const std::int64_t n = col.integer_or("partitions", 3);
  if (n < 1 || n > 100) col.fail("partitions", "must be in [1, 100]");
  s.partitions = static_cast<int>(n);
  s.drop = col.number_or("drop", s.drop);
  if (!(s.drop >= 0.0)) col.fail("drop", "must be >= 0 m");
  if (col.has("walls")) {
    s.walls = col.number_list("walls");
    if (static_cast<int>(s.walls.size()) != s.partitions - 1)
      col.fail("walls",
               fmt::format("{} partitions need {} walls between them (m from the exit lip)",
                           s.partitions, s.partitions - 1));
    for (std::size_t k = 0; k < s.walls.size(); ++k) {
      if (!(s.walls[k] > (k ? s.walls[k - 1] : 0.0)))
        col.fail("walls", "must be positive and increasing: the bins may not overlap");
    }
  }
  s.empty_fraction = col.number_or("empty_fraction", s.empty_fraction);
  if (!(s.empty_fraction >= 0.0 && s.empty_fraction < 1.0))
    col.fail("empty_fraction", "must be in [0, 1)");
  s.stop_when_empty = col.boolean_or("stop_when_empty", true);
  s.cut_size = col.number_or("cut_size", 0.0);
  if (!(s.cut_size >= 0.0 && std::isfinite(s.cut_size)))
    col.fail("cut_size",
             fmt::format("must be >= 0 m (0: phi of the smallest species), got {}", s.cut_size));
  col.finish();
  return s;
}

chute::MonitorSpec read_monitor(io::TableReader& m, const geometry::ChuteSpec& spec, double dt) {
  chute::MonitorSpec ms;
  ms.position = m.number("position");
  if (!(ms.position > 0.0 && ms.position < spec.length))
    m.fail("position", fmt::format("must lie inside the chute, in (0, {}) m", spec.length));
  ms.thickness = m.number_or("thickness", 0.02);
  ms.interval = m.number_or("interval", 0.01);
  if (!(ms.thickness > 0.0)) m.fail("thickness", "must be > 0 m");
  if (!(ms.interval >= dt)) m.fail("interval", "must be at least one time step");
  m.finish();
  return ms;
}

// A periodic chute's box: s in [0, L), and t in [-W/2, W/2) for a flat section, each at
// least three cut-offs long (the neighbour search's cells need that, at the default skin of a
// fifth of the largest diameter).
void set_periodic_box(io::TableReader& ch, const geometry::ChuteSpec& spec, Case& c) {
  double d_max = 0.0;
  for (const state::Species& sp : c.species) d_max = std::max(d_max, sp.diameter);
  const double least = 3.0 * 1.2 * d_max;
  neighbor::PeriodicBox& box = c.settings.box;
  box.periodic[0] = true;
  box.lo.x = 0.0;
  box.hi.x = spec.length;
  if (spec.length < least)
    ch.fail("length", fmt::format("a periodic chute's period must be at least {:.4g} m (three "
                                  "cut-offs of the largest bead, {:.4g} m, and its skin)",
                                  least, d_max));
  if (spec.section->is_flat()) {
    const double w = 2.0 * spec.section->half_width(0.0);
    box.periodic[1] = true;
    box.lo.y = -0.5 * w;
    box.hi.y = 0.5 * w;
    if (w < least)
      ch.table("cross_section")
          ->fail("width", fmt::format("a flat periodic section must be at least {:.4g} m wide "
                                      "(three cut-offs of the largest bead and its skin)",
                                      least));
  }
}

}  // namespace

void read_chute_case(io::TableReader& root, Case& c,
                     const std::vector<state::Material>& materials) {
  chute::ChuteCase cc;
  io::TableReader ch = *root.table("chute");
  cc.chute = read_chute_spec(ch, materials, c);
  const geometry::ChuteSpec& spec = cc.chute;
  if (auto rough = ch.table("roughness")) {
    // Coverage 0 is the smooth wall, so that a sweep can take roughness away.
    const chute::RoughnessSpec r = read_roughness(*rough, spec, c, materials);
    if (r.coverage > 0.0) cc.roughness = r;
  }
  ch.finish();

  auto fill = root.table("fill");
  auto inflow = root.table("inflow");
  if (spec.periodic) {
    if (inflow) root.fail("inflow", "a periodic chute is filled once ([fill]), not fed");
    if (!fill) root.fail("chute", "a periodic chute needs [fill]: depth, fraction, mass or count");
    if (root.has("collection"))
      root.fail("collection", "a periodic chute has no exit to collect at: leave [collection] out");
  }
  if (fill && inflow)
    root.fail("inflow", "a chute is filled behind the gate ([fill]) or fed ([inflow]), not both");
  if (!fill && !inflow)
    root.fail("chute", "a chute case needs [fill] (behind the gate) or [inflow]");
  const std::vector<insert::MixSpecies>* mix = nullptr;
  if (fill) {
    if (spec.gate == 0.0 && !spec.periodic)
      ch.fail("gate", "[fill] fills the reservoir behind the gate: set chute.gate");
    cc.fill = read_fill(*fill, spec, c, materials);
    mix = &cc.fill->mix;
  } else {
    cc.inflow = read_inflow(*inflow, spec, c, materials);
    mix = &cc.inflow->mix;
  }
  // phi counts the smallest species by particle volume.
  cc.small_mix = static_cast<std::size_t>(
      std::min_element(mix->begin(), mix->end(),
                       [](const auto& a, const auto& b) { return a.diameter < b.diameter; }) -
      mix->begin());
  cc.small_species = (*mix)[cc.small_mix].species;

  if (auto col = root.table("collection")) cc.collection = read_collection(*col);
  cc.small.species = cc.small_species;
  cc.small.cut_diameter = cc.collection.cut_size;
  const bool psd = std::any_of(mix->begin(), mix->end(), [](const auto& m) { return m.sizes; });
  if (psd && cc.collection.cut_size <= 0.0)
    root.fail("collection",
              "a mixture with a size distribution needs collection.cut_size (m): "
              "phi is then the share of the volume in beads below it");
  for (io::TableReader& m : root.tables("monitors"))
    cc.monitors.push_back(read_monitor(m, spec, c.settings.time_step));

  const geometry::Chute chute(spec);
  c.settings.gravity = chute.gravity();
  c.walls = chute.walls();
  if (spec.periodic) set_periodic_box(ch, spec, c);
  c.chute = cc;
}

}  // namespace talus::config
