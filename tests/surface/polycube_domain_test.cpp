#include "surface/polycube_domain.h"

#include <gtest/gtest.h>

#include <set>

#include "core/axis.h"
#include "core/error.h"
#include "examples/example_solids.h"
#include "support/test_support.h"
#include "surface/voxel_set.h"

namespace polyhex {
namespace {

double facet_area(const PolycubeDomain& d) {
  double a = 0;
  for (Eigen::Index f = 0; f < d.Q.rows(); ++f)
    a += (d.V.row(d.Q(f, 1)) - d.V.row(d.Q(f, 0))).norm() * (d.V.row(d.Q(f, 3)) - d.V.row(d.Q(f, 0))).norm();
  return a;
}

// Every facet is an axis-aligned rectangle whose normal (right-hand rule) is its axis label.
void expect_rectangles(const PolycubeDomain& d) {
  for (Eigen::Index f = 0; f < d.Q.rows(); ++f) {
    const Eigen::Vector3d p0 = d.V.row(d.Q(f, 0)), p1 = d.V.row(d.Q(f, 1)), p2 = d.V.row(d.Q(f, 2)), p3 = d.V.row(d.Q(f, 3));
    EXPECT_NEAR((p1 - p0).dot(p3 - p0), 0, 1e-12) << "facet " << f;
    EXPECT_LT((p0 + p2 - p1 - p3).norm(), 1e-12) << "facet " << f;
    const Eigen::Vector3d n = (p1 - p0).cross(p3 - p0).normalized();
    EXPECT_LT((n - label_normal(d.axis[f])).norm(), 1e-12) << "facet " << f;
  }
}

VoxelSet repaired(const TriMesh& surface, double cell) {
  VoxelSet v = voxelize(surface, cell);
  repair_topology(v);
  EXPECT_TRUE(is_well_composed(v));
  return v;
}

TEST(PolycubeDomain, BoxIsItsOwnPolycube) {
  const TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 1, 1));
  const VoxelSet v = repaired(box, 0.25);
  EXPECT_EQ(v.count(), 8 * 4 * 4);
  const PolycubeDomain d = polycube_domain(v);
  EXPECT_EQ(d.V.rows(), 8);
  EXPECT_EQ(d.Q.rows(), 6);
  EXPECT_EQ(d.E.rows(), 12);
  EXPECT_EQ(d.genus, 0);
  EXPECT_EQ(std::set<int>(d.axis.data(), d.axis.data() + 6).size(), 6u);
  expect_rectangles(d);
  EXPECT_NEAR(d.V.colwise().minCoeff().norm(), 0, 1e-12);
  EXPECT_NEAR((d.V.colwise().maxCoeff() - Eigen::RowVector3d(2, 1, 1)).norm(), 0, 1e-12);
}

TEST(PolycubeDomain, LShapeIsCutIntoConformingRectangles) {
  // An L-prism of cells: the top and bottom L faces each need one cut; the cut reaches a side.
  VoxelSet v = VoxelSet::uniform(Eigen::Vector3i(5, 5, 3));
  for (int i = 1; i <= 3; ++i) v.set(i, 1, 1, true);
  for (int j = 2; j <= 3; ++j) v.set(1, j, 1, true);
  ASSERT_TRUE(is_well_composed(v));
  const PolycubeDomain d = polycube_domain(v);
  EXPECT_EQ(d.genus, 0);
  expect_rectangles(d);
  // 12 corners of the L-prism; the reflex edge's two cuts on top and bottom reach two sides
  // each, and those cuts meet the other cap: 4 more.
  EXPECT_EQ(d.V.rows(), 16);
  EXPECT_NEAR(facet_area(d), static_cast<double>(voxel_boundary(v).Q.rows()), 1e-12);
  EXPECT_EQ(d.V.rows() - d.E.rows() + d.Q.rows(), 2);
}

TEST(PolycubeDomain, RepairRemovesEdgeContactsAndCavities) {
  VoxelSet v = VoxelSet::uniform(Eigen::Vector3i(6, 6, 6));
  v.set(1, 1, 1, true);
  v.set(2, 2, 1, true);  // touches the first along an edge only
  v.set(4, 4, 4, true);  // a second component
  EXPECT_FALSE(is_well_composed(v));
  const VoxelRepair r = repair_topology(v);
  EXPECT_TRUE(is_well_composed(v));
  EXPECT_EQ(r.components_removed, 2);  // before the bridge, (1,1,1) and (2,2,1) are apart too
  EXPECT_FALSE(v.at(4, 4, 4));

  VoxelSet hollow = VoxelSet::uniform(Eigen::Vector3i(7, 7, 7));
  for (int k = 1; k <= 5; ++k)
    for (int j = 1; j <= 5; ++j)
      for (int i = 1; i <= 5; ++i) hollow.set(i, j, k, !(i == 3 && j == 3 && k == 3));
  EXPECT_EQ(repair_topology(hollow).cavity_cells, 1);
  EXPECT_EQ(hollow.count(), 125);
}

TEST(PolycubeDomain, TwistedStaircasesAreTheFourCellChainsAlongThreeAxes) {
  int twisted = 0;
  for (int cfg = 0; cfg < 256; ++cfg) {
    if (!is_twisted(cfg)) continue;
    ++twisted;
    EXPECT_TRUE(is_twisted(~cfg & 255)) << cfg;  // the four cells out are one too
    std::vector<int> cells;
    for (int n = 0; n < 8; ++n)
      if (cfg >> n & 1) cells.push_back(n);
    ASSERT_EQ(cells.size(), 4u) << cfg;
    // Face neighbours differ in one bit: a chain has three such pairs, along three different axes.
    std::set<int> axes;
    int pairs = 0;
    for (size_t a = 0; a < cells.size(); ++a)
      for (size_t b = a + 1; b < cells.size(); ++b) {
        const int d = cells[a] ^ cells[b];
        if (__builtin_popcount(static_cast<unsigned>(d)) == 1) ++pairs, axes.insert(d);
      }
    EXPECT_EQ(pairs, 3) << cfg;
    EXPECT_EQ(axes.size(), 3u) << cfg;
  }
  EXPECT_EQ(twisted, 24);
  EXPECT_FALSE(is_twisted(-1));
  EXPECT_FALSE(is_twisted(256));
}

TEST(PolycubeDomain, RepairUntwistsATwistedStaircase) {
  // Kitten's 60-corner polycube had this around one corner: cells A, B = A + z, C = A + y and
  // D = C + x, a chain along z, y, x; its +y facet (over B's side) and -y facet (under D's side)
  // lie in one plane and touch only at the corner.
  VoxelSet v = VoxelSet::uniform(Eigen::Vector3i(5, 5, 5));
  v.set(1, 1, 1, true);
  v.set(1, 1, 2, true);
  v.set(1, 2, 1, true);
  v.set(2, 2, 1, true);
  ASSERT_EQ(twisted_blocks(v), 1);
  EXPECT_TRUE(is_well_composed(v));
  const VoxelRepair r = repair_topology(v);
  EXPECT_EQ(r.twisted_cells, 1);
  EXPECT_EQ(r.critical_cells, 0);
  EXPECT_EQ(v.count(), 5);
  EXPECT_TRUE(is_well_composed(v));
  EXPECT_EQ(twisted_blocks(v), 0);
  const PolycubeDomain d = polycube_domain(v);
  EXPECT_EQ(d.genus, 0);
  expect_rectangles(d);
}

TEST(PolycubeDomain, ExamplesKeepTheirGenus) {
  for (const auto& info : example_solids()) {
    SCOPED_TRACE(info.name);
    const TriMesh s = make_example(info.name, {48});
    const double cell = (s.V.colwise().maxCoeff() - s.V.colwise().minCoeff()).maxCoeff() / 24;
    const VoxelSet v = repaired(s, cell);
    EXPECT_EQ(quad_genus(voxel_boundary(v).Q), info.genus);
    const PolycubeDomain d = polycube_domain(v);
    EXPECT_EQ(d.genus, info.genus);
    expect_rectangles(d);
    EXPECT_NEAR(facet_area(d), voxel_boundary(v).Q.rows() * cell * cell, 1e-9);
    std::cout << info.name << ": " << v.count() << " cells, " << d.V.rows() << " corners, " << d.Q.rows() << " facets\n";
  }
}

}  // namespace
}  // namespace polyhex
