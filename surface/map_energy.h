#pragma once
// The distortion energy of the thesis's optimization (equations 3.6 to 3.8): the harmonic energies
// of the three image coordinates plus alpha times the area stretching, per facet.
#include "core/mesh.h"
#include "surface/surface_layout.h"

namespace polyhex {

struct MapEnergy {
  Eigen::MatrixX3d harmonic;  ///< #P x 3: H^t of image coordinate t over the triangles of each facet (3.6)
  Eigen::VectorXd area;       ///< #P: sum of image area^2 / surface area over the facet's triangles (3.7)
  /// E = H^0 + H^1 + H^2 + alpha A (3.8)
  double total(double alpha) const { return harmonic.sum() + alpha * area.sum(); }
};

/// Per-facet terms of the map U of `layout.mesh` (same coordinates), facets as `layout.face_patch`
/// says. The harmonic energy of a coordinate u on a triangle is 1/4 sum_k cot(theta_k) (u_i - u_j)^2
/// over its edges (i, j) opposite the angles theta_k of the surface triangle, that is
/// 1/2 area |grad u|^2: never negative, even where a cotangent is.
MapEnergy map_energy(const SurfaceLayout& layout, int facets, const Eigen::MatrixX3d& U);

}  // namespace polyhex
