#include "core/exact_geometry.h"

#include <gtest/gtest.h>

#include "support/test_support.h"

namespace polyhex {
namespace {

TriMesh merged(const TriMesh& a, const TriMesh& b) {
  TriMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return m;
}

TEST(ExactGeometry, CollinearIsExact) {
  EXPECT_TRUE(collinear({0, 0, 0}, {1, 1, 1}, {3, 3, 3}));
  // A squared-area test underflows to zero here; the exact predicate does not.
  EXPECT_FALSE(collinear({0, 0, 0}, {1, 0, 0}, {0, 1e-300, 0}));
}

TEST(ExactGeometry, ClosedSurfacesDoNotSelfIntersect) {
  EXPECT_TRUE(self_intersecting_pairs(test::box_surface()).empty());
  EXPECT_TRUE(self_intersecting_pairs(test::sphere_surface(3)).empty());
  EXPECT_TRUE(self_intersecting_pairs(test::torus_surface(32, 16)).empty());
  const TriMesh apart = merged(test::box_surface(), test::box_surface(Eigen::Vector3d(1.5, 0, 0), Eigen::Vector3d(2, 1, 1)));
  EXPECT_TRUE(self_intersecting_pairs(apart).empty());
}

TEST(ExactGeometry, OverlappingBoxesIntersect) {
  const TriMesh m = merged(test::box_surface(), test::box_surface(Eigen::Vector3d(0.5, 0.2, 0.2), Eigen::Vector3d(2, 0.8, 0.8)));
  const auto pairs = self_intersecting_pairs(m);
  ASSERT_FALSE(pairs.empty());
  for (const auto& [f, g] : pairs) {
    EXPECT_LT(f, 12);  // every pair is one triangle of each box
    EXPECT_GE(g, 12);
  }
}

TEST(ExactGeometry, TouchingBoxesIntersect) {
  // Face-to-face contact is an intersection too (the solids would share a face).
  const TriMesh m = merged(test::box_surface(), test::box_surface(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 1, 1)));
  EXPECT_FALSE(self_intersecting_pairs(m).empty());
}

TEST(ExactGeometry, FoldedNeighboursIntersect) {
  TriMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, 0.5, 0;  // vertex 3 lies inside triangle 0
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 1, 0, 3;  // shares edge (0,1) and folds back onto triangle 0
  EXPECT_EQ(self_intersecting_pairs(m).size(), 1u);
  m.V(3, 1) = -0.5;  // unfolded: a flat pair
  EXPECT_TRUE(self_intersecting_pairs(m).empty());
}

TEST(ExactGeometry, CrossingThroughASharedVertexIsFound) {
  TriMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, -1, 0, 1, 1, 0, 1, 0, -1, 1, 0, 1;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 3, 4;  // both have vertex 0; the second's far edge pierces the first
  EXPECT_EQ(self_intersecting_pairs(m).size(), 1u);
}

}  // namespace
}  // namespace polyhex
