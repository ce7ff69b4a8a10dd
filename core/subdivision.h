#pragma once
// Refinement of a triangle surface that keeps its geometry exactly.
#include "core/mesh.h"

namespace polyhex {

/// Splits every triangle into four at its edge midpoints: the surface is the same point set (every
/// new vertex lies on an input edge), with four times the triangles. The input's vertices come
/// first, in order and unmoved, then one per edge; each triangle's children keep its orientation.
/// Only the edges of F are used (no manifoldness needed beyond each edge's midpoint being shared
/// by the triangles that have that edge).
TriMesh midpoint_subdivision(const TriMesh& mesh);

}  // namespace polyhex
