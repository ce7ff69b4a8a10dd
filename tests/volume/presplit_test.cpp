#include "volume/presplit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <set>

#include "core/error.h"
#include "support/test_support.h"
#include "tet_grid.h"
#include "volume/tet_laplacian.h"
#include "volume/tetrahedralize.h"
#include "volume/untangle.h"

namespace polyhex {
namespace {

std::set<std::array<int, 3>> face_set(const Eigen::MatrixX3i& F) {
  std::set<std::array<int, 3>> s;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    Eigen::RowVector3i r = F.row(f);
    while (r(0) > r(1) || r(0) > r(2)) r = Eigen::RowVector3i(r(1), r(2), r(0));
    s.insert({r(0), r(1), r(2)});
  }
  return s;
}

struct Offenders {
  int edges = 0;  // interior edges with both ends on the boundary
  int faces = 0;  // interior faces with all 3 vertices on the boundary
  int tets = 0;   // tets with all 4 vertices on the boundary
};

Offenders offenders(const TetMesh& m) {
  std::vector<char> on_boundary(static_cast<size_t>(m.V.rows()), 0);
  for (int v : boundary_vertices(m)) on_boundary[static_cast<size_t>(v)] = 1;
  std::set<std::pair<int, int>> boundary_edges, bad;
  std::set<std::array<int, 3>> bad_faces;
  const Eigen::MatrixX3i B = boundary_faces(m);
  std::set<std::array<int, 3>> surface;  // vertex sets of the boundary faces
  for (Eigen::Index f = 0; f < B.rows(); ++f) {
    std::array<int, 3> sorted{B(f, 0), B(f, 1), B(f, 2)};
    std::sort(sorted.begin(), sorted.end());
    surface.insert(sorted);
  }
  for (Eigen::Index f = 0; f < B.rows(); ++f)
    for (int k = 0; k < 3; ++k) boundary_edges.insert(std::minmax(B(f, k), B(f, (k + 1) % 3)));
  Offenders o;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    int count = 0;
    for (int i = 0; i < 4; ++i) {
      count += on_boundary[static_cast<size_t>(m.T(t, i))];
      for (int j = i + 1; j < 4; ++j) {
        const auto e = std::minmax(m.T(t, i), m.T(t, j));
        if (on_boundary[static_cast<size_t>(e.first)] && on_boundary[static_cast<size_t>(e.second)] &&
            !boundary_edges.count(e))
          bad.insert(e);
      }
    }
    o.tets += count == 4;
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> f{};
      int k = 0, on = 0;
      for (int j = 0; j < 4; ++j)
        if (j != skip) on += on_boundary[static_cast<size_t>(f[static_cast<size_t>(k++)] = m.T(t, j))];
      std::sort(f.begin(), f.end());
      if (on == 3 && !surface.count(f)) bad_faces.insert(f);
    }
  }
  o.edges = static_cast<int>(bad.size());
  o.faces = static_cast<int>(bad_faces.size());
  return o;
}

void expect_presplit_invariants(const TetMesh& in, const PresplitResult& r) {
  const TetMesh& out = r.mesh;
  ASSERT_GE(out.V.rows(), in.V.rows());
  EXPECT_EQ(out.V.topRows(in.V.rows()), in.V) << "input vertices first and unmoved";
  EXPECT_EQ(out.V.rows() - in.V.rows(), r.split_edges + r.split_faces + r.split_tets) << "one vertex per split";
  double min_volume = 1e300, total = 0;
  for (Eigen::Index t = 0; t < out.T.rows(); ++t) {
    const double v = tet_signed_volume(out.V.row(out.T(t, 0)), out.V.row(out.T(t, 1)), out.V.row(out.T(t, 2)),
                                       out.V.row(out.T(t, 3)));
    min_volume = std::min(min_volume, v);
    total += v;
  }
  EXPECT_GT(min_volume, 0);
  const double volume = test::total_volume(in);
  EXPECT_NEAR(total, volume, 1e-12 * volume);
  EXPECT_EQ(boundary_vertices(out), boundary_vertices(in));
  EXPECT_EQ(face_set(boundary_faces(out)), face_set(boundary_faces(in)));
  const Offenders o = offenders(out);
  EXPECT_EQ(o.edges, 0);
  EXPECT_EQ(o.faces, 0);
  EXPECT_EQ(o.tets, 0);
  const PresplitResult again = presplit(out);
  EXPECT_EQ(again.split_edges + again.split_faces + again.split_tets, 0) << "idempotent";
}

TEST(Presplit, SingleCubeSplitsItsDiagonal) {
  const TetMesh cube = test::tet_grid(1);
  ASSERT_EQ(offenders(cube).tets, 6);
  ASSERT_EQ(offenders(cube).edges, 1);
  const PresplitResult r = presplit(cube);
  EXPECT_EQ(r.split_edges, 1);  // the diagonal, around which all 6 tets lie
  EXPECT_EQ(r.split_tets, 0);   // after which every tet has the center as a vertex
  EXPECT_EQ(r.mesh.T.rows(), 12);
  EXPECT_EQ(r.mesh.V.row(8), Eigen::RowVector3d(0.5, 0.5, 0.5));
  expect_presplit_invariants(cube, r);
}

TEST(Presplit, CornerTetIsSplitAtItsCentroid) {
  // One tet: all its vertices and edges are on the boundary, so only the centroid split applies.
  const TetMesh m = test::corner_tet();
  const PresplitResult r = presplit(m);
  EXPECT_EQ(r.split_edges, 0);
  EXPECT_EQ(r.split_tets, 1);
  EXPECT_EQ(r.mesh.T.rows(), 4);
  expect_presplit_invariants(m, r);
}

TEST(Presplit, BipyramidSplitsItsInteriorFaceAndThenUntangles) {
  // Two tets on the face (a b c), every edge on the surface: both tets have 4 boundary vertices.
  TetMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, 1, 0.3, 0.3, -1;
  m.T.resize(2, 4);
  m.T << 0, 1, 2, 3, 0, 2, 1, 4;
  ASSERT_EQ(offenders(m).faces, 1);
  const PresplitResult r = presplit(m);
  EXPECT_EQ(r.split_edges, 0);
  EXPECT_EQ(r.split_faces, 1);
  EXPECT_EQ(r.split_tets, 0);
  EXPECT_EQ(r.mesh.T.rows(), 6);
  expect_presplit_invariants(m, r);

  // The boundary map flattens the top apex d onto the plane of (a b c), as a polycube facet does:
  // a tet split at its centroid would need (a b c m) and the three others to sum to the flat
  // (a b c d), so one of them would stay inverted; the face centre can go below the plane.
  Eigen::MatrixX3d image = r.mesh.V;
  image.row(3) << 0.3, 0.3, 0;
  std::vector<char> fixed(static_cast<size_t>(r.mesh.V.rows()), 0);
  for (int v = 0; v < 5; ++v) fixed[static_cast<size_t>(v)] = 1;
  const UntangleResult u = untangle(r.mesh, image, fixed);
  EXPECT_GT(u.inverted_before, 0);
  EXPECT_EQ(u.inverted_after, 0);
}

TEST(Presplit, GridAndTetGenBall) {
  const TetMesh grid = test::tet_grid(3);
  const Offenders before = offenders(grid);
  EXPECT_GT(before.edges, 0);
  const PresplitResult g = presplit(grid);
  EXPECT_EQ(g.split_edges, before.edges);
  expect_presplit_invariants(grid, g);

  const PresplitResult box = presplit(tetrahedralize(test::box_surface()));
  std::cout << "box: " << box.split_edges << " edge and " << box.split_tets << " tet splits\n";
  expect_presplit_invariants(tetrahedralize(test::box_surface()), box);

  // Without a quality bound TetGen adds no interior vertex: many interior edges between boundary ones.
  TetrahedralizeOptions coarse;
  coarse.radius_edge = 0;
  const TetMesh ball = tetrahedralize(test::sphere_surface(3), coarse);
  const Offenders ob = offenders(ball);
  const PresplitResult b = presplit(ball);
  std::cout << "ball: " << ball.T.rows() << " tets, " << ob.edges << " interior edges between boundary vertices, "
            << ob.tets << " all-boundary tets -> " << b.split_edges << " edge and " << b.split_tets
            << " tet splits, " << b.mesh.T.rows() << " tets\n";
  EXPECT_GT(ob.edges + ob.tets, 0) << "the test should exercise the splits";
  EXPECT_EQ(b.split_edges, ob.edges);
  expect_presplit_invariants(ball, b);
}

TEST(Presplit, RejectsBadTets) {
  TetMesh m = test::tet_grid(1);
  std::swap(m.T(2, 0), m.T(2, 3));
  EXPECT_THROW(presplit(m), InvalidInput);
  m = test::tet_grid(1);
  m.T(1, 1) = -1;
  EXPECT_THROW(presplit(m), InvalidInput);
}

}  // namespace
}  // namespace polyhex
