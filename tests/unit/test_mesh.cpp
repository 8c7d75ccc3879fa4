// Triangle meshes: the facets found near a sphere against brute force, the contacts that
// push against the geometry's own answer (one on a flat or convex surface, one per side in a
// concave corner), the topology and the refusals, and STL files in both encodings.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "support.hpp"
#include "talus/core/error.hpp"
#include "talus/geometry/triangle_mesh.hpp"
#include "talus/io/stl_file.hpp"

using namespace talus;
using core::Vec3;
using geometry::Facet;
using geometry::TriangleMesh;

namespace {

// A sphere of radius R about the origin: an icosahedron refined `levels` times, its new
// vertices pushed out onto the sphere (a convex closed surface).
std::vector<Facet> icosphere(double radius, int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& p : v) p = core::normalized(p) * radius;
  const int idx[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                          {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                          {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                          {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  std::vector<Facet> f;
  for (const auto& tri : idx) f.push_back({v[tri[0]], v[tri[1]], v[tri[2]]});
  for (int l = 0; l < levels; ++l) {
    std::vector<Facet> finer;
    auto mid = [&](const Vec3& a, const Vec3& b) { return core::normalized(a + b) * radius; };
    for (const Facet& q : f) {
      const Vec3 ab = mid(q.a, q.b), bc = mid(q.b, q.c), ca = mid(q.c, q.a);
      finer.push_back({q.a, ab, ca});
      finer.push_back({ab, q.b, bc});
      finer.push_back({ca, bc, q.c});
      finer.push_back({ab, bc, ca});
    }
    f = std::move(finer);
  }
  return f;
}

// The nearest facet by looking at every one.
double brute_distance(const TriangleMesh& m, const Vec3& x, std::uint32_t* which) {
  double best = INFINITY;
  for (std::uint32_t k = 0; k < m.primitive_count(); ++k) {
    const double d = m.nearest(x, k).distance;
    if (d < best) {
      best = d;
      *which = k;
    }
  }
  return best;
}

// The touching facets of a sphere at x of radius r, and which of them push.
struct Touching {
  std::vector<std::uint32_t> facets;
  std::vector<double> distance;
  std::vector<char> keep;
  std::size_t kept() const {
    return static_cast<std::size_t>(std::count(keep.begin(), keep.end(), 1));
  }
};

Touching touching(const TriangleMesh& m, const Vec3& x, double r) {
  Touching t;
  m.for_each_near(x, r, [&](const geometry::SurfacePoint& sp) {
    t.facets.push_back(sp.primitive);
    t.distance.push_back(sp.distance);
  });
  t.keep.assign(t.facets.size(), 0);
  if (!t.facets.empty()) m.genuine_contacts(x, t.facets, t.distance, t.keep);
  return t;
}

std::string temp_file(const std::string& name, const std::string& bytes) {
  return test::temp_file("talus_test_mesh", name, bytes);
}

std::string binary_stl(const std::vector<Facet>& facets) {
  std::string s(80, ' ');
  const auto n = static_cast<std::uint32_t>(facets.size());
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const Facet& f : facets) {
    float v[12] = {0, 0, 1};
    int k = 3;
    for (const Vec3& p : {f.a, f.b, f.c}) {
      v[k++] = static_cast<float>(p.x);
      v[k++] = static_cast<float>(p.y);
      v[k++] = static_cast<float>(p.z);
    }
    s.append(reinterpret_cast<const char*>(v), sizeof v);
    s.append(2, '\0');
  }
  return s;
}

}  // namespace

TEST(Mesh, FindsTheFacetsNearASphereAsBruteForceDoes) {
  // A bumpy sheet of thin facets and a sphere's surface: every facet within reach, and no
  // other, in facet order, and the nearest of all.
  std::vector<Facet> sheet = test::facet_sheet(30, 30, 0.01, {}, 0.004, 3);
  for (Facet& f : sheet) {
    for (Vec3* p : {&f.a, &f.b, &f.c}) p->z = 0.01 * std::sin(40.0 * p->x) * std::cos(25.0 * p->y);
  }
  for (const std::vector<Facet>& facets : {sheet, icosphere(0.05, 3)}) {
    const TriangleMesh m = TriangleMesh::make(facets);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.1, 0.4);
    for (int t = 0; t < 200; ++t) {
      const Vec3 x{u(rng), u(rng) - 0.15, 0.3 * u(rng)};
      const double reach = 0.002 + 0.02 * (t % 5);
      std::vector<std::uint32_t> want, got;
      for (std::uint32_t k = 0; k < facets.size(); ++k) {
        if (m.nearest(x, k).distance < reach) want.push_back(k);
      }
      m.for_each_near(x, reach,
                      [&](const geometry::SurfacePoint& sp) { got.push_back(sp.primitive); });
      EXPECT_EQ(got, want) << t;
      std::uint32_t which = 0;
      const double d = brute_distance(m, x, &which);
      const geometry::SurfacePoint all = m.nearest(x);
      EXPECT_EQ(all.distance, d) << t;
      EXPECT_EQ(all.primitive, which) << t;
    }
  }
}

TEST(Mesh, SharesVerticesAndEdges) {
  // Two facets of a square, the second's corners written a hair off the first's.
  const double e = 1e-9;
  const TriangleMesh m = [&] {
    geometry::MeshRepairs repairs;
    TriangleMesh mesh = TriangleMesh::make(
        {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {{0, e, 0}, {1 + e, 1, 0}, {0, 1, 0}}}, &repairs);
    EXPECT_EQ(repairs.merged_corners, 2u);
    EXPECT_NEAR(repairs.tolerance, 1e-7 * std::sqrt(2.0), 1e-12);
    return mesh;
  }();
  const geometry::MeshData& d = *m.data;
  EXPECT_EQ(d.vertex_count, 4u);
  EXPECT_EQ(d.vertex, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  // Edge 2 of facet 0 (c-a) is edge 0 of facet 1 (a-b); the others are the square's sides.
  const std::uint32_t none = TriangleMesh::kNone;
  EXPECT_EQ(d.across, (std::vector<std::uint32_t>{none, none, 1, 0, none, none}));
  // The merged corners were moved onto the vertices: the shared edge is one line.
  EXPECT_EQ(m.facets()[1].a, (Vec3{0, 0, 0}));
  EXPECT_EQ(m.facets()[1].b, (Vec3{1, 1, 0}));
  EXPECT_EQ(d.around_first, (std::vector<std::uint32_t>{0, 2, 3, 5, 6}));
}

TEST(Mesh, RefusesWhatIsNotASurface) {
  auto refused = [](std::vector<Facet> f, std::size_t facet, const std::string& what) {
    try {
      TriangleMesh::make(std::move(f));
      ADD_FAILURE() << "accepted: " << what;
    } catch (const geometry::MeshError& e) {
      EXPECT_EQ(e.facet, facet);
      EXPECT_EQ(std::string(e.what()), what);
    }
  };
  const Facet ok{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  refused({ok, {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}}, 1,
          "facet 2 has no area: its corners are on one line");
  refused({{{0, 0, 0}, {1, 0, NAN}, {0, 1, 0}}}, 0, "facet 1 has a coordinate that is not finite");
  refused({ok, {{0, 0, 0}, {1, 0, 0}, {1e-12, 0, 0}}}, 1,
          "facet 2 has no area: two of its corners are the same point (within 1.41e-07 m)");
  refused({ok, {{0, 1, 0}, {0, 0, 0}, {1, 0, 0}}}, 1,
          "facet 2 repeats facet 1 (the same three corners)");
  // Three fins on one edge.
  refused({ok, {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, {{0, 0, 0}, {1, 0, 0}, {0, -1, 0}}}, 2,
          "facet 3 shares its edge from (0, 0, 0) to (1, 0, 0) with facet 1 and facet 2: an edge "
          "joins two facets at most (the mesh is not a surface there)");
  EXPECT_THROW(TriangleMesh::make({}), std::invalid_argument);
}

TEST(Mesh, ASphereOnAFlatSheetOfFacetsTouchesItOnce) {
  // Over a face, an edge, a vertex of 4, 6 or 8 facets, or thin facets of a jittered grid:
  // one contact, at the plane's distance and normal.
  for (const double jitter : {0.0, 0.002}) {
    const TriangleMesh m = TriangleMesh::make(test::facet_sheet(10, 10, 0.01, {}, jitter, 7));
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(0.02, 0.08);
    std::vector<Vec3> xs = {
        {0.05, 0.05, 0.002}, {0.05, 0.045, 0.002}, {0.04, 0.05, -0.002}, {0.045, 0.045, 0.002}};
    for (int t = 0; t < 500; ++t) xs.push_back({u(rng), u(rng), (t % 2 ? 1 : -1) * 0.001 * u(rng)});
    for (const Vec3& x : xs) {
      const Touching c = touching(m, x, 0.0025);
      ASSERT_EQ(c.kept(), 1u) << x.x << " " << x.y << " " << jitter;
      const std::size_t k =
          static_cast<std::size_t>(std::find(c.keep.begin(), c.keep.end(), 1) - c.keep.begin());
      EXPECT_NEAR(c.distance[k], std::fabs(x.z), 1e-15);
      EXPECT_NEAR(std::fabs(m.nearest(x, c.facets[k]).normal.z), 1.0, 1e-12);
    }
  }
}

TEST(Mesh, ASphereOutsideAConvexBodyTouchesItOnceAtItsNearestPoint) {
  // The distance from a point outside a convex body to its surface has one minimum: the one
  // contact is there, over a face, an edge or a vertex alike.
  const std::vector<Facet> ball = icosphere(0.05, 2);
  const TriangleMesh m = TriangleMesh::make(ball);
  std::mt19937 rng(13);
  std::normal_distribution<double> g;
  for (int t = 0; t < 2000; ++t) {
    const Vec3 dir = core::normalized(Vec3{g(rng), g(rng), g(rng)});
    const Vec3 x = dir * (0.05 + 0.0015 * (t % 3));
    const Touching c = touching(m, x, 0.004);
    ASSERT_FALSE(c.facets.empty());
    ASSERT_EQ(c.kept(), 1u) << t;
    const std::size_t k =
        static_cast<std::size_t>(std::find(c.keep.begin(), c.keep.end(), 1) - c.keep.begin());
    // An edge's two facets may differ in the last bit; the lower-numbered one is kept.
    EXPECT_NEAR(c.distance[k], m.nearest(x).distance, 1e-17) << t;
  }
  // Over a vertex exactly: the five or six facets around it all name it; one contact.
  const Vec3 corner = m.facets()[0].a * 1.03;
  const Touching c = touching(m, corner, 0.0025);
  EXPECT_GE(c.facets.size(), 5u);
  EXPECT_EQ(c.kept(), 1u);
}

TEST(Mesh, ASphereInAConcaveCornerTouchesEachSide) {
  // A right-angled V-groove of two facets a side: a sphere in it touches both sides, one
  // contact each, whichever facet of a side it is over.
  const TriangleMesh m = TriangleMesh::make({
      {{0, 0, 0}, {1, 0, 0}, {1, -1, 1}},
      {{0, 0, 0}, {1, -1, 1}, {0, -1, 1}},
      {{0, 0, 0}, {1, 1, 1}, {1, 0, 0}},
      {{0, 0, 0}, {0, 1, 1}, {1, 1, 1}},
  });
  for (const double s : {0.2, 0.5, 0.8}) {
    const Vec3 x{s, 0.0, 0.1 * std::sqrt(2.0) - 0.001};
    const Touching c = touching(m, x, 0.1);
    EXPECT_EQ(c.kept(), 2u) << s;
    double nz = 0.0;
    for (std::size_t k = 0; k < c.facets.size(); ++k) {
      if (c.keep[k]) nz += m.nearest(x, c.facets[k]).normal.z;
    }
    EXPECT_NEAR(nz, std::sqrt(2.0), 1e-12);
  }
}

TEST(Mesh, ReadsAsciiAndBinaryStl) {
  const std::vector<Facet> facets = icosphere(0.05, 1);
  const std::string ascii = temp_file("ball.stl", io::ascii_stl(facets, "ball"));
  const std::string binary = temp_file("ball-binary.stl", binary_stl(facets));
  const io::StlFile a = io::read_stl(ascii, "walls.file");
  const io::StlFile b = io::read_stl(binary, "walls.file");
  EXPECT_FALSE(a.binary);
  EXPECT_TRUE(b.binary);
  ASSERT_EQ(a.facets.size(), facets.size());
  ASSERT_EQ(b.facets.size(), facets.size());
  for (std::size_t k = 0; k < facets.size(); ++k) {
    EXPECT_EQ(a.facets[k].a, facets[k].a);
    EXPECT_EQ(a.facets[k].c, facets[k].c);
    EXPECT_NEAR(b.facets[k].b.x, facets[k].b.x, 1e-8);  // single precision
  }
  EXPECT_EQ(a.line[1], 9);  // "solid", then 7 lines a facet
  EXPECT_EQ(io::facet_place(a, 1), "facet 2, line 9");
  EXPECT_EQ(io::facet_place(b, 1), "facet 2 of 80");
}

TEST(Mesh, RefusesAMalformedStlNamingTheLine) {
  auto refused = [](const std::string& name, const std::string& text, const std::string& what) {
    const std::string path = temp_file(name, text);
    try {
      io::read_stl(path, "walls.file");
      ADD_FAILURE() << "accepted: " << name;
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.key(), "walls.file");
      EXPECT_EQ(std::string(e.what()), "walls.file = " + path + what) << name;
    }
  };
  const std::string head = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n";
  refused("four.stl", head + "vertex 0 1 0\nvertex 1 1 0\nendloop\nendfacet\nendsolid x\n",
          ":7: expected 'endloop' after three vertices (a facet is a triangle), found 'vertex'");
  refused("two.stl", head + "endloop\nendfacet\nendsolid\n",
          ":6: expected 'vertex' (a facet has three), found 'endloop'");
  refused("number.stl", head + "vertex 0 1 zero\nendloop\nendfacet\nendsolid\n",
          ":6: 'zero' is not a number");
  refused("open.stl", head + "vertex 0 1 0\nendloop\nendfacet\n",
          ":9: the file ends without 'endsolid'");
  refused("empty.stl", "solid nothing\nendsolid nothing\n", ": the mesh has no facets");
  refused("text.stl", "just words\n",
          ": not an STL file: not an ASCII one (it does not begin with 'solid')");
  refused("missing.stl", "",
          ": not an STL file: not an ASCII one (it does not begin with 'solid')");
  try {
    io::read_stl("/nonexistent/mesh.stl", "walls.file");
    ADD_FAILURE();
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "walls.file = /nonexistent/mesh.stl: cannot open the file");
  }
}
