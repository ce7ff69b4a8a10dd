#pragma once
// Harmonic (P1 Dirichlet-energy minimizing) maps of tet meshes with prescribed boundary images.
#include "core/mesh.h"

namespace polyhex {

/// Harmonic map of a tet mesh with Dirichlet values on `fixed` (P1 / cotangent stiffness matrix of
/// tet_laplacian()). The interior block of the stiffness matrix is factorized once (one
/// CholeskySolver) and the three coordinates are solved together as one #free x 3 right-hand side;
/// when every vertex is fixed nothing is factorized.
/// @param mesh    tets of positive volume
/// @param fixed   #b distinct indices into mesh.V
/// @param values  #b x 3 prescribed images, row i for vertex fixed(i)
/// @return        #V x 3 images of all vertices; the rows of `fixed` are `values` bit for bit
/// @throws InvalidInput if `fixed` is empty, out of range or repeats a vertex, if `values` has a
///         row count other than #b, or if `mesh` fails tet_laplacian()'s checks;
///         SolverError if a vertex is not connected through tet edges to any fixed vertex (the
///         map is not determined there) or the factorization fails
/// @param factorize_seconds  if given, receives the time of the factorization alone (for reports)
Eigen::MatrixX3d harmonic_map(const TetMesh& mesh, const Eigen::VectorXi& fixed, const Eigen::MatrixX3d& values,
                              double* factorize_seconds = nullptr);

/// Signed volumes of the tets of `mesh` with the vertices moved to `image`.
/// @param image  #V x 3 positions
/// @return       #T volumes, positive for a tet that keeps its orientation
/// @throws InvalidInput if image has a row count other than #V or a tet index is out of range
Eigen::VectorXd image_volumes(const TetMesh& mesh, const Eigen::MatrixX3d& image);

/// Number of tets of `mesh` whose image under `image` (#V x 3) has signed volume <= min_volume:
/// inverted or flat ones for min_volume = 0. A quality figure, not an error.
/// @throws InvalidInput like image_volumes()
int count_inverted(const TetMesh& mesh, const Eigen::MatrixX3d& image, double min_volume = 0);

}  // namespace polyhex
