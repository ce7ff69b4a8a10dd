#include "hexmesh/boundary_projection.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/exact_geometry.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

// 2 x 2 x 2 hexes filling the thin slab [0,1]^2 x [0, 0.02], and the slab's surface.
struct Slab {
  HexMesh hex = test::hex_grid(2);
  TriMesh surface = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, 0.02));
  Slab() {
    hex.V.col(0) *= 0.5;
    hex.V.col(1) *= 0.5;
    hex.V.col(2) *= 0.01;
  }
  static int vertex(int i, int j, int k) { return i + 3 * (j + 3 * k); }
};

TEST(ProjectBack, DoesNotJumpAcrossAThinPart) {
  Slab s;
  const int top = Slab::vertex(1, 1, 2);
  const Eigen::MatrixX3d from = s.hex.V;
  s.hex.V.row(top) << 0.5, 0.5, -0.003;  // pushed through the slab: the bottom is now closest
  ASSERT_NEAR(SurfaceProjector(s.surface).closest(s.hex.V.row(top).transpose()).z(), 0.0, 1e-12);
  BoundaryProjector(s.surface, s.hex).project_back(s.hex, {top}, from);
  EXPECT_LE((s.hex.V.row(top) - Eigen::RowVector3d(0.5, 0.5, 0.02)).norm(), 1e-12);
}

// Where the quads at `from` are folded their side is the wrong one: the side comes from the
// positions given instead.
TEST(ProjectBack, FoldedQuadsTakeTheirSideFromTheGivenPositions) {
  Slab s;
  const int top = Slab::vertex(1, 1, 2);
  const Eigen::MatrixX3d unfolded = s.hex.V;
  Eigen::MatrixX3d from = s.hex.V;
  for (int j = 0; j < 3; ++j) from.row(Slab::vertex(0, j, 2)).swap(from.row(Slab::vertex(2, j, 2)));  // mirrored top face
  s.hex.V = from;
  s.hex.V.row(top) << 0.5, 0.5, -0.003;  // through the slab
  const HexMesh moved = s.hex;
  const BoundaryProjector projector(s.surface, s.hex);
  projector.project_back(s.hex, {top}, from);
  EXPECT_NEAR(s.hex.V(top, 2), 0.0, 1e-12) << "the folded quads face down: the bottom";
  s.hex = moved;
  projector.project_back(s.hex, {top}, from, &unfolded);
  EXPECT_LE((s.hex.V.row(top) - Eigen::RowVector3d(0.5, 0.5, 0.02)).norm(), 1e-12);
}

TEST(ProjectBack, AShortMoveEndsAtTheClosestPoint) {
  Slab s;
  const int top = Slab::vertex(1, 1, 2), side = Slab::vertex(2, 1, 1);
  const Eigen::MatrixX3d from = s.hex.V;
  s.hex.V.row(top) << 0.6, 0.45, 0.03;
  s.hex.V.row(side) << 1.004, 0.55, 0.012;
  const HexMesh moved = s.hex;
  BoundaryProjector(s.surface, s.hex).project_back(s.hex, {top, side}, from);
  const SurfaceProjector projector(s.surface);
  for (int v : {top, side})
    EXPECT_LE((s.hex.V.row(v).transpose() - projector.closest(moved.V.row(v).transpose())).norm(), 1e-12) << v;
  // Vertices not listed do not move.
  EXPECT_TRUE(s.hex.V.row(Slab::vertex(0, 0, 0)) == from.row(Slab::vertex(0, 0, 0)));
}

TEST(ProjectBack, NeverPutsAVertexOntoAnotherOfItsQuads) {
  // Moved out past the slab's corner, a vertex next to the corner vertex has the corner as its
  // closest surface point, where that vertex already is: it stays where it was.
  Slab s;
  const int corner = Slab::vertex(2, 2, 2), next = Slab::vertex(1, 2, 2);
  const Eigen::MatrixX3d from = s.hex.V;
  s.hex.V.row(next) << 1.2, 1.2, 0.05;
  ASSERT_LE((SurfaceProjector(s.surface).closest(s.hex.V.row(next).transpose()) - from.row(corner).transpose()).norm(), 1e-12);
  BoundaryProjector(s.surface, s.hex).project_back(s.hex, {next}, from);
  EXPECT_EQ(s.hex.V.row(next), from.row(next));
  EXPECT_EQ(s.hex.V.row(corner), from.row(corner));
}

// All boundary vertices of a grid on the ball at once (the parallel path) land where each lands
// projected alone, to the bit, and on the sphere.
TEST(ProjectBack, ManyVerticesAtOnceLandWhereEachLandsAlone) {
  const int n = 8;
  HexMesh ball = test::hex_ball(n);
  const TriMesh sphere = test::sphere_surface(4, n / 2.0);
  const SurfaceProjector closest(sphere);
  std::vector<int> boundary;
  for (Eigen::Index v = 0; v < ball.V.rows(); ++v)
    if (std::abs(ball.V.row(v).norm() - n / 2.0) < 1e-9) {
      boundary.push_back(static_cast<int>(v));
      ball.V.row(v) = closest.closest(ball.V.row(v).transpose()).transpose();  // on the triangulated sphere
    }
  ASSERT_GE(boundary.size(), 256u);
  const Eigen::MatrixX3d from = ball.V;
  for (size_t i = 0; i < boundary.size(); ++i)  // a tangential push of a fifth of a cell
    ball.V.row(boundary[i]) += 0.2 * Eigen::RowVector3d(std::sin(1.0 * i), std::cos(2.0 * i), std::sin(3.0 * i));
  const HexMesh moved = ball;
  const BoundaryProjector projector(sphere, ball);
  projector.project_back(ball, boundary, from);
  for (int v : boundary) {
    HexMesh alone = moved;
    projector.project_back(alone, {v}, from);
    ASSERT_TRUE(alone.V.row(v) == ball.V.row(v)) << "vertex " << v;
    EXPECT_NEAR((closest.closest(ball.V.row(v).transpose()) - ball.V.row(v).transpose()).norm(), 0, 1e-12);
  }
}

TEST(ProjectBack, RejectsAnInteriorVertex) {
  Slab s;
  const BoundaryProjector projector(s.surface, s.hex);
  EXPECT_THROW(projector.project_back(s.hex, {Slab::vertex(1, 1, 1)}, s.hex.V), InvalidInput);
  EXPECT_THROW(projector.project_back(s.hex, {0}, Eigen::MatrixX3d::Zero(3, 3)), InvalidInput);
  const Eigen::MatrixX3d short_side = Eigen::MatrixX3d::Zero(3, 3);
  EXPECT_THROW(projector.project_back(s.hex, {0}, s.hex.V, &short_side), InvalidInput);
  HexMesh other = test::hex_grid(1);
  EXPECT_THROW(projector.project_back(other, {0}, other.V), InvalidInput);
}

}  // namespace
}  // namespace polyhex
