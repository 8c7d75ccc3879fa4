#pragma once
// Triangle meshes from STL files, ASCII or binary. A binary file is told by its size (84 bytes
// and 50 a facet, for the facet count its header gives); any other file must be ASCII, from
// `solid`. The normals the file gives are not read: a facet's normal is that of its corners
// (geometry::TriangleMesh), and a wall's facets push from both sides.

#include <string>
#include <vector>

#include "talus/geometry/triangle_mesh.hpp"

namespace talus::io {

struct StlFile {
  std::vector<geometry::Facet> facets;
  std::vector<int> line;  // ASCII: the line of each facet's `facet` keyword; binary: none
  bool binary = false;
};

// Throws core::InputError naming `key`, the file, and the line (ASCII) or facet (binary) on a
// file that cannot be opened or is malformed.
StlFile read_stl(const std::string& path, const std::string& key);

// Where facet k (counted from 0) is in the file, for a message: "facet 17, line 102".
std::string facet_place(const StlFile& file, std::size_t k);

// The facets as an ASCII STL (for tests and generated meshes).
std::string ascii_stl(const std::vector<geometry::Facet>& facets, const std::string& name);

}  // namespace talus::io
