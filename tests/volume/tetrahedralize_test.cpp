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

// A box with one edge split at its midpoint moved outward by 1e-13 (as a layout's split at a
// rounded midpoint leaves it): three input vertices collinear to rounding. The tets are positive
// and fill the box, the input vertices come first and unmoved. (TetGen puts no sliver over them
// here; on the dragon's surface map it did, and those are left out: see run_tetgen.)
TEST(Tetrahedralize, NearlyCollinearInputVerticesGiveValidTets) {
  TriMesh box = test::box_surface();
  int a = -1, b = -1;
  for (Eigen::Index u = 0; u < box.V.rows() && a < 0; ++u)
    for (Eigen::Index v = u + 1; v < box.V.rows() && a < 0; ++v) {
      if ((box.V.row(u) - box.V.row(v)).norm() != 1.0) continue;
      int faces = 0;
      for (Eigen::Index f = 0; f < box.F.rows(); ++f)
        for (int k = 0; k < 3; ++k) faces += (box.F(f, k) == u && box.F(f, (k + 1) % 3) == v) || (box.F(f, k) == v && box.F(f, (k + 1) % 3) == u);
      if (faces == 2) a = static_cast<int>(u), b = static_cast<int>(v);
    }
  ASSERT_GE(a, 0);
  const Eigen::RowVector3d centre(0.5, 0.5, 0.5), mid = 0.5 * (box.V.row(a) + box.V.row(b));
  const int m = static_cast<int>(box.V.rows());
  box.V.conservativeResize(m + 1, 3);
  box.V.row(m) = mid - 1e-13 * (centre - mid).normalized();
  const Eigen::Index n = box.F.rows();
  for (Eigen::Index f = 0; f < n; ++f)
    for (int k = 0; k < 3; ++k) {
      const int u = box.F(f, k), v = box.F(f, (k + 1) % 3), w = box.F(f, (k + 2) % 3);
      if (!((u == a && v == b) || (u == b && v == a))) continue;
      box.F.row(f) << u, m, w;
      box.F.conservativeResize(box.F.rows() + 1, 3);
      box.F.row(box.F.rows() - 1) << m, v, w;
      break;
    }
  ASSERT_EQ(box.F.rows(), 14);
  const RegionTetMesh r = tetrahedralize_regions(box, Eigen::MatrixX3d(0, 3), Eigen::VectorXi(0));
  double min_volume = 0;
  EXPECT_NEAR(total_volume(r.mesh, &min_volume), 1.0, 1e-12);
  EXPECT_GT(min_volume, 1e-12);
  EXPECT_EQ(r.mesh.V.topRows(m + 1), box.V);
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
