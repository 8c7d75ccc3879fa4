#include "talus/sim/run_case.hpp"

#include <omp.h>

#include <memory>
#include <vector>

#include "talus/io/atomic_file.hpp"
#include "talus/io/progress.hpp"
#include "talus/io/summary.hpp"
#include "talus/io/trajectory_writer.hpp"
#include "talus/io/vtk_writer.hpp"

namespace talus::sim {

Simulation build_simulation(const io::Case& c) {
  Simulation sim(c.table, c.walls, c.settings);
  for (const auto& p : c.particles) sim.add_particle(p);
  return sim;
}

CaseResult run_case(const io::Case& c, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const int threads = omp_get_max_threads();
  std::filesystem::create_directories(options.out_dir);

  Simulation sim = build_simulation(c);
  std::vector<std::unique_ptr<Observer>> observers;
  if (c.trajectory.enabled)
    observers.push_back(std::make_unique<io::TrajectoryWriter>(
        options.out_dir / "trajectory.csv", c.trajectory.ids, c.trajectory.every));
  if (c.vtk.enabled)
    observers.push_back(std::make_unique<io::VtkWriter>(options.out_dir, c.vtk.every));
  if (options.progress) observers.push_back(std::make_unique<io::ProgressLine>(c.end_time, stderr));

  std::vector<Observer*> view;
  for (auto& o : observers) view.push_back(o.get());
  CaseResult r;
  r.run = run_until(sim, c.end_time, view);
  r.summary = io::make_summary(c, sim, r.run, threads);
  io::write_file_atomically(options.out_dir / "summary.json", io::to_json(r.summary));
  return r;
}

}  // namespace talus::sim
