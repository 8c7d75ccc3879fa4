// The talus command: parses arguments and hands over to the library.

#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <new>
#include <optional>

#include "talus/config/case_file.hpp"
#include "talus/core/error.hpp"
#include "talus/core/stop_signal.hpp"
#include "talus/core/version.hpp"
#include "talus/run/check_report.hpp"
#include "talus/run/run_command.hpp"
#include "talus/sweep/sweep.hpp"

namespace {

constexpr const char* kDescription =
    "Talus: discrete-element (DEM) simulation of granular flow with Hertz-Mindlin or linear\n"
    "spring-dashpot (hooke) contacts.\n"
    "Case files are TOML in SI units; see README.md and examples/.";

// Every option of every subcommand.
struct Options {
  std::string case_file, out, resume;
  std::vector<std::string> sets;
  int threads = 1;
  bool quiet = false;
  bool no_figures = false;
  bool overwrite = false;
  int jobs = 0;
  int sweep_threads = 0;
  bool dry = false;
  std::optional<std::size_t> point;
  bool tables = false;
  std::string emit;
};

CLI::App* add_run(CLI::App& app, Options& o) {
  CLI::App* cmd = app.add_subcommand("run", "Run a case file and write its results");
  cmd->add_option("case", o.case_file, "Case file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", o.out, "Output folder (default: out/<case name>)");
  cmd->add_option("--set", o.sets,
                  "Override a case value, e.g. --set simulation.end_time=0.01 or "
                  "--set materials.0.density=2600 (repeatable)");
  cmd->add_option("--threads,-j", o.threads,
                  "OpenMP threads (default 1; results are the same for any count; on this\n"
                  "project's 2-core machines a second thread pays off only for large dense beds,\n"
                  "see bench/README.md)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--resume", o.resume,
                  "Go on from the newest usable checkpoint of an earlier run of this case\n"
                  "into DIR (stopped by a signal, killed, or crashed); writes into DIR")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--overwrite", o.overwrite,
                "Replace the results of an earlier run in the output folder (Talus' own files\n"
                "only; without it a fresh run into a folder holding results is refused)");
  cmd->add_flag("--quiet,-q", o.quiet, "No progress line and no closing message");
  cmd->add_flag("--no-figures", o.no_figures, "Do not draw the chute figures (PNG)");
  cmd->footer(
      "Writes summary.json (the resolved case, steps, wall time, particle-steps per second),\n"
      "trajectory.csv when [output.trajectory] is set, and VTK files (particles.pvd, and the\n"
      "walls in walls.pvd, drawn at every snapshot while a wall moves; vtk/) when [output.vtk]\n"
      "is set. Walls may be STL meshes ([[walls]] type = \"mesh\", file = ...) and may move\n"
      "([walls.motion]: translate, rotate, oscillate); a chute may take its wall from a mesh\n"
      "([chute] mesh = { file = ... }). [[insert]] puts beads in (a count, mass, volume\n"
      "fraction or rate, of single sizes or size distributions; in a chute case also into a\n"
      "stretch of its section, region type = \"section\"); [[outlets]] take them out and\n"
      "write outlet_K.csv; [[sensors]] count the mass through planes (sensors.csv).\n"
      "A chute case ([chute]) also writes bins.csv, exit.csv,\n"
      "discharge.csv, monitor_K.csv, chute.vtp and the figures bins.png, monitors.png and\n"
      "discharge.png, and prints the bin table and the segregation intensity S (a periodic\n"
      "chute, chute.periodic = true, has no exit: no bins, exit or discharge). A case of two\n"
      "species or more writes segregation.csv and energy.csv ([output.segregation]), and its\n"
      "summary the last separation, Lacey index and energy, and whether the energy is steady.\n"
      "Each [[fields]] entry of a chute case writes fields_<name>.csv and .png: coarse-grained\n"
      "depth profiles or cross-section maps (packing, velocity, stress, inertial number).\n"
      "A fresh run into a folder that holds an earlier run's results is refused unless\n"
      "--overwrite is given; two runs into one folder at once are refused (exit 2).\n"
      "`mpirun -np N talus run CASE` (a build with MPI) splits one run over N ranks in\n"
      "slabs (a chute's along s, a plain case's along its longest axis; docs/cluster.md);\n"
      "its checkpoints resume on any rank count, and rank 0 writes every output.\n"
      "Checkpoints of the whole state go to OUT/checkpoint/ every [checkpoint] every_wall\n"
      "seconds of wall time (default 600) or every simulated seconds, when a signal stops\n"
      "the run, and at its end (at_end = false: not); the newest `keep` (default 2) are kept.\n"
      "--resume OUT continues a stopped or killed run, with the --set options it was started\n"
      "with (and any given now on top), and gives the same results, bit for bit, as a run\n"
      "never stopped; a finished run goes on to a later --set simulation.end_time.\n"
      "SIGINT or SIGTERM stops the run cleanly after the current step, with a checkpoint and\n"
      "partial results (summary.json status \"interrupted\").\n"
      "A step that fails (non-finite values, an overlap beyond simulation.max_overlap) writes\n"
      "its state to OUT/checkpoint/failed.tck and failed.vtp (for ParaView).\n"
      "Exit status: 0 success, 2 invalid input (or the folder in use), 3 run failed (a step,\n"
      "or a file the disk would not take), 4 stopped by a signal.");
  return cmd;
}

CLI::App* add_check(CLI::App& app, Options& o) {
  CLI::App* cmd =
      app.add_subcommand("check", "Validate a case file and print its derived quantities");
  cmd->add_option("case", o.case_file, "Case file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--set", o.sets, "Override a case value (as for run)");
  cmd->footer(
      "Prints the Rayleigh time per species, dt / T_R, the contact time (Hertz's at a typical\n"
      "speed, or the linear spring's, the same at any speed) and the steps per contact, the\n"
      "particle count (with the [[insert]] beads placed at the start: a region that cannot\n"
      "hold them is refused here) and the estimated cost. An initial state whose beads overlap\n"
      "(a dump's, by more than a state saved mid-run) is refused, naming both.");
  return cmd;
}

CLI::App* add_sweep(CLI::App& app, Options& o) {
  CLI::App* cmd =
      app.add_subcommand("sweep", "Run a parameter study: a base case over axes of values");
  cmd->add_option("sweep", o.case_file, "Sweep file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", o.out, "Output folder (default: out/<sweep name>)");
  cmd->add_option("--jobs,-j", o.jobs,
                  "Runs at a time (default: one per core this process may use, as taskset or\n"
                  "a container's CPU set allows)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads", o.sweep_threads,
                  "OpenMP threads per run (default: the usable cores over --jobs, at least 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--quiet,-q", o.quiet, "No progress line");
  cmd->add_flag("--dry-run", o.dry, "Check every run's case and list the runs; run none");
  cmd->add_option("--point", o.point,
                  "Run only point K's runs (from 0) and write no tables: a job array's task");
  cmd->add_flag("--tables", o.tables,
                "Run nothing; write the tables and figures from the run folders as they are");
  cmd->add_option("--emit", o.emit,
                  "Write a cluster job instead of running: slurm (OUT/slurm.sh, a job array of\n"
                  "one task per point and a tables job after it; submit with bash OUT/slurm.sh)")
      ->check(CLI::IsMember({"slurm"}));
  cmd->footer(
      "A sweep file names a base case and axes:\n"
      "  base = \"../paper-chute.toml\"   replicates = 3   seed = 1   set = [\"key=value\", ...]\n"
      "  mode = \"grid\" (every combination) | \"zip\" (i-th values together) |\n"
      "         \"one_at_a_time\" (the base, then each axis alone) |\n"
      "         \"screen\" (two-level fractional factorial, resolution IV or better)\n"
      "  [[axes]]  key = \"fill.fraction\"  values = [0.2, 0.4]  (or from, to, step; labels = "
      "[...];\n"
      "            a screen: low = ..., high = ...)\n"
      "Every run is a separate `talus run` into DIR/runs/pNNN_rR; started again, a sweep skips\n"
      "the runs that finished, goes on with those stopped from their checkpoints and redoes\n"
      "the others, and those whose values or base case file changed since they ran. Writes "
      "sweep.csv, sweep_points.csv (mean, standard error and 95 % interval\n"
      "per point), significance.csv (ANOVA F, p and eta squared per axis and metric), for a\n"
      "screen or one at a time effects.csv (effects ranked, with 95 % intervals), report.md\n"
      "and the figures (PNG and SVG).\n"
      "SIGINT or SIGTERM stops it cleanly: the running runs stop with a checkpoint\n"
      "(\"interrupted\") and go on from it when the same command is run again.\n"
      "On a cluster: `mpirun -np N talus sweep SWEEP.toml` (or `srun -n N`) runs the sweep's\n"
      "runs across the N ranks, run k on rank k mod N, one at a time with the rank's cores,\n"
      "into one output folder (a shared file system); rank 0 writes the tables when every\n"
      "rank is done. `--emit slurm` writes a job array instead (docs/cluster.md).\n"
      "Exit status: 0 all runs finished, 1 some failed, 2 invalid input, 4 stopped by a signal.");
  return cmd;
}

CLI::App* add_plot(CLI::App& app, Options& o) {
  CLI::App* cmd = app.add_subcommand("plot", "Draw the figures of a sweep or chute run folder");
  cmd->add_option("dir", o.out, "A sweep's or a chute run's output folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  return cmd;
}

int sweep(const Options& o) {
  if (o.dry) return talus::sweep::dry_run(o.case_file);
  talus::sweep::SweepOptions s;
  s.out_dir = o.out;
  s.jobs = o.jobs;
  s.threads = o.sweep_threads;
  s.progress = !o.quiet && isatty(fileno(stderr));
  s.talus = std::filesystem::read_symlink("/proc/self/exe");
  s.point = o.point;
  if (!o.emit.empty()) return talus::sweep::emit_slurm(o.case_file, s);
  return talus::sweep::sweep_command(o.case_file, s, o.tables);
}

int plot(const Options& o) {
  const std::string what = talus::sweep::plot_command(o.out);
  fmt::print("{}\n", what);
  return what.rfind("figures in", 0) == 0 ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "talus"};
  app.set_version_flag("--version", std::string(talus::core::kVersion));
  app.require_subcommand(1);
  Options o;
  CLI::App* run_cmd = add_run(app, o);
  CLI::App* check_cmd = add_check(app, o);
  CLI::App* sweep_cmd = add_sweep(app, o);
  CLI::App* plot_cmd = add_plot(app, o);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Every invalid invocation (no subcommand, an unknown option, a missing or unreadable
    // case file, a value out of range) is invalid input: exit 2, one line and the hint.
    fmt::print(stderr,
               "error: {}\nRun 'talus --help' or 'talus SUBCOMMAND --help' for the options.\n",
               e.what());
    return 2;
  }
  talus::core::install_stop_handlers();

  try {
    if (run_cmd->parsed())
      return talus::run::run_command(
          {o.case_file, o.out, o.resume, o.sets, o.threads, o.quiet, !o.no_figures, o.overwrite});
    if (sweep_cmd->parsed()) return sweep(o);
    if (plot_cmd->parsed()) return plot(o);
    if (check_cmd->parsed()) {
      fmt::print("{}", talus::run::check_report(talus::config::load_case(o.case_file, o.sets)));
      return 0;
    }
  } catch (const talus::core::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const talus::core::Interrupted& e) {
    fmt::print(stderr, "stopped by signal {} while {}: nothing was run\n",
               talus::core::stop_signal().load(), e.what());
    return talus::core::kExitInterrupted;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr,
               "error: out of memory {} {}: the case needs more memory than this machine has "
               "('talus check' estimates it)\n",
               run_cmd->parsed() ? "running" : "reading", o.case_file);
    return 3;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 3;
  }
  return 0;
}
