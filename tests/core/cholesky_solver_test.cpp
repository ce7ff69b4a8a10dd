#include "core/cholesky_solver.h"

#include <gtest/gtest.h>

#include <Eigen/SparseCore>

#include "core/error.h"

// OpenBLAS's thread count, when OpenBLAS is the BLAS (weak: null otherwise).
extern "C" int openblas_get_num_threads() __attribute__((weak));

namespace polyhex {
namespace {

// 2D grid Laplacian plus a small diagonal shift: SPD, sparse, n = k^2.
Eigen::SparseMatrix<double> grid_laplacian(int k) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [k](int i, int j) { return i * k + j; };
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      t.emplace_back(id(i, j), id(i, j), 4.01);
      if (i + 1 < k) t.emplace_back(id(i, j), id(i + 1, j), -1), t.emplace_back(id(i + 1, j), id(i, j), -1);
      if (j + 1 < k) t.emplace_back(id(i, j), id(i, j + 1), -1), t.emplace_back(id(i, j + 1), id(i, j), -1);
    }
  Eigen::SparseMatrix<double> A(k * k, k * k);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// 3D grid Laplacian (7 points) plus a small diagonal shift, n = k^3: its supernodes range from
// one column to the separators of k^2 columns.
Eigen::SparseMatrix<double> grid_laplacian_3d(int k) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [k](int i, int j, int l) { return (i * k + j) * k + l; };
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j)
      for (int l = 0; l < k; ++l) {
        const int a = id(i, j, l);
        t.emplace_back(a, a, 6.01);
        for (const int b : {i + 1 < k ? id(i + 1, j, l) : -1, j + 1 < k ? id(i, j + 1, l) : -1, l + 1 < k ? id(i, j, l + 1) : -1})
          if (b >= 0) t.emplace_back(a, b, -1), t.emplace_back(b, a, -1);
      }
  Eigen::SparseMatrix<double> A(k * k * k, k * k * k);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

TEST(CholeskySolver, SolvesSeveralRightHandSidesWithOneFactorization) {
  const auto A = grid_laplacian(60);
  const long before = CholeskySolver::factorization_count();
  const CholeskySolver solver(A);
  Eigen::MatrixXd X = Eigen::MatrixXd::Random(A.rows(), 3);
  const Eigen::MatrixXd B = A * X;
  const Eigen::MatrixXd Y = solver.solve(B);
  const Eigen::MatrixXd Y2 = solver.solve(B.col(1));
  EXPECT_EQ(CholeskySolver::factorization_count(), before + 1);
  EXPECT_LT((Y - X).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((Y2 - X.col(1)).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(solver.size(), A.rows());
}

TEST(CholeskySolver, InterleavedSolveMatchesTheColumnSolve) {
  const auto A = grid_laplacian(20);
  const CholeskySolver solver(A);
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(A.rows(), 3);
  const Eigen::MatrixXd B = A * X;
  Eigen::VectorXd g(3 * A.rows());  // x, y, z of row i at 3i..3i+2
  for (Eigen::Index i = 0; i < A.rows(); ++i) g.segment<3>(3 * i) = B.row(i).transpose();
  solver.solve_interleaved(g);
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    ASSERT_LT((g.segment<3>(3 * i) - X.row(i).transpose()).cwiseAbs().maxCoeff(), 1e-10) << "row " << i;
  Eigen::VectorXd wrong(3 * A.rows() - 1);
  EXPECT_THROW(solver.solve_interleaved(wrong), SolverError);
}

// The preconditioner's solve: in single precision from the supernodal order on (a residual of
// float round-off, no second factorization), the exact solve below it.
TEST(CholeskySolver, PreconditioningSolvesInSinglePrecisionFromTheSupernodalOrder) {
  // 400, 22,500 and 21,952 unknowns (the last on two threads, in two groups of subtrees of the
  // elimination tree)
  for (int k : {20, 150, 28}) {
    const auto A = k == 28 ? grid_laplacian_3d(k) : grid_laplacian(k);
    const CholeskySolver solver(A);
    const long factorized = CholeskySolver::factorization_count();
    const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
    Eigen::VectorXd g(3 * A.rows()), exact;
    for (Eigen::Index i = 0; i < A.rows(); ++i) g.segment<3>(3 * i) = B.row(i).transpose();
    exact = g;
    solver.solve_interleaved(exact);
    Eigen::VectorXd first;
    for (int call = 0; call < 2; ++call) {  // the first call makes the copy, the second uses it
      Eigen::VectorXd x = g;
      solver.precondition_interleaved(x);
      if (call == 0) first = x;
      else EXPECT_TRUE(x == first) << "the same bits on every call, whatever the threads do";
      Eigen::MatrixXd X(A.rows(), 3);
      for (Eigen::Index i = 0; i < A.rows(); ++i) X.row(i) = x.segment<3>(3 * i).transpose();
      const double residual = (A * X - B).norm() / B.norm();
      if (k == 20) {
        EXPECT_TRUE(x == exact) << "below the supernodal order the solve is the exact one";
      } else {
        EXPECT_GT(residual, 1e-9) << "single precision";
        EXPECT_LT(residual, 1e-5);
        EXPECT_LT((x - exact).cwiseAbs().maxCoeff(), 1e-4 * exact.cwiseAbs().maxCoeff());
      }
    }
    EXPECT_EQ(CholeskySolver::factorization_count(), factorized);
    Eigen::VectorXd wrong(3 * A.rows() + 3);
    EXPECT_THROW(solver.precondition_interleaved(wrong), SolverError);
  }
}

TEST(CholeskySolver, BlasRunsOnOneThreadOnceAFactorizationRan) {
  // A supernodal factorization (order >= 20,000) of which the bits would otherwise depend on the
  // machine's core count.
  const auto A = grid_laplacian(150);
  const CholeskySolver solver(A);
  if (!openblas_get_num_threads) GTEST_SKIP() << "the BLAS is not OpenBLAS";
  EXPECT_EQ(openblas_get_num_threads(), 1);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
  EXPECT_LT((A * solver.solve(B) - B).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(CholeskySolver, RejectsIndefiniteAndMismatchedInput) {
  Eigen::SparseMatrix<double> A(2, 2);
  A.insert(0, 0) = 1;
  A.insert(1, 1) = -1;
  EXPECT_THROW(CholeskySolver{A}, SolverError);
  EXPECT_THROW(CholeskySolver{Eigen::SparseMatrix<double>(2, 3)}, SolverError);
  const CholeskySolver ok(grid_laplacian(3));
  EXPECT_THROW(ok.solve(Eigen::MatrixXd::Ones(4, 1)), SolverError);
}

}  // namespace
}  // namespace polyhex
