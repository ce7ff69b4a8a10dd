#pragma once
// Tetrahedralization of the solid bounded by a closed surface (TetGen inside the .cpp).
#include "core/mesh.h"

namespace polyhex {

struct TetrahedralizeOptions {
  double max_volume = -1;     ///< TetGen `a`; negative: no volume bound
  double radius_edge = 1.4;   ///< TetGen `q` (radius-edge ratio bound); <= 0 disables quality
  bool keep_surface = true;   ///< TetGen `Y`: no Steiner point on the input surface
};

/// The tets of the solid bounded by `surface`. The first #surface.V vertices of the result are the
/// surface's, in order and unmoved. Precondition: `surface` passed validated_surface() (closed,
/// manifold, outward, no self-intersection); TetGen 1.5 can crash on self-intersecting input
/// rather than report it.
/// Note: with keep_surface TetGen only inserts interior points that do not encroach on surface
/// triangles, so a volume bound much below the size of the surface triangles is not met near them.
/// @throws MeshingError with TetGen's reason when it fails; InvalidInput when `surface` is empty.
TetMesh tetrahedralize(const TriMesh& surface, const TetrahedralizeOptions& opt = {});

struct RegionTetMesh {
  TetMesh mesh;            ///< the first #surfaces.V vertices are the input's, in order and unmoved
  Eigen::VectorXi region;  ///< #mesh.T label of each tet: the label of the region point of its region
  int dropped_slivers = 0; ///< tets of four input vertices, flat in double precision, left out
  int needle_edges = 0;    ///< edges split to remove tets with a needle face (split_needle_edges())
};

/// The tets of a solid bounded by the outermost of several closed surfaces given together in
/// `surfaces` (one triangle soup: the outer boundary and the inner surfaces, which become internal
/// facets that every tet respects). Each region (a connected part of the solid between the facets)
/// gets the label of the region point that lies in it (TetGen `A` with a region list); a region
/// without a point gets label 0.
/// Precondition: the union passed the exact self-intersection test; each region point lies strictly
/// inside the solid and off every facet.
/// @param region_points  #R x 3 points, one in each region
/// @param region_labels  #R labels
/// @throws MeshingError with TetGen's reason when it fails; InvalidInput when `surfaces` is empty or
///         the region arrays differ in size.
RegionTetMesh tetrahedralize_regions(const TriMesh& surfaces, const Eigen::MatrixX3d& region_points,
                                     const Eigen::VectorXi& region_labels, const TetrahedralizeOptions& opt = {});

}  // namespace polyhex
