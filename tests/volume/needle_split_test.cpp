#include "volume/needle_split.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>

#include "volume/tet_laplacian.h"

namespace polyhex {
namespace {

double relative_volume(const TetMesh& m, Eigen::Index t) {
  double longest = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) longest = std::max(longest, (m.V.row(m.T(t, i)) - m.V.row(m.T(t, j))).norm());
  return tet_signed_volume(m.V.row(m.T(t, 0)), m.V.row(m.T(t, 1)), m.V.row(m.T(t, 2)), m.V.row(m.T(t, 3))) /
         std::pow(longest, 3);
}

double total_volume(const TetMesh& m) {
  double sum = 0;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    sum += tet_signed_volume(m.V.row(m.T(t, 0)), m.V.row(m.T(t, 1)), m.V.row(m.T(t, 2)), m.V.row(m.T(t, 3)));
  return sum;
}

std::set<std::array<int, 3>> sorted_faces(const Eigen::MatrixX3i& F) {
  std::set<std::array<int, 3>> s;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    std::array<int, 3> a{F(f, 0), F(f, 1), F(f, 2)};
    std::sort(a.begin(), a.end());
    s.insert(a);
  }
  return s;
}

// A bipyramid of 4 tets around the edge uv (u = 0, v = 1, ring a0..a3 = 2..5), the first tet split
// 1-4 at a vertex w = 6 a distance 1e-12 off the middle of uv: the two tets of that split that keep
// u and v have the needle face (u, v, w), as TetGen leaves them on a run of collinear surface
// vertices.
TetMesh bipyramid_with_needle() {
  TetMesh m;
  m.V.resize(7, 3);
  m.V << 0, 0, 0, 2, 0, 0, 1, 1, 0, 1, 0, 1, 1, -1, 0, 1, 0, -1, 1, 1e-12, 1e-12;
  m.T.resize(7, 4);
  // Ring tets (u, v, a_i, a_i+1) are positive for this ring order; the first one split at w.
  m.T << 6, 1, 2, 3,  //
      0, 6, 2, 3,     //
      0, 1, 6, 3,     //
      0, 1, 2, 6,     //
      0, 1, 3, 4,     //
      0, 1, 4, 5,     //
      0, 1, 5, 2;
  return m;
}

TEST(NeedleSplit, TheLongEdgeOfANeedleIsSplitAtItsMiddleVertexLeavingNoFlatTet) {
  TetMesh m = bipyramid_with_needle();
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) ASSERT_GT(relative_volume(m, t), 0) << "tet " << t;
  ASSERT_LT(relative_volume(m, 2), 1e-11);  // the needle tets are slivers
  const double volume = total_volume(m);
  const auto boundary = sorted_faces(boundary_faces(m));
  const NeedleSplit r = split_needle_edges(m);
  EXPECT_EQ(r.edges, 1);
  EXPECT_EQ(r.removed_tets, 2);
  EXPECT_EQ(r.left, 0);
  EXPECT_EQ(m.V.rows(), 7);                // no vertex added
  EXPECT_EQ(m.T.rows(), 7 - 2 - 3 + 2 * 3);  // the 3 other ring tets in two each
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) EXPECT_GT(relative_volume(m, t), 0.01) << "tet " << t;
  EXPECT_NEAR(total_volume(m), volume, 1e-14);
  EXPECT_EQ(sorted_faces(boundary_faces(m)), boundary);  // the same boundary
  // Conforming: every face in one tet (boundary) or two.
  std::map<std::array<int, 3>, int> uses;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> f{};
      for (int j = 0, k = 0; j < 4; ++j)
        if (j != skip) f[static_cast<size_t>(k++)] = m.T(t, j);
      std::sort(f.begin(), f.end());
      ++uses[f];
    }
  for (const auto& [f, n] : uses) EXPECT_EQ(n, boundary.count(f) ? 1 : 2);
  // The two untouched tets of the 1-4 split come first and are their own parents; the halves
  // come from the ring tets 4, 5, 6.
  ASSERT_EQ(r.parent.size(), static_cast<size_t>(m.T.rows()));
  EXPECT_EQ(r.parent[0], 0);
  EXPECT_EQ(r.parent[1], 1);
  for (size_t t = 2; t < r.parent.size(); ++t) EXPECT_GE(r.parent[t], 4);
  EXPECT_NO_THROW(tet_laplacian(m));
}

TEST(NeedleSplit, AMeshWithoutNeedlesIsUnchanged) {
  TetMesh m = bipyramid_with_needle();
  m.V.row(6) << 1, 0.3, 0.3;  // w well inside the first ring tet
  const Eigen::MatrixX4i before = m.T;
  const NeedleSplit r = split_needle_edges(m);
  EXPECT_EQ(r.edges, 0);
  EXPECT_EQ(r.left, 0);
  EXPECT_EQ(m.T, before);
}

}  // namespace
}  // namespace polyhex
