#include "volume/tetrahedralize.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "examples/example_solids.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

double total_volume(const TetMesh& m, double* min_volume) {
  double sum = 0, lo = 1e300;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    const double v = tet_signed_volume(m.V.row(m.T(t, 0)), m.V.row(m.T(t, 1)), m.V.row(m.T(t, 2)), m.V.row(m.T(t, 3)));
    sum += v;
    lo = std::min(lo, v);
  }
  *min_volume = lo;
  return sum;
}

TEST(Tetrahedralize, BoxTetsArePositiveAndFillTheVolume) {
  const TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 1, 1));
  const TetMesh m = tetrahedralize(box);
  double lo = 0;
  EXPECT_NEAR(total_volume(m, &lo), 2.0, 1e-12);
  EXPECT_GT(lo, 0);
  EXPECT_EQ(m.V.topRows(8), box.V) << "surface vertices first and unmoved";
}

TEST(Tetrahedralize, VolumeBoundRefinesTheInterior) {
  // With the surface kept (no Steiner point on it), refinement needs boundary triangles small
  // enough for interior points not to encroach on them: a subdivided sphere.
  const TriMesh sphere = test::sphere_surface(3);
  const TetMesh coarse = tetrahedralize(sphere, {-1});
  const TetMesh fine = tetrahedralize(sphere, {0.001});
  double lo = 0;
  EXPECT_NEAR(total_volume(fine, &lo), signed_volume(sphere), 1e-12);
  EXPECT_GT(lo, 0);
  EXPECT_GT(fine.T.rows(), 2 * coarse.T.rows());
  EXPECT_GT(fine.V.rows(), sphere.V.rows());
  EXPECT_EQ(fine.V.topRows(sphere.V.rows()), sphere.V);
}

TEST(Tetrahedralize, ExampleSolidKeepsItsSurface) {
  const TriMesh torus = make_example("torus", {32});
  const TetMesh m = tetrahedralize(torus);
  double lo = 0;
  EXPECT_NEAR(total_volume(m, &lo), signed_volume(torus), 1e-9 * signed_volume(torus));
  EXPECT_GT(lo, 0);
  EXPECT_EQ(m.V.topRows(torus.V.rows()), torus.V);
}

// TetGen's assert()s abort the process that calls it; it runs in a child process, so an abort
// is a MeshingError in ours, with TetGen's message. A flat "solid" (all points in one plane)
// trips `maxz > 0` in its exactinit().
TEST(Tetrahedralize, ATetGenAbortIsAnError) {
  TriMesh flat;
  flat.V.resize(4, 3);
  flat.V << -1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0;
  flat.F.resize(4, 3);
  flat.F << 0, 2, 1, 0, 1, 3, 1, 2, 3, 2, 0, 3;
  try {
    tetrahedralize(flat);
    FAIL() << "a flat surface was tetrahedralized";
  } catch (const MeshingError& e) {
    EXPECT_NE(std::string(e.what()).find("TetGen aborted"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Assertion"), std::string::npos) << e.what();
  }
  // And TetGen still works afterwards in this process.
  const TetMesh box = tetrahedralize(test::box_surface());
  EXPECT_GT(box.T.rows(), 0);
}

}  // namespace
}  // namespace polyhex
