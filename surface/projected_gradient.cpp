#include "projected_gradient.h"

#include <algorithm>
#include <cmath>
#include <deque>

namespace polyhex {

ProjectedGradientResult minimize_projected_gradient(const Objective& f, const Eigen::VectorXd& x0,
                                                    const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                                    const ProjectedGradientOptions& opt) {
  auto project = [&](const Eigen::VectorXd& x) { return Eigen::VectorXd(x.cwiseMax(lower).cwiseMin(upper)); };
  ProjectedGradientResult out;
  Eigen::VectorXd x = project(x0), g(x.size());
  double fx = f(x, g);
  ++out.evaluations;
  out.x = x;
  out.f = fx;
  out.accepted.push_back(fx);
  if (!std::isfinite(fx)) return out;
  std::deque<double> recent{fx};
  double lambda = std::clamp(g.lpNorm<Eigen::Infinity>(), opt.lambda_min, opt.lambda_max);
  Eigen::VectorXd xn(x.size()), gn(x.size());
  for (int k = 0; k < opt.max_iterations; ++k) {
    const Eigen::VectorXd d = project(x - g / lambda) - x;
    if (d.lpNorm<Eigen::Infinity>() <= opt.tolerance * std::max(1.0, x.lpNorm<Eigen::Infinity>())) {
      out.converged = true;
      break;
    }
    const double slope = g.dot(d);  // < 0: d is a descent direction when it is not zero
    const double reference = *std::max_element(recent.begin(), recent.end());
    double alpha = 1, fn = 0;
    bool accepted = false;
    for (int b = 0; b < opt.max_backtracks; ++b) {
      xn = x + alpha * d;
      fn = f(xn, gn);
      ++out.evaluations;
      if (std::isfinite(fn) && fn <= reference + opt.sufficient_decrease * alpha * slope) {
        accepted = true;
        break;
      }
      // Minimizer of the quadratic through f(x), its slope and f(x + alpha d), kept inside
      // [0.1, 0.5] alpha.
      const double q = std::isfinite(fn) ? -0.5 * alpha * alpha * slope / (fn - fx - alpha * slope) : 0.0;
      alpha = std::isfinite(q) && q >= 0.1 * alpha && q <= 0.5 * alpha ? q : 0.5 * alpha;
    }
    if (!accepted) break;
    const Eigen::VectorXd s = xn - x, y = gn - g;
    x.swap(xn);
    g.swap(gn);
    fx = fn;
    ++out.iterations;
    out.accepted.push_back(fx);
    recent.push_back(fx);
    if (static_cast<int>(recent.size()) > opt.memory) recent.pop_front();
    if (fx < out.f) {
      out.f = fx;
      out.x = x;
    }
    const double ss = s.squaredNorm();
    lambda = ss > 0 ? std::clamp(s.dot(y) / ss, opt.lambda_min, opt.lambda_max) : opt.lambda_max;
  }
  return out;
}

}  // namespace polyhex
