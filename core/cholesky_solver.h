#pragma once
// Sparse Cholesky factorization that owns its factor: factorize once, solve many right-hand sides.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace polyhex {

class CholeskySolver {
 public:
  /// Factorizes the symmetric positive definite matrix A (CHOLMOD supernodal LLT, lower triangle
  /// read). @throws SolverError if A is not square, empty, or not positive definite.
  explicit CholeskySolver(const Eigen::SparseMatrix<double>& A);
  ~CholeskySolver();
  CholeskySolver(CholeskySolver&&) noexcept;
  CholeskySolver& operator=(CholeskySolver&&) noexcept;

  /// Solves A X = B for n x k right-hand sides B, all k at once. @throws SolverError on size mismatch.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

  /// Order of A.
  Eigen::Index size() const;
  /// How many factorizations this process has performed (for tests that forbid factorizing twice).
  static long factorization_count();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace polyhex
