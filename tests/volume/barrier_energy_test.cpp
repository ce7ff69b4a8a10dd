#include "volume/barrier_energy.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "tet_grid.h"
#include "volume/untangle.h"

namespace polyhex {
namespace {

// Random references (shears and stretches of the unit tet corner) and weights, packed.
BarrierReference random_reference(Eigen::Index tets, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.4, 0.4), w(0.2, 2.0);
  BarrierReference ref;
  for (Eigen::Index t = 0; t < tets; ++t) {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    for (int i = 0; i < 9; ++i) R.data()[i] += u(rng);
    ref.Rinv.push_back(R.inverse());
    ref.weight.push_back(w(rng));
  }
  ref.pack();
  return ref;
}

// Grid vertices moved by up to 0.6 of a cell: some tets inverted, some flat, most positive.
Eigen::MatrixX3d jittered(const TetMesh& m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  Eigen::MatrixX3d X = m.V;
  for (Eigen::Index v = 0; v < X.rows(); ++v)
    for (int c = 0; c < 3; ++c) X(v, c) += u(rng);
  return X;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The lanes evaluate four tets at once; each tet alone goes through the one-tet path. Summed in
// the same order (one block below 4,096 tets), the two must agree to the bit: energy, gradient,
// least det J and the count of inverted tets, with tets before and after the four-by-four part.
TEST(BarrierEnergy, FourTetsAtOnceAreEachTetAloneToTheBit) {
  const TetMesh grid = test::tet_grid(6);  // 1,296 tets
  const Eigen::Index n = grid.T.rows() - 3;  // not a multiple of 4
  const Eigen::MatrixX4i T = grid.T.topRows(n);
  const BarrierReference ref = random_reference(n, 5);
  const Eigen::MatrixX3d X = jittered(grid, 7);
  for (double eps : {0.3, 1e-3, 1e-10}) {
    Eigen::MatrixX3d grad;
    double min_det = 0;
    int inverted = 0;
    const double E = barrier_energy(T, ref, X, eps, 0.5, &grad, &min_det, &inverted);
    double sum = 0, least = std::numeric_limits<double>::infinity();
    int count = 0;
    Eigen::MatrixX3d sum_grad = Eigen::MatrixX3d::Zero(X.rows(), 3);
    for (Eigen::Index t = 0; t < n; ++t) {
      BarrierReference one;
      one.Rinv = {ref.Rinv[static_cast<size_t>(t)]};
      one.weight = {ref.weight[static_cast<size_t>(t)]};
      one.pack();
      Eigen::MatrixX3d g;
      double d = 0;
      int c = 0;
      sum += barrier_energy(T.row(t), one, X, eps, 0.5, &g, &d, &c);
      sum_grad += g;
      least = std::min(least, d);
      count += c;
    }
    EXPECT_TRUE(same_bits(E, sum)) << "eps " << eps << ": " << E << " against " << sum;
    EXPECT_TRUE(same_bits(min_det, least)) << "eps " << eps;
    EXPECT_EQ(inverted, count);
    EXPECT_GT(inverted, 0);
    EXPECT_LT(inverted, n);
    for (Eigen::Index v = 0; v < X.rows(); ++v)
      for (int c = 0; c < 3; ++c)
        ASSERT_TRUE(same_bits(grad(v, c), sum_grad(v, c))) << "eps " << eps << ", vertex " << v << ": " << grad(v, c)
                                                           << " against " << sum_grad(v, c);
  }
}

// barrier_energy() keeps its buffers from one call to the next on a thread: a call made after
// calls on other meshes (fewer vertices, more, with and without the gradient) gives the bits of
// the same call made first, over four blocks and their gradients summed.
TEST(BarrierEnergy, ACallAfterOthersGivesTheBitsOfTheFirst) {
  const TetMesh big = test::tet_grid(12);  // 10,368 tets: four blocks
  const TetMesh small = test::tet_grid(3);
  const BarrierReference big_ref = random_reference(big.T.rows(), 17), small_ref = random_reference(small.T.rows(), 19);
  const Eigen::MatrixX3d X = jittered(big, 23), Y = jittered(small, 29);
  Eigen::MatrixX3d first, again, other;
  double first_det = 0, again_det = 0, other_det = 0;
  int first_count = 0, again_count = 0;
  const double E = barrier_energy(big.T, big_ref, X, 1e-3, 0.5, &first, &first_det, &first_count);
  barrier_energy(small.T, small_ref, Y, 1e-3, 0.5, &other, &other_det);
  barrier_energy(big.T, big_ref, X, 0.2, 0.5, nullptr, &other_det);
  barrier_energy(small.T, small_ref, Y, 0.2, 0.5, &other, &other_det);
  const double E_again = barrier_energy(big.T, big_ref, X, 1e-3, 0.5, &again, &again_det, &again_count);
  EXPECT_TRUE(same_bits(E, E_again)) << E << " against " << E_again;
  EXPECT_TRUE(same_bits(first_det, again_det));
  EXPECT_EQ(first_count, again_count);
  EXPECT_GT(first_count, 0);
  ASSERT_EQ(again.rows(), X.rows());
  for (Eigen::Index v = 0; v < X.rows(); ++v)
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(same_bits(first(v, c), again(v, c))) << "vertex " << v;
  EXPECT_GT(first.norm(), 0);
}

// The energy is the formula of untangle.h, computed here term by term with Eigen's determinant
// and std::pow for chi^(-2/3).
TEST(BarrierEnergy, IsTheTermsOfTheFormula) {
  const TetMesh grid = test::tet_grid(4);
  const BarrierReference ref = random_reference(grid.T.rows(), 11);
  const Eigen::MatrixX3d X = jittered(grid, 13);
  const double eps = 0.05, lambda = 0.5;
  double expected = 0;
  for (Eigen::Index t = 0; t < grid.T.rows(); ++t) {
    Eigen::Matrix3d E;
    for (int k = 0; k < 3; ++k) E.col(k) = (X.row(grid.T(t, k + 1)) - X.row(grid.T(t, 0))).transpose();
    const Eigen::Matrix3d J = E * ref.Rinv[static_cast<size_t>(t)];
    const double D = J.determinant(), chi = untangle_chi(D, eps);
    expected += ref.weight[static_cast<size_t>(t)] * (J.squaredNorm() / std::pow(chi, 2.0 / 3.0) + lambda * (D * D + 1) / chi);
  }
  const double E = barrier_energy(grid.T, ref, X, eps, lambda, nullptr, nullptr);
  EXPECT_NEAR(E, expected, 1e-11 * std::abs(expected));
}

// Within one unit in the last place of std::cbrt over 600 decades and of k on the cubes k^3 (not
// always k itself, as glibc's cbrt), and std::cbrt itself for zero, subnormals, infinity and
// negative numbers.
TEST(BarrierEnergy, CubeRootIsWithinOneUlpOfTheLibrary) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> decade(-300, 300);
  for (int i = 0; i < 200000; ++i) {
    const double x = std::pow(10.0, decade(rng)), ref = std::cbrt(x), got = barrier_cube_root(x);
    ASSERT_LE(std::abs(got - ref), std::nextafter(ref, INFINITY) - ref) << x;
  }
  for (int k = 1; k <= 100; ++k)
    EXPECT_LE(std::abs(barrier_cube_root(static_cast<double>(k) * k * k) - k), std::nextafter(k, INFINITY) - k) << k;
  for (double x : {0.0, 1e-310, std::numeric_limits<double>::infinity(), -8.0})
    EXPECT_TRUE(same_bits(barrier_cube_root(x), std::cbrt(x))) << x;
}

}  // namespace
}  // namespace polyhex
