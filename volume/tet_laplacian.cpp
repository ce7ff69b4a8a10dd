#include "tet_laplacian.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <string>

#include "core/error.h"

namespace polyhex {

void check_tet_indices(const TetMesh& mesh) {
  const Eigen::Index n = mesh.V.rows();
  for (Eigen::Index t = 0; t < mesh.T.rows(); ++t)
    for (int k = 0; k < 4; ++k)
      if (mesh.T(t, k) < 0 || mesh.T(t, k) >= n)
        throw InvalidInput("tet " + std::to_string(t) + " references vertex " + std::to_string(mesh.T(t, k)) +
                           " of " + std::to_string(n));
}

Eigen::SparseMatrix<double> tet_laplacian(const TetMesh& mesh) {
  check_tet_indices(mesh);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(mesh.T.rows()) * 16);
  for (Eigen::Index t = 0; t < mesh.T.rows(); ++t) {
    const Eigen::Vector3d p0 = mesh.V.row(mesh.T(t, 0));
    Eigen::Matrix3d D;  // columns: edges from vertex 0
    for (int k = 0; k < 3; ++k) D.col(k) = mesh.V.row(mesh.T(t, k + 1)).transpose() - p0;
    const double det = D.determinant();
    if (!(det > 0))
      throw InvalidInput("tet " + std::to_string(t) + " has non-positive volume " + std::to_string(det / 6));
    // Rows of D^-1 are the gradients of barycentric functions 1..3; function 0's is minus their sum.
    const Eigen::Matrix3d Dinv = D.inverse();
    Eigen::Matrix<double, 3, 4> G;
    G.rightCols<3>() = Dinv.transpose();
    G.col(0) = -G.rightCols<3>().rowwise().sum();
    const Eigen::Matrix4d Ke = (det / 6) * (G.transpose() * G);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) entries.emplace_back(mesh.T(t, i), mesh.T(t, j), Ke(i, j));
  }
  Eigen::SparseMatrix<double> K(mesh.V.rows(), mesh.V.rows());
  K.setFromTriplets(entries.begin(), entries.end());
  return K;
}

Eigen::MatrixX3i boundary_faces(const TetMesh& mesh) {
  check_tet_indices(mesh);
  static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  struct Face {
    std::array<int, 3> key;  // sorted vertices
    Eigen::Index tet;
    int local;
  };
  std::vector<Face> faces;
  faces.reserve(static_cast<size_t>(mesh.T.rows()) * 4);
  for (Eigen::Index t = 0; t < mesh.T.rows(); ++t)
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> key = {mesh.T(t, kFace[f][0]), mesh.T(t, kFace[f][1]), mesh.T(t, kFace[f][2])};
      std::sort(key.begin(), key.end());
      faces.push_back({key, t, f});
    }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    return a.key != b.key ? a.key < b.key : (a.tet != b.tet ? a.tet < b.tet : a.local < b.local);
  });
  std::vector<const Face*> single;
  for (size_t i = 0; i < faces.size();) {
    size_t j = i + 1;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j == i + 1) single.push_back(&faces[i]);
    i = j;
  }
  std::sort(single.begin(), single.end(), [](const Face* a, const Face* b) {
    return a->tet != b->tet ? a->tet < b->tet : a->local < b->local;
  });
  Eigen::MatrixX3i B(static_cast<Eigen::Index>(single.size()), 3);
  for (size_t i = 0; i < single.size(); ++i)
    for (int k = 0; k < 3; ++k) B(static_cast<Eigen::Index>(i), k) = mesh.T(single[i]->tet, kFace[single[i]->local][k]);
  return B;
}

std::vector<int> boundary_vertices(const TetMesh& mesh) {
  const Eigen::MatrixX3i B = boundary_faces(mesh);
  std::vector<int> v(B.data(), B.data() + B.size());
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

}  // namespace polyhex
