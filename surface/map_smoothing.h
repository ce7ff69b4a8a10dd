#pragma once
// Smoothing of the polycube map across patch boundaries (the end of the thesis's Algorithm 1).
#include <vector>

#include "core/mesh.h"
#include "surface/polycube_domain.h"
#include "surface/surface_layout.h"

namespace polyhex {

struct MapSmoothing {
  Eigen::MatrixX3d U;     ///< the smoothed images
  int flipped = 0;        ///< triangles flipped or crushed by it (then U is not usable)
  int free_values = 0;    ///< coordinates solved for, over the three axes
};

/// The patch maps are harmonic inside each patch with the paths fixed by arc length, so their
/// derivatives jump across polycube edges. Here each image coordinate u_a becomes one harmonic
/// function over the whole belt of facets that contain direction a: across an edge parallel to a
/// both facets share u_a (the transition function between adjacent facets is the rotation about
/// the edge, which keeps u_a), so the path vertices of such edges slide along them and the
/// interiors of both patches follow, while the coordinates that the facet planes and the other
/// edges fix stay fixed, and the corners too. One factorization per axis.
/// Only vertices within `rings` edges of a path move (the seams are where the derivatives jump),
/// and only those whose triangles all lie in patches mapped with plain cotangent weights
/// (`cotangent`, per facet: the others keep their own weighting against folds and crowding).
/// The weights are the patch maps' cotangents; a smoothed map that flips is reported, not used.
MapSmoothing smooth_across_edges(const SurfaceLayout& layout, const PolycubeDomain& domain, const Eigen::MatrixX3d& U,
                                 const std::vector<char>& cotangent, int rings = 4);

}  // namespace polyhex
