#include "corner_optimization.h"

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "core/cholesky_solver.h"
#include "core/error.h"
#include "core/progress.h"
#include "surface/derivative_free.h"
#include "surface/map_energy.h"

namespace polyhex {
namespace {

uint64_t edge_key(int a, int b) { return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b); }

// A disk-shaped neighbourhood of a corner mapped to the unit disk: boundary by arc length onto
// the circle, interior by a harmonic map with positive (clamped cotangent) weights, so bijective.
class Chart {
 public:
  // `origin`: the corner's current position, in one of the triangles.
  Chart(const TriMesh& s, std::vector<int> tris, const Eigen::Vector3d& origin)
      : s_(s), tris_(std::move(tris)), origin_(origin) {
    build();
  }

  // The surface point at chart coordinates r, or nothing outside the chart's polygon.
  std::optional<Eigen::Vector3d> point(const Eigen::Vector2d& r) const {
    for (int t : tris_) {
      const Eigen::Vector2d a = uv(s_.F(t, 0)), b = uv(s_.F(t, 1)), c = uv(s_.F(t, 2));
      const double area = cross(b - a, c - a);
      if (!(area > 0)) continue;
      const double w0 = cross(b - r, c - r) / area, w1 = cross(c - r, a - r) / area, w2 = 1 - w0 - w1;
      if (w0 >= -1e-12 && w1 >= -1e-12 && w2 >= -1e-12)
        return Eigen::Vector3d(w0 * s_.V.row(s_.F(t, 0)) + w1 * s_.V.row(s_.F(t, 1)) + w2 * s_.V.row(s_.F(t, 2)));
    }
    return std::nullopt;
  }

  // Chart coordinates of the surface point p of the chart (its closest point on the chart's triangles).
  Eigen::Vector2d coordinates(const Eigen::Vector3d& p) const {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2d r = Eigen::Vector2d::Zero();
    for (int t : tris_) {
      const Eigen::Vector3d a = s_.V.row(s_.F(t, 0)), b = s_.V.row(s_.F(t, 1)), c = s_.V.row(s_.F(t, 2));
      const Eigen::Vector3d w = closest_barycentric(p, a, b, c);
      const double d = (w[0] * a + w[1] * b + w[2] * c - p).squaredNorm();
      if (d < best) best = d, r = w[0] * uv(s_.F(t, 0)) + w[1] * uv(s_.F(t, 1)) + w[2] * uv(s_.F(t, 2));
    }
    return r;
  }

  // The surface point at r, or at the last chart point on the way from `from` to r, or the origin
  // (when `from` itself falls in no triangle: a chart triangle crushed by round-off).
  Eigen::Vector3d clamped_point(const Eigen::Vector2d& from, const Eigen::Vector2d& r) const {
    if (!r.allFinite()) return origin_;
    if (auto p = point(r)) return *p;
    double inside = 0, outside = 1;
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (inside + outside);
      (point(from + mid * (r - from)) ? inside : outside) = mid;
    }
    if (auto p = point(from + inside * (r - from))) return *p;
    return origin_;
  }

 private:
  static double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
  Eigen::Vector2d uv(int v) const { return uv_.row(local_.at(v)).transpose(); }

  void build() {
    std::unordered_set<uint64_t> directed;
    for (int t : tris_)
      for (int k = 0; k < 3; ++k) directed.insert(edge_key(s_.F(t, k), s_.F(t, (k + 1) % 3)));
    std::unordered_map<int, int> next;  // boundary: vertex -> next vertex, interior on the left
    for (int t : tris_)
      for (int k = 0; k < 3; ++k) {
        const int a = s_.F(t, k), b = s_.F(t, (k + 1) % 3);
        if (!directed.count(edge_key(b, a))) next[a] = b;
        local_.emplace(a, static_cast<int>(local_.size()));
      }
    std::vector<int> loop{next.begin()->first};
    while (next.at(loop.back()) != loop.front()) loop.push_back(next.at(loop.back()));
    std::vector<double> s(loop.size() + 1, 0.0);
    for (size_t i = 0; i < loop.size(); ++i)
      s[i + 1] = s[i] + (s_.V.row(loop[(i + 1) % loop.size()]) - s_.V.row(loop[i])).norm();
    uv_ = Eigen::MatrixX2d::Zero(static_cast<Eigen::Index>(local_.size()), 2);
    std::vector<char> on_boundary(local_.size(), 0);
    for (size_t i = 0; i < loop.size(); ++i) {
      const double angle = 2 * M_PI * s[i] / s.back();
      uv_.row(local_.at(loop[i])) << std::cos(angle), std::sin(angle);
      on_boundary[static_cast<size_t>(local_.at(loop[i]))] = 1;
    }
    std::vector<int> interior_of(local_.size(), -1);
    int ni = 0;
    for (size_t v = 0; v < local_.size(); ++v)
      if (!on_boundary[v]) interior_of[v] = ni++;
    if (ni == 0) return;
    std::vector<Eigen::Triplet<double>> trip;
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(ni, 2);
    for (int t : tris_) {
      const Eigen::Vector3d half_cot = half_cotangents(s_, t);
      for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        const double w = std::max(half_cot[k], 1e-3);
        const int li = local_.at(s_.F(t, i)), lj = local_.at(s_.F(t, j));
        for (const auto& [p, q] : {std::pair{li, lj}, std::pair{lj, li}}) {
          if (interior_of[static_cast<size_t>(p)] < 0) continue;
          trip.emplace_back(interior_of[static_cast<size_t>(p)], interior_of[static_cast<size_t>(p)], w);
          if (interior_of[static_cast<size_t>(q)] < 0) B.row(interior_of[static_cast<size_t>(p)]) += w * uv_.row(q);
          else trip.emplace_back(interior_of[static_cast<size_t>(p)], interior_of[static_cast<size_t>(q)], -w);
        }
      }
    }
    Eigen::SparseMatrix<double> L(ni, ni);
    L.setFromTriplets(trip.begin(), trip.end());
    const Eigen::MatrixXd X = CholeskySolver(L).solve(B);
    for (size_t v = 0; v < local_.size(); ++v)
      if (interior_of[v] >= 0) uv_.row(static_cast<Eigen::Index>(v)) = X.row(interior_of[v]);
  }

  const TriMesh& s_;
  std::vector<int> tris_;
  Eigen::Vector3d origin_;
  std::unordered_map<int, int> local_;
  Eigen::MatrixX2d uv_;
};

// True when the triangles form one disk: one boundary loop through vertices of boundary valence 2,
// and Euler characteristic 1.
bool is_disk(const TriMesh& s, const std::vector<int>& tris) {
  std::unordered_set<uint64_t> directed;
  std::unordered_set<int> vertices;
  for (int t : tris)
    for (int k = 0; k < 3; ++k) {
      directed.insert(edge_key(s.F(t, k), s.F(t, (k + 1) % 3)));
      vertices.insert(s.F(t, k));
    }
  std::unordered_map<int, int> next;
  size_t undirected = 0, boundary = 0;
  for (uint64_t e : directed) {
    const int a = static_cast<int>(e >> 32), b = static_cast<int>(e & 0xffffffffu);
    if (directed.count(edge_key(b, a))) {
      undirected += a < b;
      continue;
    }
    ++undirected;
    ++boundary;
    if (!next.emplace(a, b).second) return false;  // a pinched boundary vertex
  }
  if (boundary == 0) return false;
  const long chi = static_cast<long>(vertices.size()) - static_cast<long>(undirected) + static_cast<long>(tris.size());
  if (chi != 1) return false;
  size_t steps = 1;
  for (int v = next.at(next.begin()->first); v != next.begin()->first; v = next.at(v)) {
    if (!next.count(v) || ++steps > boundary) return false;
  }
  return steps == boundary;
}

// The chart triangles of the corner at p: rings of vertices around the closest triangle, at most
// `rings` of them and none farther than `reach` from p, as long as the region stays a disk.
std::vector<int> chart_triangles(const TriMesh& s, const std::vector<std::vector<int>>& vertex_faces,
                                 const Eigen::Vector3d& p, double reach, int rings) {
  int seed = 0;
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index t = 0; t < s.F.rows(); ++t) {
    const Eigen::Vector3d a = s.V.row(s.F(t, 0)), b = s.V.row(s.F(t, 1)), c = s.V.row(s.F(t, 2));
    const Eigen::Vector3d w = closest_barycentric(p, a, b, c);
    const double d = (w[0] * a + w[1] * b + w[2] * c - p).squaredNorm();
    if (d < best) best = d, seed = static_cast<int>(t);
  }
  std::unordered_set<int> inside{s.F(seed, 0), s.F(seed, 1), s.F(seed, 2)};
  std::vector<int> frontier(inside.begin(), inside.end()), tris{seed};
  for (int ring = 0; ring < rings && !frontier.empty(); ++ring) {
    std::unordered_set<int> grown = inside;
    std::vector<int> next;
    for (int v : frontier)
      for (int f : vertex_faces[static_cast<size_t>(v)])
        for (int k = 0; k < 3; ++k) {
          const int u = s.F(f, k);
          if ((s.V.row(u).transpose() - p).norm() <= reach && grown.insert(u).second) next.push_back(u);
        }
    if (next.empty()) break;
    std::unordered_set<int> faces;
    for (int v : grown)
      for (int f : vertex_faces[static_cast<size_t>(v)])
        if (grown.count(s.F(f, 0)) && grown.count(s.F(f, 1)) && grown.count(s.F(f, 2))) faces.insert(f);
    std::vector<int> candidate(faces.begin(), faces.end());
    std::sort(candidate.begin(), candidate.end());
    if (!is_disk(s, candidate)) break;
    inside = std::move(grown);
    frontier = std::move(next);
    tris = std::move(candidate);
  }
  return tris;
}

}  // namespace

std::pair<SurfaceLayout, PatchMapResult> map_with_corners(const TriMesh& surface, const PolycubeDomain& domain,
                                                         const Eigen::MatrixX3d& corner_points, int attempts,
                                                         PatchMapCache* cache) {
  PolycubeDomain targets = domain;  // trace_layout projects the domain's corners onto the surface
  targets.V = corner_points;
  SurfaceLayout layout = trace_layout(surface, targets, attempts);
  PatchMapResult maps = map_patches(layout, domain, cache);
  return {std::move(layout), std::move(maps)};
}

CornerOptimization optimize_corners(const TriMesh& surface, const PolycubeDomain& domain,
                                    const Eigen::MatrixX3d& corner_points, double energy,
                                    const Distortion& limit, const CornerOptimizationOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Index nc = corner_points.rows();
  CornerOptimization out;
  out.energy_before = out.energy_after = energy;
  out.corner_points = corner_points;
  std::vector<std::vector<int>> vertex_faces(static_cast<size_t>(surface.V.rows()));
  for (Eigen::Index t = 0; t < surface.F.rows(); ++t)
    for (int k = 0; k < 3; ++k) vertex_faces[static_cast<size_t>(surface.F(t, k))].push_back(static_cast<int>(t));
  std::vector<double> nearest(static_cast<size_t>(nc), std::numeric_limits<double>::infinity());
  for (Eigen::Index e = 0; e < domain.E.rows(); ++e) {
    const double l = (corner_points.row(domain.E(e, 0)) - corner_points.row(domain.E(e, 1))).norm();
    for (int k = 0; k < 2; ++k) nearest[static_cast<size_t>(domain.E(e, k))] = std::min(nearest[static_cast<size_t>(domain.E(e, k))], l);
  }
  std::vector<Chart> charts;
  Eigen::VectorXd x0(2 * nc);
  for (Eigen::Index c = 0; c < nc; ++c) {
    const Eigen::Vector3d p = corner_points.row(c);
    charts.emplace_back(surface,
                        chart_triangles(surface, vertex_faces, p, opt.chart_reach * nearest[static_cast<size_t>(c)],
                                        opt.chart_rings),
                        p);
    x0.segment<2>(2 * c) = charts.back().coordinates(p);
  }
  auto points = [&](const Eigen::VectorXd& x) {
    Eigen::MatrixX3d P(nc, 3);
    for (Eigen::Index c = 0; c < nc; ++c)
      P.row(c) = charts[static_cast<size_t>(c)].clamped_point(x0.segment<2>(2 * c), x.segment<2>(2 * c)).transpose();
    return P;
  };
  const int facets = static_cast<int>(domain.Q.rows());
  CornerOptimizationStats& stats = out.stats;
  stats.variables = static_cast<int>(x0.size());
  double best = energy;
  Eigen::VectorXd best_x = x0;
  PatchMapCache cache;
  auto evaluate = [&](const Eigen::VectorXd& x) {
    ++stats.evaluations;
    try {
      const auto [layout, maps] = map_with_corners(surface, domain, points(x), opt.trace_attempts, &cache);
      if (flipped_triangles(layout, domain, maps.U) == 0 && degenerate_images(layout.mesh.F, maps.U) == 0) {
        const double e = map_energy(layout, facets, maps.U).total(opt.alpha);
        if (e < best) {
          // The result must not raise the contract's distortions either (they are invariant
          // under the similarity to input coordinates, so the normalized frame measures them).
          const Distortion d = map_distortion(layout.mesh, maps.U);
          if (d.angle <= limit.angle && d.area <= limit.area) best = e, best_x = x;
        }
        return e;
      }
    } catch (const MeshingError&) {
    }
    ++stats.failed_evaluations;
    return 2 * energy;  // no valid map here: worse than where we are
  };
  {
    const auto t = std::chrono::steady_clock::now();
    evaluate(x0);
    stats.seconds_from_scratch = seconds_since(t);
  }
  DerivativeFreeOptions dfo;
  dfo.initial_radius = opt.initial_radius;
  dfo.final_radius = 1e-3;
  dfo.max_evaluations = opt.max_evaluations > 0 ? opt.max_evaluations : 2 * (2 * static_cast<int>(nc) + 1);
  dfo.max_seconds = opt.max_seconds;
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(x0.size(), -1.0), upper = Eigen::VectorXd::Constant(x0.size(), 1.0);
  minimize_derivative_free(evaluate, x0.cwiseMax(lower * 0.999).cwiseMin(upper * 0.999), lower, upper, dfo);
  stats.seconds = seconds_since(start);
  stats.seconds_per_evaluation = stats.seconds / std::max(1, stats.evaluations);
  stats.patches_solved = cache.misses;
  stats.patches_reused = cache.hits;
  if (best < energy) {
    out.corner_points = points(best_x);
    auto [layout, maps] = map_with_corners(surface, domain, out.corner_points, opt.trace_attempts, &cache);
    out.layout = std::move(layout);
    out.maps = std::move(maps);
    out.energy_after = map_energy(out.layout, facets, out.maps.U).total(opt.alpha);
    out.improved = out.energy_after < energy;
  }
  return out;
}

}  // namespace polyhex
