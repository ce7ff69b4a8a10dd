#include "hex_optimization.h"

#include <algorithm>
#include <set>

#include "core/exact_geometry.h"
#include "hexmesh/hex_extraction.h"
#include "hexmesh/hex_quality.h"

namespace polyhex {
namespace {

double hex_sj(const HexMesh& m, int h) {
  Eigen::Matrix<double, 8, 3> X;
  for (int k = 0; k < 8; ++k) X.row(k) = m.V.row(m.H(h, k));
  return hex_scaled_jacobian(X);
}

std::vector<std::vector<int>> vertex_hexes(const HexMesh& m) {
  std::vector<std::vector<int>> out(m.V.rows());
  for (Eigen::Index h = 0; h < m.H.rows(); ++h)
    for (int k = 0; k < 8; ++k) out[m.H(h, k)].push_back(static_cast<int>(h));
  return out;
}

double min_sj(const HexMesh& m, const std::vector<int>& hexes) {
  double q = 1;
  for (int h : hexes) q = std::min(q, hex_sj(m, h));
  return q;
}

}  // namespace

Padding pad(const HexMesh& mesh, double depth) {
  const Eigen::MatrixX4i B = hex_boundary(mesh.H);
  Padding out;
  out.mesh = mesh;
  std::vector<int> outer(mesh.V.rows(), -1);
  std::vector<Eigen::Vector3d> normal(mesh.V.rows(), Eigen::Vector3d::Zero());
  std::vector<double> length(mesh.V.rows(), 0.0);
  std::vector<int> count(mesh.V.rows(), 0);
  int n = static_cast<int>(mesh.V.rows());
  for (Eigen::Index q = 0; q < B.rows(); ++q) {
    const Eigen::Vector3d a = mesh.V.row(B(q, 0)), b = mesh.V.row(B(q, 1)), c = mesh.V.row(B(q, 2)), d = mesh.V.row(B(q, 3));
    const Eigen::Vector3d nq = (c - a).cross(d - b);  // twice the area, outward
    for (int k = 0; k < 4; ++k) {
      const int v = B(q, k);
      if (outer[v] < 0) outer[v] = n++;
      normal[v] += nq;
      length[v] += (mesh.V.row(B(q, (k + 1) % 4)) - mesh.V.row(v)).norm();
      ++count[v];
    }
  }
  out.mesh.V.conservativeResize(n, 3);
  out.on_boundary.assign(n, 0);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    if (outer[v] >= 0) {
      out.mesh.V.row(outer[v]) = mesh.V.row(v);
      out.on_boundary[outer[v]] = 1;
    }
  const Eigen::Index old_hexes = mesh.H.rows();
  out.mesh.H.conservativeResize(old_hexes + B.rows(), 8);
  for (Eigen::Index q = 0; q < B.rows(); ++q)
    out.mesh.H.row(old_hexes + q) << B(q, 0), B(q, 1), B(q, 2), B(q, 3), outer[B(q, 0)], outer[B(q, 1)], outer[B(q, 2)],
        outer[B(q, 3)];
  // Move the whole old boundary inward at once (a vertex alone cannot: its padding hexes also
  // have the other, unmoved corners), then halve the step of vertices around inverted hexes.
  const auto hexes = vertex_hexes(out.mesh);
  // A step is acceptable when the vertex's hexes stay positive, or no worse than its original
  // hexes were (a hex pulled back flat at a polycube corner cannot be fixed by padding alone).
  const auto original_hexes = vertex_hexes(mesh);
  std::vector<double> floor_sj(mesh.V.rows(), 0.0);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) floor_sj[v] = std::min(0.0, min_sj(mesh, original_hexes[v]));
  std::vector<double> fraction(mesh.V.rows(), 1.0);
  std::vector<Eigen::RowVector3d> step(mesh.V.rows(), Eigen::RowVector3d::Zero());
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    if (outer[v] >= 0 && normal[v].norm() > 0)
      step[v] = -(depth * length[v] / count[v]) * normal[v].normalized().transpose();
  for (int round = 0; round < 8; ++round) {
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
      if (outer[v] >= 0) out.mesh.V.row(v) = mesh.V.row(v) + fraction[v] * step[v];
    bool changed = false;
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
      if (outer[v] >= 0 && fraction[v] > 0 && min_sj(out.mesh, hexes[v]) <= floor_sj[v]) {
        fraction[v] *= 0.5;  // never zero: a padding hex of zero thickness is the worst of all
        changed = true;
      }
    if (!changed) break;
  }
  return out;
}

int smooth(HexMesh& mesh, const std::vector<VertexRole>& roles, const SurfaceProjector* surface,
           const SmoothingOptions& opt) {
  const auto hexes = vertex_hexes(mesh);
  std::vector<std::set<int>> neighbours(mesh.V.rows());
  constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (Eigen::Index h = 0; h < mesh.H.rows(); ++h)
    for (const auto& e : kEdges) {
      const int a = mesh.H(h, e[0]), b = mesh.H(h, e[1]);
      // A surface vertex is smoothed among its surface neighbours only.
      if (roles[a] != VertexRole::OnSurface || roles[b] != VertexRole::Free) neighbours[a].insert(b);
      if (roles[b] != VertexRole::OnSurface || roles[a] != VertexRole::Free) neighbours[b].insert(a);
    }
  int accepted = 0;
  for (int sweep = 0; sweep < opt.sweeps; ++sweep) {
    int moved = 0;
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
      if (roles[v] == VertexRole::Fixed || neighbours[v].empty()) continue;
      if (roles[v] == VertexRole::OnSurface && !surface) continue;
      Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
      for (int w : neighbours[v]) centroid += mesh.V.row(w);
      centroid /= static_cast<double>(neighbours[v].size());
      const Eigen::RowVector3d start = mesh.V.row(v);
      const double before = min_sj(mesh, hexes[v]);
      // Full step, then shorter ones: keep the first that does not lower the worst hex.
      for (double s : {1.0, 0.5, 0.25}) {
        Eigen::RowVector3d target = start + s * (centroid - start);
        if (roles[v] == VertexRole::OnSurface) target = surface->closest(target.transpose()).transpose();
        mesh.V.row(v) = target;
        if (min_sj(mesh, hexes[v]) > before + 1e-12) {
          ++moved;
          break;
        }
        mesh.V.row(v) = start;
      }
    }
    accepted += moved;
    if (moved == 0) break;
  }
  return accepted;
}

}  // namespace polyhex
