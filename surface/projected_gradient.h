#pragma once
// Projected gradient with the Barzilai-Borwein step and a non-monotone line search, for smooth
// objectives over a box (the thesis's equations 3.15 to 3.17; Birgin, Martinez and Raydan 2000,
// with the line search of Grippo, Lampariello and Lucidi 1986).
#include <vector>

#include "core/objective.h"

namespace polyhex {

struct ProjectedGradientOptions {
  int max_iterations = 2000;
  int memory = 10;           ///< the line search compares against the largest of the last `memory` values
  double lambda_min = 1e-10; ///< lambda_0 of equation 3.17: the BB parameter is at least this
  double lambda_max = 1e30;
  double sufficient_decrease = 1e-4;
  double tolerance = 1e-10;  ///< stop when max |P(x - g) - x| <= tolerance * max(1, max |x|)
  int max_backtracks = 40;
};

struct ProjectedGradientResult {
  Eigen::VectorXd x;            ///< the best point found
  double f = 0;                 ///< objective there
  int iterations = 0, evaluations = 0;
  bool converged = false;       ///< stopped on the tolerance, not on a limit or a failed search
  std::vector<double> accepted; ///< f at x0 and after every accepted step
};

/// Minimizes f over lower <= x <= upper from the projection of x0. lambda_0^BB = max |g(x0)|;
/// afterwards lambda_k = max(s.y / s.s, lambda_min) (equation 3.17), the trial point
/// P(x - g / lambda_k) (3.16) and a step along it accepted when f falls below the largest of the
/// last `memory` accepted values by the Armijo margin, backtracking by safeguarded quadratic
/// interpolation otherwise.
ProjectedGradientResult minimize_projected_gradient(const Objective& f, const Eigen::VectorXd& x0,
                                                    const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                                    const ProjectedGradientOptions& opt = {});

}  // namespace polyhex
