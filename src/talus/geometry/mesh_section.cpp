#include "talus/geometry/mesh_section.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace talus::geometry {

namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;  // vertex numbers, lower first

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

CrossSection mesh_section(const TriangleMesh& mesh, double s) {
  const MeshData& d = *mesh.data;
  // A vertex on the plane would be met by several facets at a corner, not along an edge:
  // move the plane off it by a hair of the mesh's size.
  const double size = core::norm(d.box_hi - d.box_lo);
  for (int tries = 0; tries < 8; ++tries) {
    bool on = false;
    for (const Facet& f : d.facets) {
      for (const Vec3& p : {f.a, f.b, f.c}) on = on || std::fabs(p.x - s) < 1e-12 * size;
    }
    if (!on) break;
    s += 1e-9 * size;
  }
  // Each cut facet is a segment between the points where the plane crosses two of its edges;
  // a point is found from its edge's two vertices in the same order whichever facet asks, so
  // that neighbours share it exactly.
  std::map<Edge, Point2> point;
  std::map<Edge, std::vector<std::size_t>> segments_at;
  std::vector<std::pair<Edge, Edge>> segments;
  for (std::size_t k = 0; k < d.facets.size(); ++k) {
    const Facet& f = d.facets[k];
    const Vec3 corner[3] = {f.a, f.b, f.c};
    Edge cut[2];
    int cuts = 0;
    for (int j = 0; j < 3; ++j) {
      const int i0 = j, i1 = (j + 1) % 3;
      if ((corner[i0].x < s) == (corner[i1].x < s)) continue;
      std::uint32_t v0 = d.vertex[3 * k + i0], v1 = d.vertex[3 * k + i1];
      Vec3 p0 = corner[i0], p1 = corner[i1];
      if (v1 < v0) {
        std::swap(v0, v1);
        std::swap(p0, p1);
      }
      const double u = (s - p0.x) / (p1.x - p0.x);
      point[{v0, v1}] = {p0.y + u * (p1.y - p0.y), p0.z + u * (p1.z - p0.z)};
      if (cuts < 2) cut[cuts] = {v0, v1};
      ++cuts;
    }
    if (cuts != 2) continue;
    segments_at[cut[0]].push_back(segments.size());
    segments_at[cut[1]].push_back(segments.size());
    segments.push_back({cut[0], cut[1]});
  }
  const std::string where = "the mesh's section at s = " + number(s) + " m";
  if (segments.empty())
    throw std::invalid_argument(where + " is empty: the mesh does not reach it");
  // Walk the line from one of its two ends (a point of one segment: a boundary edge's).
  std::vector<Edge> ends;
  for (const auto& [edge, at] : segments_at) {
    if (at.size() == 1) ends.push_back(edge);
  }
  if (ends.size() != 2)
    throw std::invalid_argument(
        where +
        (ends.empty() ? " is a closed loop"
                      : " is " + std::to_string(ends.size() / 2) + " separate lines") +
        ", not one line from rim to rim");
  std::vector<Point2> line;
  std::vector<char> used(segments.size(), 0);
  Edge at = ends[0];
  std::size_t from = segments_at[at][0];
  line.push_back(point[at]);
  for (;;) {
    used[from] = 1;
    at = segments[from].first == at ? segments[from].second : segments[from].first;
    line.push_back(point[at]);
    const std::vector<std::size_t>& next = segments_at[at];
    if (next.size() == 1) break;
    from = next[0] == from ? next[1] : next[0];
  }
  if (std::count(used.begin(), used.end(), 1) != static_cast<std::ptrdiff_t>(segments.size()))
    throw std::invalid_argument(where + " is several lines, not one from rim to rim");
  if (line.front().t > line.back().t) std::reverse(line.begin(), line.end());
  double low = line[0].n, depth = std::min(line.front().n, line.back().n);
  for (const Point2& p : line) low = std::min(low, p.n);
  if (!(depth - low > 0.0))
    throw std::invalid_argument(where + " has no depth: its rims are no higher than its floor");
  if (std::fabs(low) > 1e-3 * (depth - low))
    throw std::invalid_argument(where + " has its lowest point at n = " + number(low) +
                                " m, not 0: place the mesh (translate) with its floor's lowest "
                                "line on z = 0");
  return CrossSection::polyline(std::move(line), "mesh");
}

}  // namespace talus::geometry
