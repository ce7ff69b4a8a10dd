#include "map_energy.h"

namespace polyhex {

MapEnergy map_energy(const SurfaceLayout& layout, int facets, const Eigen::MatrixX3d& U) {
  const TriMesh& m = layout.mesh;
  MapEnergy e;
  e.harmonic = Eigen::MatrixX3d::Zero(facets, 3);
  e.area = Eigen::VectorXd::Zero(facets);
  for (Eigen::Index t = 0; t < m.F.rows(); ++t) {
    const int q = layout.face_patch[t];
    const Eigen::Vector3d x[3] = {m.V.row(m.F(t, 0)), m.V.row(m.F(t, 1)), m.V.row(m.F(t, 2))};
    const Eigen::Vector3d u[3] = {U.row(m.F(t, 0)), U.row(m.F(t, 1)), U.row(m.F(t, 2))};
    const double twice_area = (x[1] - x[0]).cross(x[2] - x[0]).norm();
    if (!(twice_area > 0)) continue;
    const Eigen::Vector3d w = half_cotangents(m, t);
    for (int k = 0; k < 3; ++k)
      e.harmonic.row(q) += 0.5 * w[k] * (u[(k + 1) % 3] - u[(k + 2) % 3]).cwiseAbs2().transpose();
    const double image_area = 0.5 * (u[1] - u[0]).cross(u[2] - u[0]).norm();
    e.area[q] += image_area * image_area / (0.5 * twice_area);
  }
  return e;
}

}  // namespace polyhex
