#include "talus/sweep/sweep_table.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <cmath>
#include <optional>

#include "talus/io/atomic_file.hpp"
#include "talus/measure/segregation.hpp"

namespace talus::sweep {

namespace {

struct RunRow {
  bool ok = false;
  double fill = 0.0, s = 0.0, s_ballistic = 0.0, s_layers = 0.0, wall = 0.0;
  double separation = 0.0, s_after_1m = 0.0;  // m; a periodic bed's S once it has run 1 m
  std::vector<double> phi, mass;
  std::int64_t inserted = 0, in_chute = 0, collected = 0, escaped = 0;
};

RunRow read_row(const std::filesystem::path& dir) {
  RunRow r;
  toml::table t;
  try {
    t = toml::parse_file((dir / "summary.toml").string());
  } catch (const std::exception&) {
    return r;
  }
  r.ok = true;
  const double none = measure::kNoData;
  r.fill = t["fill"]["achieved_fraction"].value_or(none);
  r.s = t["segregation_intensity"].value_or(none);
  r.s_ballistic = t["collection_methods"]["ballistic"]["segregation_intensity"].value_or(none);
  r.s_layers = t["collection_methods"]["layers"]["segregation_intensity"].value_or(none);
  r.wall = t["wall_time"].value_or(0.0);
  r.separation = t["segregation"]["separation"].value_or(none);
  r.s_after_1m = t["layers"]["after_1m"]["segregation_intensity"].value_or(none);
  if (t["periodic"].value_or(false)) {
    // No exit, no bins: the bed's thirds at its steady state stand in for them.
    r.s = t["layers"]["steady"]["segregation_intensity"].value_or(none);
    if (const toml::array* phi = t["layers"]["steady"]["phi"].as_array())
      for (const auto& p : *phi) {
        r.phi.push_back(p.value_or(none));
        r.mass.push_back(none);
      }
  }
  if (const toml::array* bins = t["bins"].as_array()) {
    for (const auto& b : *bins) {
      r.phi.push_back(b.as_table()->at_path("phi").value_or(none));
      r.mass.push_back(b.as_table()->at_path("mass").value_or(0.0));
    }
  }
  r.inserted = t["particles"]["inserted"].value_or<std::int64_t>(0);
  r.in_chute = t["particles"]["in_chute"].value_or<std::int64_t>(0);
  r.collected = t["particles"]["collected"].value_or<std::int64_t>(0);
  r.escaped = t["particles"]["escaped"].value_or<std::int64_t>(0);
  return r;
}

struct Stat {
  double mean = 0.0, sem = 0.0;
};

// Mean and standard error over the values that are data (not NaN); no data (NaN) for none,
// and a standard error only from two values or more.
Stat stat(const std::vector<double>& all) {
  std::vector<double> v;
  for (double x : all)
    if (!std::isnan(x)) v.push_back(x);
  Stat s{measure::kNoData, measure::kNoData};
  if (v.empty()) return s;
  s.mean = 0.0;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  if (v.size() > 1) {
    double var = 0.0;
    for (double x : v) var += (x - s.mean) * (x - s.mean);
    var /= static_cast<double>(v.size() - 1);
    s.sem = std::sqrt(var / static_cast<double>(v.size()));
  }
  return s;
}

// A mean and its standard error for a table: a dash for no data, the mean alone for one value.
std::string mean_pm(const Stat& s, const char* format) {
  if (std::isnan(s.mean)) return "—";
  const std::string m = fmt::format(fmt::runtime(format), s.mean);
  return std::isnan(s.sem) ? m + " (one run)"
                           : m + " +- " + fmt::format(fmt::runtime(format), s.sem);
}

std::string num(double x) { return fmt::format("{:.6g}", x); }

}  // namespace

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

namespace {

// A run's status in sweep.csv: done (its results read), failed, interrupted, or not run.
const char* status_name(RunOutcome::Status s, bool read) {
  switch (s) {
    case RunOutcome::Status::kInterrupted:
      return "interrupted";
    case RunOutcome::Status::kPending:
      return "not run";
    case RunOutcome::Status::kFailed:
      return "failed";
    default:
      return read ? "done" : "failed";
  }
}

// sweep.csv: one row per run, its axes' labels, status, S, and the bins' phi and mass.
std::string runs_csv(const SweepSpec& spec, const std::vector<RunSpec>& runs,
                     const SweepResult& result, const std::vector<RunRow>& rows, std::size_t bins) {
  std::string head = "run,point,replicate,seed";
  for (const Axis& a : spec.axes) head += "," + csv_field(a.key);
  head += ",status,error,achieved_fill,S,S_ballistic,S_layers,separation,S_after_1m";
  for (std::size_t b = 1; b <= bins; ++b) head += fmt::format(",phi_{}", b);
  for (std::size_t b = 1; b <= bins; ++b) head += fmt::format(",mass_{}", b);
  head += ",inserted,in_chute,collected,escaped,wall_time\n";
  std::string csv = head;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunSpec& r = runs[k];
    const RunOutcome& o = result.outcomes[k];
    const RunRow& row = rows[k];
    csv += fmt::format("{},{},{},{}", r.name, r.point, r.replicate, r.seed);
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      csv += "," + csv_field(spec.axes[a].labels[r.value_index[a]]);
    csv += fmt::format(",{},{}", status_name(o.status, row.ok), csv_field(o.error));
    if (row.ok) {
      csv += "," + num(row.fill) + "," + num(row.s) + "," + num(row.s_ballistic) + "," +
             num(row.s_layers) + "," + num(row.separation) + "," + num(row.s_after_1m);
      for (std::size_t b = 0; b < bins; ++b)
        csv += "," + (b < row.phi.size() ? num(row.phi[b]) : "");
      for (std::size_t b = 0; b < bins; ++b)
        csv += "," + (b < row.mass.size() ? num(row.mass[b]) : "");
      csv += fmt::format(",{},{},{},{},{}\n", row.inserted, row.in_chute, row.collected,
                         row.escaped, num(row.wall));
    } else {
      csv += std::string(6 + 2 * bins + 5, ',') + "\n";
    }
  }
  return csv;
}

// The finished replicates' results at one point.
struct PointRuns {
  std::vector<double> fill, s, sb, sl, separation, s_1m;
  std::vector<std::vector<double>> phi, mass;  // per bin
  const RunSpec* first = nullptr;              // the point's first run, for its axes' values
};

PointRuns point_runs(std::size_t p, const std::vector<RunSpec>& runs,
                     const std::vector<RunRow>& rows, std::size_t bins) {
  PointRuns r;
  r.phi.resize(bins);
  r.mass.resize(bins);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (runs[k].point != p) continue;
    if (!r.first) r.first = &runs[k];
    if (!rows[k].ok) continue;
    r.fill.push_back(rows[k].fill);
    r.s.push_back(rows[k].s);
    r.sb.push_back(rows[k].s_ballistic);
    r.sl.push_back(rows[k].s_layers);
    r.separation.push_back(rows[k].separation);
    r.s_1m.push_back(rows[k].s_after_1m);
    for (std::size_t b = 0; b < rows[k].phi.size(); ++b) {
      r.phi[b].push_back(rows[k].phi[b]);
      r.mass[b].push_back(rows[k].mass[b]);
    }
  }
  return r;
}

// sweep_points.csv (mean and standard error per point over the replicates that finished) and
// the report's table of points.
std::pair<std::string, std::string> point_tables(const SweepSpec& spec,
                                                 const std::vector<RunSpec>& runs,
                                                 const std::vector<RunRow>& rows,
                                                 std::size_t bins) {
  std::string pts = "point";
  for (const Axis& a : spec.axes) pts += "," + csv_field(a.key);
  for (const Axis& a : spec.axes) pts += "," + csv_field(a.key + " (value)");
  pts +=
      ",runs,achieved_fill,S,S_sem,S_ballistic,S_ballistic_sem,S_layers,S_layers_sem,"
      "separation,separation_sem,S_after_1m,S_after_1m_sem";
  for (std::size_t b = 1; b <= bins; ++b) pts += fmt::format(",phi_{0},phi_{0}_sem", b);
  for (std::size_t b = 1; b <= bins; ++b) pts += fmt::format(",mass_{0},mass_{0}_sem", b);
  pts += "\n";
  std::string md_table = "| point |";
  for (const Axis& a : spec.axes) md_table += " " + a.key + " |";
  md_table += " runs | achieved fill | S (mean +- s.e.) | separation / mm | S after 1 m |\n|---|";
  for (std::size_t a = 0; a < spec.axes.size(); ++a) md_table += "---|";
  md_table += "---|---|---|---|---|\n";
  for (std::size_t p = 0; p < point_count(spec); ++p) {
    const PointRuns r = point_runs(p, runs, rows, bins);
    pts += fmt::format("{}", p);
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      pts += "," + csv_field(spec.axes[a].labels[r.first->value_index[a]]);
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      pts += "," + csv_field(spec.axes[a].values[r.first->value_index[a]]);
    const Stat S = stat(r.s), SB = stat(r.sb), SL = stat(r.sl);
    const Stat SEP = stat(r.separation), S1 = stat(r.s_1m);
    pts += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{}", r.s.size(), num(stat(r.fill).mean),
                       num(S.mean), num(S.sem), num(SB.mean), num(SB.sem), num(SL.mean),
                       num(SL.sem), num(SEP.mean), num(SEP.sem), num(S1.mean), num(S1.sem));
    for (std::size_t b = 0; b < bins; ++b)
      pts += "," + num(stat(r.phi[b]).mean) + "," + num(stat(r.phi[b]).sem);
    for (std::size_t b = 0; b < bins; ++b)
      pts += "," + num(stat(r.mass[b]).mean) + "," + num(stat(r.mass[b]).sem);
    pts += "\n";
    md_table += fmt::format("| {} |", p);
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      md_table += " " + spec.axes[a].labels[r.first->value_index[a]] + " |";
    md_table +=
        fmt::format(" {} | {} | {} | {} | {} |\n", r.s.size(), mean_pm(stat(r.fill), "{:.3f}"),
                    mean_pm(S, "{:.4f}"), mean_pm({1e3 * SEP.mean, 1e3 * SEP.sem}, "{:.2f}"),
                    mean_pm(S1, "{:.4f}"));
  }
  return {pts, md_table};
}

// report.md: what was swept and how it went, the figures, the table of points, the failures.
std::string report(const SweepSpec& spec, const std::vector<RunSpec>& runs,
                   const SweepResult& result, const std::string& md_table) {
  std::string md = fmt::format(
      "# Sweep {}\n\nBase case `{}`, {} over {}, {} replicate(s) per point: {} runs "
      "({} run now, {} from before, {} failed) in {:.0f} s with {} at a time.\n\n",
      spec.file.filename().string(), spec.base.string(), spec.zip ? "zipped" : "a grid",
      [&] {
        std::string k;
        for (const Axis& a : spec.axes) k += (k.empty() ? "" : ", ") + a.key;
        return k;
      }(),
      spec.replicates, runs.size(), result.ran, result.skipped, result.failed, result.wall_time,
      result.jobs);
  md += "## Figures\n\n";
  for (const char* f :
       {"phi_per_bin", "segregation_intensity", "separation", "bin_masses",
        "monitor_streamwise_velocity", "monitor_transverse_velocity", "monitor_phi"})
    md += fmt::format("- `{0}.png`, `{0}.svg`\n", f);
  md += "\n## Points\n\n" + md_table +
        "\nEvery run: `sweep.csv`; per point: `sweep_points.csv`; each run's own files: `runs/`.\n";
  if (result.failed) {
    md += "\n## Failed runs\n\n";
    for (std::size_t k = 0; k < runs.size(); ++k)
      if (result.outcomes[k].status == RunOutcome::Status::kFailed)
        md += fmt::format("- `{}`: {}\n", runs[k].name, result.outcomes[k].error);
  }
  return md;
}

}  // namespace

void write_sweep_tables(const SweepSpec& spec, const std::vector<RunSpec>& runs,
                        const SweepResult& result, const std::filesystem::path& out_dir) {
  std::vector<RunRow> rows;
  std::size_t bins = 0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunOutcome::Status s = result.outcomes[k].status;
    const bool finished = s == RunOutcome::Status::kDone || s == RunOutcome::Status::kSkipped;
    rows.push_back(finished ? read_row(run_dir(out_dir, runs[k])) : RunRow{});
    bins = std::max(bins, rows.back().phi.size());
  }
  io::write_file_atomically(out_dir / "sweep.csv", runs_csv(spec, runs, result, rows, bins));
  const auto [pts, md_table] = point_tables(spec, runs, rows, bins);
  io::write_file_atomically(out_dir / "sweep_points.csv", pts);
  io::write_file_atomically(out_dir / "report.md", report(spec, runs, result, md_table));
}

}  // namespace talus::sweep
