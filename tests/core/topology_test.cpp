#include "core/topology.h"

#include <gtest/gtest.h>

#include "support/test_support.h"

namespace polyhex {
namespace {

TriMesh two_boxes() {
  TriMesh a = test::box_surface(), b = test::box_surface(Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(4, 1, 1));
  TriMesh m;
  m.V.resize(16, 3);
  m.V << a.V, b.V;
  m.F.resize(24, 3);
  m.F << a.F, (b.F.array() + 8).matrix();
  return m;
}

TEST(Topology, BoxEdgesAreManifoldAndConsistent) {
  const TriMesh box = test::box_surface();
  const EdgeTopology e = edge_topology(box.F);
  ASSERT_EQ(e.E.rows(), 18);
  for (Eigen::Index i = 0; i < e.E.rows(); ++i) {
    EXPECT_LT(e.E(i, 0), e.E(i, 1));
    EXPECT_EQ(e.face_count[i], 2);
    EXPECT_EQ(e.forward_count[i], 1);
  }
}

TEST(Topology, EulerCharacteristicGivesGenus) {
  const TriMesh sphere = test::sphere_surface(2);
  const auto es = edge_topology(sphere.F);
  const auto cs = face_components(sphere.F, static_cast<int>(sphere.V.rows()));
  EXPECT_EQ(cs.count, 1);
  EXPECT_EQ(euler_characteristics(sphere.F, es, cs), std::vector<int>{2});
  const TriMesh torus = test::torus_surface(24, 12);
  const auto et = edge_topology(torus.F);
  const auto ct = face_components(torus.F, static_cast<int>(torus.V.rows()));
  EXPECT_EQ(euler_characteristics(torus.F, et, ct), std::vector<int>{0});
}

TEST(Topology, ComponentsAreCountedSeparately) {
  const TriMesh m = two_boxes();
  const auto c = face_components(m.F, 16);
  EXPECT_EQ(c.count, 2);
  EXPECT_EQ(c.face_component[0], 0);
  EXPECT_EQ(c.face_component[23], 1);
  EXPECT_EQ(euler_characteristics(m.F, edge_topology(m.F), c), (std::vector<int>{2, 2}));
}

TEST(Topology, PinchedVertexIsNonManifold) {
  // Two boxes sharing one corner vertex (index 7 of the first is the 0 of the second).
  TriMesh m = two_boxes();
  m.V.block(8, 0, 8, 3).rowwise() -= Eigen::RowVector3d(2, -1, -1);  // second box starts at (1,1,1)
  for (Eigen::Index f = 12; f < 24; ++f)
    for (int k = 0; k < 3; ++k)
      if (m.F(f, k) == 8) m.F(f, k) = 7;
  EXPECT_EQ(non_manifold_vertices(m.F), std::vector<int>{7});
  EXPECT_TRUE(non_manifold_vertices(test::box_surface().F).empty());
}

}  // namespace
}  // namespace polyhex
