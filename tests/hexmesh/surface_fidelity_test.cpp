#include "hexmesh/surface_fidelity.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/exact_geometry.h"
#include "hexmesh/hex_extraction.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

TEST(SurfaceFidelity, AHexGridOfTheBoxFollowsItsSurface) {
  HexMesh grid = test::hex_grid(4);
  grid.V /= 4;  // [0, 1]^3
  const TriMesh box = test::box_surface();
  const SurfaceFidelity f = surface_fidelity(grid, box, 1e-9);
  EXPECT_LT(f.hausdorff, 1e-12);
  EXPECT_LT(f.surface_distance.maxCoeff(), 1e-12);
  EXPECT_EQ(f.far_area_fraction, 0);
}

TEST(SurfaceFidelity, APartCutOffIsFoundAndMeasured) {
  // The hexes stop at z = 0.75 of the unit box: its top face is cut off.
  HexMesh grid = test::hex_grid(4);
  grid.V /= 4;
  grid.V.col(2) *= 0.75;
  const TriMesh box = test::box_surface();
  const SurfaceFidelity f = surface_fidelity(grid, box, 0.1);
  EXPECT_NEAR(f.hausdorff, 0.25, 1e-12);
  EXPECT_NEAR(f.farthest.z(), 1, 1e-12);
  for (Eigen::Index v = 0; v < box.V.rows(); ++v)
    EXPECT_NEAR(f.surface_distance[v], box.V(v, 2) == 1 ? 0.25 : 0, 1e-12) << "vertex " << v;
  // The top vertices carry a third of every triangle they are in; all vertices together carry the
  // whole area (6).
  double top = 0;
  for (Eigen::Index t = 0; t < box.F.rows(); ++t) {
    const Eigen::Vector3d a = box.V.row(box.F(t, 0)), b = box.V.row(box.F(t, 1)), c = box.V.row(box.F(t, 2));
    for (int k = 0; k < 3; ++k) top += box.V(box.F(t, k), 2) == 1 ? (b - a).cross(c - a).norm() / 6 : 0;
  }
  EXPECT_NEAR(f.far_area_fraction, top / 6, 1e-12);
  EXPECT_GT(f.far_area_fraction, 0);
  EXPECT_LT(f.far_area_fraction, 1);
  // Within a tolerance past the cut, no surface is far.
  EXPECT_EQ(surface_fidelity(grid, box, 0.3).far_area_fraction, 0);
  EXPECT_THROW(surface_fidelity(HexMesh{}, box, 0.1), InvalidInput);
}

Eigen::Index vertex_at(const HexMesh& m, const Eigen::RowVector3d& p) {
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    if ((m.V.row(v) - p).norm() < 1e-12) return v;
  return -1;
}

TEST(SurfaceFidelity, AGuardAgainstUncoveringTheSurface) {
  HexMesh grid = test::hex_grid(4);
  grid.V /= 4;
  const TriMesh box = test::box_surface();
  const Eigen::MatrixX4i boundary = hex_boundary(grid.H);
  Eigen::VectorXd distance = surface_fidelity(grid, box, 0.01).surface_distance;
  const Eigen::VectorXd covered = distance;
  // Sliding a vertex within the top face uncovers nothing.
  const Eigen::Index top = vertex_at(grid, {0.5, 0.5, 1});
  ASSERT_GE(top, 0);
  Eigen::MatrixX3d slid = grid.V;
  slid.row(top) << 0.55, 0.45, 1;
  EXPECT_TRUE(keeps_surface_covered(boundary, grid.V, slid, {static_cast<int>(top)}, box, 0.01, distance));
  EXPECT_LT(distance.maxCoeff(), 1e-12);
  // Pulling the corner in uncovers the box's corner: refused, the distances as they were.
  const Eigen::Index corner = vertex_at(grid, {1, 1, 1});
  ASSERT_GE(corner, 0);
  Eigen::MatrixX3d pulled = grid.V;
  pulled.row(corner) << 0.8, 0.8, 0.8;
  EXPECT_FALSE(keeps_surface_covered(boundary, grid.V, pulled, {static_cast<int>(corner)}, box, 0.01, distance));
  EXPECT_EQ(distance, covered);
  // Within a tolerance past it, accepted, and the distances are those measured from scratch.
  EXPECT_TRUE(keeps_surface_covered(boundary, grid.V, pulled, {static_cast<int>(corner)}, box, 0.5, distance));
  const Eigen::VectorXd fresh = distances_to_surface(box.V, quad_triangles(pulled, boundary));
  EXPECT_GT(fresh.maxCoeff(), 0.05);
  EXPECT_LT((distance - fresh).cwiseAbs().maxCoeff(), 1e-12);
}

// Where boundary quads are not planar their two diagonal splits differ, and a surface vertex is
// measured to the farther one: the unit box's corner (1, 1, 1) against one hex whose vertex there
// is lowered to z = 0.6, which bends its top quad (0.348 to one split, 0.371 to the other).
TEST(SurfaceFidelity, ASurfaceVertexIsMeasuredToTheFartherSplitOfABentQuad) {
  HexMesh grid = test::hex_grid(1);
  const TriMesh box = test::box_surface();
  const Eigen::Index corner = vertex_at(grid, {1, 1, 1});
  ASSERT_GE(corner, 0);
  grid.V.row(corner) << 1, 1, 0.6;
  const Eigen::MatrixX4i boundary = hex_boundary(grid.H);
  const Eigen::MatrixX4i turned = boundary(Eigen::all, std::vector<int>{1, 2, 3, 0});
  const Eigen::VectorXd one = distances_to_surface(box.V, quad_triangles(grid.V, boundary));
  const Eigen::VectorXd other = distances_to_surface(box.V, quad_triangles(grid.V, turned));
  EXPECT_GT((one - other).cwiseAbs().maxCoeff(), 1e-3);  // the splits differ at the box's corner
  const SurfaceFidelity f = surface_fidelity(grid, box, 0.01);
  EXPECT_LT((f.surface_distance - one.cwiseMax(other)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GE(f.hausdorff, one.cwiseMax(other).maxCoeff());
  EXPECT_LT((f.farthest - Eigen::Vector3d(1, 1, 1)).norm(), 1e-12);
  EXPECT_NEAR(f.surface_distance.maxCoeff(), 0.4 / std::sqrt(1.16), 1e-12);  // to the plane 0.4 y + z = 1
  EXPECT_NEAR(one.cwiseMin(other).maxCoeff(), 0.4 / std::sqrt(1.32), 1e-12);  // to 0.4 x + 0.4 y + z = 1.4
}

}  // namespace
}  // namespace polyhex
