#include "talus/sweep/sweep_table.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "talus/io/atomic_file.hpp"
#include "talus/measure/segregation.hpp"
#include "talus/run/summary.hpp"
#include "talus/sweep/statistics.hpp"

namespace talus::sweep {

namespace {

constexpr double kNone = measure::kNoData;

// One finished run's results, read from its summary.toml; `ok` false when there is none.
struct RunRow {
  bool ok = false;
  double fill = kNone, s = kNone, s_ballistic = kNone, s_layers = kNone, wall = 0.0;
  double separation = kNone, s_after_1m = kNone;  // m; a periodic bed's S once it has run 1 m
  double depth = kNone, packing = kNone, froude = kNone;  // at the exit (periodic: the bed)
  std::vector<double> phi, mass;
  std::int64_t inserted = 0, in_chute = 0, collected = 0, escaped = 0;

  // The quantities in the tables' column order (metric_names).
  std::vector<double> metrics(std::size_t bins) const {
    std::vector<double> m = {fill,       s,     s_ballistic, s_layers, separation,
                             s_after_1m, depth, packing,     froude};
    for (std::size_t b = 0; b < bins; ++b) m.push_back(b < phi.size() ? phi[b] : kNone);
    for (std::size_t b = 0; b < bins; ++b) m.push_back(b < mass.size() ? mass[b] : kNone);
    return m;
  }
};

std::vector<std::string> metric_names(std::size_t bins) {
  std::vector<std::string> m = {"achieved_fill", "S",     "S_ballistic", "S_layers", "separation",
                                "S_after_1m",    "depth", "packing",     "froude"};
  for (std::size_t b = 1; b <= bins; ++b) m.push_back(fmt::format("phi_{}", b));
  for (std::size_t b = 1; b <= bins; ++b) m.push_back(fmt::format("mass_{}", b));
  return m;
}

// Whether significance is tested for a metric: the segregation and the regime, not the fill
// achieved or the bins' masses (set by the bins' construction).
bool tested(const std::string& metric) {
  return metric != "achieved_fill" && metric.rfind("mass_", 0) != 0;
}

RunRow read_row(const std::filesystem::path& dir) {
  RunRow r;
  toml::table t;
  try {
    t = toml::parse_file((dir / "summary.toml").string());
  } catch (const std::exception&) {
    return r;
  }
  r.ok = true;
  r.fill = t["fill"]["achieved_fraction"].value_or(kNone);
  r.s = t["segregation_intensity"].value_or(kNone);
  r.s_ballistic = t["collection_methods"]["ballistic"]["segregation_intensity"].value_or(kNone);
  r.s_layers = t["collection_methods"]["layers"]["segregation_intensity"].value_or(kNone);
  r.wall = t["wall_time"].value_or(0.0);
  r.separation = t["segregation"]["separation"].value_or(kNone);
  r.s_after_1m = t["layers"]["after_1m"]["segregation_intensity"].value_or(kNone);
  const bool periodic = t["periodic"].value_or(false);
  const auto regime = t["regime"][periodic ? "bed" : "exit"];
  r.depth = regime["depth"].value_or(kNone);
  r.packing = regime["packing"].value_or(kNone);
  r.froude = regime["froude"].value_or(kNone);
  if (periodic) {
    // No exit, no bins: the bed's thirds at its steady state stand in for them.
    r.s = t["layers"]["steady"]["segregation_intensity"].value_or(kNone);
    if (const toml::array* phi = t["layers"]["steady"]["phi"].as_array())
      for (const auto& p : *phi) {
        r.phi.push_back(p.value_or(kNone));
        r.mass.push_back(kNone);
      }
  }
  if (const toml::array* bins = t["bins"].as_array()) {
    for (const auto& b : *bins) {
      r.phi.push_back(b.as_table()->at_path("phi").value_or(kNone));
      r.mass.push_back(b.as_table()->at_path("mass").value_or(0.0));
    }
  }
  r.inserted = t["particles"]["inserted"].value_or<std::int64_t>(0);
  r.in_chute = t["particles"]["in_chute"].value_or<std::int64_t>(0);
  r.collected = t["particles"]["collected"].value_or<std::int64_t>(0);
  r.escaped = t["particles"]["escaped"].value_or<std::int64_t>(0);
  return r;
}

// A mean and its 95 % confidence interval for a table: a dash for no data, the mean alone for
// one value.
std::string mean_ci(const Estimate& e, const char* format, double scale = 1.0) {
  if (std::isnan(e.mean)) return "—";
  const std::string m = fmt::format(fmt::runtime(format), scale * e.mean);
  return std::isnan(e.ci95) ? m + " (one run)"
                            : m + " ± " + fmt::format(fmt::runtime(format), scale * e.ci95);
}

std::string num(double x) { return fmt::format("{:.6g}", x); }

// A p-value for reading: three significant digits, or "< 1e-6".
std::string p_text(double p) {
  if (std::isnan(p)) return "—";
  return p < 1e-6 ? "< 1e-6" : fmt::format("{:.3g}", p);
}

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

// sweep.csv: one row per run, its axes' labels, status, S, the regime, and the bins' phi and
// mass.
std::string runs_csv(const SweepSpec& spec, const std::vector<RunSpec>& runs,
                     const SweepResult& result, const std::vector<RunRow>& rows, std::size_t bins) {
  const std::vector<std::string> names = metric_names(bins);
  std::string csv = "run,point,replicate,seed";
  for (const Axis& a : spec.axes) csv += "," + csv_field(a.key);
  csv += ",status,error";
  for (const std::string& m : names) csv += "," + m;
  csv += ",inserted,in_chute,collected,escaped,wall_time\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const RunSpec& r = runs[k];
    const RunRow& row = rows[k];
    csv += fmt::format("{},{},{},{}", r.name, r.point, r.replicate, r.seed);
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      csv += "," + csv_field(spec.axes[a].labels[r.value_index[a]]);
    csv += fmt::format(",{},{}", status_name(result.outcomes[k].status, row.ok),
                       csv_field(result.outcomes[k].error));
    if (row.ok) {
      for (double v : row.metrics(bins)) csv += "," + num(v);
      csv += fmt::format(",{},{},{},{},{}\n", row.inserted, row.in_chute, row.collected,
                         row.escaped, num(row.wall));
    } else {
      csv += std::string(names.size() + 5, ',') + "\n";
    }
  }
  return csv;
}

// The finished runs' values of every metric: values[metric][run], NaN for a run without them.
std::vector<std::vector<double>> metric_values(const std::vector<RunRow>& rows, std::size_t bins) {
  std::vector<std::vector<double>> v(metric_names(bins).size(),
                                     std::vector<double>(rows.size(), kNone));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (!rows[k].ok) continue;
    const std::vector<double> m = rows[k].metrics(bins);
    for (std::size_t i = 0; i < m.size(); ++i) v[i][k] = m[i];
  }
  return v;
}

// The values of the runs whose index on each of `axes` is the given one.
std::vector<double> where(const std::vector<RunSpec>& runs, const std::vector<double>& values,
                          const std::vector<std::pair<std::size_t, std::size_t>>& axes) {
  std::vector<double> out;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    bool match = true;
    for (const auto& [a, i] : axes) match &= runs[k].value_index[a] == i;
    if (match) out.push_back(values[k]);
  }
  return out;
}

// sweep_points.csv (mean, standard error and 95 % interval per point over the replicates that
// finished) and the report's table of points.
std::pair<std::string, std::string> point_tables(const SweepSpec& spec,
                                                 const std::vector<RunSpec>& runs,
                                                 const std::vector<RunRow>& rows,
                                                 const std::vector<std::vector<double>>& values,
                                                 std::size_t bins) {
  const std::vector<std::string> names = metric_names(bins);
  std::string pts = "point";
  for (const Axis& a : spec.axes) pts += "," + csv_field(a.key);
  for (const Axis& a : spec.axes) pts += "," + csv_field(a.key + " (value)");
  pts += ",runs";
  for (const std::string& m : names) pts += fmt::format(",{0},{0}_sem,{0}_ci95", m);
  pts += "\n";
  std::string md = "| point |";
  for (const Axis& a : spec.axes) md += " " + a.key + " |";
  md +=
      " runs | achieved fill | S | separation / mm | S after 1 m | depth / mm | packing | Froude "
      "|\n|---|";
  for (std::size_t a = 0; a < spec.axes.size(); ++a) md += "---|";
  md += "---|---|---|---|---|---|---|---|\n";
  for (std::size_t p = 0; p < point_count(spec); ++p) {
    const RunSpec* first = nullptr;
    std::vector<Estimate> e;
    for (const auto& v : values) {
      std::vector<double> at;
      for (std::size_t k = 0; k < runs.size(); ++k)
        if (runs[k].point == p) {
          if (!first) first = &runs[k];
          at.push_back(v[k]);
        }
      e.push_back(estimate(at));
    }
    std::size_t finished = 0;
    for (std::size_t k = 0; k < runs.size(); ++k) finished += runs[k].point == p && rows[k].ok;
    pts += fmt::format("{}", p);
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      pts += "," + csv_field(spec.axes[a].labels[first->value_index[a]]);
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      pts += "," + csv_field(spec.axes[a].values[first->value_index[a]]);
    pts += fmt::format(",{}", finished);
    for (const Estimate& x : e) pts += "," + num(x.mean) + "," + num(x.sem) + "," + num(x.ci95);
    pts += "\n";
    md += fmt::format("| {} |", p);
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      md += " " + spec.axes[a].labels[first->value_index[a]] + " |";
    md +=
        fmt::format(" {} | {} | {} | {} | {} | {} | {} | {} |\n", finished, mean_ci(e[0], "{:.3f}"),
                    mean_ci(e[1], "{:.4f}"), mean_ci(e[4], "{:.2f}", 1e3), mean_ci(e[5], "{:.4f}"),
                    mean_ci(e[6], "{:.2f}", 1e3), mean_ci(e[7], "{:.3f}"), mean_ci(e[8], "{:.2f}"));
  }
  return {pts, md};
}

// One row of significance.csv: a term (an axis or an interaction) and a metric.
struct Significance {
  std::string term, metric, analysis;
  double f = kNone, p = kNone, eta_squared = kNone, df = kNone, df_error = kNone;
};

// The analyses of variance of every tested metric over the sweep's axes: one-way across the
// points of a single axis, or of a zip (its axes move together); two-way with the interaction
// for a balanced grid of two axes; for a grid of more axes (or an unbalanced one), one-way
// across each axis's values, the other axes' spread falling into the error.
std::vector<Significance> anova_rows(const SweepSpec& spec, const std::vector<RunSpec>& runs,
                                     const std::vector<std::vector<double>>& values,
                                     std::size_t bins) {
  const std::vector<std::string> names = metric_names(bins);
  std::vector<Significance> out;
  const auto add = [&](const AnovaTable& t, const std::string& metric, const std::string& how) {
    if (!t.valid) return;
    for (const AnovaTerm& term : t.terms)
      out.push_back(
          {term.name, metric, how, term.f, term.p, term.eta_squared, term.df, t.df_error});
  };
  for (std::size_t m = 0; m < names.size(); ++m) {
    if (!tested(names[m])) continue;
    const std::vector<double>& v = values[m];
    if (spec.mode == SweepSpec::Mode::kZip) {
      std::vector<std::vector<double>> groups(point_count(spec));
      for (std::size_t k = 0; k < runs.size(); ++k) groups[runs[k].point].push_back(v[k]);
      std::string keys;
      for (const Axis& a : spec.axes) keys += (keys.empty() ? "" : " + ") + a.key;
      add(one_way_anova(groups, keys), names[m], "one-way");
      continue;
    }
    if (spec.mode == SweepSpec::Mode::kOneAtATime) {
      // Each axis against the base: the points where every other axis is at the base's value.
      for (std::size_t a = 0; a < spec.axes.size(); ++a) {
        std::vector<std::pair<std::size_t, std::size_t>> others;
        for (std::size_t b = 0; b < spec.axes.size(); ++b)
          if (b != a) others.push_back({b, 0});
        std::vector<std::vector<double>> groups;
        for (std::size_t i = 0; i < spec.axes[a].values.size(); ++i) {
          auto at = others;
          at.push_back({a, i});
          groups.push_back(where(runs, v, at));
        }
        add(one_way_anova(groups, spec.axes[a].key), names[m], "one at a time");
      }
      continue;
    }
    if (spec.axes.size() == 2 && spec.axes[0].values.size() > 1 && spec.axes[1].values.size() > 1) {
      std::vector<std::vector<std::vector<double>>> cells(spec.axes[0].values.size());
      for (std::size_t i = 0; i < cells.size(); ++i)
        for (std::size_t j = 0; j < spec.axes[1].values.size(); ++j)
          cells[i].push_back(where(runs, v, {{0, i}, {1, j}}));
      const AnovaTable t = two_way_anova(cells, spec.axes[0].key, spec.axes[1].key);
      if (t.valid) {
        add(t, names[m], "two-way");
        continue;
      }
    }
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      if (spec.axes[a].values.size() < 2) continue;
      std::vector<std::vector<double>> groups;
      for (std::size_t i = 0; i < spec.axes[a].values.size(); ++i)
        groups.push_back(where(runs, v, {{a, i}}));
      add(one_way_anova(groups, spec.axes[a].key), names[m],
          spec.axes.size() == 1 ? "one-way" : "one-way, other axes pooled");
    }
  }
  return out;
}

// Effects of every tested metric, ranked per metric by their size: a screen's main effects,
// or one at a time each value's against the base's (value 0).
struct RankedEffect {
  std::string metric;
  Effect e;
  std::size_t axis = 0, value = 1, rank = 0;
};

// Ranks one metric's effects by their size into `out`.
void rank_effects(const std::string& metric, std::vector<RankedEffect> found,
                  std::vector<RankedEffect>& out) {
  std::stable_sort(found.begin(), found.end(), [](const RankedEffect& x, const RankedEffect& y) {
    return std::abs(x.e.effect) > std::abs(y.e.effect);
  });
  for (std::size_t r = 0; r < found.size(); ++r) {
    found[r].metric = metric;
    found[r].rank = r + 1;
    out.push_back(found[r]);
  }
}

// One at a time: each axis value's effect against the base, the difference of the means with
// the two-sample t interval (screen_effects on the base's runs and the value's, one factor).
std::vector<RankedEffect> one_at_a_time_rows(const SweepSpec& spec,
                                             const std::vector<RunSpec>& runs,
                                             const std::vector<std::vector<double>>& values,
                                             std::size_t bins) {
  const std::vector<std::string> names = metric_names(bins);
  std::vector<RankedEffect> out;
  for (std::size_t m = 0; m < names.size(); ++m) {
    if (!tested(names[m])) continue;
    std::vector<RankedEffect> found;
    for (std::size_t a = 0; a < spec.axes.size(); ++a)
      for (std::size_t j = 1; j < spec.axes[a].values.size(); ++j) {
        std::vector<std::vector<int>> levels;
        std::vector<std::size_t> point;
        std::vector<double> y;
        for (std::size_t k = 0; k < runs.size(); ++k) {
          const bool base = runs[k].point == 0, here = runs[k].value_index[a] == j;
          if (!base && !here) continue;
          levels.push_back({here ? 1 : -1});
          point.push_back(runs[k].point);
          y.push_back(values[m][k]);
        }
        const Effect e = screen_effects(levels, point, y, {spec.axes[a].key})[0];
        if (!std::isnan(e.effect)) found.push_back({"", e, a, j, 0});
      }
    rank_effects(names[m], std::move(found), out);
  }
  return out;
}

std::vector<RankedEffect> screen_rows(const SweepSpec& spec, const std::vector<RunSpec>& runs,
                                      const std::vector<std::vector<double>>& values,
                                      std::size_t bins) {
  const std::vector<std::string> names = metric_names(bins);
  std::vector<std::vector<int>> levels;
  std::vector<std::size_t> point;
  for (const RunSpec& r : runs) {
    levels.push_back(spec.design[r.point]);
    point.push_back(r.point);
  }
  std::vector<std::string> keys;
  for (const Axis& a : spec.axes) keys.push_back(a.key);
  std::vector<RankedEffect> out;
  for (std::size_t m = 0; m < names.size(); ++m) {
    if (!tested(names[m])) continue;
    std::size_t data = 0;
    for (double x : values[m]) data += !std::isnan(x);
    if (data < 2) continue;
    const std::vector<Effect> effects = screen_effects(levels, point, values[m], keys);
    std::vector<RankedEffect> found;
    for (std::size_t a = 0; a < effects.size(); ++a) found.push_back({"", effects[a], a, 1, 0});
    rank_effects(names[m], std::move(found), out);
  }
  return out;
}

std::string significance_csv(const std::vector<Significance>& rows) {
  std::string csv = "axis,metric,F,p,eta_squared,df,df_error,analysis\n";
  for (const Significance& s : rows)
    csv += fmt::format("{},{},{},{},{},{},{},{}\n", csv_field(s.term), s.metric, num(s.f), num(s.p),
                       num(s.eta_squared), num(s.df), num(s.df_error), s.analysis);
  return csv;
}

std::string effects_csv(const SweepSpec& spec, const std::vector<RankedEffect>& rows) {
  std::string csv = "metric,axis,low,high,effect,ci95,F,p,eta_squared,rank\n";
  for (const RankedEffect& r : rows) {
    const Axis& a = spec.axes[r.axis];
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", r.metric, csv_field(a.key),
                       csv_field(a.labels[0]), csv_field(a.labels[r.value]), num(r.e.effect),
                       num(r.e.ci95), num(r.e.f), num(r.e.p), num(r.e.eta_squared), r.rank);
  }
  return csv;
}

// The metrics the report and the account print the significance of, in that order.
const std::vector<std::string>& headline_metrics() {
  static const std::vector<std::string> m = {
      "S", "S_ballistic", "S_layers", "phi_1", "phi_3", "separation", "depth", "packing", "froude"};
  return m;
}

// The report's tables of effects, ranked, per headline metric; the lines for S and S_layers
// into `account` when given.
std::string effect_tables(const SweepSpec& spec, const std::vector<RankedEffect>& effects,
                          std::string* account) {
  std::string md;
  for (const std::string& metric : headline_metrics()) {
    std::string table;
    for (const RankedEffect& r : effects) {
      if (r.metric != metric) continue;
      const Axis& a = spec.axes[r.axis];
      const std::string ci = r.e.valid ? fmt::format(" ± {:.4g}", r.e.ci95) : "";
      table += fmt::format("| {} | {} | {} → {} | {:.4g}{} | {} | {:.3f} |\n", r.rank, a.key,
                           a.labels[0], a.labels[r.value], r.e.effect, ci, p_text(r.e.p),
                           r.e.eta_squared);
      if (account && (metric == "S" || metric == "S_layers"))
        *account += fmt::format("  {:<12} {:>2}. {:<32} effect {:+.4f}{}  p {}\n", metric, r.rank,
                                a.key, r.e.effect, ci, p_text(r.e.p));
    }
    if (!table.empty())
      md += fmt::format(
          "\n### {}\n\n| rank | axis | low → high | effect | p | eta² |\n|---|---|---|---|---|"
          "---|\n{}",
          metric, table);
  }
  return md;
}

// The report's significance section, and the lines the sweep prints.
std::pair<std::string, std::string> significance_text(const SweepSpec& spec,
                                                      const std::vector<Significance>& anova,
                                                      const std::vector<RankedEffect>& effects) {
  std::string md, account;
  if (spec.mode == SweepSpec::Mode::kScreen) {
    md += fmt::format(
        "\n## Screen: main effects\n\nA two-level fractional factorial of {} axes in {} points "
        "({}). The effect is the mean at the high level less the mean at the low, ± its 95 % "
        "confidence interval; p from its F test; eta² its share of the variance. Ranked by "
        "size per metric; every metric in `effects.csv`, the Pareto charts in "
        "`pareto_<metric>.png`.\n",
        spec.axes.size(), spec.design.size(), [&] {
          const int res = design_resolution(spec.design);
          return res == 0 ? std::string("a full factorial")
                          : fmt::format("resolution {}", res == 4   ? "IV"
                                                         : res == 5 ? "V"
                                                                    : std::to_string(res));
        }());
    md += effect_tables(spec, effects, &account);
    if (!account.empty()) account = "main effects (ranked; 95 % intervals):\n" + account;
    return {md, account};
  }
  std::string table;
  for (const std::string& metric : headline_metrics())
    for (const Significance& s : anova) {
      if (s.metric != metric) continue;
      table += fmt::format("| {} | {} | {} | {:.3g} | {} | {:.3f} | {} |\n", s.term, s.metric,
                           s.analysis, s.f, p_text(s.p), s.eta_squared, s.p < 0.05 ? "yes" : "no");
      if (metric == "S" || metric == "S_ballistic" || metric == "S_layers")
        account += fmt::format("  {:<32} {:<12} F({:g}, {:g}) = {:<8.3g} p {:<9} eta² {:.3f}\n",
                               s.term, s.metric, s.df, s.df_error, s.f, p_text(s.p), s.eta_squared);
    }
  if (table.empty()) {
    md +=
        "\n## Significance\n\nToo few finished runs for an analysis of variance (each point "
        "needs replicates, or a grid of two axes).\n";
    return {md, "significance: too few finished runs for an analysis of variance\n"};
  }
  if (spec.mode == SweepSpec::Mode::kOneAtATime)
    md +=
        "\n## Effects against the base\n\nEach value's effect: its mean less the base's, ± the "
        "95 % interval of the difference (two-sample t, pooled); p from its F test; eta² the "
        "share of the two groups' variance. Ranked by size per metric; every metric in "
        "`effects.csv`.\n" +
        effect_tables(spec, effects, nullptr);
  md +=
      "\n## Significance\n\nAnalysis of variance across the axes' points: F, its p-value and "
      "eta² (the share of the runs' variance the term explains); significant: p < 0.05. Every "
      "metric in `significance.csv`.\n\n| axis | metric | analysis | F | p | eta² | "
      "significant |\n|---|---|---|---|---|---|---|\n" +
      table;
  account = "significance (analysis of variance; all metrics in significance.csv):\n" + account;
  return {md, account};
}

// report.md: what was swept and how it went, the figures, the table of points, the
// significance, the failures.
std::string report(const SweepSpec& spec, const std::vector<RunSpec>& runs,
                   const SweepResult& result, const std::string& md_table,
                   const std::string& significance) {
  const char* how = spec.mode == SweepSpec::Mode::kZip          ? "zipped"
                    : spec.mode == SweepSpec::Mode::kScreen     ? "a two-level screen"
                    : spec.mode == SweepSpec::Mode::kOneAtATime ? "one axis at a time"
                                                                : "a grid";
  std::string md = fmt::format(
      "# Sweep {}\n\nBase case `{}`, {} over {}, {} replicate(s) per point: {} runs "
      "({} run now, {} from before, {} failed) in {:.0f} s with {} at a time.{}\n\n",
      spec.file.filename().string(), spec.base.string(), how,
      [&] {
        std::string k;
        for (const Axis& a : spec.axes) k += (k.empty() ? "" : ", ") + a.key;
        return k;
      }(),
      spec.replicates, runs.size(), result.ran, result.skipped, result.failed, result.wall_time,
      result.jobs,
      [&] {
        std::string set;
        for (const std::string& s : spec.set) set += (set.empty() ? "" : ", ") + ("`" + s + "`");
        return set.empty() ? set : " Every run with " + set + ".";
      }());
  md += "## Figures\n\n";
  if (spec.mode == SweepSpec::Mode::kScreen) {
    md += "- `pareto_<metric>.png`, `.svg`: the main effects, ranked, with their 95 % intervals\n";
  } else if (spec.mode == SweepSpec::Mode::kOneAtATime) {
    for (const char* f : {"factors_S", "factors_phi", "factors_regime"})
      md += fmt::format("- `{0}.png`, `{0}.svg`: one panel per axis, against the base\n", f);
  } else {
    for (const char* f :
         {"phi_per_bin", "segregation_intensity", "separation", "flow_regime", "bin_masses",
          "monitor_streamwise_velocity", "monitor_transverse_velocity", "monitor_phi"})
      md += fmt::format("- `{0}.png`, `{0}.svg`\n", f);
  }
  md += "\n## Points\n\nMean ± 95 % confidence interval over the replicates.\n\n" + md_table +
        "\nEvery run: `sweep.csv`; per point: `sweep_points.csv`; each run's own files: `runs/`.\n";
  md += significance;
  if (result.failed) {
    md += "\n## Failed runs\n\n";
    for (std::size_t k = 0; k < runs.size(); ++k)
      if (result.outcomes[k].status == RunOutcome::Status::kFailed)
        md += fmt::format("- `{}`: {}\n", runs[k].name, result.outcomes[k].error);
  }
  return md;
}

// sweep.json: the sweep's design for the tools that read the tables (the figures, the study's
// report): its mode, fixed values, replicates and axes.
std::string sweep_json(const SweepSpec& spec) {
  const auto quoted = [](const std::vector<std::string>& v) {
    toml::array a;
    for (const std::string& s : v) a.push_back(s);
    return a;
  };
  toml::array axes;
  for (const Axis& a : spec.axes)
    axes.push_back(
        toml::table{{"key", a.key}, {"values", quoted(a.values)}, {"labels", quoted(a.labels)}});
  toml::table t{{"file", spec.file.string()},   {"base", spec.base.string()},
                {"mode", mode_name(spec.mode)}, {"replicates", spec.replicates},
                {"set", quoted(spec.set)},      {"axes", axes}};
  // A screen's resolution (0: a full factorial), for the tools that describe it.
  if (spec.mode == SweepSpec::Mode::kScreen) t.insert("resolution", design_resolution(spec.design));
  return run::to_json(t);
}

}  // namespace

std::string write_sweep_tables(const SweepSpec& spec, const std::vector<RunSpec>& runs,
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
  io::write_file_atomically(out_dir / "sweep.json", sweep_json(spec));
  const std::vector<std::vector<double>> values = metric_values(rows, bins);
  const auto [pts, md_table] = point_tables(spec, runs, rows, values, bins);
  io::write_file_atomically(out_dir / "sweep_points.csv", pts);
  std::vector<Significance> anova;
  std::vector<RankedEffect> effects;
  if (spec.mode == SweepSpec::Mode::kScreen) {
    effects = screen_rows(spec, runs, values, bins);
    io::write_file_atomically(out_dir / "effects.csv", effects_csv(spec, effects));
    for (const RankedEffect& r : effects)
      anova.push_back({spec.axes[r.axis].key, r.metric, "screen main effect", r.e.f, r.e.p,
                       r.e.eta_squared, 1.0, kNone});
  } else {
    anova = anova_rows(spec, runs, values, bins);
    if (spec.mode == SweepSpec::Mode::kOneAtATime) {
      effects = one_at_a_time_rows(spec, runs, values, bins);
      io::write_file_atomically(out_dir / "effects.csv", effects_csv(spec, effects));
    }
  }
  io::write_file_atomically(out_dir / "significance.csv", significance_csv(anova));
  const auto [md_sig, account] = significance_text(spec, anova, effects);
  io::write_file_atomically(out_dir / "report.md", report(spec, runs, result, md_table, md_sig));
  return account;
}

}  // namespace talus::sweep
