#pragma once
// Tets with a needle face (three vertices collinear to rounding) removed by splitting the needle's
// long edge at its middle vertex: every tet on such a face is flat, and its cotangent weights are
// not finite.
#include <vector>

#include "core/mesh.h"

namespace polyhex {

struct NeedleSplitOptions {
  /// A face is a needle when twice its area is below this times its longest edge squared. Measured
  /// on fertility's surface map at 234 corners tetrahedralized by TetGen (-pzQY): 242 tets have a
  /// face near 1e-15 (straight layout paths across flat parts leave runs of collinear vertices,
  /// which TetGen joins), the next faces are above 1e-4.
  double needle = 1e-9;
  /// A tet is flat when its volume is below this times its longest edge cubed (the sliver bound
  /// of tetrahedralize()).
  double flat = 1e-12;
  int max_passes = 16;  ///< a run of k collinear vertices takes up to k - 2 passes
};

struct NeedleSplit {
  int edges = 0;         ///< long edges split
  int removed_tets = 0;  ///< tets that had a needle face, gone
  int left = 0;          ///< tets that still have a needle face (a split would have made a flat tet)
  std::vector<int> parent;  ///< #output tets: the input tet each comes from
};

/// For each needle face (u, v, w) with uv its longest edge (so w lies between u and v up to
/// rounding), removes every tet that contains u, v and w and splits every other tet around the edge
/// uv in two at w, replacing u or v by w. With w on the segment that is a conforming refinement of
/// the same solid: no vertex is added or moved and the boundary vertices stay; a flat surface
/// triangle on the boundary is replaced by the split of its neighbour. A split is made only if no
/// new tet is flat (opt.flat); otherwise the edge stays and its tets count in `left` (drop flat
/// tets of input vertices first, as tetrahedralize() does: the halves of a flat tet are flat).
/// @param mesh  tets of positive volume (modified in place)
NeedleSplit split_needle_edges(TetMesh& mesh, const NeedleSplitOptions& opt = {});

}  // namespace polyhex
