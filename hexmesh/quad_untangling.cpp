#include "quad_untangling.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/exact_geometry.h"
#include "core/progress.h"
#include "hexmesh/boundary_projection.h"
#include "hexmesh/hex_extraction.h"
#include "hexmesh/quad_smoothing.h"
#include "volume/lbfgs.h"

namespace polyhex {
namespace {

// n . (u x w) / (|u| |w|) at corner k of boundary quad i (outward turning order).
double corner_quality(const Eigen::MatrixX3d& V, const Eigen::MatrixX4i& B, Eigen::Index i, int k,
                      const Eigen::Vector3d& n) {
  const Eigen::Vector3d a = V.row(B(i, k)).transpose();
  const Eigen::Vector3d u = V.row(B(i, (k + 1) % 4)).transpose() - a, w = V.row(B(i, (k + 3) % 4)).transpose() - a;
  const double s = u.norm() * w.norm();
  return s > 0 ? n.dot(u.cross(w)) / s : 0.0;
}

// The outward surface normal at each corner of the given quads (row 4 i + k: corner k of quad i),
// taken a tenth of the way from the corner to the quad's centre: at a crease the corner's own
// closest triangle can be on the other side.
void corner_normals(const Eigen::MatrixX3d& V, const Eigen::MatrixX4i& B, const std::vector<int>& quads,
                    const BoundaryProjector& projector, std::vector<Eigen::Vector3d>& normal) {
  normal.resize(static_cast<size_t>(4 * B.rows()), Eigen::Vector3d::Zero());
  for (int i : quads) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) centre += V.row(B(i, k)).transpose() / 4;
    for (int k = 0; k < 4; ++k)
      normal[static_cast<size_t>(4 * i + k)] = projector.normal_at(0.9 * V.row(B(i, k)).transpose() + 0.1 * centre);
  }
}

// Folded corners (quality <= 0) and the worst quality over the given quads.
struct CornerCount {
  int folded = 0;
  double worst = std::numeric_limits<double>::infinity();
};
CornerCount count_corners(const Eigen::MatrixX3d& V, const Eigen::MatrixX4i& B, const std::vector<int>& quads,
                          const std::vector<Eigen::Vector3d>& normal) {
  CornerCount c;
  for (int i : quads)
    for (int k = 0; k < 4; ++k) {
      const double q = corner_quality(V, B, i, k, normal[static_cast<size_t>(4 * i + k)]);
      c.folded += q <= 0;
      c.worst = std::min(c.worst, q);
    }
  return c;
}

std::vector<int> all_quads(const Eigen::MatrixX4i& B) {
  std::vector<int> quads(static_cast<size_t>(B.rows()));
  for (Eigen::Index i = 0; i < B.rows(); ++i) quads[static_cast<size_t>(i)] = static_cast<int>(i);
  return quads;
}

// The quad corners of a region as a 2D map problem: corner c is vertex a[c] with quad neighbours
// b[c] and d[c], its area measured across the fixed unit normal n[c], against a square corner of
// edge length[c].
struct Corners2D {
  std::vector<std::array<int, 3>> abd;
  std::vector<Eigen::Vector3d> n;
  std::vector<double> length;
};

// sum_c L^2 [tr / chi(D) + lambda (D^2 + 1) / chi(D)] with D = n . (u x w) / L^2 and
// tr = (|u|^2 + |w|^2) / L^2 (u = b - a, w = d - a): the 2D foldover-free energy of the paper on
// each corner; gradient into *G when given.
double corner_energy(const Corners2D& p, const Eigen::MatrixX3d& X, double eps, double lambda, Eigen::MatrixX3d* G,
                     double* dmin = nullptr, int* nonpositive = nullptr) {
  if (G) G->setZero(X.rows(), 3);
  double E = 0, lowest = std::numeric_limits<double>::infinity();
  int bad = 0;
  for (size_t c = 0; c < p.abd.size(); ++c) {
    const auto [a, b, d] = p.abd[c];
    const Eigen::Vector3d u = (X.row(b) - X.row(a)).transpose(), w = (X.row(d) - X.row(a)).transpose();
    const double L2 = p.length[c] * p.length[c];
    const double D = p.n[c].dot(u.cross(w)) / L2, tr = (u.squaredNorm() + w.squaredNorm()) / L2;
    lowest = std::min(lowest, D);
    bad += D <= 0;
    double root = 0;
    const double ch = untangle_chi(D, eps, &root), dch = ch / root;
    const double g = (D * D + 1) / ch;
    E += L2 * (tr + lambda * (D * D + 1)) / ch;
    if (!G) continue;
    const double dE_dD = L2 * (-tr * dch / (ch * ch) + lambda * (2 * D - g * dch) / ch);
    const Eigen::Vector3d du = (2 / ch) * u + (dE_dD / L2) * w.cross(p.n[c]);
    const Eigen::Vector3d dw = (2 / ch) * w + (dE_dD / L2) * p.n[c].cross(u);
    G->row(b) += du.transpose();
    G->row(d) += dw.transpose();
    G->row(a) -= (du + dw).transpose();
  }
  if (dmin) *dmin = lowest;
  if (nonpositive) *nonpositive = bad;
  return E;
}

// Minimizes corner_energy() over the vertices `moving` of X, each in the plane of its projector,
// lowering eps between L-BFGS runs as untangle() does. Returns the iterate with the fewest
// non-positive corners (the last among equals).
Eigen::MatrixX3d untangle_corners_2d(const Corners2D& p, const Eigen::MatrixX3d& X0, const std::vector<int>& moving,
                                     const std::vector<Eigen::Matrix3d>& plane, const UntangleOptions& opt) {
  Eigen::MatrixX3d X = X0, G;
  auto scatter = [&](const Eigen::VectorXd& x) {
    for (size_t i = 0; i < moving.size(); ++i) X.row(moving[i]) = x.segment<3>(3 * static_cast<Eigen::Index>(i)).transpose();
  };
  auto restrict = [&](Eigen::VectorXd& g) {
    for (size_t i = 0; i < moving.size(); ++i)
      g.segment<3>(3 * static_cast<Eigen::Index>(i)) = plane[i] * g.segment<3>(3 * static_cast<Eigen::Index>(i));
  };
  Eigen::VectorXd x(3 * static_cast<Eigen::Index>(moving.size()));
  for (size_t i = 0; i < moving.size(); ++i) x.segment<3>(3 * static_cast<Eigen::Index>(i)) = X.row(moving[i]).transpose();
  double min_det = 0;
  int fewest = 0;
  corner_energy(p, X, 1, opt.lambda, nullptr, &min_det, &fewest);
  std::vector<double> negative;
  for (size_t c = 0; c < p.abd.size(); ++c) {
    const auto [a, b, d] = p.abd[c];
    const double D = p.n[c].dot((X.row(b) - X.row(a)).cross(X.row(d) - X.row(a)).transpose()) / (p.length[c] * p.length[c]);
    if (D <= 0) negative.push_back(D);
  }
  double eps = untangle_initial_eps(negative);
  LbfgsOptions lbfgs;
  lbfgs.max_iterations = opt.max_inner;
  lbfgs.memory = opt.lbfgs_memory;
  lbfgs.f_tolerance = opt.inner_tolerance;
  lbfgs.g_tolerance = opt.inner_tolerance;
  double mean_length = 0;
  for (double l : p.length) mean_length += l / static_cast<double>(p.length.size());
  lbfgs.first_step = 0.1 * mean_length;
  Eigen::MatrixX3d best = X;
  int stalled = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int outer = 0; outer < opt.max_outer && fewest > 0 && seconds_since(start) < opt.max_seconds; ++outer) {
    const Objective objective = [&](const Eigen::VectorXd& y, Eigen::VectorXd& grad) {
      scatter(y);
      const double E = corner_energy(p, X, eps, opt.lambda, &G);
      for (size_t i = 0; i < moving.size(); ++i) grad.segment<3>(3 * static_cast<Eigen::Index>(i)) = G.row(moving[i]).transpose();
      restrict(grad);
      return E;
    };
    const double E_prev = corner_energy(p, X, eps, opt.lambda, nullptr);
    x = minimize_lbfgs(objective, x, lbfgs).x;
    scatter(x);
    int folded = 0;
    const double E = corner_energy(p, X, eps, opt.lambda, nullptr, &min_det, &folded);
    if (folded < fewest) {
      fewest = folded;
      best = X;
      stalled = 0;
    } else if (++stalled >= opt.max_stalled_outer) {
      break;
    }
    eps = untangle_next_eps(E, E_prev, min_det, eps, opt.min_sigma);
  }
  return best;
}

}  // namespace

int folded_quad_corners(const HexMesh& mesh, const TriMesh& surface) {
  const Eigen::MatrixX4i B = hex_boundary(mesh.H);
  const BoundaryProjector projector(surface, mesh);
  const std::vector<int> quads = all_quads(B);
  std::vector<Eigen::Vector3d> normal;
  corner_normals(mesh.V, B, quads, projector, normal);
  return count_corners(mesh.V, B, quads, normal).folded;
}

QuadUntangling untangle_boundary_quads(HexMesh& mesh, const std::vector<VertexRole>& roles, const TriMesh& surface,
                                       const QuadUntanglingOptions& opt, const std::vector<char>* seeds) {
  check_roles("untangle_boundary_quads", roles, mesh);
  if (seeds && seeds->size() != static_cast<size_t>(mesh.V.rows()))
    throw InvalidInput("untangle_boundary_quads: " + std::to_string(seeds->size()) + " seed flags for " +
                       std::to_string(mesh.V.rows()) + " vertices");
  QuadUntangling out;
  const Eigen::MatrixX4i B = hex_boundary(mesh.H);
  const BoundaryProjector projector(surface, mesh);
  std::vector<std::vector<int>> quads_of(static_cast<size_t>(mesh.V.rows()));
  for (Eigen::Index i = 0; i < B.rows(); ++i)
    for (int k = 0; k < 4; ++k) quads_of[B(i, k)].push_back(static_cast<int>(i));
  const std::vector<int> every_quad = all_quads(B);
  std::vector<Eigen::Vector3d> normal;
  corner_normals(mesh.V, B, every_quad, projector, normal);
  out.folded_before = out.folded_after = count_corners(mesh.V, B, every_quad, normal).folded;
  if (opt.rounds <= 0) return out;
  const Eigen::MatrixX3d start = mesh.V;
  std::vector<double> reach(static_cast<size_t>(mesh.V.rows()), 0.0);
  for (size_t v = 0; v < reach.size(); ++v) {
    for (int i : quads_of[v])
      for (int k = 0; k < 4; ++k)
        if (B(i, k) == static_cast<int>(v))
          reach[v] += (start.row(B(i, (k + 1) % 4)) - start.row(v)).norm() + (start.row(B(i, (k + 3) % 4)) - start.row(v)).norm();
    if (!quads_of[v].empty()) reach[v] *= opt.leash / static_cast<double>(2 * quads_of[v].size());
  }
  const std::vector<Eigen::Vector3d> start_normal = normal;
  std::vector<char> held(static_cast<size_t>(mesh.V.rows()), 0);
  auto unfold = [&] {
    for (int round = 0; round < opt.rounds; ++round) {
      // The region: the vertices of bad corners and opt.rings rings of quads around them.
      std::vector<char> in(static_cast<size_t>(mesh.V.rows()), 0);
      for (Eigen::Index i = 0; i < B.rows(); ++i)
        for (int k = 0; k < 4; ++k)
          if ((!seeds || (*seeds)[B(i, k)]) && corner_quality(mesh.V, B, i, k, normal[static_cast<size_t>(4 * i + k)]) < opt.below)
            in[B(i, k)] = 1;
      for (int ring = 0; ring < opt.rings; ++ring) {
        std::vector<char> grown = in;
        for (size_t v = 0; v < in.size(); ++v)
          if (in[v])
            for (int i : quads_of[v])
              for (int k = 0; k < 4; ++k) grown[B(i, k)] = 1;
        in.swap(grown);
      }
      std::vector<int> movable, quads;
      std::vector<char> quad_in(static_cast<size_t>(B.rows()), 0);
      for (size_t v = 0; v < in.size(); ++v)
        if (in[v] && roles[v] == VertexRole::OnSurface && !held[v]) {
          movable.push_back(static_cast<int>(v));
          for (int i : quads_of[v])
            if (!quad_in[i]) quad_in[i] = 1, quads.push_back(i);
        }
      if (movable.empty()) break;
      // The local problem: the corners of the region's quads, moving vertices in their tangent planes.
      std::vector<int> local(static_cast<size_t>(mesh.V.rows()), -1), global;
      for (int i : quads)
        for (int k = 0; k < 4; ++k)
          if (local[B(i, k)] < 0) local[B(i, k)] = static_cast<int>(global.size()), global.push_back(B(i, k));
      Eigen::MatrixX3d X(static_cast<Eigen::Index>(global.size()), 3);
      for (size_t j = 0; j < global.size(); ++j) X.row(static_cast<Eigen::Index>(j)) = mesh.V.row(global[j]);
      std::vector<int> moving;
      std::vector<Eigen::Matrix3d> plane;
      for (int v : movable) {
        moving.push_back(local[v]);
        const Eigen::Vector3d n = projector.normal_at(mesh.V.row(v).transpose());
        plane.push_back(Eigen::Matrix3d::Identity() - n * n.transpose());
      }
      Corners2D problem;
      for (int i : quads) {
        double length = 0;
        for (int k = 0; k < 4; ++k) length += (mesh.V.row(B(i, (k + 1) % 4)) - mesh.V.row(B(i, k))).norm() / 4;
        for (int k = 0; k < 4; ++k) {
          problem.abd.push_back({local[B(i, k)], local[B(i, (k + 1) % 4)], local[B(i, (k + 3) % 4)]});
          problem.n.push_back(normal[static_cast<size_t>(4 * i + k)]);
          problem.length.push_back(std::max(length, std::numeric_limits<double>::min()));
        }
      }
      const CornerCount before = count_corners(mesh.V, B, quads, normal);
      const Eigen::MatrixX3d untangled = untangle_corners_2d(problem, X, moving, plane, opt.untangle);
      const Eigen::MatrixX3d from = mesh.V;
      for (int v : movable) {
        const Eigen::RowVector3d away = untangled.row(local[v]) - start.row(v);
        mesh.V.row(v) = start.row(v) + away * std::min(1.0, reach[v] / std::max(away.norm(), std::numeric_limits<double>::min()));
      }
      const Eigen::MatrixX3d unfolded = mesh.V;
      projector.project_back(mesh, movable, from, &unfolded);
      std::vector<Eigen::Vector3d> moved_normal = normal;
      corner_normals(mesh.V, B, quads, projector, moved_normal);
      const CornerCount after = count_corners(mesh.V, B, quads, moved_normal);
      if (after.folded > before.folded || (after.folded == before.folded && !(after.worst > before.worst))) {
        mesh.V = from;
        break;
      }
      normal.swap(moved_normal);
    }
  };
  // Coverage: where the unfolding leaves a part of the surface farther from the quads than they
  // were, by more than opt.cover mean edges, the moved vertices near it stay where they were and
  // the unfolding starts again.
  const Eigen::VectorXd covered = distances_to_surface(surface.V, quad_triangles(start, B));
  const double edge = mean_quad_edge(start, B);
  for (int attempt = 0;; ++attempt) {
    unfold();
    if (!(opt.cover > 0) || attempt == opt.cover_rounds) break;
    std::vector<int> moved;
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
      if (mesh.V.row(v) != start.row(v)) moved.push_back(static_cast<int>(v));
    const Uncovering u = uncovering(mesh.V, B, surface, covered, opt.cover * edge, edge, moved);
    out.uncovered += u.uncovered;
    bool more = false;
    for (int v : moved)
      if (u.near[v] && !held[v]) held[v] = 1, more = true;
    if (!more) break;
    mesh.V = start;
    normal = start_normal;
  }
  for (char h : held) out.held += h;
  out.folded_after = count_corners(mesh.V, B, every_quad, normal).folded;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) out.moved += roles[v] == VertexRole::OnSurface && mesh.V.row(v) != start.row(v);
  return out;
}

}  // namespace polyhex
