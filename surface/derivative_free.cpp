#include "derivative_free.h"

#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <vector>

namespace polyhex {
namespace {

struct Tracked {
  const std::function<double(const Eigen::VectorXd&)>* f;
  DerivativeFreeResult best;
};

double call(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto* t = static_cast<Tracked*>(data);
  const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(x, n);
  double fx = (*t->f)(v);
  if (!std::isfinite(fx)) fx = std::numeric_limits<double>::max();
  ++t->best.evaluations;
  if (t->best.evaluations == 1 || fx < t->best.f) {
    t->best.f = fx;
    t->best.x = v;
  }
  return fx;
}

}  // namespace

DerivativeFreeResult minimize_derivative_free(const std::function<double(const Eigen::VectorXd&)>& f,
                                              const Eigen::VectorXd& x0, const Eigen::VectorXd& lower,
                                              const Eigen::VectorXd& upper, const DerivativeFreeOptions& opt) {
  const auto n = static_cast<unsigned>(x0.size());
  Tracked t{&f, {}};
  if (n == 0) return t.best;
  nlopt::opt solver(nlopt::LN_BOBYQA, n);
  solver.set_lower_bounds(std::vector<double>(lower.data(), lower.data() + n));
  solver.set_upper_bounds(std::vector<double>(upper.data(), upper.data() + n));
  solver.set_min_objective(call, &t);
  solver.set_initial_step(opt.initial_radius);
  solver.set_xtol_abs(opt.final_radius);
  solver.set_maxeval(opt.max_evaluations);
  solver.set_maxtime(opt.max_seconds);
  std::vector<double> x(x0.data(), x0.data() + n);
  double fx = 0;
  try {
    solver.optimize(x, fx);
  } catch (const std::exception&) {
    // nlopt::roundoff_limited, forced stops and the like: the best point seen stands.
  }
  if (t.best.evaluations == 0) {
    t.best.x = x0;
    t.best.f = f(x0);
    t.best.evaluations = 1;
  }
  return t.best;
}

}  // namespace polyhex
