#pragma once
// The layout of the polycube on the surface: each polycube corner a surface vertex, each polycube
// edge a path of surface edges between them, each facet a disk-shaped patch of triangles.
#include <vector>

#include "core/mesh.h"
#include "surface/polycube_domain.h"

namespace polyhex {

struct SurfaceLayout {
  TriMesh mesh;                       ///< the surface with the vertices the layout needed appended
  Eigen::VectorXi corner_vertex;      ///< #C mesh vertex of each domain corner
  std::vector<std::vector<int>> paths;  ///< #E vertices from the corner E(e,0) to the corner E(e,1)
  Eigen::VectorXi face_patch;         ///< #F facet of the domain each triangle belongs to
  int split_edges = 0, split_faces = 0;  ///< refinement done to insert corners and make room for paths
};

/// Projects the corners of `domain` onto `surface` (closest points; the domain is in the same
/// coordinates) and traces the domain's edges as non-crossing shortest paths with the cyclic order
/// of the domain around every corner: a spanning tree first, then the remaining edges, each within
/// the sectors its corners allow (after Praun et al. 2001). Then checks that every patch is a disk
/// bounded by its facet's paths in order.
/// Tries up to `attempts` tracing orders (the first by length, the others perturbed). On a domain
/// of genus > 0 the same orders follow with every path checked as it is traced: it must cut
/// the surface as its edge cuts the domain (same regions, bounded by the same sides of the same
/// edges); a path that does not is replaced by one avoiding it, or its edge waits for later.
/// Without the check the livesu2015 dragon (genus 1) failed at 50, 60 and 80 corners and
/// fertility (genus 4) at 234.
/// @throws MeshingError if a path cannot be traced or the layout does not match the domain, or at
///         once (no other order tried) when the paths split more than 100 edges per vertex and
///         corner: they wind around each other (fertility at 1,000 corners ran out of memory).
SurfaceLayout trace_layout(const TriMesh& surface, const PolycubeDomain& domain, int attempts = 8);

}  // namespace polyhex
