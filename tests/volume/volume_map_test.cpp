#include "volume/volume_map.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/cholesky_solver.h"
#include "core/error.h"
#include "io/surface_io.h"
#include "support/test_support.h"
#include "surface/polycube_map.h"
#include "surface/voxel_set.h"
#include "volume/harmonic_map.h"
#include "volume/tetrahedralize.h"

namespace polyhex {
namespace {

// Radial projection of a star-shaped surface around the origin onto the cube [-h, h]^3.
Eigen::MatrixX3d onto_cube(const Eigen::MatrixX3d& V, double h) {
  Eigen::MatrixX3d U(V.rows(), 3);
  for (Eigen::Index v = 0; v < V.rows(); ++v) U.row(v) = h * V.row(v) / V.row(v).cwiseAbs().maxCoeff();
  return U;
}

void expect_rows_identical(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b, Eigen::Index offset) {
  for (Eigen::Index v = 0; v < b.rows(); ++v)
    ASSERT_TRUE(a.row(offset + v) == b.row(v)) << "row " << offset + v << " is " << a.row(offset + v) << ", not "
                                               << b.row(v);
}

TEST(VolumeMap, BallOntoCubeHasNoInvertedTetAndExactBoundary) {
  const TriMesh sphere = test::sphere_surface(3);
  const Eigen::MatrixX3d cube = onto_cube(sphere.V, 1);
  const long factorizations = CholeskySolver::factorization_count();
  const VolumeMap m = map_volume(sphere, cube);
  EXPECT_EQ(CholeskySolver::factorization_count() - factorizations, 1) << "factorize once, never twice";
  ASSERT_EQ(m.image.rows(), m.tets.V.rows());
  ASSERT_EQ(m.region.size(), m.tets.T.rows());
  EXPECT_EQ(m.region.maxCoeff(), 0);
  EXPECT_EQ(m.region.minCoeff(), 0);
  EXPECT_EQ(count_inverted(m.tets, m.tets.V), 0);
  EXPECT_EQ(count_inverted(m.tets, m.image), 0);
  EXPECT_EQ(m.inverted_after, 0);
  // The untangling runs (and reports its iterations) exactly when the harmonic map inverted tets.
  EXPECT_EQ(m.untangle_iterations > 0, m.inverted_before > 0);
  EXPECT_GE(m.untangle_inner_iterations, m.untangle_iterations);
  EXPECT_GT(m.tets.T.rows(), 2 * sphere.F.rows());
  expect_rows_identical(m.tets.V, sphere.V, 0);  // surface vertices first, unmoved
  expect_rows_identical(m.image, cube, 0);       // boundary images exact
  // Interior images inside the cube.
  EXPECT_LE(m.image.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_GE(m.seconds_factorize_and_solve, m.seconds_factorize);
}

// An untangling whose folded outer iterations are capped (here at 1 L-BFGS iteration) and that
// leaves more tets inverted than the refinement takes on (here 0) runs again without the cap: the
// map is then the uncapped one, bit for bit.
TEST(VolumeMap, ACappedUntanglingThatFailsRunsAgainUncapped) {
  // The sphere onto the cube twisted about z by 1.5 pi from bottom to top (a bijective boundary
  // image): its harmonic map folds.
  const TriMesh sphere = test::sphere_surface(3);
  Eigen::MatrixX3d cube = onto_cube(sphere.V, 1);
  for (Eigen::Index v = 0; v < cube.rows(); ++v) {
    const double a = 0.75 * 3.14159265358979323846 * cube(v, 2), x = cube(v, 0), y = cube(v, 1);
    cube(v, 0) = std::cos(a) * x - std::sin(a) * y;
    cube(v, 1) = std::sin(a) * x + std::cos(a) * y;
  }
  VolumeMapOptions uncapped;
  uncapped.local_rings = 0;
  uncapped.max_refine_rounds = 0;
  uncapped.max_refine_inverted = 0;
  uncapped.max_inverted_fraction = 1;
  uncapped.untangle.max_outer = 30;
  const VolumeMap whole = map_volume(sphere, cube, uncapped);
  ASSERT_GT(whole.inverted_before, 0);
  ASSERT_EQ(whole.inverted_after, 0);
  VolumeMapOptions capped = uncapped;
  capped.untangle.max_inner_folded = 1;
  capped.max_refine_inverted = 1 << 30;  // no second run
  const VolumeMap alone = map_volume(sphere, cube, capped);
  ASSERT_GT(alone.inverted_after, 0) << "the cap alone leaves tets inverted";
  capped.max_refine_inverted = 0;
  const VolumeMap again = map_volume(sphere, cube, capped);
  EXPECT_EQ(again.inverted_after, 0);
  EXPECT_TRUE(again.image == whole.image);
  EXPECT_EQ(again.untangle_inner_iterations, alone.untangle_inner_iterations + whole.untangle_inner_iterations);
}

TEST(VolumeMap, AffineBoundaryValuesGiveTheAffineMap) {
  Eigen::Matrix3d A;
  A << 2, 0.3, -0.1, 0.2, 1.5, 0.4, -0.3, 0.1, 0.8;
  ASSERT_GT(A.determinant(), 0);
  const Eigen::RowVector3d b(0.5, -1, 2);
  for (const TriMesh& s : {test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 1, 1)), test::sphere_surface(2)}) {
    const Eigen::MatrixX3d U = (s.V * A.transpose()).rowwise() + b;
    VolumeMapOptions opt;
    opt.max_volume = 0.01;
    const VolumeMap m = map_volume(s, U, opt);
    EXPECT_GT(m.tets.V.rows(), s.V.rows());
    const Eigen::MatrixX3d expected = (m.tets.V * A.transpose()).rowwise() + b;
    EXPECT_LE((m.image - expected).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(m.inverted_before, 0);
    EXPECT_EQ(m.inverted_after, 0);
    EXPECT_EQ(m.untangle_iterations, 0);
  }
}

// A mirrored boundary (an orientation-reversing affine map) leaves every image tet inverted
// whatever the untangling does: map_volume() hands the map as it ends to on_failure, then throws.
TEST(VolumeMap, AMapThatStaysInvertedIsHandedToOnFailureBeforeTheError) {
  const TriMesh s = test::sphere_surface(2);
  Eigen::MatrixX3d U = s.V;
  U.col(0) *= -1;
  VolumeMapOptions opt;
  opt.untangle.max_outer = 2;
  int calls = 0;
  Eigen::Index tets = 0;
  int inverted = 0;
  opt.on_failure = [&](const VolumeMap& m) {
    ++calls;
    tets = m.tets.T.rows();
    inverted = count_inverted(m.tets, m.image);
    EXPECT_EQ(inverted, m.inverted_after);
  };
  EXPECT_THROW(map_volume(s, U, opt), MeshingError);
  EXPECT_EQ(calls, 1);
  EXPECT_GT(tets, 0);
  EXPECT_GT(inverted, 0);
}

TEST(VolumeMap, BoundaryImageSizeIsChecked) {
  const TriMesh sphere = test::sphere_surface(1);
  EXPECT_THROW(map_volume(sphere, Eigen::MatrixX3d::Zero(3, 3)), InvalidInput);
}

// Region of a tet by the definition of map_nested_volume: the innermost surface containing its centroid.
Eigen::VectorXi expected_regions(const VolumeMap& m, const std::vector<TriMesh>& surfaces) {
  Eigen::VectorXi r(m.tets.T.rows());
  for (Eigen::Index t = 0; t < m.tets.T.rows(); ++t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) c += m.tets.V.row(m.tets.T(t, k)).transpose() / 4;
    r(t) = 0;
    double smallest = 1e300;
    for (size_t i = 0; i < surfaces.size(); ++i)
      if (winding_number(surfaces[i], c) > 0.5 && signed_volume(surfaces[i]) < smallest) {
        smallest = signed_volume(surfaces[i]);
        r(t) = static_cast<int>(i);
      }
  }
  return r;
}

TEST(VolumeMap, NestedSpheresOntoNestedCubes) {
  const std::vector<TriMesh> s = {test::sphere_surface(3, 1.0), test::sphere_surface(2, 0.5)};
  const std::vector<Eigen::MatrixX3d> images = {onto_cube(s[0].V, 1.0), onto_cube(s[1].V, 0.4)};
  const long factorizations = CholeskySolver::factorization_count();
  const VolumeMap m = map_nested_volume(s, images);
  EXPECT_EQ(CholeskySolver::factorization_count() - factorizations, 1);
  EXPECT_EQ(m.inverted_after, 0);
  EXPECT_EQ(count_inverted(m.tets, m.image), 0);
  EXPECT_EQ(count_inverted(m.tets, m.tets.V), 0);
  expect_rows_identical(m.tets.V, s[0].V, 0);
  expect_rows_identical(m.tets.V, s[1].V, s[0].V.rows());
  expect_rows_identical(m.image, images[0], 0);
  expect_rows_identical(m.image, images[1], s[0].V.rows());
  const Eigen::VectorXi expected = expected_regions(m, s);
  EXPECT_EQ((m.region.array() != expected.array()).count(), 0);
  EXPECT_GT((m.region.array() == 1).count(), 0);
  EXPECT_GT((m.region.array() == 0).count(), 0);
  // Every tet of the inner region maps inside the inner image surface (the cube with its edges cut
  // by the chords of the triangles across them), every outer one outside it.
  const TriMesh inner_image{images[1], s[1].F};
  for (Eigen::Index t = 0; t < m.tets.T.rows(); ++t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) c += m.image.row(m.tets.T(t, k)).transpose() / 4;
    ASSERT_EQ(winding_number(inner_image, c) > 0.5, m.region(t) == 1) << "tet " << t;
  }
}

TEST(VolumeMap, SideBySideSpheresAndAnInnerTorus) {
  // Two balls side by side and a torus (genus 1) inside a big ball; inner images are shrunk copies.
  TriMesh a = test::sphere_surface(2, 0.6), b = a, torus = test::torus_surface(24, 12, 0.8, 0.25);
  a.V.rowwise() += Eigen::RowVector3d(-1.2, 0, 0);
  b.V.rowwise() += Eigen::RowVector3d(1.2, 0, 0);
  torus.V.rowwise() += Eigen::RowVector3d(0, 0, 1.3);
  const std::vector<TriMesh> s = {test::sphere_surface(3, 3.0), a, b, torus};
  std::vector<Eigen::MatrixX3d> images = {onto_cube(s[0].V, 3.0)};
  for (size_t i = 1; i < s.size(); ++i) {
    const Eigen::RowVector3d c = s[i].V.colwise().mean();
    images.push_back((0.8 * (s[i].V.rowwise() - c)).rowwise() + c);
  }
  const VolumeMap m = map_nested_volume(s, images);
  EXPECT_EQ(m.inverted_after, 0);
  EXPECT_EQ(count_inverted(m.tets, m.image), 0);
  const Eigen::VectorXi expected = expected_regions(m, s);
  EXPECT_EQ((m.region.array() != expected.array()).count(), 0);
  for (int r = 0; r < 4; ++r) EXPECT_GT((m.region.array() == r).count(), 0) << "region " << r;
}

TEST(VolumeMap, IntersectingOrOutsideSurfacesAreRejected) {
  TriMesh moved = test::sphere_surface(2, 0.5);
  moved.V.rowwise() += Eigen::RowVector3d(0.8, 0, 0);  // crosses the unit sphere
  const TriMesh outer = test::sphere_surface(2, 1.0);
  EXPECT_THROW(map_nested_volume({outer, moved}, {outer.V, moved.V}), InvalidInput);
  moved.V.rowwise() += Eigen::RowVector3d(2, 0, 0);  // outside it
  EXPECT_THROW(map_nested_volume({outer, moved}, {outer.V, moved.V}), InvalidInput);
}

// Kitten's 60-corner polycube had a twisted corner (voxel_set.h, is_twisted), where a +y and a -y
// facet touch only at the corner: its volume map kept 6 tets inverted there whatever the
// untangling and refinement did (`volmap`, exit 3). Untwisted, no tet stays inverted.
TEST(VolumeMap, KittenMapsWithoutInvertedTetsOntoItsUntwistedPolycube) {
  POLYHEX_REQUIRE_SHARED();
  const TriMesh s = read_surface(test::shared_mesh("kitten.obj"));
  PolycubeMapOptions opt;
  opt.optimize = false;
  opt.untwist = false;
  EXPECT_GE(twisted_blocks(polycube_map(s, 1, opt).seed.voxels), 1);
  opt.untwist = true;
  const PolycubeMap m = polycube_map(s, 1, opt);
  EXPECT_TRUE(m.untwisted);
  EXPECT_EQ(twisted_blocks(m.seed.voxels), 0);
  const VolumeMap vm = map_volume(m.surface, m.U);  // throws if any tet stays inverted
  EXPECT_GT(vm.inverted_before, 0);
  EXPECT_EQ(vm.inverted_after, 0);
  EXPECT_EQ(count_inverted(vm.tets, vm.image), 0);
}

TEST(Tetrahedralize, RegionPointsLabelTheTets) {
  TriMesh all;
  const TriMesh outer = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(3, 3, 3));
  const TriMesh inner = test::box_surface(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(2, 2, 2));
  all.V.resize(16, 3);
  all.V << outer.V, inner.V;
  all.F.resize(24, 3);
  all.F << outer.F, inner.F.array() + 8;
  Eigen::MatrixX3d points(2, 3);
  points << 0.5, 0.5, 0.5, 1.5, 1.5, 1.5;
  const RegionTetMesh m = tetrahedralize_regions(all, points, Eigen::Vector2i(7, 3));
  EXPECT_EQ(m.mesh.V.topRows(16), all.V);
  double inner_volume = 0, total = 0;
  for (Eigen::Index t = 0; t < m.mesh.T.rows(); ++t) {
    const double v = tet_signed_volume(m.mesh.V.row(m.mesh.T(t, 0)), m.mesh.V.row(m.mesh.T(t, 1)),
                                       m.mesh.V.row(m.mesh.T(t, 2)), m.mesh.V.row(m.mesh.T(t, 3)));
    ASSERT_GT(v, 0);
    ASSERT_TRUE(m.region(t) == 3 || m.region(t) == 7);
    total += v;
    if (m.region(t) == 3) inner_volume += v;
  }
  EXPECT_NEAR(total, 27, 1e-9);
  EXPECT_NEAR(inner_volume, 1, 1e-9);
}

}  // namespace
}  // namespace polyhex
