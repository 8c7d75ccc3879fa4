#include "talus/geometry/triangle_mesh.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <unordered_map>

namespace talus::geometry {

namespace {

std::string facet_name(std::size_t k) { return "facet " + std::to_string(k + 1); }

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string point_text(const Vec3& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g, %.9g)", p.x, p.y, p.z);
  return buf;
}

// Corners into vertices: each corner is merged into the lowest-numbered vertex within `tol`
// of it (found through a hash grid of cells `tol` wide, so only the 27 cells around it are
// looked at) and moved onto it, so that facets sharing an edge share it exactly.
std::vector<std::uint32_t> merge_corners(std::vector<Facet>& facets, double tol,
                                         std::vector<Vec3>& vertices, MeshRepairs& repairs) {
  struct CellHash {
    std::size_t operator()(const std::array<std::int64_t, 3>& c) const {
      return static_cast<std::size_t>(c[0] * 73856093LL ^ c[1] * 19349663LL ^ c[2] * 83492791LL);
    }
  };
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::uint32_t>, CellHash> cells;
  const double inv = tol > 0.0 ? 1.0 / tol : 0.0;
  auto cell_of = [&](const Vec3& p) {
    return std::array<std::int64_t, 3>{static_cast<std::int64_t>(std::floor(p.x * inv)),
                                       static_cast<std::int64_t>(std::floor(p.y * inv)),
                                       static_cast<std::int64_t>(std::floor(p.z * inv))};
  };
  std::vector<std::uint32_t> vertex(3 * facets.size());
  for (std::size_t k = 0; k < facets.size(); ++k) {
    Vec3* corner[3] = {&facets[k].a, &facets[k].b, &facets[k].c};
    for (int j = 0; j < 3; ++j) {
      Vec3& p = *corner[j];
      const auto c = cell_of(p);
      std::uint32_t found = TriangleMesh::kNone;
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        for (std::int64_t dy = -1; dy <= 1; ++dy) {
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            const auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == cells.end()) continue;
            for (const std::uint32_t v : it->second) {
              if (v < found && core::norm(vertices[v] - p) <= tol) found = v;
            }
          }
        }
      }
      if (found == TriangleMesh::kNone) {
        found = static_cast<std::uint32_t>(vertices.size());
        vertices.push_back(p);
        cells[c].push_back(found);
      } else if (!(vertices[found] == p)) {
        ++repairs.merged_corners;
        p = vertices[found];
      }
      vertex[3 * k + static_cast<std::size_t>(j)] = found;
    }
  }
  return vertex;
}

// Each facet's neighbour across each edge; throws on an edge of more than two facets.
std::vector<std::uint32_t> find_neighbours(const std::vector<Facet>& facets,
                                           const std::vector<std::uint32_t>& vertex) {
  struct EdgeUse {
    std::uint64_t key;  // the lower vertex number, then the higher
    std::uint32_t facet;
    std::uint8_t edge;
  };
  std::vector<EdgeUse> uses;
  uses.reserve(vertex.size());
  for (std::uint32_t k = 0; k < facets.size(); ++k) {
    for (std::uint8_t j = 0; j < 3; ++j) {
      const std::uint64_t u = vertex[3 * k + j], v = vertex[3 * k + (j + 1) % 3];
      uses.push_back({std::min(u, v) << 32 | std::max(u, v), k, j});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& a, const EdgeUse& b) {
    return a.key != b.key ? a.key < b.key : a.facet < b.facet;
  });
  std::vector<std::uint32_t> across(vertex.size(), TriangleMesh::kNone);
  for (std::size_t e0 = 0, e1 = 0; e0 < uses.size(); e0 = e1) {
    while (e1 < uses.size() && uses[e1].key == uses[e0].key) ++e1;
    if (e1 - e0 > 2) {
      const EdgeUse& third = uses[e0 + 2];
      const Facet& f = facets[third.facet];
      const Vec3 corners[3] = {f.a, f.b, f.c};
      throw MeshError(third.facet,
                      "shares its edge from " + point_text(corners[third.edge]) + " to " +
                          point_text(corners[(third.edge + 1) % 3]) + " with " +
                          facet_name(uses[e0].facet) + " and " + facet_name(uses[e0 + 1].facet) +
                          ": an edge joins two facets at most (the mesh is not a surface there)");
    }
    if (e1 - e0 == 2) {
      across[3 * uses[e0].facet + uses[e0].edge] = uses[e0 + 1].facet;
      across[3 * uses[e0 + 1].facet + uses[e0 + 1].edge] = uses[e0].facet;
    }
  }
  return across;
}

FacetGrid bin_facets(const std::vector<Facet>& facets, const Vec3& box_lo, const Vec3& box_hi) {
  std::vector<Vec3> lo(facets.size()), hi(facets.size());
  std::vector<double> extent(facets.size());
  for (std::size_t k = 0; k < facets.size(); ++k) {
    const Facet& f = facets[k];
    for (int a = 0; a < 3; ++a) {
      lo[k][a] = std::min({f.a[a], f.b[a], f.c[a]});
      hi[k][a] = std::max({f.a[a], f.b[a], f.c[a]});
    }
    // The side of the square of twice its area: a long thin facet counts by its width too,
    // and the grid's cells are not as long as it is.
    extent[k] = std::sqrt(core::norm(core::cross(f.b - f.a, f.c - f.a)));
  }
  // Cells of about a facet's size (the median's), so that a sphere's box meets few cells and
  // each cell holds few facets; coarser where that would make many more cells than facets
  // (a few large facets and many small ones, or a sheet of facets across a large box).
  std::vector<double> sorted = extent;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  const Vec3 size = box_hi - box_lo;
  FacetGrid g;
  g.lo = box_lo;
  g.cell = sorted[sorted.size() / 2];
  if (!(g.cell > 0.0)) g.cell = std::max({size.x, size.y, size.z});
  const double max_cells = 32.0 * static_cast<double>(facets.size()) + 4096.0;
  for (;;) {
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) {
      g.n[a] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(size[a] / g.cell)));
      cells *= static_cast<double>(g.n[a]);
    }
    if (cells <= max_cells) break;
    g.cell *= 1.25;
  }
  auto index = [&](double x, int a) {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((x - g.lo[a]) / g.cell)),
                                    0, g.n[a] - 1);
  };
  const auto cells = static_cast<std::size_t>(g.n[0] * g.n[1] * g.n[2]);
  g.first.assign(cells + 1, 0);
  // Twice over the facets' cells: counted, then placed (in facet order, so ascending).
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> next;
    if (pass == 1) {
      for (std::size_t c = 0; c < cells; ++c) g.first[c + 1] += g.first[c];
      g.facets.resize(g.first[cells]);
      next.assign(g.first.begin(), g.first.end() - 1);
    }
    for (std::uint32_t k = 0; k < facets.size(); ++k) {
      for (std::int64_t iz = index(lo[k].z, 2); iz <= index(hi[k].z, 2); ++iz) {
        for (std::int64_t iy = index(lo[k].y, 1); iy <= index(hi[k].y, 1); ++iy) {
          for (std::int64_t ix = index(lo[k].x, 0); ix <= index(hi[k].x, 0); ++ix) {
            const auto c = static_cast<std::size_t>((iz * g.n[1] + iy) * g.n[0] + ix);
            if (pass == 0)
              ++g.first[c + 1];
            else
              g.facets[next[c]++] = k;
          }
        }
      }
    }
  }
  return g;
}

}  // namespace

TriangleMesh TriangleMesh::make(std::vector<Facet> facets, MeshRepairs* repairs) {
  if (facets.empty()) throw std::invalid_argument("the mesh has no facets");
  if (facets.size() >= kNone) throw std::invalid_argument("the mesh has more than 2^32 - 1 facets");
  auto data = std::make_shared<MeshData>();
  data->box_lo = Vec3{1, 1, 1} * std::numeric_limits<double>::infinity();
  data->box_hi = -data->box_lo;
  for (std::size_t k = 0; k < facets.size(); ++k) {
    for (const Vec3& p : {facets[k].a, facets[k].b, facets[k].c}) {
      if (!std::isfinite(p.x + p.y + p.z))
        throw MeshError(k, "has a coordinate that is not finite");
      for (int a = 0; a < 3; ++a) {
        data->box_lo[a] = std::min(data->box_lo[a], p[a]);
        data->box_hi[a] = std::max(data->box_hi[a], p[a]);
      }
    }
  }
  MeshRepairs mended;
  mended.tolerance = 1e-7 * core::norm(data->box_hi - data->box_lo);
  std::vector<Vec3> vertices;
  data->vertex = merge_corners(facets, mended.tolerance, vertices, mended);
  data->vertex_count = vertices.size();

  // Facets with no area (also those whose corners merged) and facets given twice.
  data->normals.resize(facets.size());
  std::map<std::array<std::uint32_t, 3>, std::uint32_t> seen;  // by the sorted corners
  for (std::uint32_t k = 0; k < facets.size(); ++k) {
    const Facet& f = facets[k];
    const std::uint32_t* v = &data->vertex[3 * static_cast<std::size_t>(k)];
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0])
      throw MeshError(k, "has no area: two of its corners are the same point (within " +
                             number_text(mended.tolerance) + " m)");
    const Vec3 n = core::cross(f.b - f.a, f.c - f.a);
    const double area2 = core::norm(n);
    const double longest =
        std::max({core::norm2(f.b - f.a), core::norm2(f.c - f.b), core::norm2(f.a - f.c)});
    if (!(area2 > 1e-12 * longest)) throw MeshError(k, "has no area: its corners are on one line");
    data->normals[k] = n / area2;
    // u: along b - a, zero along c - a; v the other way round; both in the plane.
    const Vec3 ab = f.b - f.a, ac = f.c - f.a, un = n / area2;
    const Vec3 pb = core::cross(ac, un), pc = core::cross(ab, un);
    data->dual_b.push_back(pb / core::dot(ab, pb));
    data->dual_c.push_back(pc / core::dot(ac, pc));
    std::array<std::uint32_t, 3> corners{v[0], v[1], v[2]};
    std::sort(corners.begin(), corners.end());
    const auto [it, fresh] = seen.emplace(corners, k);
    if (!fresh)
      throw MeshError(k, "repeats " + facet_name(it->second) + " (the same three corners)");
  }
  data->across = find_neighbours(facets, data->vertex);

  data->around_first.assign(vertices.size() + 1, 0);
  for (const std::uint32_t v : data->vertex) ++data->around_first[v + 1];
  for (std::size_t v = 0; v < vertices.size(); ++v)
    data->around_first[v + 1] += data->around_first[v];
  data->around.resize(data->vertex.size());
  std::vector<std::uint32_t> next(data->around_first.begin(), data->around_first.end() - 1);
  for (std::uint32_t k = 0; k < facets.size(); ++k) {
    for (int j = 0; j < 3; ++j) data->around[next[data->vertex[3 * k + j]]++] = k;
  }

  data->grid = bin_facets(facets, data->box_lo, data->box_hi);
  data->facets = std::move(facets);
  if (repairs) *repairs = mended;
  return TriangleMesh{std::move(data)};
}

std::vector<std::uint32_t>& TriangleMesh::facets_in_reach(const Vec3& x, double reach) const {
  thread_local std::vector<std::uint32_t> near;
  near.clear();
  const MeshData& d = *data;
  const FacetGrid& g = d.grid;
  std::int64_t i0[3], i1[3];
  for (int a = 0; a < 3; ++a) {
    const double lo = x[a] - reach, hi = x[a] + reach;
    if (!(hi >= d.box_lo[a] && lo <= d.box_hi[a])) return near;  // also for a NaN x
    i0[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((lo - g.lo[a]) / g.cell)),
                                     0, g.n[a] - 1);
    i1[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((hi - g.lo[a]) / g.cell)),
                                     0, g.n[a] - 1);
  }
  for (std::int64_t iz = i0[2]; iz <= i1[2]; ++iz) {
    for (std::int64_t iy = i0[1]; iy <= i1[1]; ++iy) {
      for (std::int64_t ix = i0[0]; ix <= i1[0]; ++ix) {
        const auto c = static_cast<std::size_t>((iz * g.n[1] + iy) * g.n[0] + ix);
        near.insert(near.end(), g.facets.begin() + g.first[c], g.facets.begin() + g.first[c + 1]);
      }
    }
  }
  // One cell's facets are ascending; several cells' need merging, and a facet in several
  // cells is there once.
  if (i0[0] != i1[0] || i0[1] != i1[1] || i0[2] != i1[2]) {
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
  }
  return near;
}

SurfacePoint TriangleMesh::nearest(const Vec3& x) const {
  const MeshData& d = *data;
  // Within a box of half-width `reach` about x every facet nearer than reach is found; widen
  // it until one is.
  Vec3 outside;
  for (int a = 0; a < 3; ++a) outside[a] = std::max({d.box_lo[a] - x[a], x[a] - d.box_hi[a], 0.0});
  double reach = core::norm(outside) + d.grid.cell;
  if (!std::isfinite(reach)) return {std::numeric_limits<double>::quiet_NaN(), {}, 0};
  for (;;) {
    SurfacePoint best{std::numeric_limits<double>::infinity(), {}, 0};
    for (const std::uint32_t k : facets_in_reach(x, reach)) {
      const SurfacePoint sp = nearest(x, k);
      if (sp.distance < best.distance) best = sp;
    }
    if (best.distance < reach) return best;
    reach *= 2.0;
  }
}

void TriangleMesh::genuine_contacts(const Vec3& x, std::span<const std::uint32_t> facets,
                                    std::span<const double> distance, std::span<char> keep) const {
  const std::size_t n = facets.size();
  if (n == 1) {
    // A sphere that touches one facet only touches no neighbour: its nearest point is on the
    // face or on an edge or corner no other facet shares.
    keep[0] = 1;
    return;
  }
  const MeshData& d = *data;
  thread_local std::vector<Feature> feature;
  feature.resize(n);
  for (std::size_t q = 0; q < n; ++q) feature[q] = this->feature(x, facets[q]);
  auto find = [&](std::uint32_t f) {
    const auto it = std::lower_bound(facets.begin(), facets.end(), f);
    return it != facets.end() && *it == f ? static_cast<std::size_t>(it - facets.begin()) : n;
  };
  bool any = false;
  for (std::size_t q = 0; q < n; ++q) {
    const std::uint32_t f = facets[q];
    const auto part = static_cast<std::uint8_t>(feature[q]);
    bool genuine = true;
    if (feature[q] == Feature::kFace) {
      genuine = true;
    } else if (part <= static_cast<std::uint8_t>(Feature::kEdge2)) {
      const std::uint32_t nb = d.across[3 * f + (part - 1)];
      if (nb != kNone) {
        // A convex edge: the facet across has its nearest point on the same edge.
        const std::size_t r = find(nb);
        const auto other = r < n ? static_cast<std::uint8_t>(feature[r]) : 0;
        genuine =
            r < n && other >= 1 && other <= 3 && d.across[3 * nb + (other - 1)] == f && f < nb;
      }
    } else {
      const std::uint32_t v = d.vertex[3 * f + (part - 4)];
      const std::uint32_t* around = d.around.data() + d.around_first[v];
      const std::uint32_t* end = d.around.data() + d.around_first[v + 1];
      genuine = *around == f;
      for (; genuine && around != end; ++around) {
        const std::size_t r = find(*around);
        const auto other = r < n ? static_cast<std::uint8_t>(feature[r]) : 0;
        genuine = r < n && other >= 4 && d.vertex[3 * *around + (other - 4)] == v;
      }
    }
    keep[q] = genuine;
    any = any || genuine;
  }
  if (!any) {
    const std::size_t best = static_cast<std::size_t>(
        std::min_element(distance.begin(), distance.begin() + static_cast<std::ptrdiff_t>(n)) -
        distance.begin());
    keep[best] = 1;
  }
}

}  // namespace talus::geometry
