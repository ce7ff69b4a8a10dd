#pragma once
// Refinement of a tet mesh before its boundary is mapped onto a polycube: no tet, no interior face
// and no interior edge may have all its vertices on the boundary, or the boundary map alone would
// decide its image and crush it flat (a tet whose 4 boundary vertices land on one polycube face)
// or fold it.
#include <array>
#include <vector>

#include "core/mesh.h"

namespace polyhex {

struct PresplitResult {
  TetMesh mesh;          ///< the refined mesh: input vertices first, unmoved, then the new ones
  int split_edges = 0;   ///< interior edges split at their midpoint
  int split_faces = 0;   ///< interior faces split at their centroid
  int split_tets = 0;    ///< tets split at their centroid
};

/// Splits (a) every interior edge whose two endpoints are boundary vertices, at its midpoint,
/// together with every tet around it (each in two), then (b) every interior face whose 3 vertices
/// are on the boundary, at its centroid (its two tets into 3 each: if the 3 land on one polycube
/// facet, the face is flat there and one of its tets would have to invert), then (c) every tet
/// whose 4 vertices are still on the boundary (only a solid of one tet), at its centroid (into 4).
/// Repeats until none is left. The new vertices are interior
/// and appended after the input ones, so boundary vertex indices, boundary faces and the
/// positions of the input vertices do not change. Every output tet has positive volume and the
/// total volume is preserved up to rounding.
/// Precondition: `mesh` is a manifold tetrahedralization of a solid (each face in at most 2 tets).
/// @throws InvalidInput if a tet references a vertex out of range or has non-positive volume
PresplitResult presplit(const TetMesh& mesh);

struct EdgeSplitResult {
  TetMesh mesh;             ///< input vertices first, unmoved; vertex #V + i is the midpoint of edges[i]
  std::vector<int> origin;  ///< per output tet, the input tet it lies in
};

/// Splits each of `edges` at its midpoint, in order, every tet around it in two (orientation
/// kept). Edges split earlier do not remove later ones, so the midpoint of edges[i] (of its two
/// input vertices) is vertex #V + i.
/// @throws InvalidInput if an entry is not an edge of the mesh refined so far (one given twice is
///         not, the second time) or a tet of `mesh` has non-positive volume
EdgeSplitResult split_edges(const TetMesh& mesh, const std::vector<std::array<int, 2>>& edges);

}  // namespace polyhex
