#include "hexmesh/hex_optimization.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "hexmesh/hex_quality.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

// Grid vertex (i, j, k) of test::hex_grid(n).
int vertex(int n, int i, int j, int k) { return i + (n + 1) * (j + (n + 1) * k); }

std::vector<VertexRole> boundary_fixed(int n) {
  std::vector<VertexRole> roles(static_cast<size_t>((n + 1) * (n + 1) * (n + 1)), VertexRole::Fixed);
  for (int k = 1; k < n; ++k)
    for (int j = 1; j < n; ++j)
      for (int i = 1; i < n; ++i) roles[static_cast<size_t>(vertex(n, i, j, k))] = VertexRole::Free;
  return roles;
}

TEST(UntangleHexes, PerfectGridStaysPerfect) {
  HexMesh grid = test::hex_grid(4);
  const HexMesh before = grid;
  const HexUntangling u = untangle_hexes(grid, boundary_fixed(4));
  EXPECT_EQ(u.inverted_before, 0);
  EXPECT_EQ(u.inverted_after, 0);
  EXPECT_LE((grid.V - before.V).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_GE(scaled_jacobians(grid).minCoeff(), 1 - 1e-9);
}

TEST(UntangleHexes, FoldedInteriorIsUntangledWithTheBoundaryFixed) {
  const int n = 4;
  HexMesh grid = test::hex_grid(n);
  // Push two interior vertices through their neighbours: their hexes invert.
  grid.V.row(vertex(n, 2, 2, 2)) << 3.6, 2.3, 1.8;
  grid.V.row(vertex(n, 1, 2, 1)) << 2.4, 0.4, 2.9;
  ASSERT_LT(scaled_jacobians(grid).minCoeff(), 0);
  const HexMesh before = grid;
  const std::vector<VertexRole> roles = boundary_fixed(n);
  const HexUntangling u = untangle_hexes(grid, roles);
  EXPECT_GT(u.inverted_before, 0);
  EXPECT_EQ(u.inverted_after, 0);
  EXPECT_GT(scaled_jacobians(grid).minCoeff(), 0.5);
  for (size_t v = 0; v < roles.size(); ++v) {
    if (roles[v] == VertexRole::Free) continue;
    ASSERT_TRUE(grid.V.row(static_cast<Eigen::Index>(v)) == before.V.row(static_cast<Eigen::Index>(v))) << "vertex " << v;
  }
}

TEST(UntangleHexes, RejectsRolesOfTheWrongSize) {
  HexMesh grid = test::hex_grid(2);
  EXPECT_THROW(untangle_hexes(grid, std::vector<VertexRole>(3, VertexRole::Free)), InvalidInput);
}

}  // namespace
}  // namespace polyhex
