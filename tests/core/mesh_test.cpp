#include "core/mesh.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/test_support.h"

namespace polyhex {
namespace {

TEST(MeshConventions, OutwardBoxHasPositiveVolume) {
  const TriMesh box = test::box_surface(Eigen::Vector3d(-1, 0, 2), Eigen::Vector3d(1, 3, 3));
  EXPECT_NEAR(signed_volume(box), 2.0 * 3.0 * 1.0, 1e-12);
  EXPECT_NEAR(surface_area(box), 2 * (2 * 3 + 3 * 1 + 2 * 1), 1e-12);
  TriMesh inverted = box;
  inverted.F.col(1).swap(inverted.F.col(2));
  EXPECT_NEAR(signed_volume(inverted), -6.0, 1e-12);
}

TEST(MeshConventions, VtkTetOrderIsPositive) {
  EXPECT_NEAR(tet_signed_volume({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}), 1.0 / 6.0, 1e-15);
  EXPECT_LT(tet_signed_volume({0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}), 0);
}

TEST(MeshConventions, RelativeVolumeIsScaleFreeAndSigned) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0.5, std::sqrt(3.0) / 2, 0), d(0.5, std::sqrt(3.0) / 6, std::sqrt(2.0 / 3.0));
  EXPECT_NEAR(tet_relative_volume(a, b, c, d), 1 / (6 * std::sqrt(2.0)), 1e-15);  // regular
  EXPECT_NEAR(tet_relative_volume(1e-3 * a, 1e-3 * b, 1e-3 * c, 1e-3 * d), 1 / (6 * std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR(tet_relative_volume(a, c, b, d), -1 / (6 * std::sqrt(2.0)), 1e-15);  // inverted
  EXPECT_LT(std::abs(tet_relative_volume(a, b, c, Eigen::Vector3d(0.3, 0.2, 1e-13))), 1e-12);  // sliver
  EXPECT_EQ(tet_relative_volume(a, a, a, a), 0.0);
}

TEST(MeshConventions, VolumeIsTranslationInvariant) {
  const TriMesh far = test::box_surface(Eigen::Vector3d::Constant(1e6), Eigen::Vector3d::Constant(1e6 + 1));
  EXPECT_NEAR(signed_volume(far), 1.0, 1e-6);
}

TEST(MeshConventions, BoundingBoxDiagonal) {
  EXPECT_NEAR(bounding_box_diagonal(test::box_surface().V), std::sqrt(3.0), 1e-15);
  EXPECT_EQ(bounding_box_diagonal(Eigen::MatrixX3d(0, 3)), 0.0);
}

}  // namespace
}  // namespace polyhex
