#include "quad_smoothing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <complex>
#include <limits>
#include <string>
#include <unordered_map>

#include "core/error.h"
#include "core/exact_geometry.h"
#include "hexmesh/boundary_projection.h"
#include "hexmesh/hex_quality.h"
#include "hexmesh/hex_extraction.h"

namespace polyhex {
namespace {

double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

}  // namespace

double mean_quad_edge(const Eigen::MatrixX3d& V, const Eigen::MatrixX4i& B) {
  double sum = 0;
  for (Eigen::Index q = 0; q < B.rows(); ++q)
    for (int k = 0; k < 4; ++k) sum += (V.row(B(q, (k + 1) % 4)) - V.row(B(q, k))).norm();
  return B.rows() > 0 ? sum / static_cast<double>(4 * B.rows()) : 0.0;
}

Uncovering uncovering(const Eigen::MatrixX3d& V, const Eigen::MatrixX4i& B, const TriMesh& surface,
                      const Eigen::VectorXd& covered, double slack, double edge, const std::vector<int>& candidates) {
  Uncovering out;
  out.near.assign(static_cast<size_t>(V.rows()), 0);
  const Eigen::VectorXd now = distances_to_surface(surface.V, quad_triangles(V, B));
  for (Eigen::Index i = 0; i < surface.V.rows(); ++i) {
    if (now[i] <= covered[i] + slack) continue;
    ++out.uncovered;
    for (int v : candidates)
      if ((V.row(v) - surface.V.row(i)).norm() < now[i] + edge) out.near[v] = 1;
  }
  return out;
}

namespace {

// Per vertex of the boundary quads B of `mesh`: its distance to the closest crease of `surface`,
// in mean boundary edge lengths, when below `within` (in those units); infinity otherwise and for
// the other vertices.
std::vector<double> crease_distances(const HexMesh& mesh, const Eigen::MatrixX4i& B, const TriMesh& surface,
                                     double crease_degrees, double within) {
  std::vector<double> distance(mesh.V.rows(), std::numeric_limits<double>::infinity());
  const double edge = mean_quad_edge(mesh.V, B), reach = within * edge;
  if (!(reach > 0)) return distance;
  // Crease edges: two triangles whose unit normals differ by more than the angle.
  Eigen::MatrixX3d N(surface.F.rows(), 3);
  for (Eigen::Index f = 0; f < surface.F.rows(); ++f) {
    const Eigen::Vector3d a = surface.V.row(surface.F(f, 0)), b = surface.V.row(surface.F(f, 1)), c = surface.V.row(surface.F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    N.row(f) = n.norm() > 0 ? Eigen::RowVector3d(n.normalized().transpose()) : Eigen::RowVector3d::Zero();
  }
  std::unordered_map<int64_t, int> first;  // edge (lower * #V + upper) -> a triangle using it
  const double cos_crease = std::cos(crease_degrees * 3.14159265358979323846 / 180);
  std::vector<std::pair<int, int>> creases;
  for (Eigen::Index f = 0; f < surface.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int u = surface.F(f, k), v = surface.F(f, (k + 1) % 3);
      const auto key = std::minmax(u, v);
      const auto [it, inserted] = first.emplace(static_cast<int64_t>(key.first) * surface.V.rows() + key.second, static_cast<int>(f));
      if (!inserted && N.row(it->second).dot(N.row(f)) < cos_crease) creases.emplace_back(key.first, key.second);
    }
  if (creases.empty()) return distance;
  // Hash grid of cell `reach`: each crease edge in every cell its box, grown by reach, meets.
  const auto cell_of = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3i((p / reach).array().floor().cast<int>());
  };
  const auto key_of = [](const Eigen::Vector3i& c) {
    return (static_cast<int64_t>(c[0]) * 73856093) ^ (static_cast<int64_t>(c[1]) * 19349663) ^ (static_cast<int64_t>(c[2]) * 83492791);
  };
  std::unordered_map<int64_t, std::vector<int>> grid;
  for (size_t e = 0; e < creases.size(); ++e) {
    const Eigen::Vector3d a = surface.V.row(creases[e].first), b = surface.V.row(creases[e].second);
    const Eigen::Vector3i lo = cell_of(a.cwiseMin(b).array() - reach), hi = cell_of(a.cwiseMax(b).array() + reach);
    for (int x = lo[0]; x <= hi[0]; ++x)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int z = lo[2]; z <= hi[2]; ++z) grid[key_of({x, y, z})].push_back(static_cast<int>(e));
  }
  for (Eigen::Index i = 0; i < B.size(); ++i) {
    const int v = B.data()[i];
    const Eigen::Vector3d p = mesh.V.row(v);
    const auto it = grid.find(key_of(cell_of(p)));
    if (it == grid.end()) continue;
    for (int e : it->second) {
      const double d = segment_distance(p, surface.V.row(creases[e].first), surface.V.row(creases[e].second));
      if (d < reach) distance[v] = std::min(distance[v], d / edge);
    }
  }
  return distance;
}

}  // namespace

std::vector<char> near_creases(const HexMesh& mesh, const TriMesh& surface, const QuadSmoothingOptions& opt) {
  const std::vector<double> d = crease_distances(mesh, hex_boundary(mesh.H), surface, opt.crease_degrees, opt.crease_reach);
  std::vector<char> near(d.size(), 0);
  for (size_t v = 0; v < d.size(); ++v) near[v] = d[v] < opt.crease_reach;
  return near;
}



QuadSmoothing smooth_boundary_quads(HexMesh& mesh, const std::vector<VertexRole>& roles, const TriMesh& surface,
                                    const QuadSmoothingOptions& opt) {
  check_roles("smooth_boundary_quads", roles, mesh);
  QuadSmoothing out;
  const Eigen::MatrixX4i B = hex_boundary(mesh.H);
  std::vector<std::vector<std::pair<int, int>>> corners(mesh.V.rows());  // (quad, corner index) per vertex
  for (Eigen::Index q = 0; q < B.rows(); ++q)
    for (int k = 0; k < 4; ++k) corners[B(q, k)].emplace_back(static_cast<int>(q), k);
  // One pass over the creases for both reaches: held within crease_reach, short leash within
  // crease_leash_reach.
  const std::vector<double> crease =
      crease_distances(mesh, B, surface, opt.crease_degrees, std::max(opt.crease_reach, opt.crease_leash_reach));
  std::vector<int> moving;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    if (roles[v] == VertexRole::OnSurface && !corners[v].empty()) {
      if (crease[v] < opt.crease_reach)
        ++out.held;
      else
        moving.push_back(static_cast<int>(v));
    }
  if (moving.empty() || opt.iterations <= 0) return out;
  const BoundaryProjector projector(surface, mesh);
  const Eigen::MatrixX3d start = mesh.V;
  std::vector<double> reach(mesh.V.rows(), 0.0);
  for (int v : moving) {
    for (const auto& [q, k] : corners[v])
      reach[v] += (start.row(B(q, (k + 1) % 4)) - start.row(v)).norm() + (start.row(B(q, (k + 3) % 4)) - start.row(v)).norm();
    reach[v] *= (crease[v] < opt.crease_leash_reach ? opt.crease_leash : opt.leash) / static_cast<double>(2 * corners[v].size());
  }
  // The shape each quad should have: a square, or where one corner is on a vertex of n != 4
  // quads (a polycube corner), the rhombus whose angle there is 360 / n degrees: 120 where three
  // quads meet on a smooth part of the surface (three squares there leave one quad with 180).
  // Near a crease whose angles add up to less than 330 degrees, the n-th part of those angles
  // (90 at the corner of a box). Measured at 10,000 cells, inverted hexes of fandisk / bunny:
  // this rule 2 / 5; squares near creases 9 / -; the n-th part of the angles near creases (any
  // sum) 7 / 5, everywhere 7 / 13.
  // Corners as complex numbers in the quad's plane, counter-clockwise, centred.
  using Complex = std::complex<double>;
  const auto corner_angle = [&](int q, int k) {
    const Eigen::Vector3d p = start.row(B(q, k)), a = start.row(B(q, (k + 1) % 4)), b = start.row(B(q, (k + 3) % 4));
    return std::acos(std::clamp((a - p).normalized().dot((b - p).normalized()), -1.0, 1.0));
  };
  constexpr double kConeTurn = 330 * 3.14159265358979323846 / 180;
  std::vector<std::array<Complex, 4>> shape(B.rows());
  for (Eigen::Index q = 0; q < B.rows(); ++q) {
    int at = 0;
    double angle = 3.14159265358979323846 / 2;
    for (int k = 0; k < 4; ++k)
      if (const auto& star = corners[B(q, k)]; star.size() != 4) {
        double sum = 0;
        for (const auto& [quad, corner] : star) sum += corner_angle(quad, corner);
        // A corner of the surface itself (a cone: its angles add up to clearly less than a
        // full turn, as at the corner of a box) keeps its angles; elsewhere a full turn.
        if (!(crease[B(q, k)] < opt.crease_reach) || sum > kConeTurn) sum = 2 * 3.14159265358979323846;
        at = k;
        angle = sum / static_cast<double>(star.size());
        break;
      }
    const Complex side = std::polar(1.0, angle);
    const std::array<Complex, 4> rhombus = {0.0, 1.0, 1.0 + side, side};
    const Complex mid = (rhombus[0] + rhombus[1] + rhombus[2] + rhombus[3]) / 4.0;
    for (int k = 0; k < 4; ++k) shape[q][(at + k) % 4] = rhombus[k] - mid;
  }
  // Each sweep: the best similarity of its shape onto every quad (least squares in the plane of
  // the quad's normal: a = sum conj(w_k) z_k / sum |w_k|^2), and each vertex towards the mean of
  // its corners in those.
  std::vector<std::array<Eigen::Vector3d, 4>> fitted(B.rows());
  std::vector<char> usable(B.rows());
  auto sweep = [&] {
    const Eigen::MatrixX3d from = mesh.V;
    for (Eigen::Index q = 0; q < B.rows(); ++q) {
      Eigen::Vector3d p[4];
      for (int k = 0; k < 4; ++k) p[k] = from.row(B(q, k)).transpose();
      const Eigen::Vector3d n = (p[2] - p[0]).cross(p[3] - p[1]);
      const Eigen::Vector3d c = (p[0] + p[1] + p[2] + p[3]) / 4;
      Eigen::Vector3d e1 = p[1] - p[0];
      usable[q] = n.norm() > 0;
      if (!usable[q]) continue;
      const Eigen::Vector3d normal = n.normalized();
      e1 = (e1 - normal * normal.dot(e1)).normalized();
      const Eigen::Vector3d e2 = normal.cross(e1);
      Complex num = 0;
      double den = 0;
      for (int k = 0; k < 4; ++k) {
        const Complex z((p[k] - c).dot(e1), (p[k] - c).dot(e2));
        num += std::conj(shape[q][k]) * z;
        den += std::norm(shape[q][k]);
      }
      const Complex a = num / den;
      for (int k = 0; k < 4; ++k) {
        const Complex t = a * shape[q][k];
        fitted[q][k] = c + t.real() * e1 + t.imag() * e2;
      }
    }
    for (int v : moving) {
      Eigen::Vector3d target = Eigen::Vector3d::Zero();
      int count = 0;
      for (const auto& [q, k] : corners[v])
        if (usable[q]) target += fitted[q][k], ++count;
      if (count == 0) continue;
      Eigen::RowVector3d p = from.row(v) + opt.weight * (target.transpose() / count - from.row(v));
      const Eigen::RowVector3d away = p - start.row(v);
      if (away.norm() > reach[v]) p = start.row(v) + away * (reach[v] / away.norm());
      mesh.V.row(v) = p;
    }
    projector.project_back(mesh, moving, from);
  };
  for (int i = 0; i < opt.iterations; ++i) sweep();
  if (opt.cover > 0) {
    const double edge = mean_quad_edge(start, B);
    const Eigen::VectorXd before = distances_to_surface(surface.V, quad_triangles(start, B));
    for (int round = 0; round < opt.cover_rounds; ++round) {
      const Uncovering u = uncovering(mesh.V, B, surface, before, opt.cover * edge, edge, moving);
      out.uncovered += u.uncovered;
      if (u.uncovered == 0) break;
      std::vector<int> kept;
      for (int v : moving)
        if (u.near[v]) {
          mesh.V.row(v) = start.row(v);
          ++out.put_back;
        } else {
          kept.push_back(v);
        }
      moving.swap(kept);
      for (int i = 0; i < opt.iterations / 2; ++i) sweep();
    }
  }
  out.moved = static_cast<int>(moving.size());
  return out;
}

int put_back_near_inverted(HexMesh& mesh, const Eigen::MatrixX3d& start, int rings) {
  if (start.rows() != mesh.V.rows())
    throw InvalidInput("put_back_near_inverted: " + std::to_string(start.rows()) + " positions for " +
                       std::to_string(mesh.V.rows()) + " vertices");
  const Eigen::VectorXd sj = scaled_jacobians(mesh);
  std::vector<char> mark(mesh.V.rows(), 0);
  for (Eigen::Index h = 0; h < mesh.H.rows(); ++h)
    if (sj[h] <= 0)
      for (int k = 0; k < 8; ++k) mark[mesh.H(h, k)] = 1;
  const auto hexes = vertex_hexes(mesh);
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<char> grown = mark;
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
      if (mark[v])
        for (int h : hexes[v])
          for (int k = 0; k < 8; ++k) grown[mesh.H(h, k)] = 1;
    mark.swap(grown);
  }
  const Eigen::MatrixX4i B = hex_boundary(mesh.H);
  int put_back = 0;
  for (Eigen::Index i = 0; i < B.size(); ++i) {
    const int v = B.data()[i];
    if (mark[v] && mesh.V.row(v) != start.row(v)) {
      mesh.V.row(v) = start.row(v);
      ++put_back;
    }
  }
  return put_back;
}

}  // namespace polyhex
