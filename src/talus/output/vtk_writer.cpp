#include "talus/output/vtk_writer.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "talus/engine/simulation.hpp"
#include "talus/io/atomic_file.hpp"

namespace talus::output {

namespace {

// Base64 (RFC 4648) of bytes, as VTK's XML format reads inline binary data.
void base64(std::string& out, const unsigned char* data, std::size_t n) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  for (std::size_t i = 0; i < n; i += 3) {
    const std::uint32_t b0 = data[i], b1 = i + 1 < n ? data[i + 1] : 0u,
                        b2 = i + 2 < n ? data[i + 2] : 0u;
    const std::uint32_t w = (b0 << 16) | (b1 << 8) | b2;
    out += kDigits[(w >> 18) & 63];
    out += kDigits[(w >> 12) & 63];
    out += i + 1 < n ? kDigits[(w >> 6) & 63] : '=';
    out += i + 2 < n ? kDigits[w & 63] : '=';
  }
}

template <class T>
constexpr const char* vtk_type() {
  if constexpr (std::is_same_v<T, double>) return "Float64";
  if constexpr (std::is_same_v<T, std::int64_t>) return "Int64";
  if constexpr (std::is_same_v<T, std::int32_t>) return "Int32";
  return "UInt8";
}

// One DataArray of n tuples of `components` values of type T, value(i, c): in text, or as
// VTK's inline binary (base64 of the byte count, a UInt64 as the header_type says, then the
// little-endian values).
template <class T, class F>
void data_array(std::string& out, VtkFormat format, const char* name, int components, std::size_t n,
                F&& value) {
  out += fmt::format(
      "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" "
      "format=\"{}\">\n          ",
      vtk_type<T>(), name, components, format == VtkFormat::kAscii ? "ascii" : "binary");
  const auto k = static_cast<std::size_t>(components);
  if (format == VtkFormat::kAscii) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t c = 0; c < k; ++c) {
        const T v = value(i, static_cast<int>(c));
        if constexpr (std::is_floating_point_v<T>)
          out += fmt::format("{}{:.9g}", c ? " " : "", v);
        else
          out += fmt::format("{}{}", c ? " " : "", static_cast<std::int64_t>(v));
      }
      out += i + 1 < n ? "\n          " : "";
    }
  } else {
    std::vector<unsigned char> bytes(8 + n * k * sizeof(T));
    const std::uint64_t size = n * k * sizeof(T);
    std::memcpy(bytes.data(), &size, 8);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < k; ++c) {
        const T v = value(i, static_cast<int>(c));
        std::memcpy(bytes.data() + 8 + (i * k + c) * sizeof(T), &v, sizeof(T));
      }
    base64(out, bytes.data(), bytes.size());
  }
  out += "\n        </DataArray>\n";
}

}  // namespace

std::string particles_vtp(const engine::Simulation& sim, VtkFormat format) {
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
  data_array<double>(out, format, "radius", 1, n, [&](std::size_t i, int) { return p.radius[i]; });
  data_array<double>(out, format, "velocity", 3, n,
                     [&](std::size_t i, int c) { return sim.velocity(i)[c]; });
  data_array<double>(out, format, "angular_velocity", 3, n,
                     [&](std::size_t i, int c) { return sim.angular_velocity(i)[c]; });
  data_array<std::int32_t>(out, format, "species", 1, n,
                           [&](std::size_t i, int) { return p.species[i]; });
  data_array<std::int64_t>(out, format, "id", 1, n, [&](std::size_t i, int) { return p.id[i]; });
  // Glued beads (a rough base) apart from the moving ones, to hide or colour them.
  data_array<std::uint8_t>(out, format, "fixed", 1, n, [&](std::size_t i, int) {
    return static_cast<std::uint8_t>(p.is_fixed(i));
  });
  out += "      </PointData>\n      <Points>\n";
  data_array<double>(out, format, "position", 3, n,
                     [&](std::size_t i, int c) { return p.x[i][c]; });
  out += "      </Points>\n      <Verts>\n";
  data_array<std::int64_t>(out, format, "connectivity", 1, n,
                           [](std::size_t i, int) { return static_cast<std::int64_t>(i); });
  data_array<std::int64_t>(out, format, "offsets", 1, n,
                           [](std::size_t i, int) { return static_cast<std::int64_t>(i + 1); });
  out += "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

VtkWriter::VtkWriter(std::filesystem::path dir, std::int64_t every, VtkFormat format)
    : Observer(engine::Trigger::every_steps(static_cast<std::uint64_t>(every))),
      dir_(std::move(dir)),
      format_(format) {
  std::filesystem::create_directories(dir_ / "vtk");
}

void VtkWriter::observe(const engine::Simulation& sim) {
  // Step 0 again: a new simulation (a chute refilled) starts the series afresh.
  if (sim.step_count() == 0) snapshots_.clear();
  write_snapshot(sim);
}

void VtkWriter::write_snapshot(const engine::Simulation& sim) {
  const std::string name = fmt::format("vtk/particles_{:09d}.vtp", sim.step_count());
  io::write_file_atomically(dir_ / name, particles_vtp(sim, format_));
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
