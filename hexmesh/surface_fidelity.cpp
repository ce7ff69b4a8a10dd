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

  SurfaceFidelity out;
  out.surface_distance = distances_to_surface(surface.V, boundary);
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

}  // namespace polyhex
