#pragma once
// Reading an initial state from a LAMMPS/LIGGGHTS text dump (`dump custom`), plain or gzip:
//   ITEM: TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS xx yy zz / ATOMS id type x y z ...
// Columns are found by name: id, type, x, y, z and radius are required; vx vy vz and
// omegax omegay omegaz are read when present. The mass column is not used (Talus takes mass
// from the material's density).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "talus/core/vec3.hpp"

namespace talus::io {

struct DumpAtom {
  std::int64_t id = 0;
  int type = 0;
  core::Vec3 x, v, w;
  double radius = 0.0;
};

struct Dump {
  std::int64_t timestep = 0;
  core::Vec3 box_lo, box_hi;
  std::array<bool, 3> periodic{};  // "pp" bounds on an axis
  std::vector<DumpAtom> atoms;
};

// Throws InputError naming the file and line on anything malformed.
Dump read_lammps_dump(const std::string& path);

}  // namespace talus::io
