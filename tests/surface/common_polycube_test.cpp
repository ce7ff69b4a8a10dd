#include "surface/common_polycube.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "io/surface_io.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

// A sphere stretched along the axes: principal axes of distinct lengths, so that its normalized
// frame is well defined.
TriMesh ellipsoid(const Eigen::Vector3d& radii, int subdivisions = 3) {
  TriMesh s = test::sphere_surface(subdivisions);
  s.V = s.V * radii.asDiagonal();
  return s;
}

// The ellipsoid with a bump off every symmetry plane: no turn maps it onto itself.
TriMesh lopsided(const Eigen::Vector3d& radii, int subdivisions = 3) {
  TriMesh s = test::sphere_surface(subdivisions);
  const Eigen::RowVector3d d = Eigen::RowVector3d(0.6, 0.6, 0.52).normalized();
  for (Eigen::Index v = 0; v < s.V.rows(); ++v) {
    const Eigen::RowVector3d p = s.V.row(v).normalized();
    s.V.row(v) *= 1 + 0.35 * std::exp(-(1 - p.dot(d)) / 0.1);
  }
  s.V = s.V * radii.asDiagonal();
  return s;
}

double diagonal(const TriMesh& s) { return (s.V.colwise().maxCoeff() - s.V.colwise().minCoeff()).norm(); }

// The common polycube of a surface and a copy of it moved by a similarity (a quarter turn about z,
// scaled 2.5 and shifted): the copy's frame is turned back onto the first's, the same layout is
// traced on both, and the inter-surface map reproduces the similarity.
TEST(CommonPolycube, ASimilarCopyGetsTheSameLayoutAndTheSimilarityAsItsMap) {
  const TriMesh a = lopsided({1.5, 1.0, 0.6});
  Eigen::Matrix3d Q;
  Q << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Eigen::RowVector3d shift(3, -1, 2);
  TriMesh b = a;
  b.V = ((2.5 * a.V * Q.transpose()).rowwise() + shift).eval();
  PolycubeMapOptions unoptimized;
  unoptimized.optimize = false;
  const CommonPolycube c = common_polycube({a, b}, 0, unoptimized);
  ASSERT_EQ(c.maps.size(), 2u);
  EXPECT_LT(c.maps[1].alignment_distance, 1e-9);
  for (const CommonSurfaceMap& m : c.maps) {
    EXPECT_EQ(m.flipped, 0);
    EXPECT_EQ(m.degenerate, 0);
    EXPECT_EQ(m.U.rows(), m.surface.V.rows());
  }
  EXPECT_EQ(c.maps[0].surface.V.rows(), c.maps[1].surface.V.rows()) << "the same layout on both";
  const Eigen::MatrixX3d ab = inter_surface_map(c, 0, 1);
  const Eigen::MatrixX3d expected = (2.5 * c.maps[0].surface.V * Q.transpose()).rowwise() + shift;
  EXPECT_LT((ab - expected).rowwise().norm().maxCoeff(), 1e-6 * diagonal(b));
  const Eigen::MatrixX3d ba = inter_surface_map(c, 1, 0);
  EXPECT_LT((ba - c.maps[0].surface.V).rowwise().norm().maxCoeff(), 1e-6 * diagonal(a));
  // The input vertices stay first and unmoved.
  EXPECT_EQ(c.maps[1].surface.V.topRows(b.V.rows()), b.V);
  // Optimized, two copies that agree to the bit end with the same maps: every corner step of one
  // is the other's. (Those of the similar copy move apart by round-off, as the shortest paths of
  // a subdivided icosahedron tie everywhere: measured 0.072 of the diagonal off the similarity
  // after 4 corner steps each, the sum of the energies 10.00 -> 9.11.)
  const CommonPolycube o = common_polycube({a, a}, 0);
  EXPECT_LT(o.energy_final, o.energy_initial);
  EXPECT_GT(o.maps[0].corner_steps, 0);
  EXPECT_EQ(o.maps[0].corner_steps, o.maps[1].corner_steps);
  EXPECT_EQ(o.maps[0].U, o.maps[1].U);
  EXPECT_EQ(inter_surface_map(o, 0, 1), o.maps[1].surface.V);
}

// Two different ellipsoids on one polycube: both maps valid, the joint optimization lowers the
// sum of their energies, and the inter-surface map takes each point to the corresponding place
// of the other (their normalized frames nearly agree) onto the other surface.
TEST(CommonPolycube, TwoEllipsoidsShareAnOptimizedPolycube) {
  const TriMesh a = ellipsoid({1.5, 1.0, 0.6});
  TriMesh b = ellipsoid({1.2, 1.0, 0.8}, 4);
  for (Eigen::Index v = 0; v < b.V.rows(); ++v) b.V(v, 0) *= 1 + 0.2 * std::tanh(b.V(v, 0));  // one end fatter
  const CommonPolycube c = common_polycube({a, b}, 0);
  EXPECT_TRUE(c.optimized);
  EXPECT_LE(c.energy_final, c.energy_initial);
  for (const CommonSurfaceMap& m : c.maps) {
    EXPECT_EQ(m.flipped, 0);
    EXPECT_EQ(m.degenerate, 0);
    EXPECT_GE(m.distortion.angle, 1.0);
    EXPECT_LT(m.distortion.angle, 2.0);
  }
  // Every domain corner is a vertex of both layouts, and the map from a to b takes a's corners to b's.
  const Eigen::MatrixX3d ab = inter_surface_map(c, 0, 1);
  for (Eigen::Index k = 0; k < c.domain.V.rows(); ++k) {
    const Eigen::RowVector3d to = ab.row(c.maps[0].layout.corner_vertex[k]);
    const Eigen::RowVector3d corner = c.maps[1].surface.V.row(c.maps[1].layout.corner_vertex[k]);
    EXPECT_LT((to - corner).norm(), 1e-9 * diagonal(b)) << "corner " << k;
  }
  // Corresponding places: within a fifth of the longest side in the normalized frames.
  const Eigen::MatrixX3d here = c.maps[0].frame.to_local(c.maps[0].surface.V), there = c.maps[1].frame.to_local(ab);
  EXPECT_LT((here - there).rowwise().norm().maxCoeff(), 0.2);
}

// Genus 1: a torus and a flattened one.
TEST(CommonPolycube, TwoToriShareAPolycube) {
  const TriMesh a = test::torus_surface(48, 24);
  TriMesh b = test::torus_surface(40, 20, 2.2, 0.6);
  b.V.col(2) *= 0.8;
  const CommonPolycube c = common_polycube({a, b}, 1);
  EXPECT_EQ(c.domain.genus, 1);
  for (const CommonSurfaceMap& m : c.maps) {
    EXPECT_EQ(m.flipped, 0);
    EXPECT_EQ(m.degenerate, 0);
  }
  EXPECT_LE(c.energy_final, c.energy_initial);
  const Eigen::MatrixX3d ba = inter_surface_map(c, 1, 0);
  EXPECT_EQ(ba.rows(), c.maps[1].surface.V.rows());
}

// The thesis's horse and cow (figure 3.6): horse.off's polycube (44 corners, no legs) for both,
// the joint optimization lowering the sum of the energies (measured 9.39 -> 4.83), each corner
// of one taken to the same corner of the other.
TEST(CommonPolycube, HorseAndSpotTheCow) {
  POLYHEX_REQUIRE_SHARED();
  const TriMesh horse = read_surface(test::shared_mesh("horse.off")), cow = read_surface(test::shared_mesh("spot.obj"));
  const CommonPolycube c = common_polycube({horse, cow}, 0);
  for (const CommonSurfaceMap& m : c.maps) {
    EXPECT_EQ(m.flipped, 0);
    EXPECT_EQ(m.degenerate, 0);
    EXPECT_LE(m.energy_final, m.energy_initial);
  }
  EXPECT_LT(c.energy_final, 0.7 * c.energy_initial);
  for (const auto& [from, to] : {std::pair{0, 1}, std::pair{1, 0}}) {
    const Eigen::MatrixX3d f = inter_surface_map(c, from, to);
    const CommonSurfaceMap &a = c.maps[static_cast<size_t>(from)], &b = c.maps[static_cast<size_t>(to)];
    for (Eigen::Index k = 0; k < c.domain.V.rows(); ++k)
      EXPECT_LT((f.row(a.layout.corner_vertex[k]) - b.surface.V.row(b.layout.corner_vertex[k])).norm(), 1e-9 * diagonal(b.surface));
  }
}

TEST(CommonPolycube, NeedsTwoSurfaces) {
  EXPECT_THROW(common_polycube({ellipsoid({1.5, 1.0, 0.6})}, 0), InvalidInput);
}

}  // namespace
}  // namespace polyhex
