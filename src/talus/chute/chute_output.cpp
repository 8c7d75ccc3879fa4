#include "talus/chute/chute_output.hpp"

#include <fmt/format.h>

#include <cmath>

#include "talus/io/atomic_file.hpp"
#include "talus/measure/segregation.hpp"

namespace talus::chute {

namespace {

// Count columns and tables leave the glued beads out: they never leave the chute.
toml::table collection_table(const chute::Collection& col, const std::vector<std::string>& labels,
                             const std::vector<char>& moving) {
  toml::array bins;
  for (std::size_t b = 0; b < col.bins.size(); ++b) {
    toml::table counts;
    for (std::size_t k = 0; k < labels.size(); ++k)
      if (moving[k]) counts.insert(labels[k], static_cast<std::int64_t>(col.bins[b].counts[k]));
    bins.push_back(toml::table{{"index", static_cast<std::int64_t>(b + 1)},
                               {"mass", col.bins[b].mass},
                               {"counts", counts},
                               {"phi", col.bins[b].phi}});
  }
  toml::table t{
      {"method", col.method}, {"segregation_intensity", col.segregation_intensity}, {"bins", bins}};
  if (col.method == "ballistic") {
    toml::array walls;
    for (double w : col.walls) walls.push_back(w);
    t.insert("walls", walls);
    t.insert("walls_from", col.walls_from_mass_split ? "equal mass split" : "case file");
  }
  return t;
}

toml::table layer_table(const LayerSplit& l) {
  toml::array phi, volume;
  for (int k = 0; k < 3; ++k) {
    phi.push_back(l.phi[k]);
    volume.push_back(l.volume[k]);
  }
  return toml::table{{"samples", static_cast<std::int64_t>(l.samples)},
                     {"time", l.samples ? l.time : measure::kNoData},
                     {"travelled", l.samples ? l.travelled : measure::kNoData},
                     {"phi", phi},
                     {"volume", volume},
                     {"segregation_intensity", l.segregation_intensity}};
}

}  // namespace

std::vector<char> moving_species(const ChuteInput& c) {
  std::vector<char> out;
  for (const state::Species& s : c.species) out.push_back(!s.fixed);
  return out;
}

std::vector<std::string> species_labels(const ChuteInput& c) {
  std::vector<std::string> out;
  for (const state::Species& s : c.species)
    out.push_back(state::species_label(s, c.table.materials()[s.material].name));
  return out;
}

void write_chute_files(const std::filesystem::path& dir, const ChuteInput& c,
                       const ChuteResult& r) {
  const auto labels = species_labels(c);
  const auto moving = moving_species(c);
  // A periodic chute has no exit: no bins, exit records or discharge.
  if (!c.chute.chute.periodic) write_exit_files(dir, labels, moving, r);
  write_monitor_files(dir, labels, moving, r);
  io::write_file_atomically(dir / "chute.vtp", chute_vtp(geometry::Chute(c.chute.chute)));
}

void write_exit_files(const std::filesystem::path& dir, const std::vector<std::string>& labels,
                      const std::vector<char>& moving, const ChuteResult& r) {
  {
    std::string out = "method,bin,mass";
    for (std::size_t k = 0; k < labels.size(); ++k)
      if (moving[k]) out += ",count_" + labels[k];
    out += ",phi\n";
    for (const chute::Collection* col : {&r.layers, &r.ballistic}) {
      for (std::size_t b = 0; b < col->bins.size(); ++b) {
        out += fmt::format("{},{},{:.9g}", col->method, b + 1, col->bins[b].mass);
        for (std::size_t k = 0; k < labels.size(); ++k)
          if (moving[k]) out += fmt::format(",{}", col->bins[b].counts[k]);
        out += fmt::format(",{:.6g}\n", col->bins[b].phi);
      }
    }
    io::write_file_atomically(dir / "bins.csv", out);
  }
  {
    std::string out = "time,id,species,mass,s,t,n,vs,vt,vn,height\n";
    for (const auto& e : r.records)
      out += fmt::format("{:.7g},{},{},{:.6g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g}\n",
                         e.time, e.id, labels[e.species], e.mass, e.position.x, e.position.y,
                         e.position.z, e.velocity.x, e.velocity.y, e.velocity.z, e.height);
    io::write_file_atomically(dir / "exit.csv", out);
  }
  {
    // Mass out of the exit against time, every 10 ms from the release.
    std::vector<double> times;
    for (const auto& e : r.records) times.push_back(e.time);
    std::string out = "time,mass_out,count_out\n";
    std::vector<std::size_t> order(r.records.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(),
              [&](auto a, auto b) { return r.records[a].time < r.records[b].time; });
    double mass = 0.0;
    std::size_t k = 0;
    const int samples = static_cast<int>(std::ceil(r.flow_time / 0.01));
    for (int s = 0; s <= samples; ++s) {
      const double t = 0.01 * s;
      while (k < order.size() && r.records[order[k]].time <= t) mass += r.records[order[k++]].mass;
      out += fmt::format("{:.4f},{:.9g},{}\n", t, mass, k);
    }
    io::write_file_atomically(dir / "discharge.csv", out);
  }
}

void write_monitor_files(const std::filesystem::path& dir, const std::vector<std::string>& labels,
                         const std::vector<char>& moving, const ChuteResult& r) {
  for (std::size_t m = 0; m < r.monitors.size(); ++m) {
    std::string out = "time,phi,depth,packing,speed,phi_layer_1,phi_layer_2,phi_layer_3";
    for (std::size_t k = 0; k < labels.size(); ++k)
      if (moving[k])
        out +=
            fmt::format(",count_{0},vs_{0},vt_{0},vn_{0},vs_sd_{0},vt_sd_{0},vn_sd_{0}", labels[k]);
    out += "\n";
    for (const auto& s : r.monitors[m].samples()) {
      out +=
          fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}", s.time, s.phi,
                      s.depth, s.packing, s.speed, s.layer_phi[0], s.layer_phi[1], s.layer_phi[2]);
      for (std::size_t k = 0; k < labels.size(); ++k)
        if (moving[k])
          out += fmt::format(",{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}", s.count[k],
                             s.mean_velocity[k].x, s.mean_velocity[k].y, s.mean_velocity[k].z,
                             s.velocity_sd[k].x, s.velocity_sd[k].y, s.velocity_sd[k].z);
      out += "\n";
    }
    io::write_file_atomically(dir / fmt::format("monitor_{}.csv", m + 1), out);
  }
}

toml::table chute_summary(const ChuteInput& c, const ChuteResult& r) {
  const auto labels = species_labels(c);
  const chute::Collection& chosen =
      c.chute.collection.method == chute::CollectionSpec::Method::kLayers ? r.layers : r.ballistic;
  const bool periodic = c.chute.chute.periodic;
  toml::table fill{{"achieved_fraction", r.fill.achieved_fraction},
                   {"achieved_depth", r.fill.achieved_depth},
                   {"mass", r.fill.mass},
                   {"count", static_cast<std::int64_t>(r.fill.count)},
                   {"phi_bar", r.fill.phi_bar}};
  if (c.chute.fill) {
    if (r.fill.target_fraction) fill.insert("target_fraction", *r.fill.target_fraction);
    if (r.fill.target_depth) fill.insert("target_depth", *r.fill.target_depth);
    fill.insert("attempts", r.fill.attempts);
    fill.insert("settle_time", r.fill.settle_time);
    fill.insert("settled", r.fill.settled);
  } else {
    fill.insert_or_assign("mass", r.inflow_mass);
    fill.insert_or_assign("count", static_cast<std::int64_t>(r.inflow_count));
  }
  const auto& a = r.particles;
  const auto moving = moving_species(c);
  toml::table t = periodic ? toml::table{} : collection_table(chosen, labels, moving);
  t.insert("periodic", periodic);
  t.insert("fill", fill);
  // With [[insert]] entries besides the fill or inflow, S is measured against the mixture of
  // everything put in.
  if (!c.inserts.empty()) t.insert("phi_bar", r.phi_bar);
  t.insert("particles",
           toml::table{
               {"inserted", static_cast<std::int64_t>(a.inserted)},
               {"in_chute", static_cast<std::int64_t>(a.in_chute)},
               {"collected", static_cast<std::int64_t>(a.collected)},
               {"escaped", static_cast<std::int64_t>(a.escaped)},
               {"escaped_through_wall", static_cast<std::int64_t>(a.escaped_through_wall)},
               {"escaped_over_rim", static_cast<std::int64_t>(a.escaped_over_rim)},
               {"escaped_behind_upper_end", static_cast<std::int64_t>(a.escaped_behind_upper_end)},
               {"roughness_spheres", static_cast<std::int64_t>(a.roughness_spheres)},
               {"balanced", a.balanced()}});
  if (!periodic)
    t.insert("collection_methods",
             toml::table{{"layers", collection_table(r.layers, labels, moving)},
                         {"ballistic", collection_table(r.ballistic, labels, moving)}});
  t.insert("flow_time", r.flow_time);
  t.insert("emptied", r.emptied);
  toml::array species;
  for (std::size_t k = 0; k < labels.size(); ++k)
    species.push_back(toml::table{{"index", static_cast<std::int64_t>(k)},
                                  {"label", labels[k]},
                                  {"material", c.table.materials()[c.species[k].material].name},
                                  {"diameter", c.species[k].diameter},
                                  {"fixed", c.species[k].fixed}});
  t.insert("species", species);
  if (c.chute.by_bead())
    t.insert("small_species", fmt::format("below {:g} mm", 1e3 * c.chute.small.cut_diameter));
  else
    t.insert("small_species", labels[c.chute.small_species]);
  toml::table regime;
  for (const FlowRegime& g : r.regimes)
    regime.insert(g.where, toml::table{{"position", g.position},
                                       {"samples", static_cast<std::int64_t>(g.samples)},
                                       {"depth", g.depth},
                                       {"packing", g.packing},
                                       {"speed", g.speed},
                                       {"froude", g.froude},
                                       {"inertial_number", g.inertial},
                                       {"dense", g.dense()}});
  t.insert("regime", regime);
  if (periodic)
    t.insert("layers", toml::table{{"after_1m", layer_table(r.layers_after_1m)},
                                   {"steady", layer_table(r.layers_steady)}});
  return t;
}

std::string chute_vtp(const geometry::Chute& chute, int sections) {
  const auto& spec = chute.spec();
  const std::vector<geometry::Point2> outline = spec.section->outline();
  const std::size_t m = outline.size();
  std::string pts, polys, offsets;
  std::size_t n_points = 0, n_polys = 0;
  if (spec.mesh) {
    // A chute of a mesh is drawn as its facets, not its section at the gate swept along.
    for (const geometry::Facet& f : spec.mesh->facets()) {
      for (const core::Vec3& p : {f.a, f.b, f.c}) {
        pts += fmt::format("{:.6g} {:.6g} {:.6g}\n", p.x, p.y, p.z);
        ++n_points;
      }
      polys += fmt::format("{} {} {}\n", n_points - 3, n_points - 2, n_points - 1);
      offsets += fmt::format("{}\n", 3 * ++n_polys);
    }
  }
  for (int k = 0; !spec.mesh && k <= sections; ++k) {
    const double s = spec.length * k / sections, b = spec.base->elevation(s);
    for (const auto& q : outline) {
      pts += fmt::format("{:.6g} {:.6g} {:.6g}\n", s, q.t, q.n + b);
      ++n_points;
    }
  }
  for (int k = 0; !spec.mesh && k < sections; ++k)
    for (std::size_t j = 0; j + 1 < m; ++j) {
      const std::size_t a = k * m + j;
      polys += fmt::format("{} {} {} {}\n", a, a + 1, a + 1 + m, a + m);
      offsets += fmt::format("{}\n", 4 * ++n_polys);
    }
  return fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <PolyData>\n    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" "
      "NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n      <Points>\n        "
      "<DataArray "
      "type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n{}        </DataArray>\n      "
      "</Points>\n"
      "      <Polys>\n        <DataArray type=\"Int64\" Name=\"connectivity\" "
      "format=\"ascii\">\n{}        "
      "</DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n{}      "
      "  "
      "</DataArray>\n      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n",
      n_points, n_polys, pts, polys, offsets);
}

}  // namespace talus::chute

namespace talus::chute {

namespace {

// A number for a table, or a dash where there is no data (NaN).
std::string or_dash(double x, const char* format) {
  return std::isnan(x) ? std::string("—") : fmt::format(fmt::runtime(format), x);
}

// The regime table: where, depth, packing, speed, Fr, I, and what that makes the flow.
std::string regime_report(const toml::table& s) {
  const toml::table* regime = s["regime"].as_table();
  if (!regime || regime->empty()) return "";
  std::string out =
      fmt::format("\nflow regime:\n{:>9} {:>8} {:>9} {:>8} {:>8} {:>8} {:>9}  {}\n", "where", "s/m",
                  "depth/mm", "packing", "u/(m/s)", "Froude", "inertial", "flow");
  for (const char* where : {"bed", "midpoint", "exit"}) {  // down the chute, not by name
    if (!regime->contains(where)) continue;
    const toml::table& g = *(*regime)[where].as_table();
    const double fr = g["froude"].value_or(measure::kNoData);
    const std::string verdict =
        std::isnan(fr) ? "no flow seen"
                       : fmt::format("{}, {}", g["dense"].value_or(false) ? "dense" : "dilute",
                                     fr > 1.0 ? "supercritical" : "subcritical");
    out += fmt::format(
        "{:>9} {:>8.3f} {:>9} {:>8} {:>8} {:>8} {:>9}  {}\n", where, g["position"].value_or(0.0),
        or_dash(1e3 * g["depth"].value_or(measure::kNoData), "{:.2f}"),
        or_dash(g["packing"].value_or(measure::kNoData), "{:.3f}"),
        or_dash(g["speed"].value_or(measure::kNoData), "{:.3f}"), or_dash(fr, "{:.2f}"),
        or_dash(g["inertial_number"].value_or(measure::kNoData), "{:.3f}"), verdict);
  }
  return out;
}

// A periodic bed's three layers, as the paper's bins would see them.
std::string layers_report(const toml::table& s) {
  std::string out = fmt::format(
      "\nthe flow in thirds of its depth (1 = bottom):\n{:>36} {:>8} {:>8} {:>8} {:>8}\n", "",
      "phi_1", "phi_2", "phi_3", "S");
  for (const auto& [key, name] :
       {std::pair{"after_1m", "after a 1 m run"}, std::pair{"steady", "last fifth of the run"}}) {
    const toml::table* l = s["layers"][key].as_table();
    if (!l) continue;
    const toml::array* phi = (*l)["phi"].as_array();
    std::string when = (*l)["samples"].value_or(0) > 0
                           ? fmt::format("{} (t = {:.2f} s)", name, (*l)["time"].value_or(0.0))
                           : fmt::format("{} (not reached)", name);
    out += fmt::format("{:>36}", when);
    for (std::size_t k = 0; k < 3; ++k)
      out += fmt::format(
          " {:>8}",
          or_dash(phi ? (*phi)[k].value_or(measure::kNoData) : measure::kNoData, "{:.4f}"));
    out += fmt::format(" {:>8}\n",
                       or_dash((*l)["segregation_intensity"].value_or(measure::kNoData), "{:.4f}"));
  }
  return out;
}

}  // namespace

std::string chute_report(const toml::table& s) {
  std::string out;
  const auto& fill = *s["fill"].as_table();
  const bool periodic = s["periodic"].value_or(false);
  const std::string settled =
      fill["settled"].value_or(false) || fill["settle_time"].value_or(0.0) > 0.0
          ? fmt::format("settled for {:.3f} s", fill["settle_time"].value_or(0.0))
          : std::string("as placed, loose");
  if (periodic)
    out += fmt::format(
        "periodic chute; fill: bed surface {:.2f} mm above the base{} ({})\n",
        1e3 * fill["achieved_depth"].value_or(0.0),
        fill.contains("target_depth")
            ? fmt::format(", aimed at {:.2f} mm settled", 1e3 * fill["target_depth"].value_or(0.0))
            : std::string(),
        settled);
  else if (fill.contains("target_fraction"))
    out += fmt::format(
        "fill: target f = {:.3f}, achieved f = {:.3f} ({} attempt(s), settled for {:.3f} s)\n",
        fill["target_fraction"].value_or(0.0), fill["achieved_fraction"].value_or(0.0),
        fill["attempts"].value_or(0), fill["settle_time"].value_or(0.0));
  out += fmt::format("mixture: {} particles, {:.4g} kg, small-particle fraction phi_bar = {:.4f}\n",
                     fill["count"].value_or(0), fill["mass"].value_or(0.0),
                     fill["phi_bar"].value_or(0.0));
  const std::string chosen = s["method"].value_or(std::string());
  for (const char* method : {"ballistic", "layers"}) {
    if (periodic) break;  // no exit, no bins
    const auto& col = *s["collection_methods"][method].as_table();
    out += fmt::format("\n{} bins{}:\n", method, method == chosen ? " (the case's method)" : "");
    out += fmt::format("{:>4} {:>10} {:>8} {:>8}\n", "bin", "mass/g", "count", "phi");
    for (const auto& b : *col["bins"].as_array()) {
      const auto& t = *b.as_table();
      std::int64_t count = 0;
      for (auto&& [k, v] : *t["counts"].as_table()) count += v.value_or<std::int64_t>(0);
      out += fmt::format("{:>4} {:>10.2f} {:>8} {:>8}\n", t["index"].value_or(0),
                         1e3 * t["mass"].value_or(0.0), count,
                         or_dash(t["phi"].value_or(measure::kNoData), "{:.4f}"));
    }
    const double S = col["segregation_intensity"].value_or(measure::kNoData);
    out += fmt::format("segregation intensity S = {}\n",
                       std::isnan(S) ? "— (nothing collected)" : fmt::format("{:.4f}", S));
  }
  out += regime_report(s);
  if (periodic) out += layers_report(s);
  const auto& p = *s["particles"].as_table();
  const char* balance = p["balanced"].value_or(false) ? "" : "  (DOES NOT BALANCE)";
  if (periodic)
    out += fmt::format("\nparticles: {} inserted = {} in the chute + {} escaped{}\n",
                       p["inserted"].value_or(0), p["in_chute"].value_or(0),
                       p["escaped"].value_or(0), balance);
  else
    out += fmt::format("\nparticles: {} inserted = {} collected + {} in the chute + {} escaped{}\n",
                       p["inserted"].value_or(0), p["collected"].value_or(0),
                       p["in_chute"].value_or(0), p["escaped"].value_or(0), balance);
  out += fmt::format("flow time {:.3f} s{}; largest overlap {:.3g} of a diameter\n",
                     s["flow_time"].value_or(0.0),
                     s["emptied"].value_or(false) ? " (chute empty)" : " (end time reached)",
                     s["max_overlap_ratio"].value_or(0.0));
  return out;
}

}  // namespace talus::chute
