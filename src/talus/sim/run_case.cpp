#include "talus/sim/run_case.hpp"

#include <omp.h>

#include <memory>
#include <sstream>
#include <vector>

#include "talus/io/atomic_file.hpp"
#include "talus/io/chute_output.hpp"
#include "talus/io/figures.hpp"
#include "talus/io/progress.hpp"
#include "talus/io/summary.hpp"
#include "talus/io/trajectory_writer.hpp"
#include "talus/io/vtk_writer.hpp"
#include "talus/sim/chute_run.hpp"

namespace talus::sim {

Simulation build_simulation(const io::Case& c) {
  Simulation sim(c.table, c.walls, c.settings);
  for (const auto& p : c.particles) sim.add_particle(p);
  return sim;
}

namespace {

std::vector<std::unique_ptr<Observer>> writers(const io::Case& c, const RunOptions& options) {
  std::vector<std::unique_ptr<Observer>> w;
  if (c.trajectory.enabled)
    w.push_back(std::make_unique<io::TrajectoryWriter>(options.out_dir / "trajectory.csv",
                                                       c.trajectory.ids, c.trajectory.every));
  if (c.vtk.enabled) w.push_back(std::make_unique<io::VtkWriter>(options.out_dir, c.vtk.every));
  return w;
}

// summary.json for people and tools, summary.toml for Talus to read back (sweeps); the JSON
// is written last, so its presence means the run's files are complete.
void write_summaries(const std::filesystem::path& dir, const toml::table& summary) {
  std::ostringstream t;
  t << summary << "\n";
  io::write_file_atomically(dir / "summary.toml", t.str());
  io::write_file_atomically(dir / "summary.json", io::to_json(summary));
}

CaseResult run_chute_case(const io::Case& c, const RunOptions& options, int threads) {
  auto owned = writers(c, options);
  std::vector<Observer*> view;
  for (auto& o : owned) view.push_back(o.get());
  const ChuteResult r = run_chute(c, {view, options.progress});

  io::RunFacts f;
  f.run = r.settle;
  f.run += r.flow;
  f.simulated_time = r.release_time + r.flow_time;
  f.threads = threads;
  f.final_particles = r.particles.in_chute;
  f.max_overlap_ratio = r.max_overlap_ratio;
  f.neighbor_builds = r.neighbor_builds;
  f.phase_times = r.phase_times;
  CaseResult out;
  out.run = f.run;
  out.summary = io::make_summary(c, f);
  for (auto&& [k, v] : io::chute_summary(c, r)) out.summary.insert_or_assign(k, v);
  out.interrupted = r.interrupted;
  out.summary.insert_or_assign("status", r.interrupted ? "interrupted" : "complete");
  out.summary.insert(
      "settle", toml::table{{"steps", static_cast<std::int64_t>(r.settle.steps)},
                            {"wall_time", r.settle.wall_time},
                            {"particle_steps_per_second", r.settle.particle_steps_per_second()}});
  out.summary.insert(
      "flow", toml::table{{"steps", static_cast<std::int64_t>(r.flow.steps)},
                          {"wall_time", r.flow.wall_time},
                          {"particle_steps_per_second", r.flow.particle_steps_per_second()}});
  io::write_chute_files(options.out_dir, c, r);
  write_summaries(options.out_dir, out.summary);
  if (options.figures) out.figures = io::draw_chute_figures(options.out_dir);
  return out;
}

}  // namespace

CaseResult run_case(const io::Case& c, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const int threads = omp_get_max_threads();
  std::filesystem::create_directories(options.out_dir);
  if (c.chute) return run_chute_case(c, options, threads);

  Simulation sim = build_simulation(c);
  auto owned = writers(c, options);
  if (options.progress)
    owned.push_back(std::make_unique<io::ProgressLine>("run", 0.0, c.end_time, stderr));
  std::vector<Observer*> view;
  for (auto& o : owned) view.push_back(o.get());

  CaseResult r;
  r.run = run_until(sim, c.end_time, view);
  io::RunFacts f;
  f.run = r.run;
  f.simulated_time = sim.time();
  f.threads = threads;
  f.final_particles = sim.particles().size();
  f.contacts_at_end = sim.contact_count();
  f.max_overlap_ratio = sim.max_overlap_ratio();
  f.neighbor_builds = sim.neighbor_builds();
  f.phase_times = sim.phase_times();
  r.summary = io::make_summary(c, f);
  r.interrupted = r.run.interrupted;
  r.summary.insert_or_assign("status", r.interrupted ? "interrupted" : "complete");
  write_summaries(options.out_dir, r.summary);
  return r;
}

}  // namespace talus::sim
