#include "hexmesh/surface_fidelity.h"

#include <gtest/gtest.h>

#include "core/error.h"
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

}  // namespace
}  // namespace polyhex
