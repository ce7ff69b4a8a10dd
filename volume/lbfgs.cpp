#include "lbfgs.h"

#include <cmath>
#include <deque>
#include <limits>
#include <utility>
#include <vector>

namespace polyhex {
namespace {

struct Point {
  double alpha = 0, f = 0, slope = 0;  // step, phi(alpha), phi'(alpha)
  Eigen::VectorXd x, g;
};

// The minimizer of the cubic interpolating (a, fa, da) and (b, fb, db), or the midpoint when that
// falls outside the inner 80% of the bracket (or does not exist).
double safeguarded_cubic(const Point& a, const Point& b) {
  const double lo = std::min(a.alpha, b.alpha), hi = std::max(a.alpha, b.alpha), w = hi - lo;
  const double mid = 0.5 * (a.alpha + b.alpha);
  if (!std::isfinite(a.f) || !std::isfinite(b.f) || !std::isfinite(b.slope)) return mid;
  const double d1 = a.slope + b.slope - 3 * (a.f - b.f) / (a.alpha - b.alpha);
  const double disc = d1 * d1 - a.slope * b.slope;
  if (!(disc >= 0)) return mid;
  const double d2 = std::copysign(std::sqrt(disc), b.alpha - a.alpha);
  const double t = b.alpha - (b.alpha - a.alpha) * (b.slope + d2 - d1) / (b.slope - a.slope + 2 * d2);
  if (!std::isfinite(t) || t < lo + 0.1 * w || t > hi - 0.1 * w) return mid;
  return t;
}

class LineSearch {
 public:
  LineSearch(const Objective& f, const LbfgsOptions& opt, int* evaluations) : f_(f), opt_(opt), evaluations_(evaluations) {}

  // A step along d from `start` satisfying the strong Wolfe conditions, or, failing that, the best
  // sufficient-decrease point seen; false when not even that was found.
  bool run(const Point& start, const Eigen::VectorXd& d, double alpha, Point* out) {
    start_ = &start;
    d_ = &d;
    budget_ = opt_.max_evaluations_per_search;
    have_best_ = false;
    Point prev = start;
    for (int i = 0; budget_ > 0; ++i) {
      Point cur = eval(alpha);
      if (!armijo(cur) || (i > 0 && cur.f >= prev.f)) return zoom(prev, cur, out);
      if (std::abs(cur.slope) <= -opt_.c2 * start.slope) return take(std::move(cur), out);
      if (cur.slope >= 0) return zoom(cur, prev, out);
      prev = std::move(cur);
      alpha *= 2;
    }
    return best(out);
  }

 private:
  Point eval(double alpha) {
    --budget_;
    ++*evaluations_;
    Point p;
    p.alpha = alpha;
    p.x = start_->x + alpha * *d_;
    p.g.resize(p.x.size());
    p.f = f_(p.x, p.g);
    p.slope = std::isfinite(p.f) ? p.g.dot(*d_) : std::numeric_limits<double>::quiet_NaN();
    if (armijo(p) && (!have_best_ || p.f < best_.f)) {
      best_ = p;
      have_best_ = true;
    }
    return p;
  }
  bool armijo(const Point& p) const {
    return std::isfinite(p.f) && p.f <= start_->f + opt_.c1 * p.alpha * start_->slope;
  }
  bool take(Point p, Point* out) {
    *out = std::move(p);
    return true;
  }
  bool best(Point* out) {
    if (!have_best_) return false;
    *out = best_;
    return true;
  }
  // lo satisfies sufficient decrease and has the lower f of the two; the minimizer lies between.
  bool zoom(Point lo, Point hi, Point* out) {
    while (budget_ > 0) {
      const double alpha = std::isfinite(hi.f) ? safeguarded_cubic(lo, hi) : 0.5 * (lo.alpha + hi.alpha);
      if (std::abs(hi.alpha - lo.alpha) <= 1e-16 * std::max(1.0, std::abs(lo.alpha))) break;
      Point cur = eval(alpha);
      if (!armijo(cur) || cur.f >= lo.f) {
        hi = std::move(cur);
      } else {
        if (std::abs(cur.slope) <= -opt_.c2 * start_->slope) return take(std::move(cur), out);
        if (cur.slope * (hi.alpha - lo.alpha) >= 0) hi = lo;
        lo = std::move(cur);
      }
    }
    return best(out);
  }

  const Objective& f_;
  const LbfgsOptions& opt_;
  int* evaluations_;
  const Point* start_ = nullptr;
  const Eigen::VectorXd* d_ = nullptr;
  int budget_ = 0;
  bool have_best_ = false;
  Point best_;
};

}  // namespace

LbfgsResult minimize_lbfgs(const Objective& f, const Eigen::VectorXd& x0, const LbfgsOptions& opt,
                           const Preconditioner& precondition) {
  LbfgsResult result;
  Point cur;
  cur.x = x0;
  cur.g.resize(x0.size());
  cur.f = f(cur.x, cur.g);
  result.evaluations = 1;
  result.x = x0;
  result.f = cur.f;
  if (x0.size() == 0 || !std::isfinite(cur.f)) return result;
  const double g0 = cur.g.lpNorm<Eigen::Infinity>();
  if (g0 == 0) {
    result.converged = true;
    return result;
  }

  // Correction pairs (s, y) and, with a preconditioner, Py = P^-1 y, newest last. P is linear, so
  // P^-1 y = P^-1 g_next - P^-1 g and P^-1 of the two-loop vector q = -g - sum a_i y_i is
  // P^-1 (-g) - sum a_i P^-1 y_i: one solve per iteration (P^-1 g at the new point), not two.
  // sy = s . y, computed once: both loops divide by it for every pair at every iteration and the
  // scaling by the newest (21 of the 43 dot products of an iteration with 10 pairs; y . s has the
  // same bits, the products commuting and the sum running in the same order).
  struct Pair {
    Eigen::VectorXd s, y, Py;
    double sy = 0;
  };
  std::deque<Pair> pairs;
  std::vector<double> a(static_cast<size_t>(std::max(opt.memory, 1)));
  LineSearch search(f, opt, &result.evaluations);
  Eigen::VectorXd Pg, Pg_prev;  // P^-1 g at cur and at the point before it
  bool pending = false;         // pairs.back().Py waits for P^-1 g at cur
  bool have_Pg = false;
  while (result.iterations < opt.max_iterations) {
    if (precondition && !have_Pg) {
      Pg = cur.g;
      precondition(Pg);
      have_Pg = true;
      if (pending) pairs.back().Py = Pg - Pg_prev;
    }
    pending = false;
    // Two-loop recursion: d = -H g.
    Eigen::VectorXd d = -cur.g;
    for (int i = static_cast<int>(pairs.size()) - 1; i >= 0; --i) {
      const Pair& p = pairs[static_cast<size_t>(i)];
      a[static_cast<size_t>(i)] = p.s.dot(d) / p.sy;
      d -= a[static_cast<size_t>(i)] * p.y;
    }
    if (precondition) {
      // d = -Pg - sum a_i Py_i in one pass over the vectors, each entry's operations in the order
      // of one d -= a_i Py_i after the other (the same bits).
      const size_t m = pairs.size();
      std::vector<const double*> Py(m);
      for (size_t i = 0; i < m; ++i) Py[i] = pairs[i].Py.data();
      for (Eigen::Index k = 0; k < d.size(); ++k) {
        double v = -Pg[k];
        for (size_t i = 0; i < m; ++i) v -= a[i] * Py[i][k];
        d[k] = v;
      }
    }
    double alpha = 1;
    if (!pairs.empty()) {
      const Pair& p = pairs.back();
      d *= p.sy / (precondition ? p.y.dot(p.Py) : p.y.squaredNorm());
    } else {
      alpha = opt.first_step / d.lpNorm<Eigen::Infinity>();
    }
    for (size_t i = 0; i < pairs.size(); ++i) {
      const Pair& p = pairs[i];
      d += (a[i] - p.y.dot(d) / p.sy) * p.s;
    }
    cur.slope = cur.g.dot(d);
    if (!(cur.slope < 0)) {  // not a descent direction: restart from steepest descent
      pairs.clear();
      d = precondition ? Eigen::VectorXd(-Pg) : Eigen::VectorXd(-cur.g);
      alpha = opt.first_step / d.lpNorm<Eigen::Infinity>();
      cur.slope = cur.g.dot(d);
    }
    cur.alpha = 0;
    Point next;
    if (!search.run(cur, d, alpha, &next)) {
      if (pairs.empty()) break;
      pairs.clear();  // the curvature estimate misled the search; retry along -g
      continue;
    }
    ++result.iterations;
    const double decrease = cur.f - next.f;
    Eigen::VectorXd s = next.x - cur.x, y = next.g - cur.g;
    const double sy = s.dot(y);
    if (sy > 1e-12 * s.norm() * y.norm()) {
      pairs.push_back({std::move(s), std::move(y), {}, sy});
      if (static_cast<int>(pairs.size()) > std::max(opt.memory, 1)) pairs.pop_front();
      pending = precondition != nullptr;
    }
    cur = std::move(next);
    if (precondition) {
      Pg_prev.swap(Pg);
      have_Pg = false;
    }
    if (decrease <= opt.f_tolerance * std::abs(cur.f) ||
        cur.g.lpNorm<Eigen::Infinity>() <= opt.g_tolerance * g0) {
      result.converged = true;
      break;
    }
  }
  result.x = cur.x;
  result.f = cur.f;
  return result;
}

}  // namespace polyhex
