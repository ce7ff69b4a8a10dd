#pragma once
// How closely the boundary of a hex mesh follows the surface it meshes, and where it does not.
#include "core/mesh.h"

namespace polyhex {

struct SurfaceFidelity {
  /// Symmetric Hausdorff distance between the boundary quads (two triangles each) and the surface,
  /// from the vertices of each to the triangles of the other (as VTK's
  /// vtkHausdorffDistancePointSetFilter, point to cell)
  double hausdorff = 0;
  Eigen::VectorXd surface_distance;  ///< #surface.V: each surface vertex's distance to the hex boundary
  /// Share of the surface area farther than the tolerance from the hex boundary: each vertex
  /// carries a third of the area of its triangles. Thin parts that the polycube does not resolve
  /// (legs, ears, horns) get few hexes, whose flat boundary quads cut them off: there it is large.
  double far_area_fraction = 0;
  Eigen::Vector3d farthest = Eigen::Vector3d::Zero();  ///< the surface vertex farthest from the hex boundary
};

/// @param tolerance  a distance, in the units of `surface`
/// @throws InvalidInput if the hex mesh or the surface is empty
SurfaceFidelity surface_fidelity(const HexMesh& hex, const TriMesh& surface, double tolerance);

}  // namespace polyhex
