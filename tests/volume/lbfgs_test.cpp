#include "volume/lbfgs.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <functional>
#include <limits>

namespace polyhex {
namespace {

double rosenbrock(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  double f = 0;
  g.setZero(x.size());
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i) {
    const double a = x(i + 1) - x(i) * x(i), b = 1 - x(i);
    f += 100 * a * a + b * b;
    g(i) += -400 * a * x(i) - 2 * b;
    g(i + 1) += 200 * a;
  }
  return f;
}

TEST(Lbfgs, MinimizesRosenbrock) {
  for (int n : {2, 10}) {
    Eigen::VectorXd x0 = Eigen::VectorXd::Constant(n, -1.2);
    x0(n - 1) = 1;
    LbfgsOptions opt;
    opt.max_iterations = 2000;
    opt.f_tolerance = 0;
    opt.g_tolerance = 1e-12;
    const LbfgsResult r = minimize_lbfgs(rosenbrock, x0, opt);
    EXPECT_TRUE(r.converged) << n;
    EXPECT_LE((r.x - Eigen::VectorXd::Ones(n)).cwiseAbs().maxCoeff(), 1e-6) << n;
    EXPECT_LE(r.f, 1e-12);
    Eigen::VectorXd g(n);
    EXPECT_EQ(rosenbrock(r.x, g), r.f) << "reported value is the value at x";
  }
}

TEST(Lbfgs, BacktracksOutOfTheDomain) {
  // f = sum (x_i - 2)^2 - log x_i is +infinity for x_i <= 0; minimum at 1 + sqrt(6)/2.
  const Objective f = [](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    if ((x.array() <= 0).any()) return std::numeric_limits<double>::infinity();
    g = 2 * (x.array() - 2) - x.array().inverse();
    return ((x.array() - 2).square() - x.array().log()).sum();
  };
  Eigen::VectorXd x0 = Eigen::VectorXd::LinSpaced(5, 0.01, 0.5);
  LbfgsOptions opt;
  opt.first_step = 100;  // the first trial lands far outside the domain
  opt.g_tolerance = 1e-12;
  opt.f_tolerance = 0;
  const LbfgsResult r = minimize_lbfgs(f, x0, opt);
  EXPECT_TRUE(r.converged);
  EXPECT_LE((r.x.array() - (1 + std::sqrt(6.0) / 2)).abs().maxCoeff(), 1e-8);
}

TEST(Lbfgs, StopsAtTheIterationLimitWithTheBestPoint) {
  Eigen::VectorXd x0(2);
  x0 << -1.2, 1;
  LbfgsOptions opt;
  opt.max_iterations = 3;
  const LbfgsResult r = minimize_lbfgs(rosenbrock, x0, opt);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_FALSE(r.converged);
  Eigen::VectorXd g(2);
  EXPECT_LT(r.f, rosenbrock(x0, g));
}

}  // namespace
}  // namespace polyhex

namespace polyhex {
namespace {

// f = x'Ax/2 - b'x with A the 1D Dirichlet Laplacian of n points plus a small diagonal: condition
// number about n^2, as for a mesh energy.
struct Chain {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  explicit Chain(int n) : A(Eigen::MatrixXd::Zero(n, n)), b(Eigen::VectorXd::Ones(n)) {
    for (int i = 0; i < n; ++i) {
      A(i, i) = 2.001;
      if (i > 0) A(i, i - 1) = A(i - 1, i) = -1;
    }
  }
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& g) const {
    g = A * x - b;
    return 0.5 * x.dot(A * x) - b.dot(x);
  }
};

TEST(Lbfgs, PreconditionerWithTheExactHessianConvergesAtOnce) {
  const Chain f(200);
  const Eigen::LLT<Eigen::MatrixXd> llt(f.A);
  const Eigen::VectorXd solution = llt.solve(f.b);
  LbfgsOptions opt;
  opt.max_iterations = 1000;
  opt.g_tolerance = 1e-10;
  opt.f_tolerance = 0;
  const LbfgsResult plain = minimize_lbfgs(std::cref(f), Eigen::VectorXd::Zero(200), opt);
  const Preconditioner exact = [&](Eigen::VectorXd& v) { v = llt.solve(v); };
  opt.first_step = 1e9;  // the preconditioned step is the Newton step; do not shorten it
  const LbfgsResult pre = minimize_lbfgs(std::cref(f), Eigen::VectorXd::Zero(200), opt, exact);
  EXPECT_TRUE(pre.converged);
  EXPECT_LE((pre.x - solution).cwiseAbs().maxCoeff(), 1e-6 * solution.cwiseAbs().maxCoeff());
  EXPECT_LE(pre.iterations, 3);
  EXPECT_GT(plain.iterations, 10 * pre.iterations) << "the preconditioner must matter";
}

// A solve of the preconditioner is the costly part of an iteration (a CHOLMOD solve on the volume
// map): one per iteration, and the result that of gamma P^-1 with P^-1 y solved on its own.
TEST(Lbfgs, OnePreconditionerSolvePerIteration) {
  const Chain f(200);
  const Eigen::VectorXd solution = Eigen::LLT<Eigen::MatrixXd>(f.A).solve(f.b);
  int solves = 0;
  const Preconditioner jacobi = [&](Eigen::VectorXd& v) {
    ++solves;
    v = v.cwiseQuotient(f.A.diagonal());
  };
  LbfgsOptions opt;
  opt.max_iterations = 1000;
  opt.g_tolerance = 1e-9;
  opt.f_tolerance = 0;
  const LbfgsResult r = minimize_lbfgs(std::cref(f), Eigen::VectorXd::Zero(200), opt, jacobi);
  EXPECT_TRUE(r.converged);
  EXPECT_GT(r.iterations, 20);
  EXPECT_LE(solves, r.iterations + 1);
  EXPECT_LE((r.x - solution).cwiseAbs().maxCoeff(), 1e-6 * solution.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace polyhex
