#include "hex_quality.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>

#include "core/error.h"

namespace polyhex {
namespace {


// Returns false when an edge is shorter than verdict's DBL_MIN threshold.
bool normalized_det(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double& out) {
  const double la = a.squaredNorm(), lb = b.squaredNorm(), lc = c.squaredNorm();
  if (la <= DBL_MIN || lb <= DBL_MIN || lc <= DBL_MIN) return false;
  out = a.dot(b.cross(c)) / std::sqrt(la * lb * lc);
  return true;
}

}  // namespace

double hex_scaled_jacobian(const Eigen::Matrix<double, 8, 3>& X) {
  auto p = [&](int i) { return Eigen::Vector3d(X.row(i).transpose()); };
  // Centre: the principal axes of the trilinear map (verdict's calc_hex_efg 1, 2, 3).
  const Eigen::Vector3d xi = (p(1) - p(0)) + (p(2) - p(3)) + (p(5) - p(4)) + (p(6) - p(7));
  const Eigen::Vector3d eta = (p(3) - p(0)) + (p(2) - p(1)) + (p(7) - p(4)) + (p(6) - p(5));
  const Eigen::Vector3d zeta = (p(4) - p(0)) + (p(5) - p(1)) + (p(6) - p(2)) + (p(7) - p(3));
  double sj = 0, best = DBL_MAX;
  if (!normalized_det(xi, eta, zeta, sj)) return -1.0;
  best = sj;
  for (const auto& c : kHexCornerFrames) {
    if (!normalized_det(p(c[1]) - p(c[0]), p(c[2]) - p(c[0]), p(c[3]) - p(c[0]), sj)) return -1.0;
    best = std::min(best, sj);
  }
  return std::clamp(best, -1.0, 1.0);
}

Eigen::VectorXd scaled_jacobians(const HexMesh& mesh) {
  Eigen::VectorXd sj(mesh.H.rows());
  Eigen::Matrix<double, 8, 3> X;
  for (Eigen::Index h = 0; h < mesh.H.rows(); ++h) {
    for (int k = 0; k < 8; ++k) X.row(k) = mesh.V.row(mesh.H(h, k));
    sj[h] = hex_scaled_jacobian(X);
  }
  return sj;
}

QualityReport quality_report(const Eigen::VectorXd& sj) {
  QualityReport r;
  r.cells = static_cast<int>(sj.size());
  if (sj.size() == 0) return r;
  r.min = sj.minCoeff();
  r.max = sj.maxCoeff();
  r.mean = sj.mean();
  r.stdev = std::sqrt((sj.array() - r.mean).square().mean());
  for (double q : sj) {
    if (q <= 0) ++r.inverted;
    const int bin = std::clamp(static_cast<int>(std::floor((q + 1.0) / 0.2)), 0, 9);
    ++r.histogram[bin];
  }
  return r;
}

WorstHex worst_hex(const HexMesh& mesh, const Eigen::VectorXd& sj) {
  if (sj.size() != mesh.H.rows())
    throw InvalidInput("worst_hex: " + std::to_string(sj.size()) + " scaled Jacobians for " + std::to_string(mesh.H.rows()) +
                       " hexes");
  WorstHex w;
  if (sj.size() == 0) return w;
  w.scaled_jacobian = sj.minCoeff(&w.index);
  for (int k = 0; k < 8; ++k) w.centre += mesh.V.row(mesh.H(w.index, k)).transpose() / 8;
  return w;
}

}  // namespace polyhex
