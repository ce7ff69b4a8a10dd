#pragma once
// Harmonic (P1 Dirichlet-energy minimizing) maps of tet meshes with prescribed boundary images.
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/SparseCore>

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

class CholeskySolver;

/// The harmonic map of one tet mesh with one set of fixed vertices, owning the factorization of the
/// interior block K_ff of the P1 stiffness matrix: map() solves for any boundary values, and
/// precondition() applies K_ff^-1 to a gradient over the free vertices, which makes it the
/// preconditioner of the untangling of the same mesh (volume/untangle.h) without a second
/// factorization (in single precision from CHOLMOD's supernodal order on:
/// CholeskySolver::precondition_interleaved()).
class HarmonicMap {
 public:
  /// Validates, assembles and factorizes (once; nothing when every vertex is fixed).
  /// @throws as harmonic_map()
  HarmonicMap(const TetMesh& mesh, const Eigen::VectorXi& fixed);
  ~HarmonicMap();
  HarmonicMap(HarmonicMap&&) noexcept;
  HarmonicMap& operator=(HarmonicMap&&) noexcept;

  /// #V x 3 images; the rows of the fixed vertices are `values` (#fixed x 3, row i for fixed(i))
  /// bit for bit. @throws InvalidInput if values has a row count other than #fixed
  Eigen::MatrixX3d map(const Eigen::MatrixX3d& values) const;
  /// The vertices that are not fixed, ascending: the order of precondition()'s coordinates.
  const std::vector<int>& free_vertices() const { return free_vertices_; }
  /// g (3 #free, coordinates of free vertex i at 3i..3i+2) := K_ff^-1 g, per coordinate.
  void precondition(Eigen::VectorXd& g) const;
  /// precondition() as an L-BFGS preconditioner (for untangle()); it refers to *this.
  std::function<void(Eigen::VectorXd&)> preconditioner() const {
    return [this](Eigen::VectorXd& g) { precondition(g); };
  }
  /// Seconds the factorization took.
  double factorize_seconds() const { return factorize_seconds_; }

 private:
  Eigen::Index n_ = 0;
  Eigen::VectorXi fixed_;
  std::vector<int> free_vertices_;
  Eigen::SparseMatrix<double> K_fb_;  ///< #free x #fixed coupling block of the stiffness matrix
  std::unique_ptr<CholeskySolver> solver_;
  double factorize_seconds_ = 0;
};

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
