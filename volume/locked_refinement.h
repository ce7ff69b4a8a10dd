#pragma once
// Refinement around the tets an untangling leaves inverted: where fixed vertices lock a tet (an
// interior vertex joined to fixed vertices on both faces of a convex polycube edge, squeezed onto
// the edge line), splitting the edges at its free vertices gives the untangling vertices of its own
// between them and the fixed ones.
#include <vector>

#include "core/mesh.h"

namespace polyhex {

struct LockedRefinement {
  TetMesh tets;            ///< the refined mesh: input vertices first, unmoved, then the midpoints
  Eigen::MatrixX3d image;  ///< the input image, each midpoint's row the mean of its edge's two rows
  Eigen::VectorXi region;  ///< per tet, the label of the input tet it lies in
  int split_edges = 0;     ///< edges split (= new vertices, all free)
};

/// Splits every edge that has an end at a free vertex of an image tet with signed volume <= 0 at its
/// midpoint (split_edges() of presplit.h, in ascending order of the edges), in the solid and in
/// the image: a tet's halves keep its orientation in both, so no image tet inverts and the
/// inverted ones are now halves with free vertices between them and the fixed ones. Nothing is
/// split when every vertex of the inverted tets is fixed (split_edges = 0).
/// @param is_fixed  #tets.V flags (the boundary of the map)
/// @param region    #tets.T labels
/// @throws InvalidInput on sizes that do not match or a solid tet of non-positive volume
LockedRefinement refine_around_inverted(const TetMesh& tets, const Eigen::MatrixX3d& image,
                                        const Eigen::VectorXi& region, const std::vector<char>& is_fixed);

}  // namespace polyhex
