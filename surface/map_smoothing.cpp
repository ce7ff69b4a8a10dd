#include "map_smoothing.h"

#include <Eigen/SparseCore>
#include <algorithm>
#include <vector>

#include "core/axis.h"
#include "core/cholesky_solver.h"
#include "core/error.h"
#include "surface/patch_map.h"

namespace polyhex {

MapSmoothing smooth_across_edges(const SurfaceLayout& layout, const PolycubeDomain& d, const Eigen::MatrixX3d& U,
                                 const std::vector<char>& cotangent, int rings) {
  const TriMesh& m = layout.mesh;
  const Eigen::Index nv = m.V.rows();
  MapSmoothing out;
  out.U = U;
  // What fixes each vertex: a corner everything; a path vertex the coordinates its edge keeps
  // constant; a patch vertex its facet's plane coordinate.
  std::vector<int> edge_of(static_cast<size_t>(nv), -1), facet_of(static_cast<size_t>(nv), -1);
  std::vector<char> corner(static_cast<size_t>(nv), 0);
  for (Eigen::Index c = 0; c < layout.corner_vertex.size(); ++c) corner[static_cast<size_t>(layout.corner_vertex[c])] = 1;
  for (size_t e = 0; e < layout.paths.size(); ++e)
    for (int v : layout.paths[e]) edge_of[static_cast<size_t>(v)] = static_cast<int>(e);
  std::vector<char> movable(static_cast<size_t>(nv), 1);
  for (Eigen::Index t = 0; t < m.F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      facet_of[static_cast<size_t>(m.F(t, k))] = layout.face_patch[t];
      if (!cotangent[static_cast<size_t>(layout.face_patch[t])]) movable[static_cast<size_t>(m.F(t, k))] = 0;
    }
  // Rings from the paths (breadth first over the mesh edges).
  std::vector<int> ring(static_cast<size_t>(nv), -1);
  std::vector<std::vector<int>> neighbours(static_cast<size_t>(nv));
  for (Eigen::Index t = 0; t < m.F.rows(); ++t)
    for (int k = 0; k < 3; ++k) neighbours[static_cast<size_t>(m.F(t, k))].push_back(m.F(t, (k + 1) % 3));
  std::vector<int> frontier;
  for (Eigen::Index v = 0; v < nv; ++v)
    if (edge_of[static_cast<size_t>(v)] >= 0) ring[static_cast<size_t>(v)] = 0, frontier.push_back(static_cast<int>(v));
  for (int r = 1; r <= rings && !frontier.empty(); ++r) {
    std::vector<int> next;
    for (int v : frontier)
      for (int u : neighbours[static_cast<size_t>(v)])
        if (ring[static_cast<size_t>(u)] < 0) ring[static_cast<size_t>(u)] = r, next.push_back(u);
    frontier = std::move(next);
  }
  // Cotangent weights of the surface per triangle corner (the opposite edge).
  Eigen::MatrixX3d w(m.F.rows(), 3);
  for (Eigen::Index t = 0; t < m.F.rows(); ++t) w.row(t) = half_cotangents(m, t).transpose();

  for (int a = 0; a < 3; ++a) {
    std::vector<int> free_index(static_cast<size_t>(nv), -1);
    int n = 0;
    for (Eigen::Index v = 0; v < nv; ++v) {
      const auto sv = static_cast<size_t>(v);
      bool is_free = false;
      if (corner[sv] || ring[sv] < 0 || !movable[sv]) is_free = false;
      else if (edge_of[sv] >= 0) {
        const auto e = static_cast<Eigen::Index>(edge_of[sv]);
        is_free = d.V(d.E(e, 0), a) != d.V(d.E(e, 1), a);  // the edge runs along a
      } else if (facet_of[sv] >= 0) {
        is_free = label_axis(d.axis[facet_of[sv]]) != a;  // the facet contains direction a
      }
      if (is_free) free_index[sv] = n++;
    }
    if (n == 0) continue;
    out.free_values += n;
    std::vector<Eigen::Triplet<double>> trip;
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
    for (Eigen::Index t = 0; t < m.F.rows(); ++t)
      for (int k = 0; k < 3; ++k) {
        const int x = m.F(t, (k + 1) % 3), y = m.F(t, (k + 2) % 3);
        for (const auto& [p, q] : {std::pair{x, y}, std::pair{y, x}}) {
          const int ip = free_index[static_cast<size_t>(p)];
          if (ip < 0) continue;
          trip.emplace_back(ip, ip, w(t, k));
          const int iq = free_index[static_cast<size_t>(q)];
          if (iq < 0) b[ip] += w(t, k) * U(q, a);
          else trip.emplace_back(ip, iq, -w(t, k));
        }
      }
    Eigen::SparseMatrix<double> L(n, n);
    L.setFromTriplets(trip.begin(), trip.end());
    Eigen::VectorXd u;
    try {
      u = CholeskySolver(L).solve(b);
    } catch (const SolverError&) {  // negative cotangents can leave the system indefinite
      out.flipped = static_cast<int>(m.F.rows());
      return out;
    }
    for (Eigen::Index v = 0; v < nv; ++v)
      if (free_index[static_cast<size_t>(v)] >= 0) out.U(v, a) = u[free_index[static_cast<size_t>(v)]];
  }
  out.flipped = flipped_triangles(layout, d, out.U) + degenerate_images(m.F, out.U);
  return out;
}

}  // namespace polyhex
