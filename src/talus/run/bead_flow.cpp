#include "talus/run/bead_flow.hpp"

#include <fmt/format.h>

#include "talus/io/atomic_file.hpp"

namespace talus::run {

BeadFlow::BeadFlow(const config::Case& c) {
  for (const insert::InsertSpec& s : c.inserts) {
    inserts.push_back(std::make_unique<insert::Insertion>(s));
    updaters.push_back(inserts.back().get());
  }
  for (const insert::OutletSpec& s : c.outlets) {
    outlets.push_back(std::make_unique<insert::Outlet>(s));
    updaters.push_back(outlets.back().get());
  }
}

void BeadFlow::start(engine::Simulation& sim) {
  for (auto& in : inserts) in->update(sim);
}

std::size_t BeadFlow::inserted() const {
  std::size_t n = 0;
  for (const auto& in : inserts) {
    for (const insert::Inserted& s : in->inserted()) n += s.count;
  }
  return n;
}

std::size_t BeadFlow::taken_out() const {
  std::size_t n = 0;
  for (const auto& o : outlets) n += o->records().size();
  return n;
}

void BeadFlow::gather(const engine::Simulation& sim) {
  for (const auto& o : outlets) o->gather(sim);
}

void BeadFlow::save(core::ArchiveWriter& out) const {
  out.section("bead-flow");
  for (const engine::Updater* u : updaters) u->save(out);
}

void BeadFlow::restore(core::ArchiveReader& in) {
  in.expect_section("bead-flow");
  for (engine::Updater* u : updaters) u->restore(in);
}

namespace {

std::vector<std::string> labels(const config::Case& c) {
  std::vector<std::string> out;
  for (const state::Species& sp : c.species)
    out.push_back(state::species_label(sp, c.table.materials()[sp.material].name));
  return out;
}

const char* amount_name(insert::InsertSpec::Amount a) {
  switch (a) {
    case insert::InsertSpec::Amount::kCount:
      return "count";
    case insert::InsertSpec::Amount::kMass:
      return "mass";
    case insert::InsertSpec::Amount::kVolumeFraction:
      return "volume_fraction";
    case insert::InsertSpec::Amount::kRate:
      return "rate";
  }
  return "";
}

}  // namespace

void add_insertions(toml::table& summary, const config::Case& c,
                    std::span<const insert::Insertion* const> insertions, double time) {
  const std::vector<std::string> label = labels(c);
  toml::array inserts;
  for (const insert::Insertion* in : insertions) {
    const insert::InsertSpec& s = in->spec();
    toml::array species;
    double mass = 0.0;
    std::int64_t count = 0;
    for (std::size_t k = 0; k < s.species.size(); ++k) {
      const insert::Inserted& got = in->inserted()[k];
      mass += got.mass;
      count += static_cast<std::int64_t>(got.count);
      toml::table t{{"species", label[s.species[k].species]},
                    {"mass_fraction", s.species[k].fraction},
                    {"mass_due", s.species[k].fraction * in->due_mass()},
                    {"mass", got.mass},
                    {"count", static_cast<std::int64_t>(got.count)}};
      const insert::SizeSampler& sampler = in->samplers()[k];
      if (!sampler.sizes().is_single()) {
        // The size classes: bounds, the mass share asked for and the share inserted.
        toml::array bounds, asked, got_share;
        for (double b : sampler.sizes().class_bounds()) bounds.push_back(b);
        for (double f : sampler.class_shares()) asked.push_back(f);
        for (double m : sampler.class_mass())
          got_share.push_back(got.mass > 0.0 ? m / got.mass : 0.0);
        t.insert("class_bounds", bounds);
        t.insert("class_share_asked", asked);
        t.insert("class_share_inserted", got_share);
      }
      species.push_back(t);
    }
    inserts.push_back(toml::table{{"entry", s.key},
                                  {"amount", amount_name(s.amount)},
                                  {"target", s.target},
                                  {"mass_due", in->due_mass()},
                                  {"mass", mass},
                                  {"count", count},
                                  {"finished", in->finished()},
                                  {"species", species}});
    // A rate whose stop has passed with beads still owed: its region could not take them.
    const bool behind =
        !in->finished() && s.amount == insert::InsertSpec::Amount::kRate && time >= s.stop;
    if (auto* w = summary["warnings"].as_array(); w && behind)
      w->push_back(fmt::format(
          "{}: {:.4g} kg of the {:.4g} kg due found no place in its region by the end (the "
          "beads wait there for room): the region is too small for the rate, or buried; widen "
          "or raise it, or give the beads a faster start",
          s.key, in->due_mass() - mass, in->due_mass()));
  }
  if (!inserts.empty()) summary.insert_or_assign("insertion", inserts);
}

void add_bead_flow(toml::table& summary, const config::Case& c, const BeadFlow& flow, double time) {
  std::vector<const insert::Insertion*> inserts;
  for (const auto& in : flow.inserts) inserts.push_back(in.get());
  add_insertions(summary, c, inserts, time);
  const std::vector<std::string> label = labels(c);
  toml::array outlets;
  for (std::size_t k = 0; k < flow.outlets.size(); ++k) {
    const insert::Outlet& o = *flow.outlets[k];
    std::vector<double> t, m;
    std::vector<std::vector<double>> ts(c.species.size()), ms(c.species.size());
    std::vector<std::int64_t> n(c.species.size(), 0);
    for (const insert::OutletRecord& r : o.records()) {
      t.push_back(r.time);
      m.push_back(r.mass);
      ts[r.species].push_back(r.time);
      ms[r.species].push_back(r.mass);
      ++n[r.species];
    }
    double total = 0.0;
    for (double x : m) total += x;
    toml::array species;
    for (std::size_t s = 0; s < c.species.size(); ++s) {
      if (n[s] == 0) continue;
      double sm = 0.0;
      for (double x : ms[s]) sm += x;
      species.push_back(toml::table{{"species", label[s]},
                                    {"count", n[s]},
                                    {"mass", sm},
                                    {"steady_rate", insert::steady_rate(ts[s], ms[s])}});
    }
    outlets.push_back(toml::table{{"name", o.spec().name},
                                  {"file", fmt::format("outlet_{}.csv", k + 1)},
                                  {"count", static_cast<std::int64_t>(t.size())},
                                  {"mass", total},
                                  {"first", t.empty() ? 0.0 : t.front()},
                                  {"last", t.empty() ? 0.0 : t.back()},
                                  {"steady_rate", insert::steady_rate(t, m)},
                                  {"species", species}});
  }
  if (!outlets.empty()) summary.insert_or_assign("outlets", outlets);
}

void write_outlet_files(const std::filesystem::path& dir, const config::Case& c,
                        const BeadFlow& flow) {
  const std::vector<std::string> label = labels(c);
  for (std::size_t k = 0; k < flow.outlets.size(); ++k) {
    std::string out = "time,id,species,label,mass,diameter,x,y,z,vx,vy,vz\n";
    for (const insert::OutletRecord& r : flow.outlets[k]->records()) {
      out +=
          fmt::format("{:.9g},{},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g}\n",
                      r.time, r.id, r.species, label[r.species], r.mass, r.diameter, r.position.x,
                      r.position.y, r.position.z, r.velocity.x, r.velocity.y, r.velocity.z);
    }
    io::write_file_atomically(dir / fmt::format("outlet_{}.csv", k + 1), out);
  }
}

}  // namespace talus::run
