#pragma once
// Unfolding the boundary quads of a hex mesh on the input surface.
#include <vector>

#include "core/mesh.h"
#include "hexmesh/hex_optimization.h"
#include "volume/untangle.h"

namespace polyhex {

struct QuadUntanglingOptions {
  /// A boundary quad corner is bad when n . (u x w) / (|u| |w|) is below this, with u, w its two
  /// edges (in the quad's turning order) and n the outward surface normal there: <= 0 is a corner
  /// folded on the surface, which leaves its padding hex inverted whatever the interior does.
  double below = 0.2;
  int rings = 2;   ///< the region: bad corners' vertices and this many rings of boundary quads around them
  /// A vertex ends at most this many of its mean boundary edge lengths from where it started.
  double leash = 2.0;
  /// Coverage: a vertex of the surface that ends farther from the boundary quads than it started,
  /// by more than this many mean boundary edge lengths, is uncovered; the moved vertices near it
  /// stay and the unfolding starts again. <= 0: no such rule (bunny then lost an ear: Hausdorff
  /// 0.078 -> 0.18 of the diagonal). 0.5 was tried (bench/hex.sh, 10,000 cells): fandisk 3 -> 0
  /// inverted hexes in two runs, but horse 0 -> 2, bunny 3 -> 7 (another run: 0), spot's minimum
  /// 0.306 -> 0.252: not taken.
  double cover = 0.25;
  int cover_rounds = 3;  ///< restarts at most
  int rounds = 3;  ///< untangles in the tangent planes, each followed by putting the vertices back on the surface; 0: none
  /// Outer iterations, L-BFGS iterations, lambda and eps schedule of each unfolding (the regions
/// are small: no preconditioner).
  UntangleOptions untangle = [] {
    UntangleOptions u;
    u.max_outer = 30;
    u.max_stalled_outer = 3;
    u.max_seconds = 60;  // as UntangleOptions: a safety cap, not a budget
    return u;
  }();
};

struct QuadUntangling {
  int folded_before = 0;  ///< boundary quad corners with n . (u x w) <= 0 (of 4 per quad)
  int folded_after = 0;
  int moved = 0;          ///< OnSurface vertices that moved and stayed moved
  int uncovered = 0;      ///< surface vertices found uncovered, summed over the restarts
  int held = 0;           ///< vertices held for coverage
};

/// The folded boundary quad corners of `mesh` (n . (u x w) <= 0, n the normal of the surface
/// triangle closest to the point a tenth of the way from the corner to the quad's centre: at a
/// crease the corner's own closest triangle can be on the other face).
int folded_quad_corners(const HexMesh& mesh, const TriMesh& surface);

/// Moves the OnSurface vertices of `mesh` near bad boundary quad corners (opt.below; regions of
/// opt.rings rings of quads) so that no corner stays folded on the surface: per corner, the 2D
/// foldover-free energy of Garanzha et al. 2021 (shape tr / chi(D) and area (D^2 + 1) / chi(D),
/// D = n . (u x w) over a square corner of the quad's mean edge), eps lowered between L-BFGS runs
/// as untangle() does, every vertex sliding in the tangent plane of the surface where it is; then
/// each vertex at most opt.leash of its edges from where it started, and BoundaryProjector puts
/// it back on `surface` (on the side of the unfolded quads). A round that does not lower the
/// folded corners of the region (or, as many, does not raise the worst corner) is undone and ends
/// the rounds. Then the coverage rule (opt.cover). Only the boundary moves; the hexes behind it
/// are left to untangle_hexes().
/// @param roles  #mesh.V
/// @param seeds  if given (#mesh.V flags), only bad corners at flagged vertices start regions
/// @throws InvalidInput if roles or seeds do not have #V entries
QuadUntangling untangle_boundary_quads(HexMesh& mesh, const std::vector<VertexRole>& roles, const TriMesh& surface,
                                       const QuadUntanglingOptions& opt = {}, const std::vector<char>* seeds = nullptr);

}  // namespace polyhex
