#include "tet_locator.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace polyhex {

TetLocator::TetLocator(const Eigen::MatrixX3d& V, const Eigen::MatrixX4i& T) : V_(V), T_(T) {
  if (T.rows() == 0) throw InvalidInput("tet locator: no tets");
  lo_ = V.colwise().minCoeff().transpose();
  const Eigen::Vector3d extent = V.colwise().maxCoeff().transpose() - lo_;
  // About one tet per bucket on average.
  size_ = std::max(std::cbrt(std::max(extent.prod(), 1e-300) / static_cast<double>(T.rows())), 1e-12 * extent.maxCoeff());
  dims_ = ((extent / size_).array().floor().cast<int>() + 1).cwiseMin(1024);
  size_ = std::max(size_, (extent.array() / dims_.cast<double>().array()).maxCoeff());
  const long long nb = static_cast<long long>(dims_.x()) * dims_.y() * dims_.z();
  std::vector<int> count(static_cast<size_t>(nb) + 1, 0);
  auto each_bucket = [&](int t, auto&& f) {
    Eigen::Vector3d a = V.row(T(t, 0)).transpose(), b = a;
    for (int k = 1; k < 4; ++k) {
      a = a.cwiseMin(V.row(T(t, k)).transpose());
      b = b.cwiseMax(V.row(T(t, k)).transpose());
    }
    const Eigen::Vector3i i0 = bucket(a), i1 = bucket(b);
    for (int z = i0.z(); z <= i1.z(); ++z)
      for (int y = i0.y(); y <= i1.y(); ++y)
        for (int x = i0.x(); x <= i1.x(); ++x) f(x + static_cast<long long>(dims_.x()) * (y + static_cast<long long>(dims_.y()) * z));
  };
  for (int t = 0; t < T.rows(); ++t) each_bucket(t, [&](long long b) { ++count[b + 1]; });
  for (long long b = 0; b < nb; ++b) count[b + 1] += count[b];
  start_ = count;
  items_.resize(static_cast<size_t>(count[nb]));
  std::vector<int> fill(count.begin(), count.end() - 1);
  for (int t = 0; t < T.rows(); ++t) each_bucket(t, [&](long long b) { items_[fill[b]++] = t; });
}

Eigen::Vector3i TetLocator::bucket(const Eigen::Vector3d& p) const {
  const Eigen::Vector3i i = ((p - lo_) / size_).array().floor().cast<int>();
  return i.cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones());
}

Eigen::Vector4d TetLocator::barycentric(int t, const Eigen::Vector3d& p) const {
  const Eigen::Vector3d a = V_.row(T_(t, 0)).transpose();
  Eigen::Matrix3d M;
  for (int k = 0; k < 3; ++k) M.col(k) = V_.row(T_(t, k + 1)).transpose() - a;
  const Eigen::Vector3d w = M.partialPivLu().solve(p - a);
  return {1 - w.sum(), w[0], w[1], w[2]};
}

TetLocator::Hit TetLocator::locate(const Eigen::Vector3d& p) const {
  Hit best;
  best.outside = std::numeric_limits<double>::infinity();
  const Eigen::Vector3i c = bucket(p);
  for (int ring = 0; ring <= 2 && best.outside > 0; ++ring) {
    for (int z = c.z() - ring; z <= c.z() + ring; ++z)
      for (int y = c.y() - ring; y <= c.y() + ring; ++y)
        for (int x = c.x() - ring; x <= c.x() + ring; ++x) {
          if (std::max({std::abs(x - c.x()), std::abs(y - c.y()), std::abs(z - c.z())}) != ring) continue;
          if (x < 0 || y < 0 || z < 0 || x >= dims_.x() || y >= dims_.y() || z >= dims_.z()) continue;
          const long long b = x + static_cast<long long>(dims_.x()) * (y + static_cast<long long>(dims_.y()) * z);
          for (int i = start_[b]; i < start_[b + 1]; ++i) {
            const Eigen::Vector4d w = barycentric(items_[i], p);
            const double out = std::max(0.0, -w.minCoeff());
            if (w.allFinite() && out < best.outside) {
              best.outside = out;
              best.tet = items_[i];
              best.barycentric = w;
              if (out == 0) break;
            }
          }
        }
  }
  if (best.tet < 0) throw MeshingError("tet locator: no tet near the point");
  best.barycentric = best.barycentric.cwiseMax(0.0);
  best.barycentric /= best.barycentric.sum();
  return best;
}

}  // namespace polyhex
