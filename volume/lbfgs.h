#pragma once
// Limited-memory BFGS minimization of a smooth function with a strong-Wolfe line search
// (Nocedal & Wright, Numerical Optimization, algorithms 7.4, 3.5 and 3.6).
#include <Eigen/Core>
#include <functional>

#include "core/objective.h"

namespace polyhex {

struct LbfgsOptions {
  int max_iterations = 200;    ///< iterations (line searches) at most
  int memory = 10;             ///< correction pairs kept for the inverse-Hessian estimate
  double f_tolerance = 1e-10;  ///< stop when an iteration lowers f by <= f_tolerance * |f|
  double g_tolerance = 1e-10;  ///< stop when max |g_i| <= g_tolerance * max |g_i| at x0
  double first_step = 1;       ///< largest coordinate change of the first trial step along -g
  double c1 = 1e-4;            ///< sufficient decrease (Armijo) constant
  double c2 = 0.9;             ///< curvature (strong Wolfe) constant, c1 < c2 < 1
  int max_evaluations_per_search = 40;  ///< line search gives up after this many evaluations
};

struct LbfgsResult {
  Eigen::VectorXd x;     ///< the best point found (f finite there when f(x0) is)
  double f = 0;          ///< objective at x
  int iterations = 0;    ///< accepted steps
  int evaluations = 0;   ///< objective calls, x0 included
  bool converged = false;  ///< stopped on f_tolerance or g_tolerance (not on a limit or a failed search)
};

/// Replaces v by P^-1 v for a fixed symmetric positive definite P that approximates the Hessian up
/// to a scale (for mesh energies: a Laplacian), the initial inverse-Hessian estimate of L-BFGS.
using Preconditioner = std::function<void(Eigen::VectorXd& v)>;

/// Minimizes `f` from x0. Never throws for a difficult objective: it returns the best point found.
/// With a preconditioner P the initial inverse-Hessian estimate of every iteration is
/// gamma P^-1 with gamma = s.y / y.P^-1 y of the newest pair (Nocedal & Wright 7.20 in the metric
/// of P), and the first step is along -P^-1 g.
LbfgsResult minimize_lbfgs(const Objective& f, const Eigen::VectorXd& x0, const LbfgsOptions& opt = {},
                           const Preconditioner& precondition = {});

}  // namespace polyhex
