#include "surface/staircase_simplification.h"

#include <gtest/gtest.h>

#include <iostream>

#include "examples/example_solids.h"
#include "support/test_support.h"
#include "surface/polycube_domain.h"

namespace polyhex {
namespace {

// Cells of [lo, hi) set.
void fill(VoxelSet& v, const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) {
  for (int k = lo.z(); k < hi.z(); ++k)
    for (int j = lo.y(); j < hi.y(); ++j)
      for (int i = lo.x(); i < hi.x(); ++i) v.set(i, j, k, true);
}

// A staircase of `steps` steps, each one cell high and two deep, on a slab, in an empty margin.
VoxelSet staircase(int steps) {
  VoxelSet v = VoxelSet::uniform(Eigen::Vector3i(2 * steps + 4, 6, steps + 4));
  for (int s = 0; s < steps; ++s) fill(v, Eigen::Vector3i(2 + 2 * s, 2, 2), Eigen::Vector3i(2 * steps + 2, 4, 3 + s));
  return v;
}

TEST(StaircaseSimplification, GeometricCornersOfBoxesLAndStaircase) {
  VoxelSet box = VoxelSet::uniform(Eigen::Vector3i(6, 6, 6));
  fill(box, Eigen::Vector3i(1, 1, 1), Eigen::Vector3i(5, 4, 3));
  EXPECT_EQ(geometric_corners(box), 8);
  VoxelSet l = VoxelSet::uniform(Eigen::Vector3i(6, 6, 4));
  fill(l, Eigen::Vector3i(1, 1, 1), Eigen::Vector3i(5, 2, 3));
  fill(l, Eigen::Vector3i(1, 1, 1), Eigen::Vector3i(2, 5, 3));
  EXPECT_EQ(geometric_corners(l), 12);  // an L-shaped prism
  // A staircase of s steps in profile has 2 (2 s + 2) corners: its profile polygon, front and back.
  EXPECT_EQ(geometric_corners(staircase(4)), 2 * (2 * 4 + 2));
  // polycube_domain() has every geometric corner, and more where it cuts regions into rectangles.
  EXPECT_GE(polycube_domain(l).V.rows(), geometric_corners(l));
}

// The invariants of every result: well-composed, one component, no cavity, the genus, the outer
// layer empty; the corner count is that of the domain.
void expect_valid(const VoxelSet& v, int genus, const StaircaseResult& r) {
  EXPECT_TRUE(is_well_composed(v));
  VoxelSet copy = v;
  const VoxelRepair repair = repair_topology(copy);
  EXPECT_EQ(repair.components_removed, 0);
  EXPECT_EQ(repair.cavity_cells, 0);
  EXPECT_EQ(copy.inside, v.inside);
  EXPECT_EQ(quad_genus(voxel_boundary(v).Q), genus);
  for (int k = 0; k < v.dims.z(); ++k)
    for (int j = 0; j < v.dims.y(); ++j)
      for (int i = 0; i < v.dims.x(); ++i)
        if (i == 0 || j == 0 || k == 0 || i + 1 == v.dims.x() || j + 1 == v.dims.y() || k + 1 == v.dims.z()) {
          EXPECT_FALSE(v.at(i, j, k)) << i << " " << j << " " << k;
        }
  const PolycubeDomain d = polycube_domain(v);
  EXPECT_EQ(r.corners, d.V.rows());
  EXPECT_EQ(d.genus, genus);
}

TEST(StaircaseSimplification, AStaircaseFlattensIntoAWedgeOfFewCorners) {
  const VoxelSet reference = staircase(4);
  VoxelSet v = reference;
  const StaircaseResult r = simplify_staircases(v, reference, 0, {.corner_budget = 12});
  expect_valid(v, 0, r);
  EXPECT_LE(r.corners, 12);
  EXPECT_GT(r.moves, 0);
  // The closest profile of two levels to heights 1, 2, 3, 4 (segments of 2 x 2 cells) is 2, 2, 4, 4
  // or 1, 1, 3, 3: 8 cells changed. A greedy may take a little more, never the slab's 40.
  EXPECT_LE(r.mismatch, 16);
  long long diff = 0;
  for (size_t c = 0; c < v.inside.size(); ++c) diff += v.inside[c] != reference.inside[c];
  EXPECT_EQ(diff, r.mismatch);
}

// Rounded solids: the moves flatten staircases while the topology holds. They stop where no move
// removes a geometric corner, which can be above the budget (polycube_domain() adds corners where
// misaligned features make it cut regions; seed_polycube() removes lattice planes then).
TEST(StaircaseSimplification, VoxelizedSolidsKeepTheirGenusAndLoseCorners) {
  const std::tuple<const char*, int, int> solids[] = {{"sphere", 0, 8}, {"torus", 1, 40}, {"bracket", 2, 80}};
  for (const auto& [name, genus, budget] : solids) {
    SCOPED_TRACE(name);
    VoxelSet v = voxelize(make_example(name, {48}), 0.08);
    repair_topology(v);
    ASSERT_EQ(quad_genus(voxel_boundary(v).Q), genus);
    const VoxelSet reference = v;
    const int before = static_cast<int>(polycube_domain(v).V.rows());
    ASSERT_GT(before, budget);
    const StaircaseResult r = simplify_staircases(v, reference, genus, {.corner_budget = budget});
    expect_valid(v, genus, r);
    EXPECT_GT(r.moves, 0);
    EXPECT_LT(geometric_corners(v), geometric_corners(reference) / 2);
    EXPECT_LT(r.corners, before);
    EXPECT_LT(r.mismatch, reference.count() / 2);  // a simplification, not a new shape
    std::cout << name << ": corners " << before << " -> " << r.corners << " (geometric " << geometric_corners(reference)
              << " -> " << geometric_corners(v) << ") in " << r.moves << " moves, mismatch " << r.mismatch << " of "
              << reference.count() << " cells\n";
  }
}


// A staircase of 4 steps on a slab with a leg, a column of one cell, 5 cells long, under it:
// flattening the steps costs cells next to the set, cutting off the leg cells up to 5 cells from
// it. Counted cell for cell (distance_power 0) the leg goes first (5 cells for its 8 corners);
// counted by distance squared, steps go and the leg stays whole.
TEST(StaircaseSimplification, DistanceWeightedMovesKeepALegAndFlattenTheSteps) {
  constexpr int kLeg = 5;
  VoxelSet reference = VoxelSet::uniform(Eigen::Vector3i(12, 6, 8 + kLeg));
  for (int s = 0; s < 4; ++s) fill(reference, Eigen::Vector3i(2 + 2 * s, 2, 2 + kLeg), Eigen::Vector3i(10, 4, 3 + kLeg + s));
  fill(reference, Eigen::Vector3i(3, 2, 2), Eigen::Vector3i(4, 3, 2 + kLeg));
  auto leg_kept = [&](const VoxelSet& v) {
    for (int k = 2; k < 2 + kLeg; ++k)
      if (!v.at(3, 2, k)) return false;
    return true;
  };
  const int before = static_cast<int>(polycube_domain(reference).V.rows());
  for (double power : {0.0, 2.0}) {
    SCOPED_TRACE(power);
    VoxelSet v = reference;
    const StaircaseResult r = simplify_staircases(v, reference, 0, {.corner_budget = before - 8, .distance_power = power});
    expect_valid(v, 0, r);
    EXPECT_LE(r.corners, before - 8);
    // Measured: power 0 cuts the leg in one move (64 -> 38 corners, 5 cells), power 2 flattens two
    // steps (64 -> 48 corners, 4 cells).
    EXPECT_EQ(leg_kept(v), power > 0);
    if (power > 0) {
      EXPECT_LE(r.mismatch, 8);
      for (int k = 0; k < 2 + kLeg; ++k) EXPECT_EQ(v.at(3, 2, k), reference.at(3, 2, k)) << k;
    }
  }
}

}  // namespace
}  // namespace polyhex
