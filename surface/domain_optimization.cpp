#include "domain_optimization.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/axis.h"
#include "core/progress.h"

namespace polyhex {

DomainEnergy::DomainEnergy(const PolycubeDomain& d, const MapEnergy& energy, double alpha, double penalty)
    : alpha_(alpha) {
  const Eigen::Index nc = d.V.rows();
  index_.resize(nc, 3);
  const double extent = std::max(1e-300, (d.V.colwise().maxCoeff() - d.V.colwise().minCoeff()).maxCoeff());
  int variables = 0;
  for (int i = 0; i < 3; ++i) {
    std::vector<Eigen::Index> order(static_cast<size_t>(nc));
    for (Eigen::Index c = 0; c < nc; ++c) order[static_cast<size_t>(c)] = c;
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return d.V(a, i) < d.V(b, i); });
    auto& coords = coordinates_[static_cast<size_t>(i)];
    for (Eigen::Index c : order) {
      if (coords.empty() || d.V(c, i) - coords.back() > 1e-9 * extent) coords.push_back(d.V(c, i));
      index_(c, i) = static_cast<int>(coords.size()) - 1;
    }
    offset_[static_cast<size_t>(i)] = variables;
    variables += static_cast<int>(coords.size()) - 1;
  }
  beta0_.resize(variables);
  for (int i = 0; i < 3; ++i) {
    const auto& coords = coordinates_[static_cast<size_t>(i)];
    for (size_t j = 0; j + 1 < coords.size(); ++j) beta0_[offset_[static_cast<size_t>(i)] + static_cast<Eigen::Index>(j)] = coords[j + 1] - coords[j];
  }
  for (Eigen::Index q = 0; q < d.Q.rows(); ++q) {
    const int t = label_axis(d.axis[q]);
    Facet f{};
    double side0[2];
    for (int s = 0; s < 2; ++s) {
      const int a = (t + 1 + s) % 3;
      f.axis[s] = a;
      f.lo[s] = std::numeric_limits<int>::max();
      f.hi[s] = -1;
      for (int k = 0; k < 4; ++k) {
        f.lo[s] = std::min(f.lo[s], index_(d.Q(q, k), a));
        f.hi[s] = std::max(f.hi[s], index_(d.Q(q, k), a));
      }
      side0[s] = side(beta0_, a, f.lo[s], f.hi[s]);
      f.c[s] = energy.harmonic(q, a) / (side0[s] * side0[s]);
    }
    const double a0 = side0[0] * side0[1];
    f.c_area = energy.area[q] / (a0 * a0);
    area0_ += a0;
    facets_.push_back(f);
  }
  lambda_ = penalty * distortion(beta0_) / (area0_ * area0_);
}

double DomainEnergy::side(const Eigen::VectorXd& beta, int axis, int lo, int hi) const {
  return beta.segment(offset_[static_cast<size_t>(axis)] + lo, hi - lo).sum();
}

double DomainEnergy::total_area(const Eigen::VectorXd& beta) const {
  double area = 0;
  for (const Facet& f : facets_) area += side(beta, f.axis[0], f.lo[0], f.hi[0]) * side(beta, f.axis[1], f.lo[1], f.hi[1]);
  return area;
}

double DomainEnergy::distortion(const Eigen::VectorXd& beta) const {
  double e = 0;
  for (const Facet& f : facets_) {
    const double w = side(beta, f.axis[0], f.lo[0], f.hi[0]), h = side(beta, f.axis[1], f.lo[1], f.hi[1]);
    e += f.c[0] * w * w + f.c[1] * h * h + alpha_ * f.c_area * w * w * h * h;
  }
  return e;
}

double DomainEnergy::value(const Eigen::VectorXd& beta, Eigen::VectorXd* grad) const {
  const double residual = total_area(beta) - area0_;
  double e = distortion(beta) + lambda_ * residual * residual;
  if (grad) {
    grad->setZero(beta.size());
    for (const Facet& f : facets_) {
      const double w = side(beta, f.axis[0], f.lo[0], f.hi[0]), h = side(beta, f.axis[1], f.lo[1], f.hi[1]);
      const double dw = 2 * f.c[0] * w + 2 * alpha_ * f.c_area * w * h * h + 2 * lambda_ * residual * h;
      const double dh = 2 * f.c[1] * h + 2 * alpha_ * f.c_area * w * w * h + 2 * lambda_ * residual * w;
      grad->segment(offset_[static_cast<size_t>(f.axis[0])] + f.lo[0], f.hi[0] - f.lo[0]).array() += dw;
      grad->segment(offset_[static_cast<size_t>(f.axis[1])] + f.lo[1], f.hi[1] - f.lo[1]).array() += dh;
    }
  }
  return e;
}

Eigen::MatrixX3d DomainEnergy::corners(const Eigen::VectorXd& beta) const {
  Eigen::MatrixX3d V(index_.rows(), 3);
  for (int i = 0; i < 3; ++i) {
    const auto& coords = coordinates_[static_cast<size_t>(i)];
    std::vector<double> partial(coords.size(), coords.front());
    for (size_t j = 1; j < coords.size(); ++j) partial[j] = partial[j - 1] + beta[offset_[static_cast<size_t>(i)] + static_cast<Eigen::Index>(j) - 1];
    for (Eigen::Index c = 0; c < V.rows(); ++c) V(c, i) = partial[static_cast<size_t>(index_(c, i))];
  }
  return V;
}

DomainOptimization optimize_domain(const PolycubeDomain& d, const MapEnergy& energy, const DomainOptimizationOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  const DomainEnergy model(d, energy, opt.alpha, opt.penalty);
  const Eigen::VectorXd& beta0 = model.initial();
  DomainOptimization out;
  out.variables = static_cast<int>(beta0.size());
  out.energy_before = model.distortion(beta0);
  const Eigen::VectorXd lower = opt.min_segment_fraction * beta0;
  const Eigen::VectorXd upper = Eigen::VectorXd::Constant(beta0.size(), std::numeric_limits<double>::infinity());
  const ProjectedGradientResult r = minimize_projected_gradient(
      [&](const Eigen::VectorXd& beta, Eigen::VectorXd& g) { return model.value(beta, &g); }, beta0, lower, upper,
      opt.solver);
  Eigen::VectorXd beta = r.x * std::sqrt(model.total_area(beta0) / model.total_area(r.x));
  out.iterations = r.iterations;
  out.evaluations = r.evaluations;
  out.energy_after = model.distortion(beta);
  if (!(out.energy_after < out.energy_before)) {  // rounding or the area rescaling undid the gain
    beta = beta0;
    out.energy_after = out.energy_before;
  }
  out.max_change = ((beta - beta0).array() / beta0.array()).abs().maxCoeff();
  out.V = model.corners(beta);
  const Eigen::RowVector3d centre0 = 0.5 * (d.V.colwise().minCoeff() + d.V.colwise().maxCoeff());
  const Eigen::RowVector3d centre = 0.5 * (out.V.colwise().minCoeff() + out.V.colwise().maxCoeff());
  out.V.rowwise() += centre0 - centre;
  out.seconds = seconds_since(start);
  return out;
}

}  // namespace polyhex
