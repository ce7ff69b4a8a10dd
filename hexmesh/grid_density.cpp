#include "grid_density.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace polyhex {
namespace {

int bin_of(const AxisDensity& d, double x) {
  const int n = static_cast<int>(d.bins.size());
  const int b = static_cast<int>(std::floor((x - d.lo) / (d.hi - d.lo) * n));
  return std::clamp(b, 0, n - 1);
}

}  // namespace

double AxisDensity::integral(double a, double b) const {
  const int n = static_cast<int>(bins.size());
  const double width = (hi - lo) / n;
  double sum = 0;
  // Beyond [lo, hi] the end bins' values.
  if (a < lo) sum += bins.front() * (std::min(b, lo) - a), a = std::min(b, lo);
  if (b > hi) sum += bins.back() * (b - std::max(a, hi)), b = std::max(a, hi);
  for (int i = bin_of(*this, a); i < n && a < b; ++i) {
    const double end = std::min(b, lo + (i + 1) * width);
    sum += bins[static_cast<size_t>(i)] * (end - a);
    a = end;
  }
  return sum;
}

std::vector<double> AxisDensity::edges_within(double a, double b) const {
  std::vector<double> out;
  const int n = static_cast<int>(bins.size());
  const double width = (hi - lo) / n;
  for (int i = 1; i < n; ++i) {
    const double e = lo + i * width;
    if (e > a && e < b) out.push_back(e);
  }
  return out;
}

std::array<AxisDensity, 3> grid_density(const TetMesh& tets, const Eigen::MatrixX3d& image, double cell_size,
                                        const GridDensityOptions& opt) {
  if (image.rows() != tets.V.rows()) throw InvalidInput("grid density: the image needs one row per tet vertex");
  if (!(cell_size > 0)) throw InvalidInput("grid density: the cell size must be positive");
  const Eigen::Index n = tets.T.rows();
  // Per tet: image volume, centroid, the solid's length per unit of polycube along each axis.
  Eigen::VectorXd weight(n);
  Eigen::MatrixX3d centre(n, 3), stretch(n, 3);
  for (Eigen::Index t = 0; t < n; ++t) {
    const Eigen::Matrix3d U = tet_edge_matrix(image, tets.T, t);
    const double det = U.determinant();
    weight[t] = det > 0 ? det / 6 : 0;  // inverted or flat image tets say nothing about the spacing
    centre.row(t) = 0.25 * (image.row(tets.T(t, 0)) + image.row(tets.T(t, 1)) + image.row(tets.T(t, 2)) +
                            image.row(tets.T(t, 3)));
    if (det > 0)
      stretch.row(t) = (tet_edge_matrix(tets.V, tets.T, t) * U.inverse()).colwise().norm();
    else
      stretch.row(t).setOnes();
  }
  const double total = weight.sum();
  if (!(total > 0)) throw InvalidInput("grid density: the image has no positive tet");
  std::array<AxisDensity, 3> out;
  for (int a = 0; a < 3; ++a) {
    AxisDensity& d = out[static_cast<size_t>(a)];
    d.lo = image.col(a).minCoeff();
    d.hi = image.col(a).maxCoeff();
    const int bins = std::max(1, static_cast<int>(std::lround((d.hi - d.lo) / (opt.bin * cell_size))));
    std::vector<double> sum(static_cast<size_t>(bins), 0.0), mass(static_cast<size_t>(bins), 0.0);
    d.bins.assign(static_cast<size_t>(bins), 1.0);
    for (Eigen::Index t = 0; t < n; ++t) {
      const size_t b = static_cast<size_t>(bin_of(d, centre(t, a)));
      sum[b] += weight[t] * std::pow(stretch(t, a), opt.power);
      mass[b] += weight[t];
    }
    // Empty bins take the next filled one's value (the last one's beyond it).
    int last = -1;
    for (int b = 0; b < bins; ++b)
      if (mass[static_cast<size_t>(b)] > 0) {
        const double v = std::pow(sum[static_cast<size_t>(b)] / mass[static_cast<size_t>(b)], 1 / opt.power);
        for (int e = last + 1; e <= b; ++e) d.bins[static_cast<size_t>(e)] = v;
        last = b;
      }
    for (int e = last + 1; e < bins && last >= 0; ++e) d.bins[static_cast<size_t>(e)] = d.bins[static_cast<size_t>(last)];
    for (int pass = 0; pass < opt.smoothing && bins > 2; ++pass) {
      std::vector<double> s = d.bins;
      for (int b = 0; b < bins; ++b)
        s[static_cast<size_t>(b)] = 0.25 * d.bins[static_cast<size_t>(std::max(b - 1, 0))] + 0.5 * d.bins[static_cast<size_t>(b)] +
                                    0.25 * d.bins[static_cast<size_t>(std::min(b + 1, bins - 1))];
      d.bins = std::move(s);
    }
    // Clamped around, then scaled to, a volume-weighted mean of 1.
    auto mean = [&] {
      double m = 0;
      for (int b = 0; b < bins; ++b) m += d.bins[static_cast<size_t>(b)] * mass[static_cast<size_t>(b)];
      return m / total;
    };
    const double m = mean();
    for (double& v : d.bins) v = std::clamp(std::max(v, opt.floor * m), m / opt.max_ratio, m * opt.max_ratio);
    const double scale = 1 / mean();
    for (double& v : d.bins) v *= scale;
    // Uniform (every bin floored, or an affine map): exactly 1, so that quantize() spaces the
    // axis as without a density, bit for bit.
    const auto [low, high] = std::minmax_element(d.bins.begin(), d.bins.end());
    if (*high - *low <= 1e-12 * *high) d.bins.assign(d.bins.size(), 1.0);
  }
  return out;
}

double density_volume_factor(const TetMesh& tets, const Eigen::MatrixX3d& image, const std::array<AxisDensity, 3>& density) {
  double sum = 0, total = 0;
  for (Eigen::Index t = 0; t < tets.T.rows(); ++t) {
    const double det = tet_edge_matrix(image, tets.T, t).determinant();
    if (det <= 0) continue;
    const Eigen::RowVector3d c = 0.25 * (image.row(tets.T(t, 0)) + image.row(tets.T(t, 1)) + image.row(tets.T(t, 2)) +
                                         image.row(tets.T(t, 3)));
    double p = 1;
    for (int a = 0; a < 3; ++a) {
      const AxisDensity& d = density[static_cast<size_t>(a)];
      p *= d.bins[static_cast<size_t>(bin_of(d, c[a]))];
    }
    sum += det * p;
    total += det;
  }
  return total > 0 ? sum / total : 1.0;
}

}  // namespace polyhex
