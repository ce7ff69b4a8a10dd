#pragma once
// Sparse Cholesky factorization that owns its factor: factorize once, solve many right-hand sides.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace polyhex {

class CholeskySolver {
 public:
  /// Factorizes the symmetric positive definite matrix A (CHOLMOD LLT, lower triangle read;
  /// supernodal from order 20,000, simplicial below). @throws SolverError if A is not square, empty, or not positive definite.
  explicit CholeskySolver(const Eigen::SparseMatrix<double>& A);
  ~CholeskySolver();
  CholeskySolver(CholeskySolver&&) noexcept;
  CholeskySolver& operator=(CholeskySolver&&) noexcept;

  /// Solves A X = B for n x k right-hand sides B, all k at once. @throws SolverError on size mismatch.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

  /// Solves A X = G in place for the three columns of G stored vertex after vertex in g (size
  /// 3 n: x, y, z of row i at 3i..3i+2), the layout of mesh optimizers' gradients.
  /// @throws SolverError if g.size() != 3 * size()
  void solve_interleaved(Eigen::VectorXd& g) const;

  /// solve_interleaved() for preconditioning, where an approximate solve will do: with a
  /// supernodal factor, in single precision (a copy of the factor in floats, made by the first
  /// call: half the bytes that a solve streams; relative residual on a 32^3 grid
  /// Laplacian: 2.6e-5), on two threads (two groups of subtrees of the elimination tree; the bits
  /// do not depend on the thread count), exact below the supernodal order.
  /// @throws SolverError if g.size() != 3 * size()
  void precondition_interleaved(Eigen::VectorXd& g) const;

  /// Order of A.
  Eigen::Index size() const;
  /// How many factorizations this process has performed (for tests that forbid factorizing twice).
  static long factorization_count();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace polyhex
