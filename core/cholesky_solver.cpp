#include "cholesky_solver.h"

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <atomic>
#include <mutex>
#include <vector>

#include "error.h"
#include "parallel.h"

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
//
// Each supernode's rows of y are gathered into a contiguous block of 4-float rows (Row4, a vector
// register each) and L is read once, in place, four columns at a time: Eigen's dense kernels, used
// here before, copied (packed) every block of L before using it, which with three right-hand sides
// cost more than the products (11% of bunny's whole hex run at 30,000 cells in a profile, 6% in
// the products). The elimination tree is split below its top chain into two groups of subtrees
// of about equal size, which run on two threads: the forward solve of each group adds its updates
// of the top's rows into a buffer of its own, the top then runs alone, and in the backward solve
// the top runs first, then the two groups together. The split depends on the factor only, so the
// result does not depend on the thread count. On a 34^3 grid Laplacian (39,304 unknowns) on the
// 2-core machine of bench/hex.md: 12.3-13.4 ms a solve with Eigen's kernels, 8.1-9.0 in place on
// one thread, 4.7-4.8 on two.
typedef float Row4 __attribute__((vector_size(16)));

struct SinglePrecisionFactor {
  std::vector<int> first_column, row_start, rows, perm;
  std::vector<std::size_t> value_start;
  std::vector<float> values;
  std::vector<int> group[3];  // supernodes ascending: the two groups of subtrees, then the top
  std::vector<int> top_slot;  // per column: its index among the top's columns, -1 below the top
  int top_columns = 0, widest = 0;

  explicit SinglePrecisionFactor(const cholmod_factor& L) {
    const auto* super = static_cast<const int*>(L.super);
    const auto* pi = static_cast<const int*>(L.pi);
    const auto* px = static_cast<const int*>(L.px);
    const auto* s = static_cast<const int*>(L.s);
    const auto* x = static_cast<const double*>(L.x);
    const auto* p = static_cast<const int*>(L.Perm);
    const auto nsuper = static_cast<int>(L.nsuper);
    first_column.assign(super, super + nsuper + 1);
    row_start.assign(pi, pi + nsuper + 1);
    value_start.assign(px, px + nsuper + 1);
    rows.assign(s, s + pi[nsuper]);
    values.assign(x, x + px[nsuper]);
    perm.assign(p, p + L.n);
    split(nsuper);
  }

  void split(int nsuper) {
    // The supernodal elimination tree: a supernode's parent holds its first row below its columns.
    std::vector<int> owner(perm.size()), parent(nsuper, -1);
    std::vector<std::size_t> work(nsuper, 0);
    std::vector<std::vector<int>> children(nsuper + 1);  // [nsuper]: the roots
    for (int sn = 0; sn < nsuper; ++sn)
      for (int k = first_column[sn]; k < first_column[sn + 1]; ++k) owner[k] = sn;
    for (int sn = 0; sn < nsuper; ++sn) {  // a parent comes after its children (later columns)
      const int ncol = first_column[sn + 1] - first_column[sn], nrow = row_start[sn + 1] - row_start[sn];
      widest = std::max(widest, nrow);
      work[sn] += value_start[sn + 1] - value_start[sn];
      if (nrow > ncol) parent[sn] = owner[rows[row_start[sn] + ncol]];
      children[parent[sn] < 0 ? nsuper : parent[sn]].push_back(sn);
      if (parent[sn] >= 0) work[parent[sn]] += work[sn];
    }
    // Down the chain of single children from the roots: the top; the subtrees below it go to the
    // lighter group, heaviest first.
    std::vector<int> label(nsuper, 2);
    int node = nsuper;
    while (children[node].size() == 1) node = children[node][0];
    std::vector<int> below = children[node];
    std::stable_sort(below.begin(), below.end(), [&](int a, int b) { return work[a] > work[b]; });
    std::size_t load[2] = {0, 0};
    for (int root : below) {
      const int g = load[1] < load[0] ? 1 : 0;
      load[g] += work[root];
      label[root] = g;
    }
    for (int sn = nsuper; sn-- > 0;)  // parents first
      if (parent[sn] >= 0 && label[parent[sn]] < 2) label[sn] = label[parent[sn]];
    top_slot.assign(perm.size(), -1);
    for (int sn = 0; sn < nsuper; ++sn) {
      group[label[sn]].push_back(sn);
      if (label[sn] == 2)
        for (int k = first_column[sn]; k < first_column[sn + 1]; ++k) top_slot[k] = top_columns++;
    }
  }

  // L y = b on supernode sn: its updates of the rows below it go into y, those of the top's rows
  // into `top` when given. Y: scratch of `widest` rows.
  void forward(int sn, std::vector<Row4>& y, Row4* Y, Row4* top) const {
    const int k1 = first_column[sn], ncol = first_column[sn + 1] - k1, nrow = row_start[sn + 1] - row_start[sn];
    const int* r = rows.data() + row_start[sn];
    const float* L = values.data() + value_start[sn];
    for (int i = 0; i < ncol; ++i) Y[i] = y[k1 + i];
    for (int i = ncol; i < nrow; ++i) Y[i] = Row4{0, 0, 0, 0};
    // The diagonal block column by column, then the rows below it four columns at a time.
    for (int j = 0; j < ncol; ++j) {
      const float* Lj = L + static_cast<std::size_t>(j) * static_cast<std::size_t>(nrow);
      const Row4 p = Y[j] / Lj[j];
      Y[j] = p;
      for (int i = j + 1; i < ncol; ++i) Y[i] -= Lj[i] * p;
    }
    int j = 0;
    for (; j + 4 <= ncol; j += 4) {
      const float* L0 = L + static_cast<std::size_t>(j) * static_cast<std::size_t>(nrow);
      const float *L1 = L0 + nrow, *L2 = L1 + nrow, *L3 = L2 + nrow;
      const Row4 p0 = Y[j], p1 = Y[j + 1], p2 = Y[j + 2], p3 = Y[j + 3];
      for (int i = ncol; i < nrow; ++i) Y[i] -= L0[i] * p0 + L1[i] * p1 + L2[i] * p2 + L3[i] * p3;
    }
    for (; j < ncol; ++j) {
      const float* Lj = L + static_cast<std::size_t>(j) * static_cast<std::size_t>(nrow);
      const Row4 p = Y[j];
      for (int i = ncol; i < nrow; ++i) Y[i] -= Lj[i] * p;
    }
    for (int i = 0; i < ncol; ++i) y[k1 + i] = Y[i];
    for (int i = ncol; i < nrow; ++i) {
      const int slot = top ? top_slot[r[i]] : -1;
      if (slot >= 0) top[slot] += Y[i];
      else y[r[i]] += Y[i];
    }
  }

  // L^T x = y on supernode sn (the rows below it final).
  void backward(int sn, std::vector<Row4>& y, Row4* Y) const {
    const int k1 = first_column[sn], ncol = first_column[sn + 1] - k1, nrow = row_start[sn + 1] - row_start[sn];
    const int* r = rows.data() + row_start[sn];
    const float* L = values.data() + value_start[sn];
    for (int i = 0; i < nrow; ++i) Y[i] = y[r[i]];
    // The rows below the diagonal block four columns at a time, then the block column by column.
    int j = 0;
    for (; j + 4 <= ncol; j += 4) {
      const float* L0 = L + static_cast<std::size_t>(j) * static_cast<std::size_t>(nrow);
      const float *L1 = L0 + nrow, *L2 = L1 + nrow, *L3 = L2 + nrow;
      Row4 s0{0, 0, 0, 0}, s1 = s0, s2 = s0, s3 = s0;
      for (int i = ncol; i < nrow; ++i) {
        const Row4 yi = Y[i];
        s0 += L0[i] * yi, s1 += L1[i] * yi, s2 += L2[i] * yi, s3 += L3[i] * yi;
      }
      Y[j] -= s0, Y[j + 1] -= s1, Y[j + 2] -= s2, Y[j + 3] -= s3;
    }
    for (; j < ncol; ++j) {
      const float* Lj = L + static_cast<std::size_t>(j) * static_cast<std::size_t>(nrow);
      Row4 s{0, 0, 0, 0};
      for (int i = ncol; i < nrow; ++i) s += Lj[i] * Y[i];
      Y[j] -= s;
    }
    for (int jj = ncol - 1; jj >= 0; --jj) {
      const float* Lj = L + static_cast<std::size_t>(jj) * static_cast<std::size_t>(nrow);
      Row4 s = Y[jj];
      for (int i = jj + 1; i < ncol; ++i) s -= Lj[i] * Y[i];
      Y[jj] = s / Lj[jj];
    }
    for (int i = 0; i < ncol; ++i) y[k1 + i] = Y[i];
  }

  // L L^T X = P B P^T in place on the n x 3 rows of g (x, y, z of row i at 3i..3i+2).
  void solve(double* g) const {
    const std::size_t n = perm.size();
    std::vector<Row4> y(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double* gk = g + 3 * static_cast<std::size_t>(perm[k]);
      y[k] = Row4{static_cast<float>(gk[0]), static_cast<float>(gk[1]), static_cast<float>(gk[2]), 0.0f};
    }
    std::vector<Row4> scratch[2] = {std::vector<Row4>(static_cast<std::size_t>(widest)),
                                    std::vector<Row4>(static_cast<std::size_t>(widest))};
    std::vector<Row4> top[2] = {std::vector<Row4>(static_cast<std::size_t>(top_columns), Row4{0, 0, 0, 0}),
                                std::vector<Row4>(static_cast<std::size_t>(top_columns), Row4{0, 0, 0, 0})};
    parallel_blocks(2, [&](long b) {
      for (int sn : group[b]) forward(sn, y, scratch[b].data(), top[b].data());
    });
    for (std::size_t k = 0; k < n; ++k)
      if (top_slot[k] >= 0) y[k] += top[0][top_slot[k]] + top[1][top_slot[k]];
    for (int sn : group[2]) forward(sn, y, scratch[0].data(), nullptr);
    for (auto it = group[2].rbegin(); it != group[2].rend(); ++it) backward(*it, y, scratch[0].data());
    parallel_blocks(2, [&](long b) {
      for (auto it = group[b].rbegin(); it != group[b].rend(); ++it) backward(*it, y, scratch[b].data());
    });
    for (std::size_t k = 0; k < n; ++k) {
      double* gk = g + 3 * static_cast<std::size_t>(perm[k]);
      for (int c = 0; c < 3; ++c) gk[c] = y[k][c];
    }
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
