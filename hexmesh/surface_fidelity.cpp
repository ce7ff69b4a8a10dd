#include "surface_fidelity.h"

#include <algorithm>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/exact_geometry.h"
#include "hexmesh/hex_extraction.h"

namespace polyhex {

SurfaceFidelity surface_fidelity(const HexMesh& hex, const TriMesh& surface, double tolerance) {
  if (hex.H.rows() == 0 || surface.F.rows() == 0)
    throw InvalidInput("surface fidelity: " + std::to_string(hex.H.rows()) + " hexes and " +
                       std::to_string(surface.F.rows()) + " surface triangles");
  const Eigen::MatrixX4i B = hex_boundary(hex.H);
  // The boundary quads' triangles over the boundary vertices only, so that interior vertices do not
  // count as samples of the boundary.
  std::vector<char> used(static_cast<size_t>(hex.V.rows()), 0);
  for (Eigen::Index i = 0; i < B.size(); ++i) used[static_cast<size_t>(B.data()[i])] = 1;
  std::vector<int> remap(static_cast<size_t>(hex.V.rows()), -1);
  int n = 0;
  for (Eigen::Index v = 0; v < hex.V.rows(); ++v)
    if (used[static_cast<size_t>(v)]) remap[static_cast<size_t>(v)] = n++;
  Eigen::MatrixX3d V(n, 3);
  for (Eigen::Index v = 0; v < hex.V.rows(); ++v)
    if (used[static_cast<size_t>(v)]) V.row(remap[static_cast<size_t>(v)]) = hex.V.row(v);
  const Eigen::MatrixX4i Q = B.unaryExpr([&](int v) { return remap[static_cast<size_t>(v)]; });
  const TriMesh boundary = quad_triangles(V, Q);
  // Each quad split along its other diagonal too: where a quad is not planar the two splits are
  // different surfaces, and a surface vertex is measured to the farther of them, so that no split
  // (VTK's triangle filter's among them) finds it farther than reported. VTK's point-to-quad
  // distance (hexcheck.py) approximates bent quads otherwise and can read higher than both.
  const Eigen::MatrixX4i turned = Q(Eigen::all, std::vector<int>{1, 2, 3, 0});
  const TriMesh other = quad_triangles(V, turned);

  SurfaceFidelity out;
  out.surface_distance =
      distances_to_surface(surface.V, boundary).cwiseMax(distances_to_surface(surface.V, other));
  Eigen::Index far = 0;
  const double to_surface = distances_to_surface(boundary.V, surface).maxCoeff();
  out.hausdorff = std::max(to_surface, out.surface_distance.maxCoeff(&far));
  out.farthest = surface.V.row(far).transpose();
  double area = 0, far_area = 0;
  for (Eigen::Index f = 0; f < surface.F.rows(); ++f) {
    const Eigen::Vector3d a = surface.V.row(surface.F(f, 0)), b = surface.V.row(surface.F(f, 1)),
                          c = surface.V.row(surface.F(f, 2));
    const double third = (b - a).cross(c - a).norm() / 6;
    area += 3 * third;
    for (int k = 0; k < 3; ++k)
      if (out.surface_distance[surface.F(f, k)] > tolerance) far_area += third;
  }
  out.far_area_fraction = area > 0 ? far_area / area : 0;
  return out;
}

bool keeps_surface_covered(const Eigen::MatrixX4i& boundary, const Eigen::MatrixX3d& before, const Eigen::MatrixX3d& after,
                           const std::vector<int>& moved, const TriMesh& surface, double tolerance,
                           Eigen::VectorXd& distance, double within) {
  std::vector<char> is_moved(static_cast<size_t>(before.rows()), 0);
  for (int v : moved) is_moved[static_cast<size_t>(v)] = 1;
  Eigen::AlignedBox3d changed;
  for (Eigen::Index q = 0; q < boundary.rows(); ++q) {
    bool touched = false;
    for (int k = 0; k < 4; ++k) touched = touched || is_moved[static_cast<size_t>(boundary(q, k))];
    if (!touched) continue;
    for (int k = 0; k < 4; ++k) {
      changed.extend(before.row(boundary(q, k)).transpose());
      changed.extend(after.row(boundary(q, k)).transpose());
    }
  }
  if (changed.isEmpty()) return true;
  std::vector<Eigen::Index> affected;
  for (Eigen::Index s = 0; s < surface.V.rows(); ++s)
    if (changed.exteriorDistance(surface.V.row(s).transpose()) <= distance[s]) affected.push_back(s);
  if (affected.empty()) return true;
  Eigen::MatrixX3d points(static_cast<Eigen::Index>(affected.size()), 3);
  for (size_t i = 0; i < affected.size(); ++i) points.row(static_cast<Eigen::Index>(i)) = surface.V.row(affected[i]);
  // Each affected point's new distance is at most its distance before plus the largest move (the
  // quads it was closest to moved no more), so only the quads within that reach of the points can
  // hold the closest point: the same distances as against the whole boundary, from a small tree.
  double shift = 0, reach = 0;
  for (int v : moved) shift = std::max(shift, (after.row(v) - before.row(v)).norm());
  Eigen::AlignedBox3d near_points;
  for (size_t i = 0; i < affected.size(); ++i) {
    near_points.extend(points.row(static_cast<Eigen::Index>(i)).transpose());
    reach = std::max(reach, distance[affected[i]] + shift);
  }
  near_points.min().array() -= reach;
  near_points.max().array() += reach;
  std::vector<Eigen::Index> near_quads;
  for (Eigen::Index q = 0; q < boundary.rows(); ++q) {
    Eigen::AlignedBox3d box;
    for (int k = 0; k < 4; ++k) box.extend(after.row(boundary(q, k)).transpose());
    if (box.intersects(near_points)) near_quads.push_back(q);
  }
  Eigen::MatrixX4i local(static_cast<Eigen::Index>(near_quads.size()), 4);
  for (size_t i = 0; i < near_quads.size(); ++i) local.row(static_cast<Eigen::Index>(i)) = boundary.row(near_quads[i]);
  const Eigen::VectorXd now = distances_to_surface(points, quad_triangles(after, local));
  const double bound = within >= 0 ? within : distance.maxCoeff();
  for (size_t i = 0; i < affected.size(); ++i)
    if (now[static_cast<Eigen::Index>(i)] > std::max(distance[affected[i]] + tolerance, bound)) return false;
  for (size_t i = 0; i < affected.size(); ++i) distance[affected[i]] = now[static_cast<Eigen::Index>(i)];
  return true;
}

}  // namespace polyhex
