#include "talus/output/vtk_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <type_traits>
#include <vector>

#include "talus/engine/simulation.hpp"
#include "talus/io/atomic_file.hpp"

namespace talus::output {

using core::Vec3;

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

// The wall's surface as triangles in the world at time t, for drawing: a mesh's facets, a
// cylinder in 96 strips a turn (48 for a half), a rectangle in two, a plane as the square of
// the particles' span about their centroid's foot on it. The chute's own surface is drawn
// once, in chute.vtp.
void wall_triangles(const geometry::Wall& w, double t, const Vec3& lo, const Vec3& hi,
                    std::vector<geometry::Facet>& out) {
  const std::size_t first = out.size();
  auto quad = [&out](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    out.push_back({a, b, c});
    out.push_back({a, c, d});
  };
  std::visit(
      [&](const auto& s) {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, geometry::TriangleMesh>) {
          out.insert(out.end(), s.facets().begin(), s.facets().end());
        } else if constexpr (std::is_same_v<S, geometry::Cylinder>) {
          const Vec3 e1 = s.half ? -s.open : geometry::perpendicular(s.axis);
          const Vec3 e2 = core::cross(s.axis, e1);
          const int n = s.half ? 48 : 96;
          const double turn = s.half ? std::numbers::pi : 2.0 * std::numbers::pi;
          const double a0 = s.half ? -0.5 * std::numbers::pi : 0.0;
          auto at = [&](int k, double along) {
            const double a = a0 + turn * k / n;
            return s.origin + s.axis * along + (e1 * std::cos(a) + e2 * std::sin(a)) * s.radius;
          };
          for (int k = 0; k < n; ++k)
            quad(at(k, 0), at(k + 1, 0), at(k + 1, s.length), at(k, s.length));
        } else if constexpr (std::is_same_v<S, geometry::Rectangle>) {
          const Vec3 u = s.u * s.half_u, v = s.v * s.half_v;
          quad(s.center - u - v, s.center + u - v, s.center + u + v, s.center - u + v);
        } else if constexpr (std::is_same_v<S, geometry::Plane>) {
          const Vec3 mid = (lo + hi) * 0.5;
          const Vec3 foot = mid - s.normal * core::dot(mid - s.point, s.normal);
          const double half = 0.6 * std::max(core::norm(hi - lo), 1e-3);
          const Vec3 u = geometry::perpendicular(s.normal) * half;
          const Vec3 v = core::cross(s.normal, u);
          quad(foot - u - v, foot + u - v, foot + u + v, foot - u + v);
        }
      },
      w.shape);
  if (!w.motion.moves()) return;
  const geometry::Pose pose = w.motion.pose(t);
  for (std::size_t k = first; k < out.size(); ++k) {
    for (Vec3* p : {&out[k].a, &out[k].b, &out[k].c}) *p = pose.to_world(*p);
  }
}

}  // namespace

std::string walls_vtp(const engine::Simulation& sim, VtkFormat format) {
  // The particles' span (every rank's own, in a split run), for the planes' squares.
  const state::ParticleStore& p = sim.particles();
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  double span[6] = {kNone, kNone, kNone, kNone, kNone, kNone};  // -lo, then hi
  for (std::size_t i = 0; i < sim.owned_count(); ++i) {
    for (int a = 0; a < 3; ++a) {
      span[a] = std::max(span[a], -p.x[i][a]);
      span[3 + a] = std::max(span[3 + a], p.x[i][a]);
    }
  }
  sim.max_over_ranks(span);
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  if (span[0] != kNone) {
    lo = {-span[0], -span[1], -span[2]};
    hi = {span[3], span[4], span[5]};
  }
  std::vector<geometry::Facet> tri;
  std::vector<std::int32_t> wall;
  for (std::size_t w = 0; w < sim.walls().size(); ++w) {
    if (!sim.wall_active(w)) continue;
    wall_triangles(sim.walls()[w], sim.time(), lo, hi, tri);
    wall.resize(tri.size(), static_cast<std::int32_t>(w));
  }
  const std::size_t n = tri.size();
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <PolyData>\n";
  out += fmt::format(
      "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
      3 * n, n);
  out += "      <CellData Scalars=\"wall\">\n";
  data_array<std::int32_t>(out, format, "wall", 1, n, [&](std::size_t k, int) { return wall[k]; });
  out += "      </CellData>\n      <Points>\n";
  data_array<double>(out, format, "position", 3, 3 * n, [&](std::size_t q, int c) {
    const geometry::Facet& f = tri[q / 3];
    return (q % 3 == 0 ? f.a : q % 3 == 1 ? f.b : f.c)[c];
  });
  out += "      </Points>\n      <Polys>\n";
  data_array<std::int64_t>(out, format, "connectivity", 1, 3 * n,
                           [](std::size_t q, int) { return static_cast<std::int64_t>(q); });
  data_array<std::int64_t>(out, format, "offsets", 1, n,
                           [](std::size_t k, int) { return static_cast<std::int64_t>(3 * k + 3); });
  out += "      </Polys>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

namespace {

// The .vtp file of the particles of `p` in the order of their slots in `o`, with velocity(slot)
// and spin(slot) at the step.
template <class Velocity, class Spin>
std::string vtp_of(const state::ParticleStore& p, const std::vector<std::uint32_t>& o,
                   Velocity&& velocity, Spin&& spin, VtkFormat format) {
  const std::size_t n = o.size();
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
  data_array<double>(out, format, "radius", 1, n,
                     [&](std::size_t i, int) { return p.radius[o[i]]; });
  data_array<double>(out, format, "velocity", 3, n,
                     [&](std::size_t i, int c) { return velocity(o[i])[c]; });
  data_array<double>(out, format, "angular_velocity", 3, n,
                     [&](std::size_t i, int c) { return spin(o[i])[c]; });
  data_array<std::int32_t>(out, format, "species", 1, n,
                           [&](std::size_t i, int) { return p.species[o[i]]; });
  data_array<std::int64_t>(out, format, "id", 1, n, [&](std::size_t i, int) { return p.id[o[i]]; });
  // Glued beads (a rough base) apart from the moving ones, to hide or colour them.
  data_array<std::uint8_t>(out, format, "fixed", 1, n, [&](std::size_t i, int) {
    return static_cast<std::uint8_t>(p.is_fixed(o[i]));
  });
  out += "      </PointData>\n      <Points>\n";
  data_array<double>(out, format, "position", 3, n,
                     [&](std::size_t i, int c) { return p.x[o[i]][c]; });
  out += "      </Points>\n      <Verts>\n";
  data_array<std::int64_t>(out, format, "connectivity", 1, n,
                           [](std::size_t i, int) { return static_cast<std::int64_t>(i); });
  data_array<std::int64_t>(out, format, "offsets", 1, n,
                           [](std::size_t i, int) { return static_cast<std::int64_t>(i + 1); });
  out += "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

}  // namespace

std::string particles_vtp(const engine::Simulation& sim, VtkFormat format) {
  // In the order of the ids, the same whatever re-orders the slots or splits the run.
  if (!sim.domain()) {
    return vtp_of(
        sim.particles(), state::slots_by_id(sim.particles()),
        [&](std::size_t i) { return sim.velocity(i); },
        [&](std::size_t i) { return sim.angular_velocity(i); }, format);
  }
  // Gathered at rank 0, as LAMMPS' dumps are: one file whatever the rank count.
  const state::ParticleStore all =
      sim.gather_particles_at_root([](const state::ParticleStore&, std::size_t) { return true; });
  if (sim.domain()->rank() != 0) return {};
  return vtp_of(
      all, state::slots_by_id(all), [&](std::size_t i) { return all.v[i]; },
      [&](std::size_t i) { return all.w[i]; }, format);
}

VtkWriter::VtkWriter(std::filesystem::path dir, std::int64_t every, VtkFormat format)
    : Observer(engine::Trigger::every_steps(static_cast<std::uint64_t>(every))),
      dir_(std::move(dir)),
      format_(format) {}

void VtkWriter::observe(const engine::Simulation& sim) {
  // Step 0 again: a new simulation (a chute refilled) starts the series afresh.
  if (sim.step_count() == 0) {
    snapshots_.clear();
    wall_snapshots_.clear();
  }
  write_snapshot(sim);
}

void VtkWriter::write_snapshot(const engine::Simulation& sim) {
  // Every rank makes the files (a split run's gather), rank 0 writes them.
  const bool writes = !sim.domain() || sim.domain()->rank() == 0;
  const std::string name = fmt::format("vtk/particles_{:09d}.vtp", sim.step_count());
  const std::string particles = particles_vtp(sim, format_);
  if (writes) {
    // Made by the writing process at its first snapshot: a split run's other ranks build
    // their writers while rank 0 checks the folder for an earlier run's files.
    std::filesystem::create_directories(dir_ / "vtk");
    io::write_file_atomically(dir_ / name, particles);
  }
  snapshots_.emplace_back(sim.time(), name);
  // The walls: at every snapshot while one moves; else once, and again when one is removed.
  std::vector<char> active;
  bool drawn = false, moving = false;
  for (std::size_t w = 0; w < sim.walls().size(); ++w) {
    active.push_back(static_cast<char>(sim.wall_active(w)));
    const geometry::Wall& wall = sim.walls()[w];
    if (!sim.wall_active(w) || std::holds_alternative<geometry::ChuteSurface>(wall.shape)) continue;
    drawn = true;
    moving = moving || wall.motion.moves();
  }
  if (!drawn || (!moving && !wall_snapshots_.empty() && active == walls_drawn_)) return;
  const std::string walls = fmt::format("vtk/walls_{:09d}.vtp", sim.step_count());
  const std::string drawn_walls = walls_vtp(sim, format_);
  if (writes) io::write_file_atomically(dir_ / walls, drawn_walls);
  wall_snapshots_.emplace_back(sim.time(), walls);
  walls_drawn_ = active;
}

void VtkWriter::finish(const engine::Simulation& sim) {
  // The final state is always in the series.
  if (snapshots_.empty() || snapshots_.back().first != sim.time()) write_snapshot(sim);
  if (!sim.domain() || sim.domain()->rank() == 0) write_index();
}

void VtkWriter::save(core::ArchiveWriter& out) const {
  out.section("vtk");
  for (const auto* series : {&snapshots_, &wall_snapshots_}) {
    out.put<std::uint64_t>(series->size());
    for (const auto& [t, name] : *series) {
      out.put(t);
      out.put_string(name);
    }
  }
  out.put_vector(walls_drawn_);
}

void VtkWriter::restore(core::ArchiveReader& in) {
  in.expect_section("vtk");
  for (auto* series : {&snapshots_, &wall_snapshots_}) {
    const auto n = in.get<std::uint64_t>();
    series->clear();
    for (std::uint64_t k = 0; k < n; ++k) {
      const double t = in.get<double>();
      series->emplace_back(t, in.get_string());
    }
  }
  in.get_vector(walls_drawn_);
}

void VtkWriter::write_index() const {
  auto index = [this](const std::vector<std::pair<double, std::string>>& series) {
    std::string out =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  "
        "<Collection>\n";
    // Simulation times kept, shown from the time origin as it is at the end: a chute's
    // release, which is known only once the fill has settled (the settling then at negative
    // times).
    for (const auto& [t, name] : series)
      out += fmt::format("    <DataSet timestep=\"{:.9g}\" file=\"{}\"/>\n", time_of(t), name);
    out += "  </Collection>\n</VTKFile>\n";
    return out;
  };
  io::write_file_atomically(dir_ / "particles.pvd", index(snapshots_));
  if (!wall_snapshots_.empty())
    io::write_file_atomically(dir_ / "walls.pvd", index(wall_snapshots_));
}

}  // namespace talus::output
