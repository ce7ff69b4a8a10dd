#include "cholesky_solver.h"

#include <Eigen/CholmodSupport>
#include <atomic>

#include "error.h"

// OpenBLAS's own thread count (weak: absent with another BLAS, then nothing is set).
extern "C" void openblas_set_num_threads(int) __attribute__((weak));

namespace polyhex {
namespace {
std::atomic<long> g_factorizations{0};

// CHOLMOD's supernodal factorization and solves call BLAS on each supernode. OpenBLAS splits
// those calls over as many threads as the machine has cores, which makes the bits of a solve
// depend on the machine (bunny's hex run at 25,000 cells: its first hex untangling left 288
// inverted corners with OpenBLAS on 2 threads, 275 on 1, and the hexes differed by up to 1.4% of
// the diagonal), and its idle threads spin: that run spent 42 s in the kernel with 2 threads, 3.7 s
// with one, in the same wall time (92 / 90 s). The pipeline's parallelism is its own (core/parallel).
void single_threaded_blas() {
  static const bool done = [] {
    if (openblas_set_num_threads) openblas_set_num_threads(1);
    return true;
  }();
  (void)done;
}
}  // namespace

// Below this order the simplicial factorization: the supernodes of small (surface patch) systems
// are small, and BLAS calls on them cost more than they save (measured while OpenBLAS still ran
// on all cores).
constexpr Eigen::Index kSupernodalFrom = 20000;

struct CholeskySolver::Impl {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> supernodal;
  Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>> simplicial;
  Eigen::Index n = 0;
  bool use_supernodal() const { return n >= kSupernodalFrom; }
  Eigen::ComputationInfo info() const { return use_supernodal() ? supernodal.info() : simplicial.info(); }
};

CholeskySolver::CholeskySolver(const Eigen::SparseMatrix<double>& A) : impl_(std::make_unique<Impl>()) {
  if (A.rows() != A.cols() || A.rows() == 0)
    throw SolverError("Cholesky: matrix must be square and non-empty, got " + std::to_string(A.rows()) + " x " +
                      std::to_string(A.cols()));
  impl_->n = A.rows();
  single_threaded_blas();
  if (impl_->use_supernodal()) impl_->supernodal.compute(A);
  else impl_->simplicial.compute(A);
  ++g_factorizations;
  if (impl_->info() != Eigen::Success)
    throw SolverError("Cholesky: factorization of a " + std::to_string(A.rows()) +
                      " x " + std::to_string(A.rows()) + " matrix failed (not positive definite)");
}

CholeskySolver::~CholeskySolver() = default;
CholeskySolver::CholeskySolver(CholeskySolver&&) noexcept = default;
CholeskySolver& CholeskySolver::operator=(CholeskySolver&&) noexcept = default;

Eigen::MatrixXd CholeskySolver::solve(const Eigen::MatrixXd& B) const {
  if (B.rows() != impl_->n)
    throw SolverError("Cholesky: right-hand side has " + std::to_string(B.rows()) + " rows, matrix order is " +
                      std::to_string(impl_->n));
  Eigen::MatrixXd X = impl_->use_supernodal() ? Eigen::MatrixXd(impl_->supernodal.solve(B))
                                               : Eigen::MatrixXd(impl_->simplicial.solve(B));
  if (impl_->info() != Eigen::Success) throw SolverError("Cholesky: solve failed");
  return X;
}

Eigen::Index CholeskySolver::size() const { return impl_->n; }

long CholeskySolver::factorization_count() { return g_factorizations.load(); }

void CholeskySolver::solve_interleaved(Eigen::VectorXd& g) const {
  if (g.size() != 3 * size())
    throw SolverError("Cholesky: " + std::to_string(g.size()) + " interleaved values for order " + std::to_string(size()));
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  Eigen::Map<Rows> G(g.data(), size(), 3);
  G = solve(G);
}

}  // namespace polyhex
