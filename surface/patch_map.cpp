#include "patch_map.h"

#include <Eigen/SVD>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "core/axis.h"
#include "core/cholesky_solver.h"
#include "core/error.h"

namespace polyhex {
namespace {

bool folded(const Eigen::MatrixX3d& U, const Eigen::MatrixX3i& F, const std::vector<int>& tris, const Eigen::Vector3d& n) {
  for (int t : tris) {
    const Eigen::Vector3d a = U.row(F(t, 0)), b = U.row(F(t, 1)), c = U.row(F(t, 2));
    if ((b - a).cross(c - a).dot(n) <= 0) return true;
  }
  return false;
}

uint64_t mix(uint64_t h, uint64_t v) {  // splitmix64 finalizer over h ^ v
  uint64_t z = h ^ (v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
uint64_t bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

}  // namespace

const PatchMapCache::Entry* PatchMapCache::find(uint64_t key) const {
  const auto it = entries_.find(key);
  return it == entries_.end() ? nullptr : &it->second;
}

void PatchMapCache::insert(uint64_t key, Entry entry) {
  if (entries_.size() >= 20000) entries_.clear();  // a bound on memory; the recent patches come back soon
  entries_[key] = std::move(entry);
}

PatchMapResult map_patches(const SurfaceLayout& layout, const PolycubeDomain& d, PatchMapCache* cache) {
  const TriMesh& m = layout.mesh;
  const Eigen::Index nv = m.V.rows();
  PatchMapResult out;
  out.U = Eigen::MatrixX3d::Constant(nv, 3, std::numeric_limits<double>::quiet_NaN());
  std::vector<char> fixed(nv, 0);
  // Boundary: every path by arc length onto its edge.
  for (Eigen::Index e = 0; e < d.E.rows(); ++e) {
    const auto& p = layout.paths[e];
    std::vector<double> s(p.size(), 0.0);
    for (size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (m.V.row(p[i]) - m.V.row(p[i - 1])).norm();
    const Eigen::RowVector3d A = d.V.row(d.E(e, 0)), B = d.V.row(d.E(e, 1));
    for (size_t i = 0; i < p.size(); ++i) {
      const double t = s.back() > 0 ? s[i] / s.back() : double(i) / double(p.size() - 1);
      out.U.row(p[i]) = (1 - t) * A + t * B;
      fixed[p[i]] = 1;
    }
  }
  out.cotangent.assign(static_cast<size_t>(d.Q.rows()), 1);
  std::vector<std::vector<int>> tris(d.Q.rows());
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) tris[layout.face_patch[f]].push_back(static_cast<int>(f));
  // Index of each interior vertex of the patch at hand among its interior vertices (-1 outside it).
  std::vector<int> local(static_cast<size_t>(nv), -1);
  std::vector<int> interior;
  for (Eigen::Index q = 0; q < d.Q.rows(); ++q) {
    for (int v : interior) local[static_cast<size_t>(v)] = -1;
    interior.clear();
    for (int t : tris[q])
      for (int k = 0; k < 3; ++k) {
        const int v = m.F(t, k);
        if (!fixed[v] && local[static_cast<size_t>(v)] < 0) {
          local[static_cast<size_t>(v)] = static_cast<int>(interior.size());
          interior.push_back(v);
        }
      }
    if (interior.empty()) continue;
    uint64_t key = mix(static_cast<uint64_t>(q), tris[q].size());
    if (cache) {
      for (int t : tris[q])
        for (int k = 0; k < 3; ++k) {
          const int v = m.F(t, k);
          for (int c = 0; c < 3; ++c) key = mix(key, bits(m.V(v, c)));
          if (fixed[v])
            for (int c = 0; c < 3; ++c) key = mix(key, bits(out.U(v, c)));
        }
      if (const PatchMapCache::Entry* hit = cache->find(key)) {
        ++cache->hits;
        for (size_t i = 0; i < interior.size(); ++i) out.U.row(interior[i]) = hit->interior.row(static_cast<Eigen::Index>(i));
        out.positive_weight_patches += hit->positive_weights;
        out.reweighted_patches += hit->reweighted;
        out.cotangent[q] = !hit->positive_weights && !hit->reweighted;
        continue;
      }
      ++cache->misses;
    }
    const int positive_before = out.positive_weight_patches, reweighted_before = out.reweighted_patches;
    const Eigen::Vector3d normal = label_normal(d.axis[q]);
    const int plane_axis = label_axis(d.axis[q]);
    const double plane = d.V(d.Q(q, 0), plane_axis);
    const auto& T = tris[q];
    // Cotangent weight of the edge opposite corner k of each patch triangle.
    std::vector<std::array<double, 3>> cot_w(T.size());
    double mean = 0;
    for (size_t i = 0; i < T.size(); ++i) {
      const Eigen::Vector3d w = half_cotangents(m, T[i]);
      for (int k = 0; k < 3; ++k) {
        cot_w[i][k] = w[k];
        mean += std::abs(w[k]);
      }
    }
    mean /= std::max<double>(1.0, 3.0 * T.size());
    // Solves the patch with weights w(i, k) for the edge opposite corner k of triangle i; false if singular.
    auto solve = [&](const auto& w) {
      std::vector<Eigen::Triplet<double>> trip;
      Eigen::MatrixXd B = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(interior.size()), 3);
      for (size_t i = 0; i < T.size(); ++i)
        for (int k = 0; k < 3; ++k) {
          const int x0 = m.F(T[i], (k + 1) % 3), y0 = m.F(T[i], (k + 2) % 3);
          const double wk = w(i, k);
          for (const auto& [x, y] : {std::pair{x0, y0}, std::pair{y0, x0}}) {
            if (fixed[x]) continue;
            const int ix = local[static_cast<size_t>(x)];
            trip.emplace_back(ix, ix, wk);
            if (fixed[y]) B.row(ix) += wk * out.U.row(y);
            else trip.emplace_back(ix, local[static_cast<size_t>(y)], -wk);
          }
        }
      Eigen::SparseMatrix<double> L(static_cast<Eigen::Index>(interior.size()), static_cast<Eigen::Index>(interior.size()));
      L.setFromTriplets(trip.begin(), trip.end());
      Eigen::MatrixXd X;
      try {
        X = CholeskySolver(L).solve(B);
      } catch (const SolverError&) {
        return false;
      }
      for (size_t i = 0; i < interior.size(); ++i) {
        out.U.row(interior[i]) = X.row(static_cast<Eigen::Index>(i));
        out.U(interior[i], plane_axis) = plane;  // the facet plane coordinate is constant; keep it exact
      }
      return true;
    };
    auto positive = [&](size_t i, int k) { return std::max(cot_w[i][k], 1e-3 * mean); };
    if (!solve([&](size_t i, int k) { return cot_w[i][k]; }) || folded(out.U, m.F, T, normal)) {
      ++out.positive_weight_patches;
      if (!solve(positive) || folded(out.U, m.F, T, normal))
        throw MeshingError("patch map: facet " + std::to_string(q) + " folds even with positive weights");
    }
    // Crowding: a harmonic map of a long protrusion squeezes it exponentially. Where triangles are
    // crushed, reweight the edges by the stretch at their ends (after Yoshizawa et al. 2004, made
    // symmetric), which keeps the weights positive and so the map bijective.
    auto worst_ratio = [&](std::vector<double>* vertex_stretch) {
      double area_s = 0, area_u = 0;
      std::vector<double> as(T.size()), au(T.size());
      for (size_t i = 0; i < T.size(); ++i) {
        const int t = T[i];
        as[i] = 0.5 * (m.V.row(m.F(t, 1)) - m.V.row(m.F(t, 0))).cross(m.V.row(m.F(t, 2)) - m.V.row(m.F(t, 0))).norm();
        au[i] = 0.5 * (out.U.row(m.F(t, 1)) - out.U.row(m.F(t, 0))).cross(out.U.row(m.F(t, 2)) - out.U.row(m.F(t, 0))).norm();
        area_s += as[i];
        area_u += au[i];
      }
      double worst = std::numeric_limits<double>::infinity();
      std::unordered_map<int, std::pair<double, double>> acc;  // vertex -> (sum A sigma^2, sum A)
      for (size_t i = 0; i < T.size(); ++i) {
        const double ratio = (au[i] / area_u) / std::max(as[i] / area_s, 1e-300);
        worst = std::min(worst, ratio);
        if (vertex_stretch) {
          const double sigma2 = 1.0 / std::max(ratio, 1e-30);  // surface area per image area
          for (int k = 0; k < 3; ++k) {
            auto& [num, den] = acc[m.F(T[i], k)];
            num += as[i] * sigma2;
            den += as[i];
          }
        }
      }
      if (vertex_stretch)
        for (const auto& [v, nd] : acc) (*vertex_stretch)[v] = std::sqrt(nd.first / nd.second);
      return worst;
    };
    std::vector<double> stretch(nv, 1.0);
    double worst = worst_ratio(&stretch);
    if (worst < 1e-3) {
      ++out.reweighted_patches;
      std::vector<double> scale(T.size() * 3, 1.0);
      for (int iteration = 0; iteration < 12 && worst < 1e-1; ++iteration) {
        for (size_t i = 0; i < T.size(); ++i)
          for (int k = 0; k < 3; ++k) {
            const int x = m.F(T[i], (k + 1) % 3), y = m.F(T[i], (k + 2) % 3);
            scale[3 * i + k] /= std::sqrt(stretch[x] * stretch[y]);
          }
        const Eigen::MatrixX3d before = out.U;
        if (!solve([&](size_t i, int k) { return positive(i, k) * scale[3 * i + k]; }) || folded(out.U, m.F, T, normal)) {
          out.U = before;
          break;
        }
        const double next = worst_ratio(&stretch);
        if (next <= worst) {
          out.U = before;
          break;
        }
        worst = next;
      }
    }
    out.cotangent[q] = out.positive_weight_patches == positive_before && out.reweighted_patches == reweighted_before;
    if (cache) {
      PatchMapCache::Entry entry;
      entry.interior.resize(static_cast<Eigen::Index>(interior.size()), 3);
      for (size_t i = 0; i < interior.size(); ++i) entry.interior.row(static_cast<Eigen::Index>(i)) = out.U.row(interior[i]);
      entry.positive_weights = out.positive_weight_patches > positive_before;
      entry.reweighted = out.reweighted_patches > reweighted_before;
      cache->insert(key, std::move(entry));
    }
  }
  return out;
}

int flipped_triangles(const SurfaceLayout& layout, const PolycubeDomain& d, const Eigen::MatrixX3d& U) {
  int n = 0;
  const auto& F = layout.mesh.F;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::Vector3d a = U.row(F(t, 0)), b = U.row(F(t, 1)), c = U.row(F(t, 2));
    if ((b - a).cross(c - a).dot(label_normal(d.axis[layout.face_patch[t]])) <= 0) ++n;
  }
  return n;
}

int degenerate_images(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& U) {
  const double diag = bounding_box_diagonal(U);
  int n = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    n += 0.5 * (U.row(F(t, 1)) - U.row(F(t, 0))).cross(U.row(F(t, 2)) - U.row(F(t, 0))).norm() <= 1e-14 * diag * diag;
  return n;
}

Distortion map_distortion(const TriMesh& s, const Eigen::MatrixX3d& U) {
  const Eigen::Index nf = s.F.rows();
  Distortion out;
  out.per_triangle_angle.resize(nf);
  out.per_triangle_area.resize(nf);
  double area_s = 0, area_u = 0;
  for (Eigen::Index t = 0; t < nf; ++t) {
    area_s += 0.5 * (s.V.row(s.F(t, 1)) - s.V.row(s.F(t, 0))).cross(s.V.row(s.F(t, 2)) - s.V.row(s.F(t, 0))).norm();
    area_u += 0.5 * (U.row(s.F(t, 1)) - U.row(s.F(t, 0))).cross(U.row(s.F(t, 2)) - U.row(s.F(t, 0))).norm();
  }
  const double scale = area_u > 0 ? std::sqrt(area_s / area_u) : 1.0;
  // A triangle in its own plane: (|e1|, 0) and (e2.x, e2.y).
  auto frame = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const Eigen::Vector3d e1 = b - a, e2 = c - a;
    const Eigen::Vector3d x = e1.normalized(), y = e1.cross(e2).cross(e1).normalized();
    Eigen::Matrix2d M;
    M << e1.norm(), e2.dot(x), 0, e2.dot(y);
    return M;
  };
  double wsum = 0;
  for (Eigen::Index t = 0; t < nf; ++t) {
    const Eigen::Vector3d a = s.V.row(s.F(t, 0)), b = s.V.row(s.F(t, 1)), c = s.V.row(s.F(t, 2));
    const double A = 0.5 * (b - a).cross(c - a).norm();
    const Eigen::Matrix2d X = frame(a, b, c);
    const Eigen::Matrix2d Y = frame(scale * U.row(s.F(t, 0)).transpose(), scale * U.row(s.F(t, 1)).transpose(),
                                    scale * U.row(s.F(t, 2)).transpose());
    const Eigen::Vector2d sv = Eigen::JacobiSVD<Eigen::Matrix2d>(Y * X.inverse()).singularValues();
    if (!(A > 0) || !(sv[1] > 0) || !sv.allFinite()) {
      out.per_triangle_angle[t] = out.per_triangle_area[t] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    out.per_triangle_angle[t] = 0.5 * (sv[0] / sv[1] + sv[1] / sv[0]);
    out.per_triangle_area[t] = 0.5 * (sv[0] * sv[1] + 1 / (sv[0] * sv[1]));
    out.angle += A * out.per_triangle_angle[t];
    out.area += A * out.per_triangle_area[t];
    wsum += A;
  }
  if (wsum > 0) out.angle /= wsum, out.area /= wsum;
  return out;
}

}  // namespace polyhex
