#include "barrier_energy.h"

#include "core/parallel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// Lanes are passed only between always-inlined functions: no ABI crosses a call.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace polyhex {
namespace {

// Four doubles (GCC/Clang vector extension): +, -, *, / lane by lane, as IEEE doubles each.
using Lanes = double __attribute__((vector_size(32)));
using LaneBits = std::int64_t __attribute__((vector_size(32)));

#define POLYHEX_INLINE __attribute__((always_inline)) inline

POLYHEX_INLINE double get(double v, int) { return v; }
POLYHEX_INLINE double get(const Lanes& v, int l) { return v[l]; }
POLYHEX_INLINE void set(double& v, int, double x) { v = x; }
POLYHEX_INLINE void set(Lanes& v, int l, double x) { v[l] = x; }

POLYHEX_INLINE double root2(double x) { return std::sqrt(x); }
POLYHEX_INLINE Lanes root2(Lanes x) {
#if defined(__SSE2__)
  const __m128d lo = _mm_sqrt_pd(_mm_set_pd(x[1], x[0])), hi = _mm_sqrt_pd(_mm_set_pd(x[3], x[2]));
  return Lanes{lo[0], lo[1], hi[0], hi[1]};
#else
  return Lanes{std::sqrt(x[0]), std::sqrt(x[1]), std::sqrt(x[2]), std::sqrt(x[3])};
#endif
}

// x >= 0 ? a : b.
POLYHEX_INLINE double if_nonnegative(double x, double a, double b) { return x >= 0 ? a : b; }
POLYHEX_INLINE Lanes if_nonnegative(Lanes x, Lanes a, Lanes b) {
  const LaneBits m = x >= 0;
  return reinterpret_cast<Lanes>((m & reinterpret_cast<LaneBits>(a)) | (~m & reinterpret_cast<LaneBits>(b)));
}

// glibc's cbrt (sysdeps/ieee754/dbl-64/s_cbrt.c): x = xm 2^xe with xm in [0.5, 1), a polynomial
// in xm, one Halley step, times 2^(xe mod 3 / 3), then 2^(xe / 3) added to the exponent (exact:
// the result of a normal x is normal).
constexpr double kCbrt2 = 1.2599210498948731648, kCbrt4 = 1.5874010519681994748;
constexpr double kFactor[5] = {1.0 / kCbrt4, 1.0 / kCbrt2, 1.0, kCbrt2, kCbrt4};

template <class V>
POLYHEX_INLINE V cbrt_core(V xm, V factor) {
  const V u = (0.354895765043919860 +
               ((1.50819193781584896 +
                 ((-2.11499494167371287 +
                   ((2.44693122563534430 + ((-1.83469277483613086 + (0.784932344976639262 - 0.145263899385486377 * xm) * xm) * xm)) *
                    xm)) *
                  xm)) *
                xm));
  const V t2 = u * u * u;
  return u * (t2 + 2.0 * xm) / (2.0 * t2 + xm) * factor;
}

POLYHEX_INLINE double cube_root(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const int biased = static_cast<int>(bits >> 52) & 0x7ff;
  if (biased == 0 || biased == 0x7ff || (bits >> 63)) return std::cbrt(x);
  const int xe = biased - 1022;
  const std::uint64_t mantissa = (bits & 0x000fffffffffffffULL) | (std::uint64_t{1022} << 52);
  double xm;
  std::memcpy(&xm, &mantissa, sizeof xm);
  const double y = cbrt_core(xm, kFactor[2 + xe % 3]);
  std::uint64_t ybits;
  std::memcpy(&ybits, &y, sizeof ybits);
  ybits += static_cast<std::uint64_t>(static_cast<std::int64_t>(xe / 3)) << 52;
  std::memcpy(&x, &ybits, sizeof x);
  return x;
}

POLYHEX_INLINE Lanes cube_root(Lanes x) {
  const LaneBits bits = reinterpret_cast<LaneBits>(x);
  const LaneBits biased = (bits >> 52) & 0x7ff;
  const LaneBits special = (biased == 0) | (biased == 0x7ff) | (bits < 0);
  const LaneBits xe = biased - 1022;
  const Lanes xm = reinterpret_cast<Lanes>((bits & 0x000fffffffffffffLL) | (std::int64_t{1022} << 52));
  const LaneBits rem = xe % 3;
  Lanes factor;
  for (int l = 0; l < 4; ++l) factor[l] = kFactor[2 + rem[l]];
  Lanes y = reinterpret_cast<Lanes>(reinterpret_cast<LaneBits>(cbrt_core(xm, factor)) + ((xe / 3) << 52));
  for (int l = 0; l < 4; ++l)
    if (special[l]) y[l] = std::cbrt(x[l]);
  return y;
}

struct Partial {
  double E = 0, dmin = std::numeric_limits<double>::infinity();
  int nonpositive = 0;
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> grad;
};

struct Inputs {
  const int* T[4];   // the four vertex columns of the tets
  const double* x;   // vertex positions, row after row
  const BarrierReference* ref;
  double eps, lambda;
};

// Tets t .. t + L - 1 (L = 1 for double, 4 for Lanes; t a multiple of 4 for Lanes). Each sum is in
// the order of the Eigen 3x3 expressions on SSE2 that this replaced (a35feee), so that the hexes
// stayed the same to the bit: J = E Rinv and dE/dE = dE/dJ Rinv^T add rows 0 and 1 from the left,
// row 2 as a0 + (a1 + a2); |J|^2 as Eigen's reduction by pairs.
template <class V, int L>
POLYHEX_INLINE void tets(const Inputs& in, Eigen::Index t, bool with_gradient, Partial& out) {
  int idx[4][L];
  for (int k = 0; k < 4; ++k)
    for (int l = 0; l < L; ++l) idx[k][l] = in.T[k][t + l];
  V E[3][3] = {};
  for (int l = 0; l < L; ++l) {
    const double* p0 = in.x + 3 * idx[0][l];
    for (int k = 0; k < 3; ++k) {
      const double* p = in.x + 3 * idx[k + 1][l];
      for (int i = 0; i < 3; ++i) set(E[i][k], l, p[i] - p0[i]);
    }
  }
  V R[9], w;  // R[3 j + i] = Rinv(i, j)
  if constexpr (L == 1) {
    const double* r = in.ref->Rinv[static_cast<size_t>(t)].data();
    for (int q = 0; q < 9; ++q) R[q] = r[q];
    w = in.ref->weight[static_cast<size_t>(t)];
  } else {
    const double* block = in.ref->packed.data() + 40 * (t / 4);
    for (int q = 0; q < 9; ++q) std::memcpy(&R[q], block + 4 * q, sizeof(V));
    std::memcpy(&w, block + 36, sizeof(V));
  }
  V J[3][3];
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 2; ++i) J[i][j] = (E[i][0] * R[3 * j] + E[i][1] * R[3 * j + 1]) + E[i][2] * R[3 * j + 2];
    J[2][j] = E[2][0] * R[3 * j] + (E[2][1] * R[3 * j + 1] + E[2][2] * R[3 * j + 2]);
  }
  V C[3][3];  // cofactors: d det J / d J
  for (int r = 0; r < 3; ++r) {
    const int a = (r + 1) % 3, b = (r + 2) % 3;
    C[r][0] = J[a][1] * J[b][2] - J[a][2] * J[b][1];
    C[r][1] = J[a][2] * J[b][0] - J[a][0] * J[b][2];
    C[r][2] = J[a][0] * J[b][1] - J[a][1] * J[b][0];
  }
  const V D = J[0][0] * C[0][0] + (J[0][1] * C[0][1] + J[0][2] * C[0][2]);
  const double eps = in.eps, lambda = in.lambda;
  const V root = root2(eps * eps + D * D);
  const V c = if_nonnegative(D, 0.5 * (D + root), 0.5 * eps * eps / (root - D));  // untangle_chi()
  const V dc = c / root;                                                           // d chi / d D
  const V cr = cube_root(c), c23 = 1 / (cr * cr);                                  // chi^(-2/3)
  V sq[9];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) sq[3 * j + i] = J[i][j] * J[i][j];
  const V tr = ((sq[0] + sq[2]) + (sq[4] + sq[6])) + ((sq[1] + sq[3]) + (sq[5] + sq[7])) + sq[8];
  const V f = tr * c23;
  const V g = (D * D + 1) / c;
  const V term = w * (f + lambda * g);
  for (int l = 0; l < L; ++l) {
    out.E += get(term, l);
    out.dmin = std::min(out.dmin, get(D, l));
    out.nonpositive += get(D, l) <= 0;
  }
  if (!with_gradient) return;
  const V dE_dD = w * (-2.0 / 3.0 * f / c * dc + lambda * (2 * D - g * dc) / c);
  const V k = 2 * w * c23;
  V dJ[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) dJ[i][j] = k * J[i][j] + dE_dD * C[i][j];
  V G[3][3];  // dE / d edges: dJ Rinv^T
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 2; ++i) G[i][j] = (dJ[i][0] * R[j] + dJ[i][1] * R[3 + j]) + dJ[i][2] * R[6 + j];
    G[2][j] = dJ[2][0] * R[j] + (dJ[2][1] * R[3 + j] + dJ[2][2] * R[6 + j]);
  }
  double* grad = out.grad.data();
  for (int l = 0; l < L; ++l) {
    for (int e = 0; e < 3; ++e)
      for (int i = 0; i < 3; ++i) grad[3 * idx[e + 1][l] + i] += get(G[i][e], l);
    for (int i = 0; i < 3; ++i) grad[3 * idx[0][l] + i] -= get(G[i][0], l) + (get(G[i][1], l) + get(G[i][2], l));
  }
}

// Tets [begin, end), in order: one by one up to a multiple of 4, then four by four.
#if defined(__x86_64__)
__attribute__((target_clones("avx2", "default")))
#endif
void accumulate(const Inputs& in, Eigen::Index rows, Eigen::Index begin, Eigen::Index end, bool with_gradient,
                Partial& out) {
  if (with_gradient) out.grad.setZero(rows, 3);
  Eigen::Index t = begin;
  for (; t < end && t % 4 != 0; ++t) tets<double, 1>(in, t, with_gradient, out);
  for (; t + 4 <= end; t += 4) tets<Lanes, 4>(in, t, with_gradient, out);
  for (; t < end; ++t) tets<double, 1>(in, t, with_gradient, out);
}

}  // namespace

void BarrierReference::pack() {
  const size_t n = Rinv.size();
  packed.assign(40 * ((n + 3) / 4), 0.0);
  for (size_t t = 0; t < n; ++t) {
    double* block = packed.data() + 40 * (t / 4) + t % 4;
    for (int q = 0; q < 9; ++q) block[4 * q] = Rinv[t].data()[q];
    block[36] = weight[t];
  }
}

// What one call needs besides its inputs, kept from call to call on the calling thread: buffers
// of a few MB allocated afresh each call cost their page faults and zeroing again (about 8% of a
// single-threaded call on a 262,144-tet hex grid in a profile; with the gradient summed on both
// threads, 6.1-6.7 -> 4.7-6.1 ms a call there).
struct Workspace {
  std::vector<Partial> parts;
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> rows;
  bool busy = false;
};

double barrier_energy(const Eigen::MatrixX4i& T, const BarrierReference& ref, const Eigen::MatrixX3d& X, double eps,
                      double lambda, Eigen::MatrixX3d* grad, double* min_det, int* nonpositive) {
  // A fixed number of blocks summed in block order: the same sums whatever the thread count.
  constexpr Eigen::Index kBlocks = 4;
  const Eigen::Index n = T.rows(), blocks = n >= 4096 ? kBlocks : 1;
  // A call nested in another on the same thread (a task run while a parallel loop waits) gets
  // its own workspace.
  thread_local Workspace kept;
  Workspace own;
  Workspace& ws = kept.busy ? own : kept;
  ws.busy = true;
  struct Release {
    Workspace& w;
    ~Release() { w.busy = false; }
  } release{ws};
  ws.parts.resize(static_cast<size_t>(blocks));
  for (Partial& p : ws.parts) {
    p.E = 0;
    p.dmin = std::numeric_limits<double>::infinity();
    p.nonpositive = 0;
  }
  ws.rows = X;
  Inputs in{{T.col(0).data(), T.col(1).data(), T.col(2).data(), T.col(3).data()}, ws.rows.data(), &ref, eps, lambda};
  parallel_blocks(blocks, [&](long b) {
    accumulate(in, ws.rows.rows(), n * b / blocks, n * (b + 1) / blocks, grad != nullptr, ws.parts[static_cast<size_t>(b)]);
  });
  double E = 0, dmin = std::numeric_limits<double>::infinity();
  int count = 0;
  for (const Partial& p : ws.parts) {
    E += p.E;
    dmin = std::min(dmin, p.dmin);
    count += p.nonpositive;
  }
  if (grad) {
    // Each entry 0 + the blocks' partial gradients in block order, rows split over the threads.
    const Eigen::Index rows = X.rows();
    grad->resize(rows, 3);
    const long chunks = rows >= 4096 ? kBlocks : 1;
    parallel_blocks(chunks, [&](long c) {
      for (Eigen::Index r = rows * c / chunks; r < rows * (c + 1) / chunks; ++r)
        for (int k = 0; k < 3; ++k) {
          double sum = 0;
          for (const Partial& p : ws.parts) sum += p.grad(r, k);
          (*grad)(r, k) = sum;
        }
    });
  }
  if (min_det) *min_det = dmin;
  if (nonpositive) *nonpositive = count;
  return E;
}

double barrier_cube_root(double x) { return cube_root(x); }

}  // namespace polyhex
