#include "talus/output/vtk_writer.hpp"

#include <fmt/format.h>

#include "talus/engine/simulation.hpp"
#include "talus/io/atomic_file.hpp"

namespace talus::output {

namespace {

template <class F>
void data_array(std::string& out, const char* type, const char* name, int components, std::size_t n,
                F&& value) {
  out += fmt::format(
      "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" "
      "format=\"ascii\">\n",
      type, name, components);
  for (std::size_t i = 0; i < n; ++i) {
    out += "          ";
    value(out, i);
    out += '\n';
  }
  out += "        </DataArray>\n";
}

void vec(std::string& out, const core::Vec3& v) {
  out += fmt::format("{:.9g} {:.9g} {:.9g}", v.x, v.y, v.z);
}

}  // namespace

std::string particles_vtp(const engine::Simulation& sim) {
  const state::ParticleStore& p = sim.particles();
  const std::size_t n = p.size();
  std::string out;
  out.reserve(200 + n * 200);
  out +=
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <PolyData>\n";
  out += fmt::format(
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
      n, n);
  out += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  data_array(out, "Float64", "radius", 1, n,
             [&](std::string& o, std::size_t i) { o += fmt::format("{:.9g}", p.radius[i]); });
  data_array(out, "Float64", "velocity", 3, n,
             [&](std::string& o, std::size_t i) { vec(o, sim.velocity(i)); });
  data_array(out, "Float64", "angular_velocity", 3, n,
             [&](std::string& o, std::size_t i) { vec(o, sim.angular_velocity(i)); });
  data_array(out, "Int32", "species", 1, n,
             [&](std::string& o, std::size_t i) { o += fmt::format("{}", p.species[i]); });
  data_array(out, "Int64", "id", 1, n,
             [&](std::string& o, std::size_t i) { o += fmt::format("{}", p.id[i]); });
  out += "      </PointData>\n      <Points>\n";
  data_array(out, "Float64", "position", 3, n,
             [&](std::string& o, std::size_t i) { vec(o, p.x[i]); });
  out += "      </Points>\n      <Verts>\n";
  data_array(out, "Int64", "connectivity", 1, n,
             [&](std::string& o, std::size_t i) { o += fmt::format("{}", i); });
  data_array(out, "Int64", "offsets", 1, n,
             [&](std::string& o, std::size_t i) { o += fmt::format("{}", i + 1); });
  out += "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

VtkWriter::VtkWriter(std::filesystem::path dir, std::int64_t every)
    : Observer(engine::Trigger::every_steps(static_cast<std::uint64_t>(every))),
      dir_(std::move(dir)) {
  std::filesystem::create_directories(dir_ / "vtk");
}

void VtkWriter::observe(const engine::Simulation& sim) {
  // Step 0 again: a new simulation (a chute refilled) starts the series afresh.
  if (sim.step_count() == 0) snapshots_.clear();
  write_snapshot(sim);
}

void VtkWriter::write_snapshot(const engine::Simulation& sim) {
  const std::string name = fmt::format("vtk/particles_{:09d}.vtp", sim.step_count());
  io::write_file_atomically(dir_ / name, particles_vtp(sim));
  snapshots_.emplace_back(sim.time(), name);
}

void VtkWriter::finish(const engine::Simulation& sim) {
  // The final state is always in the series.
  if (snapshots_.empty() || snapshots_.back().first != sim.time()) write_snapshot(sim);
  write_index();
}

void VtkWriter::save(core::ArchiveWriter& out) const {
  out.section("vtk");
  out.put<std::uint64_t>(snapshots_.size());
  for (const auto& [t, name] : snapshots_) {
    out.put(t);
    out.put_string(name);
  }
}

void VtkWriter::restore(core::ArchiveReader& in) {
  in.expect_section("vtk");
  const auto n = in.get<std::uint64_t>();
  snapshots_.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    const double t = in.get<double>();
    snapshots_.emplace_back(t, in.get_string());
  }
}

void VtkWriter::write_index() const {
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  // Simulation times kept, shown from the time origin as it is at the end: a chute's release,
  // which is known only once the fill has settled (the settling then at negative times).
  for (const auto& [t, name] : snapshots_)
    out += fmt::format("    <DataSet timestep=\"{:.9g}\" file=\"{}\"/>\n", time_of(t), name);
  out += "  </Collection>\n</VTKFile>\n";
  io::write_file_atomically(dir_ / "particles.pvd", out);
}

}  // namespace talus::output
