#pragma once
// The untangling energy of untangle.h over a set of tets, evaluated four tets at a time.
#include <vector>

#include <Eigen/Core>

namespace polyhex {

/// Per tet: the inverse of its reference edge matrix (columns: edges from vertex 0) and its weight.
struct BarrierReference {
  std::vector<Eigen::Matrix3d> Rinv;
  std::vector<double> weight;
  /// Rinv and weight of tets 4b..4b+3 lane by lane, built by pack(): block b holds Rinv(i, j) at
  /// [40 b + 4 (3 j + i) + lane] and the weight at [40 b + 36 + lane].
  std::vector<double> packed;
  void pack();
};

/// The terms of untangle(): sum over tets t of weight_t (|J_t|^2 / chi(D_t, eps)^(2/3) + lambda
/// (D_t^2 + 1) / chi(D_t, eps)), J_t = edges of X on t times Rinv_t, D_t = det J_t; dE/dX into
/// *grad (#X x 3) when grad is given, min D_t into *min_det, the count of D_t <= 0 into
/// *nonpositive. Every tet's terms are the same floating-point operations in the same order,
/// whether it is evaluated alone or in a lane of four (and on every x86-64 with or without AVX2),
/// and the tets are summed in a fixed order of blocks: the result does not depend on the thread
/// count, on scheduling, nor on the machine. `ref` must be packed. Its buffers (4 partial
/// gradients and a copy of X, 5 x #X x 3 doubles) stay allocated on the calling thread for the
/// next call.
double barrier_energy(const Eigen::MatrixX4i& T, const BarrierReference& ref, const Eigen::MatrixX3d& X, double eps,
                      double lambda, Eigen::MatrixX3d* grad, double* min_det, int* nonpositive = nullptr);

/// The cube root of x: the algorithm of glibc's cbrt, inline (std::cbrt itself outside the positive
/// normal doubles). It gave the bits of glibc 2.36's cbrt on all of 20 million samples over 600
/// decades; the tests ask for one ulp of std::cbrt.
double barrier_cube_root(double x);

}  // namespace polyhex
