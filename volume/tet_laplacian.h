#pragma once
// P1 finite elements on tet meshes: the stiffness (cotangent Laplacian) matrix and the boundary.
#include <Eigen/SparseCore>
#include <vector>

#include "core/mesh.h"

namespace polyhex {

/// Stiffness matrix of linear (P1) finite elements on `mesh`: K = sum over tets of vol * G^T G,
/// where the columns of G are the gradients of the tet's 4 barycentric functions. For nodal
/// values u, u^T K u is the Dirichlet energy (integral of |grad u|^2) of the piecewise linear
/// interpolant. K is symmetric positive semi-definite and its rows sum to zero; the off-diagonal
/// entries are the 3D cotangent weights (with the sign convention K(i,j) = -w_ij).
/// @return #V x #V, column major, entries summed
/// @throws InvalidInput if a tet references a vertex out of range or has non-positive volume
Eigen::SparseMatrix<double> tet_laplacian(const TetMesh& mesh);

/// Faces of exactly one tet, oriented outward (counter-clockwise seen from outside), in order of
/// (tet, local face) with local faces (1 2 3), (0 3 2), (0 1 3), (0 2 1).
/// @return #B x 3 vertex indices
/// @throws InvalidInput if a tet references a vertex out of range
Eigen::MatrixX3i boundary_faces(const TetMesh& mesh);

/// Vertices of the boundary faces, sorted increasingly, without repetition.
/// @throws InvalidInput if a tet references a vertex out of range
std::vector<int> boundary_vertices(const TetMesh& mesh);

/// Checks that every entry of mesh.T indexes mesh.V. @throws InvalidInput naming the first bad tet.
void check_tet_indices(const TetMesh& mesh);

}  // namespace polyhex
