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
/// @throws MeshingError with TetGen's reason when it fails; InvalidInput when `surface` is empty.
TetMesh tetrahedralize(const TriMesh& surface, const TetrahedralizeOptions& opt = {});

}  // namespace polyhex
