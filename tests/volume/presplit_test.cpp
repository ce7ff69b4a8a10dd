#include "volume/presplit.h"

#include <gtest/gtest.h>

#include <array>
#include <set>

#include "core/error.h"
#include "support/test_support.h"
#include "tet_grid.h"
#include "volume/tet_laplacian.h"
#include "volume/tetrahedralize.h"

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
  int tets = 0;   // tets with all 4 vertices on the boundary
};

Offenders offenders(const TetMesh& m) {
  std::vector<char> on_boundary(static_cast<size_t>(m.V.rows()), 0);
  for (int v : boundary_vertices(m)) on_boundary[static_cast<size_t>(v)] = 1;
  std::set<std::pair<int, int>> boundary_edges, bad;
  const Eigen::MatrixX3i B = boundary_faces(m);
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
  }
  o.edges = static_cast<int>(bad.size());
  return o;
}

void expect_presplit_invariants(const TetMesh& in, const PresplitResult& r) {
  const TetMesh& out = r.mesh;
  ASSERT_GE(out.V.rows(), in.V.rows());
  EXPECT_EQ(out.V.topRows(in.V.rows()), in.V) << "input vertices first and unmoved";
  EXPECT_EQ(out.V.rows() - in.V.rows(), r.split_edges + r.split_tets) << "one vertex per split";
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
  EXPECT_EQ(o.tets, 0);
  const PresplitResult again = presplit(out);
  EXPECT_EQ(again.split_edges + again.split_tets, 0) << "idempotent";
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
