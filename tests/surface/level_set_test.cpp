#include "surface/level_set.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "examples/example_solids.h"
#include "io/surface_validation.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

TEST(LevelSet, SphereFromFunctionMeshesToAClosedSphere) {
  const double h = 0.05;
  const LevelSet ls = LevelSet::from_function([](const Eigen::Vector3d& p) { return p.norm() - 1.0; },
                                              Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-1.2), Eigen::Vector3d::Constant(1.2)), h);
  const TriMesh m = ls.mesh();
  const SurfaceReport r = inspect_surface(m, "sphere");
  ASSERT_TRUE(r.valid()) << r.problems[0];
  EXPECT_EQ(r.genus, std::vector<int>{0});
  EXPECT_NEAR(signed_volume(m), 4.0 / 3.0 * M_PI, 0.02 * 4.0 / 3.0 * M_PI);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) EXPECT_NEAR(m.V.row(v).norm(), 1.0, 0.5 * h);
  EXPECT_NEAR(static_cast<double>(ls.interior_voxel_count()) * h * h * h, 4.0 / 3.0 * M_PI, 0.03 * 4.0);
}

TEST(LevelSet, SurfaceVoxelizationAndCsgKeepTopologyAndVolume) {
  const TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 1, 1));
  LevelSet solid = LevelSet::from_surface(box, 0.05);
  EXPECT_NEAR(signed_volume(solid.mesh()), 2.0, 0.03);
  // Drill a hole through it: genus 1, volume reduced by the cylinder's.
  solid.subtract(LevelSet::from_function([](const Eigen::Vector3d& p) { return std::hypot(p.x() - 1, p.y() - 0.5) - 0.25; },
                                         Eigen::AlignedBox3d(Eigen::Vector3d(0.6, 0.1, -0.2), Eigen::Vector3d(1.4, 0.9, 1.2)), 0.05));
  const TriMesh drilled = solid.mesh();
  const SurfaceReport r = inspect_surface(drilled, "drilled");
  ASSERT_TRUE(r.valid()) << r.problems[0];
  EXPECT_EQ(r.genus, std::vector<int>{1});
  EXPECT_NEAR(signed_volume(drilled), 2.0 - M_PI * 0.25 * 0.25, 0.04);
}

TEST(Examples, EveryExampleIsAValidClosedSurfaceOfItsGenus) {
  for (const auto& info : example_solids()) {
    SCOPED_TRACE(info.name);
    const TriMesh m = make_example(info.name, {48});
    const SurfaceReport r = inspect_surface(m, info.name);
    ASSERT_TRUE(r.valid()) << r.problems[0];
    EXPECT_TRUE(r.outward);
    EXPECT_EQ(r.components, 1);
    EXPECT_EQ(r.genus, std::vector<int>{info.genus});
  }
  EXPECT_THROW(make_example("nonesuch"), InvalidInput);
  EXPECT_THROW(make_example("torus", {4}), InvalidInput);
}

}  // namespace
}  // namespace polyhex
