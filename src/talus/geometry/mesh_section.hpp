#pragma once
// The section of a chute given as a mesh (chute frame: x = s, y = t, z = n): the mesh cut by
// the plane x = s, one line from rim to rim, as a CrossSection polyline. A chute of a mesh
// takes its fill region, fill fraction, bins and monitors from its section at the gate; its
// wall is the mesh itself.

#include "talus/geometry/cross_section.hpp"
#include "talus/geometry/triangle_mesh.hpp"

namespace talus::geometry {

// Throws std::invalid_argument, saying why, where the plane does not cut the mesh in one
// open line (it misses it, or cuts it in several pieces or a loop), or where the line's
// lowest point is not at n = 0 (within 0.1 % of its depth).
CrossSection mesh_section(const TriangleMesh& mesh, double s);

}  // namespace talus::geometry
