#include "hexmesh/hex_optimization.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/exact_geometry.h"
#include "hexmesh/hex_extraction.h"
#include "hexmesh/hex_quality.h"
#include "hexmesh/surface_fidelity.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

// Grid vertex (i, j, k) of test::hex_grid(n).
int vertex(int n, int i, int j, int k) { return i + (n + 1) * (j + (n + 1) * k); }

std::vector<VertexRole> boundary_fixed(int n) {
  std::vector<VertexRole> roles(static_cast<size_t>((n + 1) * (n + 1) * (n + 1)), VertexRole::Fixed);
  for (int k = 1; k < n; ++k)
    for (int j = 1; j < n; ++j)
      for (int i = 1; i < n; ++i) roles[static_cast<size_t>(vertex(n, i, j, k))] = VertexRole::Free;
  return roles;
}

// Roles as the pipeline gives them on test::hex_grid(n), the box [0, n]^3: box edges and corners
// fixed, the other boundary vertices on the surface.
std::vector<VertexRole> box_roles(const HexMesh& grid, int n) {
  std::vector<VertexRole> roles(grid.V.rows(), VertexRole::Free);
  for (Eigen::Index v = 0; v < grid.V.rows(); ++v) {
    int on_sides = 0;
    for (int a = 0; a < 3; ++a) on_sides += grid.V(v, a) == 0 || grid.V(v, a) == n;
    if (on_sides > 0) roles[v] = on_sides == 1 ? VertexRole::OnSurface : VertexRole::Fixed;
  }
  return roles;
}

// Pillowing the ball: one hex per boundary quad between the old boundary, moved inward, and its
// copy where it was; none inverted, and the new boundary is the copies.
TEST(Pad, EveryBoundaryQuadGetsAHexOnTheOldBoundary) {
  const HexMesh ball = test::hex_ball(4);
  const Eigen::MatrixX4i B = hex_boundary(ball.H);
  for (double depth : {0.25, 0.5}) {
    const Padding p = pad(ball, depth);
    ASSERT_EQ(p.mesh.H.rows(), ball.H.rows() + B.rows());
    std::vector<int> old(B.data(), B.data() + B.size());
    std::sort(old.begin(), old.end());
    ASSERT_EQ(p.mesh.V.rows(), ball.V.rows() + std::unique(old.begin(), old.end()) - old.begin());
    // The new outer vertices are the old boundary, where it was; the old ones moved inward.
    for (Eigen::Index q = 0; q < B.rows(); ++q)
      for (int k = 0; k < 4; ++k) {
        const int inner = p.mesh.H(ball.H.rows() + q, k), outer = p.mesh.H(ball.H.rows() + q, k + 4);
        EXPECT_EQ(inner, B(q, k));
        EXPECT_TRUE(p.on_boundary[outer]);
        EXPECT_EQ(p.mesh.V.row(outer), ball.V.row(inner));
        EXPECT_LT(p.mesh.V.row(inner).norm(), ball.V.row(inner).norm());
      }
    EXPECT_GT(scaled_jacobians(p.mesh).minCoeff(), 0) << "depth " << depth;
    // The new boundary is the outer copies only, so no hex has two faces on it (each padding hex
    // has four outer vertices, one face).
    const Eigen::MatrixX4i padded = hex_boundary(p.mesh.H);
    EXPECT_EQ(padded.rows(), B.rows());
    for (Eigen::Index i = 0; i < padded.size(); ++i) EXPECT_TRUE(p.on_boundary[padded.data()[i]]);
  }
}

TEST(UntangleHexes, PerfectGridStaysPerfect) {
  HexMesh grid = test::hex_grid(4);
  const HexMesh before = grid;
  const HexUntangling u = untangle_hexes(grid, boundary_fixed(4));
  EXPECT_EQ(u.inverted_before, 0);
  EXPECT_EQ(u.inverted_after, 0);
  EXPECT_LE((grid.V - before.V).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_GE(scaled_jacobians(grid).minCoeff(), 1 - 1e-9);
}

// test::hex_grid(6) with layers a quarter as thick as wide at both ends (z = 0, 0.25, 0.5, 1.5,
// 2.5, 2.75, 3), as a padding layer is.
HexMesh graded_grid() {
  HexMesh grid = test::hex_grid(6);
  const double z[] = {0, 0.25, 0.5, 1.5, 2.5, 2.75, 3};
  for (Eigen::Index v = 0; v < grid.V.rows(); ++v) grid.V(v, 2) = z[static_cast<int>(std::lround(grid.V(v, 2)))];
  return grid;
}

TEST(UntangleHexes, GradedBoxGridStaysWhereItIs) {
  // Every corner already is the corner of its hex's own box, the energy's minimum; cube targets
  // would thicken the thin layers.
  const int n = 6;
  HexMesh grid = graded_grid();
  const HexMesh before = grid;
  const HexUntangling u = untangle_hexes(grid, boundary_fixed(n));
  EXPECT_EQ(u.inverted_after, 0);
  EXPECT_LE((grid.V - before.V).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_GE(scaled_jacobians(grid).minCoeff(), 1 - 1e-9);
  HexMesh cubes = before;
  untangle_hexes(cubes, boundary_fixed(n), {}, HexTarget::Cube);
  EXPECT_GT((cubes.V - before.V).cwiseAbs().maxCoeff(), 0.01) << "cube targets move the thin layers";
}

TEST(UntangleHexes, PerHexTargetsAimEachHexAtItsOwn) {
  // The graded grid with Cube targets flagged on the two thin layers at the top only.
  const int n = 6;
  HexMesh grid = graded_grid();
  const HexMesh before = grid;
  HexTargets top(HexTarget::Box);
  top.cube.assign(static_cast<size_t>(grid.H.rows()), 0);
  for (Eigen::Index h = 0; h < grid.H.rows(); ++h) {
    double low = 3;
    for (int k = 0; k < 8; ++k) low = std::min(low, grid.V(grid.H(h, k), 2));
    top.cube[static_cast<size_t>(h)] = low >= 2.5;
  }
  untangle_hexes(grid, boundary_fixed(n), {}, top);
  // How far the vertices of the planes z = a moved up or down at most.
  auto moved = [&](const HexMesh& m, double a) {
    double d = 0;
    for (Eigen::Index v = 0; v < m.V.rows(); ++v)
      if (before.V(v, 2) == a) d = std::max(d, std::abs(m.V(v, 2) - a));
    return d;
  };
  EXPECT_GT(moved(grid, 2.75), 0.01) << "the flagged layers aim at cubes: they thicken";
  EXPECT_LT(moved(grid, 0.25), 0.2 * moved(grid, 2.75)) << "the boxes at the other end change less";
  EXPECT_GT(scaled_jacobians(grid).minCoeff(), 0);
  // All hexes flagged is Cube, bit for bit.
  HexMesh flagged = before, cubes = before;
  std::fill(top.cube.begin(), top.cube.end(), 1);
  untangle_hexes(flagged, boundary_fixed(n), {}, top);
  untangle_hexes(cubes, boundary_fixed(n), {}, HexTarget::Cube);
  EXPECT_TRUE(flagged.V == cubes.V);
  top.cube.pop_back();
  EXPECT_THROW(untangle_hexes(flagged, boundary_fixed(n), {}, top), InvalidInput);
}

TEST(UntangleHexes, FoldedInteriorIsUntangledWithTheBoundaryFixed) {
  const int n = 4;
  HexMesh grid = test::hex_grid(n);
  // Push two interior vertices through their neighbours: their hexes invert.
  grid.V.row(vertex(n, 2, 2, 2)) << 3.6, 2.3, 1.8;
  grid.V.row(vertex(n, 1, 2, 1)) << 2.4, 0.4, 2.9;
  ASSERT_LT(scaled_jacobians(grid).minCoeff(), 0);
  const HexMesh before = grid;
  const std::vector<VertexRole> roles = boundary_fixed(n);
  const HexUntangling u = untangle_hexes(grid, roles);
  EXPECT_GT(u.inverted_before, 0);
  EXPECT_EQ(u.inverted_after, 0);
  EXPECT_GT(scaled_jacobians(grid).minCoeff(), 0.5);
  for (size_t v = 0; v < roles.size(); ++v) {
    if (roles[v] == VertexRole::Free) continue;
    ASSERT_TRUE(grid.V.row(static_cast<Eigen::Index>(v)) == before.V.row(static_cast<Eigen::Index>(v))) << "vertex " << v;
  }
}

TEST(PutBackHarmed, OnlyTheHexesMadeWorseGoBack) {
  // Two interior vertices with no hex in common: b moves back onto the grid (its hexes improve),
  // a moves off it (its hexes, perfect before, get worse).
  const int n = 4;
  const HexMesh grid = test::hex_grid(n);
  const int a = vertex(n, 1, 1, 1), b = vertex(n, 3, 3, 3);
  HexMesh mesh = grid;
  mesh.V.row(b) += Eigen::RowVector3d(0.3, -0.2, 0.1);
  const Eigen::MatrixX3d origin = mesh.V;
  const Eigen::VectorXd before = scaled_jacobians(mesh);
  mesh.V.row(b) = grid.V.row(b);
  mesh.V.row(a) += Eigen::RowVector3d(0.4, 0.3, -0.2);
  PutBackOptions opt;
  opt.floor = 0.99;
  opt.passes = 0;
  EXPECT_EQ(put_back_harmed(mesh, boundary_fixed(n), origin, before, opt), 1);
  EXPECT_TRUE(mesh.V.row(a) == origin.row(a));
  EXPECT_TRUE(mesh.V.row(b) == grid.V.row(b));
  // With a floor below what the move left, nothing counts as harmed.
  mesh.V.row(a) += Eigen::RowVector3d(0.1, 0, 0);
  opt.floor = 0.5;
  EXPECT_EQ(put_back_harmed(mesh, boundary_fixed(n), origin, before, opt), 0);
  EXPECT_THROW(put_back_harmed(mesh, boundary_fixed(n), origin, before.head(3), opt), InvalidInput);
}

// An interior vertex pushed towards a corner of its cell leaves one of its hexes at 0.18, and a
// vertex of the boundary (Fixed) moved inward leaves a boundary hex at 0.20 whose only free vertex
// is its inner corner. Both are lifted above 0.3 by the free vertices alone; no hex crosses below
// 0.3, neither the least nor the mean scaled Jacobian falls, and no other vertex moves.
TEST(RaiseWorstHexes, LiftsTheHexesBelowTheBarWithoutLoweringAnyOther) {
  const int n = 4;
  HexMesh grid = test::hex_grid(n);
  const std::vector<VertexRole> roles = boundary_fixed(n);
  const HexMesh perfect = grid;
  EXPECT_EQ(raise_worst_hexes(grid, roles).moves, 0);
  EXPECT_TRUE(grid.V == perfect.V);

  grid.V.row(vertex(n, 2, 2, 2)) += Eigen::RowVector3d(0.3, 0.3, -0.3);
  grid.V.row(vertex(n, 0, 1, 1)) += Eigen::RowVector3d(0.6, 0.2, 0.1);
  const HexMesh before = grid;
  const Eigen::VectorXd sj_before = scaled_jacobians(grid);
  ASSERT_GT(sj_before.minCoeff(), 0);
  ASSERT_EQ((sj_before.array() < 0.3).count(), 2);
  const WorstHexRaise r = raise_worst_hexes(grid, roles);
  const Eigen::VectorXd sj = scaled_jacobians(grid);
  EXPECT_GT(r.moves, 0);
  EXPECT_EQ(r.below_before, (sj_before.array() < 0.3).count());
  EXPECT_EQ(r.below_after, (sj.array() < 0.3).count());
  EXPECT_EQ(r.below_after, 0);
  EXPECT_DOUBLE_EQ(r.min_before, sj_before.minCoeff());
  EXPECT_DOUBLE_EQ(r.min_after, sj.minCoeff());
  EXPECT_GT(r.min_after, 0.4);
  for (Eigen::Index h = 0; h < sj.size(); ++h) {
    EXPECT_GE(sj[h], r.min_before) << "hex " << h;
    if (sj_before[h] >= 0.3) {
      EXPECT_GE(sj[h], 0.3) << "hex " << h;
    }
  }
  EXPECT_GE(sj.mean(), sj_before.mean());
  for (size_t v = 0; v < roles.size(); ++v) {
    if (roles[v] == VertexRole::Free) continue;
    ASSERT_TRUE(grid.V.row(static_cast<Eigen::Index>(v)) == before.V.row(static_cast<Eigen::Index>(v))) << "vertex " << v;
  }
  EXPECT_THROW(raise_worst_hexes(grid, std::vector<VertexRole>(3, VertexRole::Free)), InvalidInput);
}

// A vertex of the top face slid off its place along the face: one hex under it sinks to 0.08.
// The free vertices alone lift it a little; with the surface the face vertex moves too, back along
// the face (on it) and at most half an edge, and the hex ends above 0.3; the box edges (Fixed) stay
// and the boundary keeps the surface covered.
TEST(RaiseWorstHexes, SurfaceVerticesMoveOnTheSurfaceUnderTheCoverageGuard) {
  const int n = 4;
  HexMesh grid = test::hex_grid(n);
  const std::vector<VertexRole> roles = box_roles(grid, n);
  const TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(n));
  const int top = vertex(n, 2, 2, n);
  grid.V.row(top) += Eigen::RowVector3d(0.5, 0.45, 0);
  const HexMesh before = grid;
  const double hausdorff_before = surface_fidelity(grid, box, 0.01).hausdorff;
  HexMesh free_only = grid;
  const WorstHexRaise r_free = raise_worst_hexes(free_only, roles);
  ASSERT_LT(r_free.min_before, 0.1);
  EXPECT_GE(r_free.min_after, r_free.min_before);
  EXPECT_TRUE(free_only.V.row(top) == before.V.row(top));
  WorstHexOptions held;
  held.move_fixed = false;
  const WorstHexRaise r = raise_worst_hexes(grid, roles, held, &box);
  EXPECT_GT(r.min_after, 0.3);
  EXPECT_GT(r.min_after, r_free.min_after);
  EXPECT_EQ(r.below_after, 0);
  EXPECT_NEAR(grid.V(top, 2), n, 1e-12);  // on the top face
  EXPECT_LT((grid.V.row(top) - before.V.row(top)).norm(), 0.6);
  EXPECT_LT((grid.V.row(top) - test::hex_grid(n).V.row(top)).norm(), (before.V.row(top) - test::hex_grid(n).V.row(top)).norm());
  for (size_t v = 0; v < roles.size(); ++v) {
    if (roles[v] != VertexRole::Fixed) continue;
    ASSERT_TRUE(grid.V.row(static_cast<Eigen::Index>(v)) == before.V.row(static_cast<Eigen::Index>(v))) << "vertex " << v;
  }
  EXPECT_LE(surface_fidelity(grid, box, 0.01).hausdorff, hausdorff_before + 1e-12);
}

// With the whole boundary Fixed, a vertex of a box edge slid off the edge onto the top face: a
// hex under it sinks to 0.08. Held, it stays and the interior lifts the hex only partly; with
// move_fixed it moves back towards the edge, on the surface, the hex ends higher and the surface
// is covered at least as before.
TEST(RaiseWorstHexes, FixedVerticesOfTheWorstHexesMoveWithMoveFixed) {
  const int n = 4;
  HexMesh grid = test::hex_grid(n);
  const std::vector<VertexRole> roles = boundary_fixed(n);
  const TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(n));
  const int edge = vertex(n, 2, 0, n);
  ASSERT_EQ(roles[static_cast<size_t>(edge)], VertexRole::Fixed);
  grid.V.row(edge) += Eigen::RowVector3d(0.5, 0.45, 0);
  const HexMesh before = grid;
  const double hausdorff_before = surface_fidelity(grid, box, 0.01).hausdorff;
  HexMesh kept = grid;
  WorstHexOptions held;
  held.move_fixed = false;
  const WorstHexRaise r_held = raise_worst_hexes(kept, roles, held, &box);
  ASSERT_LT(r_held.min_before, 0.1);
  EXPECT_TRUE(kept.V.row(edge) == before.V.row(edge));
  const WorstHexRaise r = raise_worst_hexes(grid, roles, {}, &box);
  std::cout << "min " << r.min_before << " -> " << r_held.min_after << " held, " << r.min_after << " moved\n";
  EXPECT_GT(r.min_after, r_held.min_after);
  EXPECT_NEAR(grid.V(edge, 2), n, 1e-12);  // on the top face
  const Eigen::RowVector3d home = test::hex_grid(n).V.row(edge);
  EXPECT_LT((grid.V.row(edge) - home).norm(), (before.V.row(edge) - home).norm());
  EXPECT_LE(surface_fidelity(grid, box, 0.01).hausdorff, hausdorff_before + 1e-12);
}

// A vertex of the top face slid across its cell's diagonal folds the hexes under it. Unfolding
// leaves none inverted, inverts none, raises the least scaled Jacobian and keeps the top vertex
// on its face and the box edges (Fixed, move_fixed off) where they are; a perfect grid stays.
TEST(RaiseWorstHexes, UnfoldingLeavesNoHexInvertedAndInvertsNone) {
  const int n = 4;
  HexMesh grid = test::hex_grid(n);
  const std::vector<VertexRole> roles = box_roles(grid, n);
  const TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(n));
  WorstHexOptions unfold;
  unfold.unfold = true;
  unfold.move_fixed = false;
  EXPECT_EQ(raise_worst_hexes(grid, roles, unfold, &box).moves, 0);
  const int top = vertex(n, 2, 2, n);
  grid.V.row(top) += Eigen::RowVector3d(0.8, 0.8, 0);
  const HexMesh before = grid;
  const Eigen::VectorXd sj_before = scaled_jacobians(grid);
  ASSERT_GE((sj_before.array() <= 0).count(), 1);
  const WorstHexRaise r = raise_worst_hexes(grid, roles, unfold, &box);
  const Eigen::VectorXd sj = scaled_jacobians(grid);
  EXPECT_EQ(r.inverted_before, (sj_before.array() <= 0).count());
  EXPECT_EQ(r.inverted_after, 0);
  EXPECT_EQ((sj.array() <= 0).count(), 0);
  EXPECT_GT(r.min_after, r.min_before);
  EXPECT_DOUBLE_EQ(r.min_after, sj.minCoeff());
  EXPECT_NEAR(grid.V(top, 2), n, 1e-12);  // on the top face
  for (Eigen::Index v = 0; v < grid.V.rows(); ++v)
    if (roles[static_cast<size_t>(v)] == VertexRole::Fixed) {
      ASSERT_TRUE(grid.V.row(v) == before.V.row(v)) << "vertex " << v;
    }
}

TEST(UntangleHexes, RejectsRolesOfTheWrongSize) {
  HexMesh grid = test::hex_grid(2);
  EXPECT_THROW(untangle_hexes(grid, std::vector<VertexRole>(3, VertexRole::Free)), InvalidInput);
}

}  // namespace
}  // namespace polyhex

namespace polyhex {
namespace {

TEST(ReleaseInverted, FreesTheSurfaceVertexThatLocksInvertedHexes) {
  const int n = 3;
  HexMesh grid = test::hex_grid(n);
  const TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(n));
  const std::vector<VertexRole> roles = box_roles(grid, n);
  // A top vertex slid on the surface past its neighbour: the hexes below it fold, and untangling
  // the Free vertices alone cannot unfold them.
  const int top = vertex(n, 1, 1, n);
  grid.V.row(top) << 2.6, 1.2, n;
  untangle_hexes(grid, roles);
  const long locked = (scaled_jacobians(grid).array() <= 0).count();
  ASSERT_GT(locked, 0);
  const Release r = release_inverted(grid, roles, box);
  EXPECT_TRUE(r.kept);
  EXPECT_EQ(r.inverted_before, locked);
  EXPECT_EQ(r.inverted_after, 0);
  EXPECT_EQ((scaled_jacobians(grid).array() <= 0).count(), 0);
  EXPECT_GE(r.freed, 1);
  EXPECT_NEAR(grid.V(top, 2), n, 1e-9);  // back on the top face
  const SurfaceProjector projector(box);
  for (Eigen::Index v = 0; v < grid.V.rows(); ++v) {
    if (roles[v] == VertexRole::Free) continue;
    EXPECT_LE((projector.closest(grid.V.row(v).transpose()) - grid.V.row(v).transpose()).norm(), 1e-9) << v;
  }
}

TEST(ReleaseInverted, LeavesAMeshWithoutInvertedHexesAlone) {
  HexMesh grid = test::hex_grid(2);
  const HexMesh before = grid;
  const Release r = release_inverted(grid, std::vector<VertexRole>(grid.V.rows(), VertexRole::Fixed),
                                     test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(2)));
  EXPECT_FALSE(r.kept);
  EXPECT_EQ(r.inverted_after, 0);
  EXPECT_TRUE(grid.V == before.V);
  EXPECT_THROW(release_inverted(grid, {}, test::box_surface()), InvalidInput);
}

}  // namespace
}  // namespace polyhex

namespace polyhex {
namespace {

// A grid of the box [0, n]^3 whose vertices on the insides of its faces slid along the faces:
// sliding them back restores the cubes, the faces stay where they are.
TEST(SlideHexes, TangentialDisplacementsOnTheFacesAreUndone) {
  const int n = 6;
  HexMesh grid = test::hex_grid(n);
  const TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(n));
  const std::vector<VertexRole> roles = box_roles(grid, n);
  for (Eigen::Index v = 0; v < grid.V.rows(); ++v) {
    if (roles[v] != VertexRole::OnSurface) continue;
    int side_axis = 0;
    for (int a = 0; a < 3; ++a)
      if (grid.V(v, a) == 0 || grid.V(v, a) == n) side_axis = a;
    // Away from the box edges (there the surface bends and vertices hold), a swirl along the face.
    const int a = (side_axis + 1) % 3, b = (side_axis + 2) % 3;
    const double x = grid.V(v, a), y = grid.V(v, b);
    if (x < 2 || x > n - 2 || y < 2 || y > n - 2) continue;
    grid.V(v, a) += 0.3 * std::sin(1.7 * x + 0.9 * y);
    grid.V(v, b) += 0.3 * std::cos(0.8 * x - 1.3 * y);
  }
  const HexMesh before = grid;
  ASSERT_LT(scaled_jacobians(grid).minCoeff(), 0.9);
  const HexUntangling u = slide_hexes(grid, roles, box);
  EXPECT_EQ(u.inverted_after, 0);
  EXPECT_GT(scaled_jacobians(grid).minCoeff(), 0.97);
  const SurfaceProjector projector(box);
  for (Eigen::Index v = 0; v < grid.V.rows(); ++v) {
    if (roles[v] == VertexRole::Free) continue;
    EXPECT_LE((projector.closest(grid.V.row(v).transpose()) - grid.V.row(v).transpose()).norm(), 1e-9) << v;
    if (roles[v] == VertexRole::Fixed) {
      EXPECT_TRUE(grid.V.row(v) == before.V.row(v)) << v;
    }
  }
}

}  // namespace
}  // namespace polyhex
