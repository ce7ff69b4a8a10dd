#pragma once
// The polycube domain: the boundary of a voxel set, its coplanar faces merged into rectangles that
// meet edge to edge (a conforming quad layout: no corner of one facet lies inside another's side).
#include "core/mesh.h"
#include "surface/voxel_set.h"

namespace polyhex {

struct PolycubeDomain {
  Eigen::MatrixX3d V;        ///< #C corner positions (world coordinates)
  Eigen::MatrixX3i lattice;  ///< #C corner positions on the voxel lattice
  Eigen::MatrixX4i Q;        ///< #P facets: rectangles of 4 corners, counter-clockwise seen from outside
  Eigen::VectorXi axis;      ///< #P outward axis label of each facet, 0..5 = +X -X +Y -Y +Z -Z
  Eigen::MatrixX2i E;        ///< polycube edges: the facet sides, each once (the dual graph's edges)
  int genus = 0;
};

/// Merges the boundary faces of a well-composed voxel set (see repair_topology) into rectangles.
/// Every planar region is cut along lattice lines, starting from its reflex corners and from the
/// corners its neighbours impose on its boundary, until all facets are rectangles meeting edge to
/// edge. @throws MeshingError if the set is empty or not well-composed.
PolycubeDomain polycube_domain(const VoxelSet& voxels);

}  // namespace polyhex
