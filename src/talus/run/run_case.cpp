#include "talus/run/run_case.hpp"

#include <omp.h>

#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "talus/chute/chute_output.hpp"
#include "talus/chute/chute_run.hpp"
#include "talus/core/error.hpp"
#include "talus/io/atomic_file.hpp"
#include "talus/io/checkpoint_file.hpp"
#include "talus/io/folder_lock.hpp"
#include "talus/output/progress.hpp"
#include "talus/run/bead_flow.hpp"
#include "talus/run/checkpointer.hpp"
#include "talus/run/figures.hpp"
#include "talus/run/summary.hpp"

namespace talus::run {

engine::Simulation build_simulation(const config::Case& c) {
  engine::Simulation sim(c.table, c.walls, c.settings);
  for (const auto& p : c.particles) sim.add_particle(p);
  return sim;
}

namespace {

// The writers a case asks for; resuming, they leave their files alone until restored.
std::vector<std::unique_ptr<engine::Observer>> writers(const config::Case& c,
                                                       const RunOptions& options, bool resuming) {
  std::vector<std::unique_ptr<engine::Observer>> w;
  config::OutputPlace at{options.out_dir, resuming, {}};
  if (c.chute) {
    // Heights above the chute's base: the frame's n less the base profile's elevation.
    at.height = [base = c.chute->chute.base](const core::Vec3& x) {
      return x.z - base->elevation(x.x);
    };
  }
  for (const config::Output& o : c.outputs) w.push_back(o.make(at));
  return w;
}

// summary.json for people and tools, summary.toml for Talus to read back (sweeps); the JSON
// is written last, so its presence means the run's files are complete.
void write_summaries(const std::filesystem::path& dir, const toml::table& summary) {
  std::ostringstream t;
  t << summary << "\n";
  io::write_file_atomically(dir / "summary.toml", t.str());
  io::write_file_atomically(dir / "summary.json", run::to_json(summary));
}

// The newest checkpoint that reads and fits the case, with `start` given each one's state in
// turn (newest first) until one restores without an ArchiveError; a rejected one is named on
// stderr (`warn`) and the one before it tried. Throws core::InputError when none is usable.
template <class Start>
auto resume_newest(const std::filesystem::path& dir, const std::string& fingerprint, Start&& start,
                   bool warn = true) {
  std::vector<std::string> rejected;
  for (const auto& file : io::list_checkpoints(dir)) {
    try {
      const io::Checkpoint ck = io::read_checkpoint(file, fingerprint);
      auto r = start(ck);
      return r;
    } catch (const io::CheckpointError& e) {
      rejected.push_back(fmt::format("{}: {}", file.filename().string(), e.what()));
    } catch (const core::ArchiveError& e) {
      rejected.push_back(fmt::format("{}: {}", file.filename().string(), e.what()));
    }
    if (warn)
      fmt::print(stderr, "warning: checkpoint rejected, {}; trying the one before\n",
                 rejected.back());
  }
  std::string why = rejected.empty()
                        ? "there is none (a run writes one every [checkpoint] interval, when a "
                          "signal stops it, and at its end): start afresh without --resume, "
                          "adding --overwrite to replace what the folder holds"
                        : "none is usable:";
  for (const auto& r : rejected) why += "\n  " + r;
  throw core::InputError("--resume", 0,
                         fmt::format("cannot resume from {}: {}", dir.string(), why));
}

CaseResult chute_case_result(const config::Case& c, int threads, const chute::ChuteResult& r) {
  run::RunFacts f;
  f.run = r.settle;
  f.run += r.flow;
  f.simulated_time = r.release_time + r.flow_time;
  f.threads = threads;
  f.final_particles = r.particles.in_chute;
  f.max_overlap_ratio = r.max_overlap_ratio;
  f.contacts_at_end = r.contacts_at_end;
  f.neighbor_builds = r.neighbor_builds;
  f.phase_times = r.phase_times;
  CaseResult out;
  out.run = f.run;
  out.summary = run::make_summary(c, f);
  for (auto&& [k, v] : chute::chute_summary(c.chute_input(), r)) out.summary.insert_or_assign(k, v);
  std::vector<const insert::Insertion*> feeds;
  for (const auto& feed : r.feeds) feeds.push_back(feed.get());
  run::add_insertions(out.summary, c, feeds, r.release_time + r.flow_time);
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
  return out;
}

// A split run's ranks in its summary (rank 0's).
void add_ranks(toml::table& summary, const engine::SplitReport& ranks) {
  toml::array per_rank;
  for (double n : ranks.particles) per_rank.push_back(static_cast<std::int64_t>(n));
  summary.insert_or_assign(
      "ranks", toml::table{{"count", ranks.count},
                           {"axis", std::string(1, "xyz"[ranks.axis])},
                           {"particles_at_end", per_rank},
                           {"imbalance", ranks.imbalance},
                           {"note", "phase_seconds and listed_pairs_at_end are rank 0's"}});
}

// A chute case, on one process or split over the ranks of `comm` (every rank runs it, and rank
// 0 writes the files).
CaseResult run_chute_case(const config::Case& c, const RunOptions& options, int threads,
                          Checkpointer& checkpoint, core::Comm* comm) {
  const bool root = !comm || comm->rank() == 0;
  toml::table measured;  // what the writers measured, while they are still there
  auto start = [&](const std::string* state) {
    std::vector<std::unique_ptr<engine::Observer>> owned = writers(c, options, state != nullptr);
    std::vector<engine::Observer*> view;
    for (auto& o : owned) view.push_back(o.get());
    chute::ChuteResult r = chute::run_chute(
        c.chute_input(), {view, options.progress && root, &checkpoint, state, comm});
    add_writer_summaries(measured, view);
    return r;
  };
  std::string resumed_from;
  const chute::ChuteResult r = options.resume ? resume_newest(
                                                    checkpoint.dir(), checkpoint.fingerprint(),
                                                    [&](const io::Checkpoint& ck) {
                                                      auto res = start(&ck.state);
                                                      resumed_from = ck.file.string();
                                                      return res;
                                                    },
                                                    root)
                                              : start(nullptr);
  CaseResult out;
  if (!root) {
    out.run = r.settle;
    out.run += r.flow;
    out.interrupted = r.interrupted;
    return out;
  }
  out = chute_case_result(c, threads, r);
  if (r.ranks) add_ranks(out.summary, *r.ranks);
  for (auto&& [k, v] : measured) out.summary.insert_or_assign(k, v);
  out.resumed_from = resumed_from;
  if (!resumed_from.empty()) out.summary.insert_or_assign("resumed_from", resumed_from);
  chute::write_chute_files(options.out_dir, c.chute_input(), r);
  write_summaries(options.out_dir, out.summary);
  if (options.figures) out.figures = run::draw_chute_figures(options.out_dir);
  return out;
}

// A split run's work summed over its ranks, and its longest wall time (every rank must ask
// at the same step); as it is in one that is not split.
engine::RunResult summed_over_ranks(const engine::Simulation& sim, engine::RunResult r) {
  double steps = r.particle_steps, wall = r.wall_time;
  sim.sum_over_ranks({&steps, 1});
  sim.max_over_ranks({&wall, 1});
  r.particle_steps = steps;
  r.wall_time = wall;
  return r;
}

// The state of a plain run for a checkpoint: the simulation, the insertions and outlets, the
// writers and the run so far.
void save_plain(core::ArchiveWriter& a, const engine::Simulation& sim, BeadFlow& flow,
                std::span<engine::Observer* const> view, const engine::RunResult& so_far) {
  a.section("plain-run");
  a.put(summed_over_ranks(sim, so_far));
  sim.save(a);
  flow.gather(sim);
  flow.save(a);
  for (engine::Observer* o : view) o->gather(sim);
  engine::save_observers(a, {view.begin(), view.end()});
}

engine::RunResult restore_plain(std::string_view state, engine::Simulation& sim, BeadFlow& flow,
                                std::span<engine::Observer* const> view) {
  core::ArchiveReader a(state);
  a.expect_section("plain-run");
  const auto before = a.get<engine::RunResult>();
  sim.restore(a);
  flow.restore(a);
  engine::restore_observers(a, view);
  if (!a.at_end()) throw core::ArchiveError("trailing data after the run's state");
  return before;
}

std::string case_fingerprint(const config::Case& c) {
  // What may change on resuming: the end time (to run on) and the checkpoint settings.
  toml::table t = c.resolved;
  t.erase("checkpoint");
  if (auto* s = t["simulation"].as_table()) s->erase("end_time");
  std::ostringstream o;
  o << t;
  return io::fingerprint_of(o.str());
}

// A plain case: built from the case file, or restored from a checkpoint, then split over the
// ranks of `comm` if there is one (each keeping its own share; every rank runs, rank 0 writes).
CaseResult run_plain_case(const config::Case& c, const RunOptions& options, int threads,
                          Checkpointer& checkpoint, core::Comm* comm) {
  const bool root = !comm || comm->rank() == 0;
  struct Plain {
    engine::Simulation sim;
    BeadFlow flow;
    std::vector<std::unique_ptr<engine::Observer>> owned;
    std::vector<engine::Observer*> view;  // the writers, which checkpoints keep by name
    engine::RunResult before;
    std::string from;
    std::unique_ptr<output::ProgressLine> progress;  // keeps nothing: not checkpointed
    std::vector<engine::Observer*> observers;        // the writers and the progress line
  };
  auto start = [&](const io::Checkpoint* ck) {
    auto p =
        std::make_unique<Plain>(Plain{build_simulation(c), BeadFlow(c), {}, {}, {}, {}, {}, {}});
    p->owned = writers(c, options, ck);
    for (auto& o : p->owned) p->view.push_back(o.get());
    p->observers = p->view;
    if (options.progress && root) {
      p->progress = std::make_unique<output::ProgressLine>("run", 0.0, c.end_time, stderr);
      p->observers.push_back(p->progress.get());
    }
    if (ck) {
      p->before = restore_plain(ck->state, p->sim, p->flow, p->view);
      p->from = ck->file.string();
    } else {
      p->flow.start(p->sim);
    }
    if (comm) {
      p->sim.split_over(*comm);
      // The saved work is the whole run's: rank 0 carries it into the sum over the ranks.
      if (!root) p->before.particle_steps = 0.0;
    }
    return p;
  };
  auto p = options.resume ? resume_newest(
                                checkpoint.dir(), checkpoint.fingerprint(),
                                [&](const io::Checkpoint& ck) { return start(&ck); }, root)
                          : start(nullptr);
  engine::Simulation& sim = p->sim;
  checkpoint.set_save([&](core::ArchiveWriter& a, const engine::RunResult& so_far) {
    engine::RunResult all = p->before;
    all += so_far;
    save_plain(a, sim, p->flow, p->view, all);
    return sim.step_count();
  });
  CaseResult r;
  r.run = engine::run_until(sim, c.end_time,
                            engine::Loop{p->flow.updaters, p->observers, {}, true, &checkpoint});
  r.run += p->before;
  r.run = summed_over_ranks(sim, r.run);
  p->flow.gather(sim);
  r.resumed_from = p->from;
  r.interrupted = r.run.interrupted;
  // Counted over the ranks: each contact once, by the rank whose particle has the lower id.
  double counts[2] = {static_cast<double>(sim.owned_count()),
                      static_cast<double>(sim.own_contact_count())};
  sim.sum_over_ranks(counts);
  double overlap = sim.max_overlap_ratio();
  sim.max_over_ranks({&overlap, 1});
  const engine::SplitReport ranks = sim.split_report();
  if (!root) return r;
  run::RunFacts f;
  f.run = r.run;
  f.simulated_time = sim.time();
  f.threads = threads;
  f.final_particles = static_cast<std::size_t>(counts[0]);
  f.contacts_at_end = static_cast<std::size_t>(counts[1]);
  f.listed_pairs_at_end = sim.listed_pair_count();
  f.max_overlap_ratio = overlap;
  f.neighbor_builds = sim.neighbor_builds();
  f.phase_times = sim.phase_times();
  r.summary = run::make_summary(c, f);
  if (auto* count = r.summary["particle_count"].as_table()) {
    count->insert_or_assign("inserted", static_cast<std::int64_t>(p->flow.inserted()));
    count->insert_or_assign("taken_out", static_cast<std::int64_t>(p->flow.taken_out()));
  }
  add_bead_flow(r.summary, c, p->flow, sim.time());
  write_outlet_files(options.out_dir, c, p->flow);
  add_writer_summaries(r.summary, p->view);
  if (comm) add_ranks(r.summary, ranks);
  if (!r.resumed_from.empty()) r.summary.insert_or_assign("resumed_from", r.resumed_from);
  r.summary.insert_or_assign("status", r.interrupted ? "interrupted" : "complete");
  write_summaries(options.out_dir, r.summary);
  return r;
}

}  // namespace

CaseResult run_case(const config::Case& c, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const int threads = omp_get_max_threads();
  // Split over the ranks of a launch (engine/domain.hpp): every rank runs the case, rank 0
  // alone keeps the output folder.
  core::Comm* comm = options.comm && options.comm->size() > 1 ? options.comm : nullptr;
  const bool root = !comm || comm->rank() == 0;
  std::optional<io::FolderLock> lock;
  if (root) lock.emplace(options.out_dir);
  Checkpointer checkpoint(options.out_dir / "checkpoint", c.checkpoint, case_fingerprint(c));
  if (root && options.resume) {
    resume_newest(
        checkpoint.dir(), checkpoint.fingerprint(),
        [](const io::Checkpoint&) {
          return 0;  // only whether one reads and fits: nothing restored or changed yet
        },
        false);
    // Until the summaries are written again at the end, the folder's results are incomplete:
    // the summary of the run stopped here must not vouch for files being rewritten.
    for (const char* name : {"summary.json", "summary.toml"})
      std::filesystem::remove(options.out_dir / name);
  } else if (root) {
    clear_for_fresh_run(options.out_dir, options.overwrite);
  }
  if (root && !options.record.case_file.empty()) write_run_record(checkpoint.dir(), options.record);
  if (c.chute) return run_chute_case(c, options, threads, checkpoint, comm);
  return run_plain_case(c, options, threads, checkpoint, comm);
}

}  // namespace talus::run
