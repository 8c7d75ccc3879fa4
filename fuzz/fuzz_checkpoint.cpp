// Fuzz target: the checkpoint reader. The first byte picks the layer:
//   even: the file container (header, version, checksum, framing): decode_checkpoint;
//   odd:  the state inside it, past the checksum a mutated file would rarely get through:
//         restored into a simulation of a small case, its exit records, a section monitor and
//         the VTK writer (by name), then stepped once.
// Every input must restore or be refused with CheckpointError / ArchiveError; a restored one
// may fail its step only with a SimulationError naming the bad state.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "checkpoint_setup.hpp"
#include "talus/core/error.hpp"
#include "talus/geometry/chute.hpp"
#include "talus/chute/exit_removal.hpp"
#include "talus/config/case_file.hpp"
#include "talus/io/checkpoint_file.hpp"
#include "talus/output/vtk_writer.hpp"
#include "talus/chute/section_monitor.hpp"
#include "talus/engine/simulation.hpp"

using talus_fuzz::fuzz_case;
using talus_fuzz::fuzz_chute;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] % 2 == 0) {
    try {
      (void)talus::io::decode_checkpoint(bytes, "0123456789abcdef");
    } catch (const talus::io::CheckpointError&) {
    }
    return 0;
  }
  const talus::config::Case& c = fuzz_case();
  talus::engine::Simulation sim(c.table, c.walls, c.settings);
  talus::chute::ExitRemoval exit(fuzz_chute());
  talus::chute::SectionMonitor monitor(fuzz_chute(), talus::chute::MonitorSpec{}, 2, talus::measure::SmallRule{}, "monitor-0");
  talus::output::VtkWriter vtk(std::filesystem::temp_directory_path() / "talus-fuzz-vtk", 1000);
  try {
    talus::core::ArchiveReader in(bytes);
    sim.restore(in);
    exit.restore(in);
    talus::engine::Observer* const observers[] = {&monitor, &vtk};
    talus::engine::restore_observers(in, observers);
  } catch (const talus::core::ArchiveError&) {
    return 0;
  }
  try {
    sim.step();
    exit.update(sim);
  } catch (const talus::core::SimulationError&) {
  }
  return 0;
}
