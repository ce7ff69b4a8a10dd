#pragma once
// Putting boundary vertices of a hex mesh that moved off the input surface back on it, near where
// they were: the globally closest surface point can lie across a thin part (an ear, a horn).
#include <vector>

#include "core/mesh.h"

namespace polyhex {

/// Puts the given boundary vertices of `mesh`, moved off the surface from their positions in
/// `from` (on it), at the closest point of the surface among the triangles reached from the
/// triangle under `from` through triangles within reach of it (twice the move plus the mean
/// boundary edge), whose normal faces the side of the vertex's boundary quads.
/// @param from  #mesh.V positions, on the surface for the given vertices
/// @throws InvalidInput if `from` does not have #mesh.V rows or a vertex is not on the boundary
void project_back(HexMesh& mesh, const std::vector<int>& vertices, const Eigen::MatrixX3d& from, const TriMesh& surface);

}  // namespace polyhex
