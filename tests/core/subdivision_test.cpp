#include "core/subdivision.h"

#include <gtest/gtest.h>

#include "core/topology.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

// The refined surface is the same closed, oriented surface: the input vertices first and unmoved,
// every edge used once each way, the Euler characteristic, volume and area kept, each new vertex
// the midpoint of an input edge.
void expect_same_surface(const TriMesh& in, const TriMesh& out) {
  ASSERT_EQ(out.F.rows(), 4 * in.F.rows());
  const EdgeTopology input_edges = edge_topology(in.F), edges = edge_topology(out.F);
  ASSERT_EQ(out.V.rows(), in.V.rows() + input_edges.E.rows());
  EXPECT_EQ(out.V.topRows(in.V.rows()), in.V);
  for (Eigen::Index e = 0; e < edges.E.rows(); ++e) {
    ASSERT_EQ(edges.face_count[e], 2);
    ASSERT_EQ(edges.forward_count[e], 1);
  }
  const Components in_parts = face_components(in.F, static_cast<int>(in.V.rows())),
                   out_parts = face_components(out.F, static_cast<int>(out.V.rows()));
  EXPECT_EQ(euler_characteristics(out.F, edges, out_parts), euler_characteristics(in.F, input_edges, in_parts));
  EXPECT_NEAR(signed_volume(out), signed_volume(in), 1e-12 * std::abs(signed_volume(in)));
  EXPECT_NEAR(surface_area(out), surface_area(in), 1e-12 * surface_area(in));
  for (Eigen::Index e = 0; e < input_edges.E.rows(); ++e) {
    const Eigen::RowVector3d m = 0.5 * (in.V.row(input_edges.E(e, 0)) + in.V.row(input_edges.E(e, 1)));
    bool found = false;
    for (Eigen::Index v = in.V.rows(); v < out.V.rows() && !found; ++v) found = out.V.row(v) == m;
    EXPECT_TRUE(found) << "no vertex at the midpoint of edge " << e;
  }
}

TEST(MidpointSubdivision, BoxKeepsItsSurface) {
  const TriMesh box = test::box_surface(Eigen::Vector3d(-1, 0, 2), Eigen::Vector3d(1, 3, 3));
  expect_same_surface(box, midpoint_subdivision(box));
  const TriMesh twice = midpoint_subdivision(midpoint_subdivision(box));
  EXPECT_EQ(twice.F.rows(), 16 * box.F.rows());
  EXPECT_NEAR(signed_volume(twice), 6.0, 1e-12);
}

TEST(MidpointSubdivision, TorusKeepsItsSurfaceAndGenus) {
  const TriMesh torus = test::torus_surface(12, 8);
  expect_same_surface(torus, midpoint_subdivision(torus));
}

}  // namespace
}  // namespace polyhex
