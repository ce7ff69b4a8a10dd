#include "hexmesh/quad_smoothing.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "hexmesh/hex_extraction.h"
#include "hexmesh/hex_quality.h"
#include "support/test_support.h"
#include "top_face_grid.h"

namespace polyhex {
namespace {

constexpr int kN = test::kTopN;  // test::hex_grid(kN): the box [0, kN]^3
int vertex(int i, int j, int k) { return test::top_grid_vertex(i, j, k); }

// Largest deviation from 90 degrees of a corner angle, over the quads of the top face (z = kN).
double top_face_skew_degrees(const HexMesh& mesh) {
  const Eigen::MatrixX4i B = hex_boundary(mesh.H);
  double worst = 0;
  for (Eigen::Index q = 0; q < B.rows(); ++q) {
    bool top = true;
    for (int k = 0; k < 4; ++k) top = top && mesh.V(B(q, k), 2) == kN;
    if (!top) continue;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = mesh.V.row(B(q, k)), a = mesh.V.row(B(q, (k + 1) % 4)), b = mesh.V.row(B(q, (k + 3) % 4));
      const double c = (a - p).normalized().dot((b - p).normalized());
      worst = std::max(worst, std::abs(std::acos(std::clamp(c, -1.0, 1.0)) * 180 / 3.14159265358979323846 - 90));
    }
  }
  return worst;
}

// The grid with the inner vertices of its top face sheared along x (tangentially, inside the
// face), those on the surface and everything else of the boundary fixed.
struct ShearedTop {
  HexMesh mesh = test::hex_grid(kN);
  std::vector<VertexRole> roles;
  ShearedTop() {
    roles = test::top_face_roles(mesh);
    for (int j = 1; j < kN; ++j)
      for (int i = 1; i < kN; ++i)
        mesh.V(vertex(i, j, kN), 0) += 0.3 * (j - kN / 2.0) * std::sin(3.14159265358979323846 * i / kN);
  }
};

TEST(QuadSmoothing, ShearedFaceBecomesSquareAndStaysOnIt) {
  ShearedTop s;
  const TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(kN));
  const Eigen::MatrixX3d start = s.mesh.V;
  const double before = top_face_skew_degrees(s.mesh);
  ASSERT_GT(before, 30);
  QuadSmoothingOptions opt;
  opt.iterations = 200;
  opt.leash = opt.crease_leash = 2;  // the shear moved vertices up to 0.9 of an edge
  const QuadSmoothing r = smooth_boundary_quads(s.mesh, s.roles, box, opt);
  EXPECT_EQ(r.moved, (kN - 1) * (kN - 1));
  EXPECT_EQ(r.held, 0);
  EXPECT_EQ(r.uncovered, 0);  // a plane: nothing to uncover
  EXPECT_LT(top_face_skew_degrees(s.mesh), 1.0) << "from " << before;
  test::expect_moved_on_top_face(s.mesh, s.roles, start);
  for (Eigen::Index v = 0; v < s.mesh.V.rows(); ++v)
    EXPECT_LE((s.mesh.V.row(v) - start.row(v)).norm(), 2.0 + 1e-12) << v;  // leash: 2 unit edges
}

TEST(QuadSmoothing, LeashBoundsTheMove) {
  ShearedTop s;
  const TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(kN));
  const Eigen::MatrixX3d start = s.mesh.V;
  QuadSmoothingOptions opt;
  opt.leash = opt.crease_leash = 0.1;  // the face's inner vertices are within 2 edges of a box edge
  smooth_boundary_quads(s.mesh, s.roles, box, opt);
  double farthest = 0;
  for (Eigen::Index v = 0; v < s.mesh.V.rows(); ++v) farthest = std::max(farthest, (s.mesh.V.row(v) - start.row(v)).norm());
  EXPECT_GT(farthest, 0.0);
  // Mean boundary edge lengths around a sheared vertex are at most 1.3: the leash is 0.13.
  EXPECT_LE(farthest, 0.13 + 1e-12);
}

TEST(QuadSmoothing, BoxEdgesAreCreasesAndTheirVerticesStay) {
  HexMesh grid = test::hex_grid(kN);
  const TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(kN));
  const std::vector<char> near = near_creases(grid, box);
  std::vector<VertexRole> roles(grid.V.rows(), VertexRole::Free);
  int on_edges = 0;
  for (Eigen::Index v = 0; v < grid.V.rows(); ++v) {
    int sides = 0;
    for (int a = 0; a < 3; ++a) sides += grid.V(v, a) == 0 || grid.V(v, a) == kN;
    EXPECT_EQ(near[v] != 0, sides >= 2) << v;  // on a box edge, and nothing else (a face's own diagonals are flat)
    on_edges += sides >= 2;
    if (sides > 0) roles[v] = VertexRole::OnSurface;
  }
  const Eigen::MatrixX3d start = grid.V;
  const QuadSmoothing r = smooth_boundary_quads(grid, roles, box);
  EXPECT_EQ(r.held, on_edges);
  for (Eigen::Index v = 0; v < grid.V.rows(); ++v)
    if (near[v]) {
      EXPECT_EQ(grid.V.row(v), start.row(v)) << v;
    }
  EXPECT_LT((grid.V - start).cwiseAbs().maxCoeff(), 1e-9);  // a square grid is the fixed point
}

TEST(QuadSmoothing, PutBackNearInvertedRestoresTheBoundaryAroundAFold) {
  HexMesh grid = test::hex_grid(3);
  const Eigen::MatrixX3d start = grid.V;
  const int top = 1 + 4 * (1 + 4 * 3);  // (1, 1, 3) on the top face
  grid.V(top, 0) += 1.6;                // past its neighbour: hexes under it fold
  const int inner = 1 + 4 * (1 + 4 * 1);
  grid.V(inner, 2) += 0.1;              // an interior vertex moved: not a boundary vertex, stays
  ASSERT_LE(scaled_jacobians(grid).minCoeff(), 0);
  EXPECT_EQ(put_back_near_inverted(grid, start, 1), 1);
  EXPECT_EQ(grid.V.row(top), start.row(top));
  EXPECT_NE(grid.V.row(inner), start.row(inner));
  EXPECT_EQ(put_back_near_inverted(grid, start, 1), 0);
  EXPECT_THROW(put_back_near_inverted(grid, start.topRows(3), 1), InvalidInput);
  EXPECT_THROW(smooth_boundary_quads(grid, std::vector<VertexRole>(3), test::box_surface()), InvalidInput);
}

}  // namespace
}  // namespace polyhex
