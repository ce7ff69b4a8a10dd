#include "cholesky_solver.h"

#include <Eigen/CholmodSupport>
#include <atomic>
#include <mutex>
#include <vector>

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

// Eigen keeps the factor to itself; the single-precision copy below reads it.
struct Supernodal : Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> {
  const cholmod_factor* factor() const { return m_cholmodFactor; }
};

// The supernodal factor in single precision, for the preconditioner solves of mesh optimizers
// (precondition_interleaved()): half the bytes of L to stream per solve, which is what such a
// solve is bound by (a 32^3 grid Laplacian, 3 right-hand sides, runs interleaved on a shared
// 2-core machine: 14.4-19.3 ms in double through CHOLMOD, 8.6-12.9 ms here). Per supernode: its
// first column, its rows, its values column after column (rows x columns, the triangular diagonal
// block first).
struct SinglePrecisionFactor {
  std::vector<int> first_column, row_start, rows, perm;
  std::vector<std::size_t> value_start;
  std::vector<float> values;

  explicit SinglePrecisionFactor(const cholmod_factor& L) {
    const auto* super = static_cast<const int*>(L.super);
    const auto* pi = static_cast<const int*>(L.pi);
    const auto* px = static_cast<const int*>(L.px);
    const auto* s = static_cast<const int*>(L.s);
    const auto* x = static_cast<const double*>(L.x);
    const auto* p = static_cast<const int*>(L.Perm);
    const auto nsuper = static_cast<std::size_t>(L.nsuper);
    first_column.assign(super, super + nsuper + 1);
    row_start.assign(pi, pi + nsuper + 1);
    value_start.assign(px, px + nsuper + 1);
    rows.assign(s, s + pi[nsuper]);
    values.assign(x, x + px[nsuper]);
    perm.assign(p, p + L.n);
  }

  // L L^T X = P B P^T in place on the n x 3 rows of g (x, y, z of row i at 3i..3i+2).
  void solve(double* g) const {
    using Block = Eigen::Matrix<float, Eigen::Dynamic, 3>;
    const auto n = static_cast<Eigen::Index>(perm.size());
    Block y(n, 3);
    for (Eigen::Index k = 0; k < n; ++k)
      for (int c = 0; c < 3; ++c) y(k, c) = static_cast<float>(g[3 * perm[static_cast<std::size_t>(k)] + c]);
    const std::size_t nsuper = first_column.size() - 1;
    Block part, update;
    auto block = [&](std::size_t sn, Eigen::Index& k1, Eigen::Index& ncol, Eigen::Index& nrow) {
      k1 = first_column[sn];
      ncol = first_column[sn + 1] - k1;
      nrow = row_start[sn + 1] - row_start[sn];
      return Eigen::Map<const Eigen::MatrixXf>(values.data() + value_start[sn], nrow, ncol);
    };
    for (std::size_t sn = 0; sn < nsuper; ++sn) {  // L y = b
      Eigen::Index k1, ncol, nrow;
      const auto Ls = block(sn, k1, ncol, nrow);
      part = Ls.topRows(ncol).triangularView<Eigen::Lower>().solve(y.middleRows(k1, ncol));
      y.middleRows(k1, ncol) = part;
      if (nrow == ncol) continue;
      update.noalias() = Ls.bottomRows(nrow - ncol) * part;
      const int* r = rows.data() + row_start[sn] + ncol;
      for (Eigen::Index i = 0; i < nrow - ncol; ++i) y.row(r[i]) -= update.row(i);
    }
    for (std::size_t sn = nsuper; sn-- > 0;) {  // L^T x = y
      Eigen::Index k1, ncol, nrow;
      const auto Ls = block(sn, k1, ncol, nrow);
      part = y.middleRows(k1, ncol);
      if (nrow > ncol) {
        const int* r = rows.data() + row_start[sn] + ncol;
        update.resize(nrow - ncol, 3);
        for (Eigen::Index i = 0; i < nrow - ncol; ++i) update.row(i) = y.row(r[i]);
        part.noalias() -= Ls.bottomRows(nrow - ncol).transpose() * update;
      }
      y.middleRows(k1, ncol) = Ls.topRows(ncol).triangularView<Eigen::Lower>().transpose().solve(part);
    }
    for (Eigen::Index k = 0; k < n; ++k)
      for (int c = 0; c < 3; ++c) g[3 * perm[static_cast<std::size_t>(k)] + c] = y(k, c);
  }
};

struct CholeskySolver::Impl {
  Supernodal supernodal;
  Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>> simplicial;
  std::unique_ptr<SinglePrecisionFactor> single;  // made by the first precondition_interleaved()
  std::once_flag single_made;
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

void CholeskySolver::precondition_interleaved(Eigen::VectorXd& g) const {
  const cholmod_factor* L = impl_->use_supernodal() ? impl_->supernodal.factor() : nullptr;
  // Below the supernodal order, or a factor not in the layout that SinglePrecisionFactor reads:
  // the exact solve (which checks the size).
  if (!L || !L->is_super || L->itype != CHOLMOD_INT || L->xtype != CHOLMOD_REAL || L->dtype != CHOLMOD_DOUBLE ||
      g.size() != 3 * size()) {
    solve_interleaved(g);
    return;
  }
  std::call_once(impl_->single_made, [&] { impl_->single = std::make_unique<SinglePrecisionFactor>(*L); });
  impl_->single->solve(g.data());
}

}  // namespace polyhex
