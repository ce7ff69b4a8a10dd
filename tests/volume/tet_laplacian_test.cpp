#include "volume/tet_laplacian.h"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <set>

#include "core/error.h"
#include "support/test_support.h"
#include "tet_grid.h"
#include "volume/tetrahedralize.h"

namespace polyhex {
namespace {

void expect_laplacian_invariants(const TetMesh& m) {
  const Eigen::SparseMatrix<double> K = tet_laplacian(m);
  ASSERT_EQ(K.rows(), m.V.rows());
  ASSERT_EQ(K.cols(), m.V.rows());
  const Eigen::MatrixXd D = Eigen::MatrixXd(K);
  const double scale = D.cwiseAbs().maxCoeff();
  EXPECT_LE((D - D.transpose()).cwiseAbs().maxCoeff(), 1e-15 * scale) << "symmetric";
  EXPECT_LE(D.rowwise().sum().cwiseAbs().maxCoeff(), 1e-12 * scale) << "rows sum to zero";
  EXPECT_GT(D.diagonal().minCoeff(), 0);

  // For a linear function u = a . x + b the P1 interpolant is exact: u^T K u = volume * |a|^2.
  const double volume = test::total_volume(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-2, 2);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::Vector3d a(U(rng), U(rng), U(rng));
    const double b = U(rng);
    const Eigen::VectorXd u = (m.V * a).array() + b;
    const double energy = u.dot(K * u);
    EXPECT_NEAR(energy, volume * a.squaredNorm(), 1e-10 * std::max(1.0, volume * a.squaredNorm()));
  }
}

TEST(TetLaplacian, SingleTetMatchesTheCotangentFormula) {
  // Corner tet of the unit cube: gradients -(1,1,1), e1, e2, e3 and volume 1/6.
  const TetMesh m = test::corner_tet();
  const Eigen::MatrixXd K = Eigen::MatrixXd(tet_laplacian(m));
  Eigen::Matrix4d expected;
  expected << 3, -1, -1, -1, -1, 1, 0, 0, -1, 0, 1, 0, -1, 0, 0, 1;
  EXPECT_LE((K - expected / 6).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(TetLaplacian, InvariantsOnAGridAndOnATetGenBall) {
  expect_laplacian_invariants(test::tet_grid(3, 0.5));
  TetMesh ball = tetrahedralize(test::sphere_surface(2));
  expect_laplacian_invariants(ball);
  // Away from the origin and anisotropic: the element matrices do not depend on position.
  ball.V = (ball.V * Eigen::Vector3d(3, 1, 0.5).asDiagonal()).rowwise() + Eigen::RowVector3d(10, -4, 2);
  expect_laplacian_invariants(ball);
}

TEST(TetLaplacian, RejectsBadTets) {
  TetMesh m = test::tet_grid(1);
  std::swap(m.T(0, 1), m.T(0, 2));
  EXPECT_THROW(tet_laplacian(m), InvalidInput);
  m = test::tet_grid(1);
  m.T(3, 2) = 99;
  EXPECT_THROW(tet_laplacian(m), InvalidInput);
  EXPECT_THROW(boundary_faces(m), InvalidInput);
}

TEST(TetLaplacian, BoundaryFacesAreOutwardAndEncloseTheVolume) {
  const int n = 3;
  const TetMesh m = test::tet_grid(n);
  const Eigen::MatrixX3i B = boundary_faces(m);
  EXPECT_EQ(B.rows(), 6 * 2 * n * n);
  // Outward faces enclose the tets' volume (divergence theorem) and point away from the center.
  const TriMesh surface{m.V, B};
  EXPECT_NEAR(signed_volume(surface), test::total_volume(m), 1e-12);
  const Eigen::RowVector3d center(1.5, 1.5, 1.5);
  for (Eigen::Index f = 0; f < B.rows(); ++f) {
    const Eigen::RowVector3d a = m.V.row(B(f, 0)), b = m.V.row(B(f, 1)), c = m.V.row(B(f, 2));
    const Eigen::RowVector3d normal = (b - a).cross(c - a);
    EXPECT_GT(normal.dot((a + b + c) / 3 - center), 0) << "face " << f;
  }
  // Boundary vertices: exactly those with a coordinate 0 or n.
  std::vector<int> expected;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        if (i == 0 || j == 0 || k == 0 || i == n || j == n || k == n) expected.push_back(test::grid_vertex(n, i, j, k));
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(boundary_vertices(m), expected);
}

TEST(TetLaplacian, TetGenBallBoundaryIsTheInputSurface) {
  const TriMesh sphere = test::sphere_surface(2);
  const TetMesh m = tetrahedralize(sphere);
  const Eigen::MatrixX3i B = boundary_faces(m);
  ASSERT_EQ(B.rows(), sphere.F.rows());
  auto canonical = [](Eigen::RowVector3i f) {  // rotation with the smallest index first, orientation kept
    while (f(0) > f(1) || f(0) > f(2)) f = Eigen::RowVector3i(f(1), f(2), f(0));
    return std::array<int, 3>{f(0), f(1), f(2)};
  };
  std::set<std::array<int, 3>> in, out;
  for (Eigen::Index f = 0; f < sphere.F.rows(); ++f) in.insert(canonical(sphere.F.row(f)));
  for (Eigen::Index f = 0; f < B.rows(); ++f) out.insert(canonical(B.row(f)));
  EXPECT_EQ(in, out);
  const std::vector<int> bv = boundary_vertices(m);
  ASSERT_EQ(bv.size(), static_cast<size_t>(sphere.V.rows()));
  for (size_t i = 0; i < bv.size(); ++i) EXPECT_EQ(bv[i], static_cast<int>(i));
}

}  // namespace
}  // namespace polyhex
