#include "talus/config/case_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>

#include "talus/config/case_readers.hpp"
#include "talus/config/chute_case.hpp"
#include "talus/contact/mixing.hpp"
#include "talus/core/error.hpp"
#include "talus/core/rotation.hpp"
#include "talus/io/lammps_dump.hpp"
#include "talus/io/stl_file.hpp"
#include "talus/io/toml_reader.hpp"
#include "talus/neighbor/verlet_list.hpp"

namespace talus::config {

using core::Vec3;

// A case run re-orders its particles in cell order at every neighbour rebuild
// (engine::Settings::reorder_every): a list built from particles in cell order visits only
// half of the cells around each, and neighbours in space sit near each other in memory. The
// engine's own default is never, so that code building a simulation keeps its particles in
// the slots it added them to.
constexpr std::size_t kReorderEvery = 1;

std::uint16_t material_index(io::TableReader& r, std::string_view key,
                             const std::vector<state::Material>& materials) {
  const std::string name = r.string(key);
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == name) return static_cast<std::uint16_t>(i);
  }
  std::string names;
  for (const auto& m : materials) names += (names.empty() ? "'" : ", '") + m.name + "'";
  r.fail(key,
         fmt::format("no material named '{}' (defined: {})", name, names.empty() ? "none" : names));
}

std::uint16_t species_index(std::vector<state::Species>& species, std::uint16_t material,
                            double diameter, bool fixed) {
  for (std::size_t s = 0; s < species.size(); ++s) {
    if (species[s].material == material && species[s].diameter == diameter &&
        species[s].fixed == fixed && species[s].min_diameter == 0.0)
      return static_cast<std::uint16_t>(s);
  }
  species.push_back({material, diameter, fixed});
  return static_cast<std::uint16_t>(species.size() - 1);
}

namespace {

// One [[contacts]] entry's model (contact/models.hpp; hertz-mindlin by default) and its
// parameters for materials a and b.
contact::ModelParams read_contact(io::TableReader& e, const state::Material& a,
                                  const state::Material& b) {
  const std::string model = e.string_or("model", contact::HertzMindlin::kName);
  const double restitution = e.number("restitution");
  const double friction = e.number("friction");
  const double rolling = e.number_or("rolling_friction", 0.0);
  if (!(restitution > 0.0 && restitution <= 1.0))
    e.fail("restitution", fmt::format("must be in (0, 1], got {}", restitution));
  if (!(friction >= 0.0)) e.fail("friction", fmt::format("must be >= 0, got {}", friction));
  if (!(rolling >= 0.0)) e.fail("rolling_friction", fmt::format("must be >= 0, got {}", rolling));
  if (model == contact::HertzMindlin::kName)
    return contact::HertzMindlin::mix(a, b, restitution, friction, rolling);
  if (model == contact::Hooke::kName) {
    const double k_n = e.number("stiffness");
    if (!(k_n > 0.0 && std::isfinite(k_n)))
      e.fail("stiffness", fmt::format("must be a finite k_n > 0 in N/m, got {}", k_n));
    const double k_t = e.number_or("tangential_stiffness", 2.0 / 7.0 * k_n);
    if (!(k_t > 0.0 && std::isfinite(k_t)))
      e.fail("tangential_stiffness", fmt::format("must be a finite k_t > 0 in N/m, got {}", k_t));
    return contact::Hooke::make(k_n, k_t, restitution, friction, rolling);
  }
  std::string names;
  for (std::string_view n : contact::kModelNames)
    names += (names.empty() ? "'" : ", '") + std::string(n) + "'";
  e.fail("model", fmt::format("unknown contact model '{}' (the models: {})", model, names));
}

// The [[contacts]] entries into the pair table: one per material pair, all of one model.
void read_contacts(io::TableReader& root, contact::PairTable& table) {
  const std::vector<state::Material>& materials = table.materials();
  for (io::TableReader& e : root.tables("contacts")) {
    const std::vector<std::string> between = e.string_list("between");
    if (between.size() != 2) e.fail("between", "must name exactly two materials");
    std::size_t idx[2];
    for (int s = 0; s < 2; ++s) {
      const auto it = std::find_if(materials.begin(), materials.end(),
                                   [&](const auto& m) { return m.name == between[s]; });
      if (it == materials.end())
        e.fail("between", fmt::format("no material named '{}'", between[s]));
      idx[s] = static_cast<std::size_t>(it - materials.begin());
    }
    if (table.has(idx[0], idx[1]))
      e.fail("between", fmt::format("the pair '{}'-'{}' is defined twice", between[0], between[1]));
    const contact::ModelParams params = read_contact(e, materials[idx[0]], materials[idx[1]]);
    e.finish();
    try {
      table.set(idx[0], idx[1], params);
    } catch (const std::invalid_argument& err) {
      e.fail("model", fmt::format("{} (one model for all [[contacts]] of a case)", err.what()));
    }
  }
}

void read_initial_state(io::TableReader& r, Case& c, const std::vector<state::Material>& materials,
                        double& d_max) {
  const std::string format = r.string("format");
  if (format != "lammps-dump")
    r.fail("format", fmt::format("unknown format '{}'; allowed: lammps-dump", format));
  std::filesystem::path file = r.string("file");
  if (file.is_relative()) file = std::filesystem::path(c.file).parent_path() / file;
  struct TypeMap {
    std::uint16_t material;
    bool fixed;
  };
  std::map<int, TypeMap> types;
  for (io::TableReader& t : r.tables("types")) {
    const std::int64_t type = t.integer_or("type", -1);
    if (type < 0) t.fail("type", "required: the dump's type number");
    types[static_cast<int>(type)] = {material_index(t, "material", materials),
                                     t.boolean_or("fixed", false)};
    t.finish();
  }
  r.finish();
  const io::Dump dump = io::read_lammps_dump(file.string());
  for (const io::DumpAtom& a : dump.atoms) {
    const auto it = types.find(a.type);
    if (it == types.end())
      r.fail(
          "types",
          fmt::format("{} has atoms of type {}, which no [[initial_state.types]] entry maps to a "
                      "material",
                      file.string(), a.type));
    if (it->second.fixed && !(a.v == Vec3{} && a.w == Vec3{}))
      r.fail("types",
             fmt::format("{}: atom {} is of type {}, which is fixed, but the dump gives it a "
                         "velocity ({:.6g}, {:.6g}, {:.6g}) m/s or spin ({:.6g}, {:.6g}, {:.6g}) "
                         "rad/s: fixed beads never move; give them none, or make the type free "
                         "(for a wall that moves, give a [[walls]] entry a motion)",
                         file.string(), a.id, a.type, a.v.x, a.v.y, a.v.z, a.w.x, a.w.y, a.w.z));
    state::ParticleInit p;
    p.material = it->second.material;
    p.fixed = it->second.fixed;
    p.radius = a.radius;
    p.position = a.x;
    p.velocity = a.v;
    p.angular_velocity = a.w;
    p.species = species_index(c.species, p.material, 2.0 * a.radius, p.fixed);
    d_max = std::max(d_max, 2.0 * a.radius);
    c.particles.push_back(p);
  }
  // The dump's periodic axes ("pp") and box, unless [simulation.periodic] gave them.
  if (!c.settings.box.any()) {
    c.settings.box.periodic = dump.periodic;
    c.settings.box.lo = dump.box_lo;
    c.settings.box.hi = dump.box_hi;
  }
}

state::Material read_material(io::TableReader& r) {
  state::Material m;
  m.name = r.string("name");
  m.density = r.number("density");
  m.youngs_modulus = r.number("youngs_modulus");
  m.poisson_ratio = r.number("poisson_ratio");
  if (!(m.density > 0.0)) r.fail("density", fmt::format("must be > 0 kg/m^3, got {}", m.density));
  if (!(m.youngs_modulus > 0.0))
    r.fail("youngs_modulus", fmt::format("must be > 0 Pa, got {}", m.youngs_modulus));
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    r.fail("poisson_ratio", fmt::format("must be in (-1, 0.5), got {}", m.poisson_ratio));
  r.finish();
  return m;
}

Vec3 unit(io::TableReader& r, std::string_view key) {
  const Vec3 v = r.vec3(key);
  const double n = core::norm(v);
  if (!(n > 0.0)) r.fail(key, "must be a non-zero vector");
  return v / n;
}

// A wall's prescribed motion (geometry/motion.hpp).
geometry::Motion read_motion(io::TableReader& m) {
  using Kind = geometry::Motion::Kind;
  geometry::Motion motion;
  const std::string type = m.string("type");
  auto finite = [&m](std::string_view key, double v, std::string_view unit_name) {
    if (!std::isfinite(v)) m.fail(key, fmt::format("must be a finite number of {}", unit_name));
    return v;
  };
  if (type == "translate") {
    motion.kind = Kind::kTranslate;
    motion.velocity = m.vec3("velocity");
  } else if (type == "rotate") {
    motion.kind = Kind::kRotate;
    motion.axis_point = m.vec3("axis_point");
    motion.axis = unit(m, "axis");
    motion.angular_velocity = finite("angular_velocity", m.number("angular_velocity"), "rad/s");
  } else if (type == "oscillate") {
    motion.kind = Kind::kOscillate;
    motion.axis = unit(m, "direction");
    motion.amplitude = m.number("amplitude");
    if (!(motion.amplitude > 0.0 && std::isfinite(motion.amplitude)))
      m.fail("amplitude", fmt::format("must be > 0 m, got {}", motion.amplitude));
    motion.frequency = m.number("frequency");
    if (!(motion.frequency > 0.0 && std::isfinite(motion.frequency)))
      m.fail("frequency", fmt::format("must be > 0 Hz, got {}", motion.frequency));
  } else {
    m.fail("type", fmt::format("unknown motion '{}'; allowed: translate, rotate, oscillate", type));
  }
  motion.start = m.number_or("start", 0.0);
  if (!(motion.start >= 0.0 && std::isfinite(motion.start)))
    m.fail("start", fmt::format("must be >= 0 s, got {}", motion.start));
  if (const auto stop = m.optional_number("stop")) {
    if (!(*stop > motion.start))
      m.fail("stop", fmt::format("must be after start ({} s), got {}", motion.start, *stop));
    motion.stop = *stop;
  }
  m.finish();
  return motion;
}

geometry::Wall read_wall(io::TableReader& r, const std::vector<state::Material>& materials,
                         Case& into) {
  geometry::Wall w;
  const std::string type = r.string("type");
  if (type == "mesh") {
    w.shape = read_mesh(r, into);
  } else if (type == "plane") {
    w.shape = geometry::Plane{r.vec3("point"), unit(r, "normal")};
  } else if (type == "rectangle") {
    const Vec3 c = r.vec3("center");
    const Vec3 eu = r.vec3("edge_u"), ev = r.vec3("edge_v");
    const double lu = core::norm(eu), lv = core::norm(ev);
    if (!(lu > 0.0)) r.fail("edge_u", "must be a non-zero vector");
    if (!(lv > 0.0)) r.fail("edge_v", "must be a non-zero vector");
    if (std::fabs(core::dot(eu, ev)) > 1e-9 * lu * lv)
      r.fail("edge_v", "must be perpendicular to edge_u");
    w.shape = geometry::Rectangle{c, eu / lu, ev / lv, 0.5 * lu, 0.5 * lv};
  } else if (type == "cylinder" || type == "half_cylinder") {
    const Vec3 a = r.vec3("start"), b = r.vec3("end");
    const double len = core::norm(b - a);
    if (!(len > 0.0)) r.fail("end", "must differ from start");
    geometry::Cylinder cyl{a, (b - a) / len, len, r.number("radius"), false, {}};
    if (!(cyl.radius > 0.0)) r.fail("radius", "must be > 0 m");
    if (type == "half_cylinder") {
      Vec3 open = r.vec3("open");
      open -= cyl.axis * core::dot(open, cyl.axis);
      if (!(core::norm(open) > 1e-12))
        r.fail("open", "must have a part perpendicular to the axis (start to end)");
      cyl.half = true;
      cyl.open = core::normalized(open);
    }
    w.shape = cyl;
  } else {
    r.fail("type", fmt::format("unknown wall type '{}'; allowed: plane, rectangle, cylinder, "
                               "half_cylinder, mesh",
                               type));
  }
  w.material = material_index(r, "material", materials);
  if (const auto t = r.optional_number("remove_at")) {
    if (!(*t >= 0.0)) r.fail("remove_at", fmt::format("must be >= 0 s, got {}", *t));
    w.remove_time = *t;
  }
  if (std::optional<io::TableReader> m = r.table("motion")) w.motion = read_motion(*m);
  w.name = r.string_or("name", type);
  r.finish();
  return w;
}

// Overlaps in the initial state, through periodic images too. A [[particles]] entry may
// overlap nothing. A dump is often a state saved mid-run, whose contacts overlap a little
// under the beads' weight: an overlap there is refused when the elastic energy it holds would
// send the pair apart faster than the typical speed the time step was checked for, which the
// run could not resolve (an overlap of hand-made positions; of a dump of other units).
void check_particles(const Case& c, std::vector<io::TableReader>& entries,
                     const std::string& dump_key, int dump_line) {
  state::ParticleStore store;
  for (const state::ParticleInit& p : c.particles)
    store.add(p, c.table.materials()[p.material].density);
  neighbor::VerletList list;
  list.build(store, 0.0, c.settings.box);
  const std::array<Vec3, 27> shifts = c.settings.box.shifts();
  const double speed = analyse_timing(c).typical_speed;
  auto name = [&](std::size_t i) {
    return i < entries.size()
               ? fmt::format("particle {} ({}, line {})", i, entries[i].path(), entries[i].line())
               : fmt::format("atom {} of the dump", i - entries.size() + 1);
  };
  // The speed the overlap's energy gives the pair, and whether it is refused.
  auto too_fast = [&](std::size_t i, double launch) {
    return i < entries.size() || launch > speed;
  };
  auto refuse = [&](std::size_t i, const std::string& message) {
    if (i < entries.size()) entries[i].fail("position", message);
    throw core::InputError(dump_key, dump_line, fmt::format("{}: {}", dump_key, message));
  };
  for (std::size_t i = 0; i < store.size(); ++i) {
    for (std::uint32_t k = list.first[i]; k < list.first[i + 1]; ++k) {
      const std::uint32_t j = list.second[k];
      const Vec3 shift = c.settings.box.any() ? shifts[list.image[k]] : Vec3{};
      const double gap = core::norm(store.x[j] + shift - store.x[i]);
      const double overlap = store.radius[i] + store.radius[j] - gap;
      if (!(overlap > 0.0)) continue;
      const double mi = store.is_fixed(i) ? 0.0 : store.mass[i];
      const double mj = store.is_fixed(j) ? 0.0 : store.mass[j];
      const double m_eff = mi > 0.0 && mj > 0.0 ? mi * mj / (mi + mj) : std::max(mi, mj);
      const double r_eff = store.radius[i] * store.radius[j] / (store.radius[i] + store.radius[j]);
      if (m_eff <= 0.0) continue;  // two glued beads never move
      const double energy = contact::overlap_energy(c.table, store.material[i], store.material[j],
                                                    m_eff, r_eff, overlap);
      const double launch = std::sqrt(2.0 * energy / m_eff);
      if (!too_fast(std::max<std::size_t>(i, j), launch)) continue;
      refuse(
          std::max<std::size_t>(i, j),
          fmt::format("{} overlaps {}{} by {:.4g} m ({:.3g} % of the smaller diameter; centres "
                      "{:.6g} m apart, radii add to {:.6g} m){}",
                      name(std::max<std::size_t>(i, j)), name(std::min<std::size_t>(i, j)),
                      c.settings.box.any() && list.image[k] != neighbor::kNoShift
                          ? " through the periodic boundary"
                          : "",
                      overlap, 100.0 * overlap / (2.0 * std::min(store.radius[i], store.radius[j])),
                      gap, store.radius[i] + store.radius[j],
                      i < entries.size() && j < entries.size()
                          ? ""
                          : fmt::format(": its elastic energy would part them at {:.3g} m/s, "
                                        "beyond the {:.3g} m/s the time step is checked for",
                                        launch, speed)));
    }
  }
  for (std::size_t i = 0; i < store.size(); ++i) {
    if (store.is_fixed(i)) continue;
    for (const geometry::Wall& w : c.walls) {
      const double d = geometry::nearest_at(w, store.x[i], 0.0).distance;
      if (!(d < store.radius[i])) continue;
      const double overlap = store.radius[i] - d;
      const double launch =
          std::sqrt(2.0 *
                    contact::overlap_energy(c.table, store.material[i], w.material, store.mass[i],
                                            store.radius[i], overlap) /
                    store.mass[i]);
      if (!too_fast(i, launch)) continue;
      refuse(i, fmt::format("{} overlaps wall '{}' (centre {:.6g} m from it, radius {:.6g} m){}",
                            name(i), w.name, d, store.radius[i],
                            i < entries.size()
                                ? ""
                                : fmt::format(": its elastic energy would push it off at {:.3g} "
                                              "m/s, beyond the {:.3g} m/s the time step is "
                                              "checked for",
                                              launch, speed)));
    }
  }
}

// Sizes that look like millimetres read as metres.
void add_unit_warnings(Case& c) {
  for (const state::Species& sp : c.species) {
    if (sp.diameter > 0.1)
      c.warnings.push_back(fmt::format(
          "a bead {:.4g} m across ({} species): Talus takes SI units, so this is {:.4g} mm; did "
          "you mean mm?",
          sp.diameter, state::species_label(sp, c.table.materials()[sp.material].name),
          1e3 * sp.diameter));
  }
  const bool domain = !(c.settings.domain_lo == c.settings.domain_hi);
  for (int a = 0; domain && a < 3; ++a) {
    const double size = c.settings.domain_hi[a] - c.settings.domain_lo[a];
    if (size > 1000.0) {
      c.warnings.push_back(fmt::format(
          "the domain is {:.4g} m along {}, over 1 km: Talus takes SI units; did you mean mm?",
          size, "xyz"[a]));
      break;
    }
  }
}

void check_time_step(const Case& c, io::TableReader& sim) {
  const TimingReport t = analyse_timing(c);
  const double dt = c.settings.time_step;
  for (const SpeciesTiming& s : t.species) {
    const double steps = s.contact_time / dt;
    const std::string who = fmt::format("{} spheres of {:.4g} m", s.material, s.diameter);
    if (steps < kMinStepsPerContact)
      sim.fail("time_step",
               fmt::format("{:.3g} s cannot resolve a contact of {}: it lasts {:.3g} s at {:.3g} "
                           "m/s, only {:.2g} steps (at least {:.0f} needed, {:.0f} advised)",
                           dt, who, s.contact_time, t.typical_speed, steps, kMinStepsPerContact,
                           kWarnStepsPerContact));
  }
  // After the time step's own test, which names the likelier mistake.
  if (c.end_time < dt)
    sim.fail("end_time", fmt::format("{} s is less than one time step ({} s): the run would make "
                                     "no step",
                                     c.end_time, dt));
}

void add_warnings(Case& c) {
  const TimingReport t = analyse_timing(c);
  const double dt = c.settings.time_step;
  if (c.end_time / dt > kWarnSteps)
    c.warnings.push_back(fmt::format(
        "simulation.end_time = {:.3g} s is {:.3g} steps of {:.3g} s, more than 10^12: years of "
        "computing at any speed",
        c.end_time, c.end_time / dt, dt));
  for (const SpeciesTiming& s : t.species) {
    const std::string who = fmt::format("{} spheres of {:.4g} m", s.material, s.diameter);
    if (dt > kWarnRayleighFraction * s.rayleigh_time)
      c.warnings.push_back(
          fmt::format("simulation.time_step = {:.3g} s is {:.2f} of the Rayleigh "
                      "time of {} (advised: below {})",
                      dt, dt / s.rayleigh_time, who, kWarnRayleighFraction));
    if (s.contact_time / dt < kWarnStepsPerContact)
      c.warnings.push_back(
          fmt::format("a contact of {} spans only {:.1f} steps at {:.3g} m/s "
                      "(advised: at least {:.0f})",
                      who, s.contact_time / dt, t.typical_speed, kWarnStepsPerContact));
  }
}

// [simulation]'s time step, end time and gravity (a chute case's gravity comes from [chute]).
void read_times_and_gravity(io::TableReader& sim, bool chute, Case& c) {
  c.settings.time_step = sim.number("time_step");
  if (!(c.settings.time_step > 0.0))
    sim.fail("time_step", fmt::format("must be > 0 s, got {}", c.settings.time_step));
  c.end_time = sim.number("end_time");
  if (!(c.end_time > 0.0)) sim.fail("end_time", fmt::format("must be > 0 s, got {}", c.end_time));

  if (chute && sim.has("gravity"))
    sim.fail(
        "gravity",
        "a chute case tilts gravity by chute.inclination_deg; set its size with chute.gravity");
  c.settings.gravity = chute ? Vec3{} : sim.vec3_or("gravity", {0.0, 0.0, -9.81});
}

std::vector<state::Material> read_materials(io::TableReader& root) {
  std::vector<state::Material> materials;
  for (io::TableReader& m : root.tables("materials")) {
    materials.push_back(read_material(m));
    for (std::size_t i = 0; i + 1 < materials.size(); ++i) {
      if (materials[i].name == materials.back().name)
        m.fail("name", fmt::format("material '{}' is defined twice", materials.back().name));
    }
  }
  if (materials.empty()) root.fail("materials", "at least one [[materials]] entry is needed");
  return materials;
}

// The [[particles]] entries into c.particles (and their species); d_max becomes the largest
// diameter. Returns the entries, for the checks that name them.
std::vector<io::TableReader> read_particles(io::TableReader& root,
                                            const std::vector<state::Material>& materials, Case& c,
                                            double& d_max) {
  std::vector<io::TableReader> entries = root.tables("particles");
  for (io::TableReader& e : entries) {
    state::ParticleInit p;
    p.material = material_index(e, "material", materials);
    const double d = e.number("diameter");
    if (!(d > 0.0)) e.fail("diameter", fmt::format("must be > 0 m, got {}", d));
    p.radius = 0.5 * d;
    d_max = std::max(d_max, d);
    p.species = species_index(c.species, p.material, d);
    p.position = e.vec3("position");
    p.velocity = e.vec3_or("velocity", {});
    p.angular_velocity = e.vec3_or("angular_velocity", {});
    e.finish();
    c.particles.push_back(p);
  }
  return entries;
}

void read_periodic(io::TableReader& per, neighbor::PeriodicBox& box) {
  const std::vector<std::string> axes = per.string_list("axes");
  for (const std::string& a : axes) {
    if (a != "x" && a != "y" && a != "z")
      per.fail("axes", fmt::format("'{}' is not an axis: x, y or z", a));
    box.periodic[a[0] - 'x'] = true;
  }
  box.lo = per.vec3("lo");
  box.hi = per.vec3("hi");
  for (int a = 0; a < 3; ++a) {
    if (box.periodic[a] && !(box.hi[a] > box.lo[a]))
      per.fail("hi", "must exceed lo along every periodic axis");
  }
  per.finish();
}

// Every material pair that can meet (particles with particles, particles with walls) needs its
// [[contacts]] entry.
void check_pairs_defined(io::TableReader& root, const Case& c) {
  const std::vector<state::Material>& materials = c.table.materials();
  std::vector<char> used(materials.size(), 0);
  for (const auto& p : c.particles) used[p.material] = 1;
  for (const auto& in : c.inserts) {
    for (const auto& s : in.species) used[s.material] = 1;
  }
  std::vector<char> wall(materials.size(), 0);
  for (const auto& w : c.walls) wall[w.material] = 1;
  if (c.chute) {
    // The chute's wall and its roughness spheres (fixed particles, which meet only the
    // moving beads), and its beads.
    wall[c.chute->chute.material] = 1;
    if (c.chute->roughness) wall[c.chute->roughness->material] = 1;
    for (const auto* feed : {c.chute->fill ? &c.chute->fill->mix : nullptr,
                             c.chute->inflow ? &c.chute->inflow->mix : nullptr}) {
      if (feed)
        for (const auto& m : *feed) used[m.material] = 1;
    }
  }
  for (std::size_t a = 0; a < materials.size(); ++a) {
    if (!used[a]) continue;
    for (std::size_t b = 0; b < materials.size(); ++b) {
      const bool wall_material = wall[b] != 0;
      if ((used[b] || wall_material) && !c.table.has(a, b))
        root.fail("contacts", fmt::format("no [[contacts]] entry between '{}' and '{}'",
                                          materials[a].name, materials[b].name));
    }
  }
}

// The neighbour skin (default a fifth of the largest diameter d_max), the overlap limit, the
// re-ordering, and the periodic box's size against the cut-off.
void read_neighbor_settings(io::TableReader& sim, double d_max, Case& c) {
  const double default_skin = d_max > 0.0 ? 0.2 * d_max : 0.0;
  c.settings.skin = sim.number_or("neighbor_skin", default_skin);
  // Output names particles by id, so a case run can let their slots follow space.
  c.settings.reorder_every = kReorderEvery;
  c.settings.max_overlap = sim.number_or("max_overlap", c.settings.max_overlap);
  if (c.settings.box.any()) {
    for (int a = 0; a < 3; ++a) {
      if (c.settings.box.periodic[a] && c.settings.box.length(a) < 3.0 * (d_max + c.settings.skin))
        sim.fail("periodic",
                 fmt::format("the periodic box is {:.4g} m along {}, less than 3 cut-offs of "
                             "{:.4g} m (largest diameter plus skin)",
                             c.settings.box.length(a), "xyz"[a], d_max + c.settings.skin));
    }
  }
  if (!(c.settings.max_overlap > 0.0 && c.settings.max_overlap < 1.0))
    sim.fail("max_overlap", fmt::format("must be in (0, 1) (of the smaller diameter), got {}",
                                        c.settings.max_overlap));
  if (!(c.settings.skin >= 0.0))
    sim.fail("neighbor_skin", fmt::format("must be >= 0 m, got {}", c.settings.skin));
}

void read_domain(io::TableReader& domain, bool chute, engine::Settings& s) {
  if (chute) domain.fail("lo", "a chute case's domain is the chute: leave simulation.domain out");
  s.domain_lo = domain.vec3("lo");
  s.domain_hi = domain.vec3("hi");
  for (int a = 0; a < 3; ++a) {
    if (!(s.domain_lo[a] < s.domain_hi[a]))
      domain.fail("hi", fmt::format("must exceed lo along {} ({} >= {})", "xyz"[a], s.domain_lo[a],
                                    s.domain_hi[a]));
  }
  domain.finish();
}

void read_checkpoint(io::TableReader& ck, engine::CheckpointSpec& spec) {
  spec.every = ck.number_or("every", spec.every);
  spec.every_wall = ck.number_or("every_wall", spec.every_wall);
  spec.keep = static_cast<int>(ck.integer_or("keep", spec.keep));
  spec.at_end = ck.boolean_or("at_end", spec.at_end);
  if (!(spec.every >= 0.0))
    ck.fail("every", fmt::format("must be >= 0 s of simulated time (0: none), got {}", spec.every));
  if (!(spec.every_wall >= 0.0))
    ck.fail("every_wall",
            fmt::format("must be >= 0 s of wall time (0: none), got {}", spec.every_wall));
  if (spec.keep < 2 || spec.keep > 100)
    ck.fail("keep", fmt::format("must be 2 to 100 (the newest are kept; a damaged newest "
                                "one falls back to the one before), got {}",
                                spec.keep));
  ck.finish();
}

}  // namespace

// The facets of an STL file placed in the case: scaled about the file's origin, rotated about
// it, then moved by `translate`.
geometry::TriangleMesh read_mesh(io::TableReader& r, Case& c) {
  std::filesystem::path file = r.string("file");
  if (file.is_relative()) file = std::filesystem::path(c.file).parent_path() / file;
  const double scale = r.number_or("scale", 1.0);
  if (!(scale > 0.0)) r.fail("scale", fmt::format("must be > 0, got {}", scale));
  const Vec3 translate = r.vec3_or("translate", {});
  core::Rotation rotation;
  if (std::optional<io::TableReader> rot = r.table("rotate")) {
    const Vec3 axis = unit(*rot, "axis");
    const double angle = rot->number("angle_deg");
    if (!std::isfinite(angle)) rot->fail("angle_deg", "must be a finite number of degrees");
    rot->finish();
    rotation = core::Rotation::about(axis, angle * std::numbers::pi / 180.0);
  }
  io::StlFile stl = io::read_stl(file.string(), r.key_path("file"));
  for (geometry::Facet& f : stl.facets) {
    for (Vec3* v : {&f.a, &f.b, &f.c}) *v = rotation.apply(*v * scale) + translate;
  }
  geometry::MeshRepairs repairs;
  try {
    geometry::TriangleMesh mesh = geometry::TriangleMesh::make(stl.facets, &repairs);
    if (repairs.merged_corners > 0)
      c.warnings.push_back(fmt::format(
          "{} = {}: {} facet corners lay within {:.3g} m of a vertex but not on it; they were "
          "merged into it",
          r.key_path("file"), file.string(), repairs.merged_corners, repairs.tolerance));
    return mesh;
  } catch (const geometry::MeshError& e) {
    r.fail("file",
           fmt::format("{}: {}: {}", file.string(), io::facet_place(stl, e.facet), e.detail));
  } catch (const std::invalid_argument& e) {
    r.fail("file", fmt::format("{}: {}", file.string(), e.what()));
  }
}

// Without simulation.domain, a box around the initial particles and the insertion regions with
// a margin of 1 m or twice their largest extent on every side, whichever is more: wide enough
// for any flow the case sets up, narrow enough to stop a particle flung off before its numbers
// overflow. With one, every initial particle and insertion region must lie inside.
void check_domain(Case& c, std::optional<io::TableReader>& domain,
                  const std::vector<io::TableReader>& entries) {
  // What must be inside: each point, with who it is.
  std::vector<std::pair<Vec3, std::string>> points;
  for (std::size_t i = 0; i < c.particles.size(); ++i)
    points.emplace_back(c.particles[i].position, "");
  for (const insert::InsertSpec& in : c.inserts) {
    points.emplace_back(in.region.lo, in.key + ".region");
    points.emplace_back(in.region.hi, in.key + ".region");
  }
  if (points.empty()) return;
  if (domain) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vec3 x = points[i].first;
      for (int a = 0; a < 3; ++a) {
        if (c.settings.box.periodic[a]) continue;
        if (x[a] < c.settings.domain_lo[a] || x[a] > c.settings.domain_hi[a]) {
          const std::string what =
              points[i].second.empty()
                  ? fmt::format("particle {} at ({}, {}, {}) m is outside it", i, x.x, x.y, x.z)
                  : fmt::format("{} reaches ({}, {}, {}) m, outside it", points[i].second, x.x, x.y,
                                x.z);
          if (i < entries.size()) entries[i].fail("position", "outside simulation.domain: " + what);
          domain->fail("lo", what);
        }
      }
    }
    return;
  }
  Vec3 lo = points[0].first, hi = lo;
  for (const auto& [x, who] : points) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], x[a]);
      hi[a] = std::max(hi[a], x[a]);
    }
  }
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  const double margin = std::max(1.0, 2.0 * extent);
  for (int a = 0; a < 3; ++a) {
    c.settings.domain_lo[a] = lo[a] - margin;
    c.settings.domain_hi[a] = hi[a] + margin;
  }
}

Case parse_case(std::string_view text, const std::string& name,
                const std::vector<std::string>& overrides) {
  Case c;
  c.file = name;
  c.resolved = io::parse_toml_text(text, name);
  for (const std::string& o : overrides) io::apply_override(c.resolved, o);
  io::TableReader root(c.resolved, "", name);

  auto sim = root.table("simulation");
  if (!sim)
    root.fail("simulation", "the case needs a [simulation] table with time_step and end_time");
  const bool chute = root.has("chute");
  if (chute && sim->has("periodic"))
    sim->fail("periodic",
              "simulation.periodic with [chute]: a chute is made periodic along s by "
              "chute.periodic = true (and across t by a flat cross-section); leave "
              "simulation.periodic out");
  read_times_and_gravity(*sim, chute, c);
  const std::vector<state::Material> materials = read_materials(root);
  c.table = contact::PairTable(materials);
  read_contacts(root, c.table);
  double d_max = 0.0;
  std::vector<io::TableReader> particle_entries = read_particles(root, materials, c, d_max);
  if (auto per = sim->table("periodic")) read_periodic(*per, c.settings.box);
  int dump_line = 0;
  if (auto init = root.table("initial_state")) {
    dump_line = init->line_of("file");
    read_initial_state(*init, c, materials, d_max);
  }
  for (io::TableReader& e : root.tables("walls")) c.walls.push_back(read_wall(e, materials, c));
  if (chute) {
    if (!c.walls.empty()) root.fail("walls", "a chute case builds its own walls from [chute]");
    read_chute_case(root, c, materials);
    for (const state::Species& sp : c.species) d_max = std::max(d_max, sp.diameter);
  }
  if (c.walls.size() > 0xffff) root.fail("walls", "at most 65535 walls");
  read_inserts(root, c, materials);
  for (const insert::InsertSpec& in : c.inserts) d_max = std::max(d_max, in.largest_diameter());
  read_outlets(root, c);

  check_pairs_defined(root, c);
  read_neighbor_settings(*sim, d_max, c);
  std::optional<io::TableReader> domain = sim->table("domain");
  if (domain) read_domain(*domain, chute, c.settings);
  sim->finish();

  if (auto out = root.table("output")) read_outputs(*out, c);
  read_fields(root, c);
  read_sensors(root, c);
  add_default_outputs(c);
  if (auto ck = root.table("checkpoint")) read_checkpoint(*ck, c.checkpoint);
  root.finish();

  if (!chute) check_domain(c, domain, particle_entries);
  check_particles(c, particle_entries, "initial_state.file", dump_line);
  add_unit_warnings(c);
  check_time_step(c, *sim);
  add_warnings(c);
  return c;
}

Case load_case(const std::string& file, const std::vector<std::string>& overrides) {
  return parse_case(io::read_text_file(file), file, overrides);
}

TimingReport analyse_timing(const Case& c) {
  TimingReport r;
  r.typical_speed = 1.0;
  for (const auto& p : c.particles)
    r.typical_speed = std::max(r.typical_speed, core::norm(p.velocity));
  for (const auto& in : c.inserts)
    r.typical_speed = std::max(r.typical_speed, core::norm(in.velocity));
  for (const auto& w : c.walls)
    r.typical_speed = std::max(r.typical_speed, geometry::fastest_speed(w));
  const auto& mats = c.table.materials();
  for (const state::Species& sp : c.species) {
    SpeciesTiming s;
    const state::Material& m = mats[sp.material];
    const double radius = 0.5 * sp.smallest();
    s.material = m.name;
    s.label = state::species_label(sp, m.name);
    s.diameter = sp.smallest();
    s.count = static_cast<std::size_t>(
        std::count_if(c.particles.begin(), c.particles.end(),
                      [&](const auto& p) { return &c.species[p.species] == &sp; }));
    s.rayleigh_time = contact::rayleigh_time(radius, m);
    const double mass = core::sphere_mass(radius, m.density);
    // The shortest of its contacts with an equal sphere and with each wall material.
    s.contact_time = std::numeric_limits<double>::infinity();
    if (c.table.has(sp.material, sp.material)) {
      s.contact_time = contact::contact_time(c.table, sp.material, sp.material, 0.5 * mass,
                                             0.5 * radius, r.typical_speed);
    }
    for (const auto& w : c.walls) {
      s.contact_time = std::min(
          s.contact_time,
          contact::contact_time(c.table, sp.material, w.material, mass, radius, r.typical_speed));
    }
    r.species.push_back(s);
  }
  return r;
}

}  // namespace talus::config
