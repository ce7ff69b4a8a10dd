#pragma once
// Improving a pulled-back hex mesh: a padding layer along the boundary and quality-guarded smoothing.
#include <vector>

#include "core/mesh.h"

namespace polyhex {

/// Pillowing: every boundary vertex is duplicated onto the surface and the original moved inward,
/// and every boundary quad becomes a new hex between them, so that no hex keeps two faces on the
/// surface along a polycube edge. The new vertices are appended; returns which are on the boundary.
struct Padding {
  HexMesh mesh;
  std::vector<char> on_boundary;  ///< #mesh.V
};
/// @param depth  how far inward the old boundary moves, as a fraction of its local edge length
Padding pad(const HexMesh& mesh, double depth = 0.25);

struct SmoothingOptions {
  int sweeps = 30;  ///< passes over the free vertices
};

class SurfaceProjector;

/// Vertex roles in smoothing.
enum class VertexRole : char { Free, Fixed, OnSurface };

/// Moves every free vertex towards the centroid of its edge neighbours when that does not lower
/// the lowest scaled Jacobian of its hexes (so an inverted hex can only get better), in sweeps.
/// OnSurface vertices move to the surface point closest to the centroid of their boundary
/// neighbours, under the same rule, so the boundary stays on the input surface.
/// @param roles  #V
/// @return the number of accepted moves
int smooth(HexMesh& mesh, const std::vector<VertexRole>& roles, const SurfaceProjector* surface,
           const SmoothingOptions& opt = {});

}  // namespace polyhex
