#pragma once
// How closely the boundary of a hex mesh follows the surface it meshes, and where it does not.
#include <vector>

#include "core/mesh.h"

namespace polyhex {

struct SurfaceFidelity {
  /// Symmetric Hausdorff distance between the boundary quads (two triangles each) and the surface,
  /// from the vertices of each to the triangles of the other (as VTK's
  /// vtkHausdorffDistancePointSetFilter, point to cell)
  double hausdorff = 0;
  /// #surface.V: each surface vertex's distance to the hex boundary, the larger of those to its
  /// quads split along one diagonal and along the other. They differ where quads are not planar
  /// (bunny's ear tip under a dilated seed: 5.72% and 6.41% of the diagonal; VTK's split gave the
  /// second).
  Eigen::VectorXd surface_distance;
  /// Share of the surface area farther than the tolerance from the hex boundary: each vertex
  /// carries a third of the area of its triangles. Thin parts that the polycube does not resolve
  /// (legs, ears, horns) get few hexes, whose flat boundary quads cut them off: there it is large.
  double far_area_fraction = 0;
  Eigen::Vector3d farthest = Eigen::Vector3d::Zero();  ///< the surface vertex farthest from the hex boundary
};

/// @param tolerance  a distance, in the units of `surface`
/// @throws InvalidInput if the hex mesh or the surface is empty
SurfaceFidelity surface_fidelity(const HexMesh& hex, const TriMesh& surface, double tolerance);

/// A guard for steps that move boundary vertices of a hex mesh along the surface: whether moving
/// the vertices `moved` from `before` to `after` (the other rows equal) leaves every vertex of the
/// surface within max(its distance before + `tolerance`, `within`) of the hex boundary, `within`
/// being the farthest distance before unless given (>= 0): the step never takes the hex boundary
/// farther from the surface than it already is somewhere (the surface's side of the Hausdorff
/// distance does not grow), and elsewhere pulls it at most `tolerance` farther off. (With `tolerance` alone as the bound, bunny at 10,000 cells
/// kept too few releases and its mean scaled Jacobian fell 0.882 -> 0.835.) Only the surface
/// vertices that can be affected are measured again: those no farther from the bounding box of the
/// moved boundary quads (before and after) than from the hex boundary.
/// @param boundary  the boundary quads of the hex mesh (hex_boundary())
/// @param distance  #surface.V distances to the hex boundary at `before`
///        (SurfaceFidelity::surface_distance); updated to `after` when the result is true
bool keeps_surface_covered(const Eigen::MatrixX4i& boundary, const Eigen::MatrixX3d& before, const Eigen::MatrixX3d& after,
                           const std::vector<int>& moved, const TriMesh& surface, double tolerance,
                           Eigen::VectorXd& distance, double within = -1);

}  // namespace polyhex
