#pragma once
// A wall: a shape, the material its contacts use, and the time it is removed (a gate).

#include <cstdint>
#include <limits>
#include <string>

#include "talus/geometry/wall_shapes.hpp"

namespace talus::geometry {

struct Wall {
  WallShape shape;
  std::uint16_t material = 0;
  double remove_time = std::numeric_limits<double>::infinity();  // s
  std::string name;
};

}  // namespace talus::geometry
