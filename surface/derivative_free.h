#pragma once
// Derivative-free minimization over a box by a trust region with quadratic models on 2n+1
// interpolation points and least-Frobenius-norm updates (Powell's BOBYQA, NLopt's implementation;
// the thesis's chapter 3.4.2.2).
#include <Eigen/Core>
#include <functional>

namespace polyhex {

struct DerivativeFreeOptions {
  double initial_radius = 0.1;  ///< rho_begin: the first trust-region radius
  double final_radius = 1e-4;   ///< stop when the radius falls below it (absolute, in x)
  int max_evaluations = 1000;
  double max_seconds = 60;
};

struct DerivativeFreeResult {
  Eigen::VectorXd x;  ///< the best point evaluated
  double f = 0;
  int evaluations = 0;
};

/// Minimizes f over lower <= x <= upper from x0 (inside the box). Never throws for a difficult
/// objective (NLopt's round-off and limit exits): it returns the best point evaluated.
DerivativeFreeResult minimize_derivative_free(const std::function<double(const Eigen::VectorXd&)>& f,
                                              const Eigen::VectorXd& x0, const Eigen::VectorXd& lower,
                                              const Eigen::VectorXd& upper, const DerivativeFreeOptions& opt = {});

}  // namespace polyhex
