#include "mesh.h"


namespace polyhex {

double tet_signed_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                         const Eigen::Vector3d& d) {
  return (b - a).dot((c - a).cross(d - a)) / 6.0;
}

double signed_volume(const TriMesh& mesh) {
  // Tets against the centroid instead of the origin keep the sum accurate far from the origin.
  const Eigen::Vector3d o = mesh.V.rows() ? Eigen::Vector3d(mesh.V.colwise().mean()) : Eigen::Vector3d::Zero();
  double volume = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    volume += tet_signed_volume(o, mesh.V.row(mesh.F(f, 0)), mesh.V.row(mesh.F(f, 1)), mesh.V.row(mesh.F(f, 2)));
  return volume;
}

double surface_area(const TriMesh& mesh) {
  double area = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

double bounding_box_diagonal(const Eigen::MatrixX3d& V) {
  if (V.rows() == 0) return 0;
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

}  // namespace polyhex
