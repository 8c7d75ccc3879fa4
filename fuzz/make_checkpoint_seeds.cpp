// Writes the seed corpus of the checkpoint fuzz target: the state of the fuzz case after
// some steps (particles in contact with each other and the floor, so that springs and wall
// history are in it), as the state layer (first byte 1) and as a whole checkpoint file in
// its container (first byte 0). Usage: make_checkpoint_seeds DIR

#include <fmt/format.h>

#include <cstdio>
#include <fstream>

#include "checkpoint_setup.hpp"
#include "talus/chute/exit_removal.hpp"
#include "talus/io/checkpoint_file.hpp"
#include "talus/output/vtk_writer.hpp"
#include "talus/chute/section_monitor.hpp"
#include "talus/engine/simulation.hpp"

namespace {

void write(const std::filesystem::path& file, char layer, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.put(layer);
  out << bytes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_checkpoint_seeds DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  const talus::config::Case& c = talus_fuzz::fuzz_case();
  talus::engine::Simulation sim(c.table, c.walls, c.settings);
  for (const auto& p : c.particles) sim.add_particle(p);
  talus::chute::ExitRemoval exit(talus_fuzz::fuzz_chute());
  talus::chute::SectionMonitor monitor(talus_fuzz::fuzz_chute(), talus::chute::MonitorSpec{0.1, 0.02, 0.001}, 2, talus::measure::SmallRule{},
                                       "monitor-0");
  monitor.set_release_time(0.0);
  talus::output::VtkWriter vtk(std::filesystem::temp_directory_path() / "talus-fuzz-vtk", 1000);
  for (int stage = 0; stage < 3; ++stage) {
    for (int k = 0; k < 1500; ++k) {
      sim.step();
      if (monitor.trigger().fire(sim.step_count(), sim.time(), sim.settings().time_step))
        monitor.observe(sim);
    }
    talus::core::ArchiveWriter a;
    sim.save(a);
    exit.save(a);
    const talus::engine::Observer* const observers[] = {&monitor, &vtk};
    talus::engine::save_observers(a, observers);
    write(dir / fmt::format("state-{}", stage), 1, a.data());
    write(dir / fmt::format("file-{}", stage), 0,
          talus::io::encode_checkpoint(sim.step_count(), "0123456789abcdef", a.data()));
  }
  std::printf("seeds in %s (%zu contacts at the end)\n", dir.c_str(), sim.contact_count());
  return 0;
}
