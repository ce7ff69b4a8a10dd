#include "io/surface_validation.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

TEST(SurfaceValidation, ClosedSurfacesAreValidWithTheirGenus) {
  for (const auto& [mesh, genus] : {std::pair{test::box_surface(), 0}, std::pair{test::sphere_surface(3), 0},
                                    std::pair{test::torus_surface(30, 12), 1}}) {
    const SurfaceReport r = inspect_surface(mesh, "m");
    EXPECT_TRUE(r.valid()) << (r.problems.empty() ? "" : r.problems[0]);
    EXPECT_TRUE(r.closed && r.manifold && r.oriented && r.outward);
    EXPECT_EQ(r.components, 1);
    EXPECT_EQ(r.genus, std::vector<int>{genus});
  }
}

TEST(SurfaceValidation, OpenSurfaceNamesItsBoundaryEdge) {
  TriMesh m = test::box_surface();
  m.F.conservativeResize(11, 3);
  const SurfaceReport r = inspect_surface(m, "open.obj");
  EXPECT_FALSE(r.valid());
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.boundary_edges, 3);
  EXPECT_NE(r.problems[0].find("open.obj: edge ("), std::string::npos) << r.problems[0];
  EXPECT_NE(r.problems[0].find("not closed"), std::string::npos);
  EXPECT_THROW(validated_surface(m, "open.obj"), InvalidInput);
}

TEST(SurfaceValidation, NonManifoldEdgeAndVertex) {
  TriMesh m = test::box_surface();
  m.F.conservativeResize(13, 3);
  m.F.row(12) << 0, 1, 7;  // a fin on edge (0,1): three triangles there
  SurfaceReport r = inspect_surface(m, "fin");
  EXPECT_FALSE(r.manifold);
  EXPECT_GE(r.non_manifold_edges, 1);

  // Two boxes sharing a corner: edge-manifold, closed, but vertex 7 is pinched.
  TriMesh a = test::box_surface(), b = test::box_surface(Eigen::Vector3d::Ones(), Eigen::Vector3d::Constant(2));
  TriMesh two;
  two.V.resize(15, 3);
  two.V << a.V, b.V.bottomRows(7);
  two.F.resize(24, 3);
  Eigen::MatrixX3i bf = b.F.array() + 7;
  // b's vertex 0 is a's vertex 7 (both at (1,1,1)); b's others follow a's.
  two.F << a.F, bf;
  r = inspect_surface(two, "pinch");
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.non_manifold_vertices, 1);
  EXPECT_FALSE(r.valid());
  EXPECT_NE(r.problems[0].find("vertex 7 is non-manifold"), std::string::npos) << r.problems[0];
}

TEST(SurfaceValidation, InconsistentOrientation) {
  TriMesh m = test::box_surface();
  std::swap(m.F(3, 1), m.F(3, 2));
  const SurfaceReport r = inspect_surface(m, "flip");
  EXPECT_FALSE(r.oriented);
  EXPECT_EQ(r.misoriented_edges, 3);
  EXPECT_NE(r.problems[0].find("inconsistent orientation"), std::string::npos);
}

TEST(SurfaceValidation, InsideOutIsReorientedNotRejected) {
  TriMesh m = test::sphere_surface(2);
  m.F.col(1).swap(m.F.col(2));
  SurfaceReport r;
  const TriMesh fixed = validated_surface(m, "inward", &r);
  EXPECT_TRUE(r.valid());
  EXPECT_FALSE(r.outward);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("inside out"), std::string::npos);
  EXPECT_GT(signed_volume(fixed), 0);
  EXPECT_EQ(fixed.V, m.V);  // vertex order kept
}

TEST(SurfaceValidation, DegenerateDuplicateAndNonFinite) {
  TriMesh m = test::box_surface();
  m.V.row(2) = m.V.row(0) * 0.5 + m.V.row(1) * 0.5;  // triangle 0 = (0, 2, 1) becomes a segment
  SurfaceReport r = inspect_surface(m, "flat");
  EXPECT_GE(r.degenerate_triangles, 1);
  EXPECT_FALSE(r.valid());
  EXPECT_NE(r.problems[0].find("degenerate"), std::string::npos);

  TriMesh d = test::box_surface();
  d.F.conservativeResize(13, 3);
  d.F.row(12) = d.F.row(0);
  r = inspect_surface(d, "dup");
  EXPECT_EQ(r.duplicate_triangles, 1);
  EXPECT_NE(r.problems[0].find("triangle 12"), std::string::npos) << r.problems[0];

  TriMesh n = test::box_surface();
  n.V(5, 2) = std::nan("");
  r = inspect_surface(n, "nan");
  EXPECT_FALSE(r.finite);
  EXPECT_NE(r.problems[0].find("vertex 5"), std::string::npos);
}

TEST(SurfaceValidation, SelfIntersectionIsReportedWithTheFirstPair) {
  TriMesh m = test::torus_surface(30, 12);
  // Push one vertex through the opposite side of the tube.
  m.V.row(0) = Eigen::RowVector3d(2.0 - 0.7 * 1.5, 0, 0);
  const SurfaceReport r = inspect_surface(m, "pierced");
  EXPECT_GT(r.self_intersections, 0);
  EXPECT_FALSE(r.valid());
  EXPECT_NE(r.problems.back().find("intersects"), std::string::npos);
  ValidationOptions fast;
  fast.self_intersections = false;
  EXPECT_EQ(inspect_surface(m, "pierced", fast).self_intersections, 0);
}

TEST(SurfaceValidation, ComponentsGetAGenusEach) {
  TriMesh a = test::sphere_surface(1), b = test::torus_surface(20, 10);
  b.V.col(0).array() += 10;
  TriMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  const SurfaceReport r = inspect_surface(m, "two");
  EXPECT_TRUE(r.valid());
  EXPECT_EQ(r.components, 2);
  EXPECT_EQ(r.genus, (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace polyhex
