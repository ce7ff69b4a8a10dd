#pragma once
// Point location in a tet mesh: a uniform grid of buckets over the tets' bounding boxes.
#include <vector>

#include "core/mesh.h"

namespace polyhex {

class TetLocator {
 public:
  /// Indexes the tets of (V, T); `V` is usually the image of a tet mesh. Buckets are sized so that
  /// a tet overlaps a few of them.
  TetLocator(const Eigen::MatrixX3d& V, const Eigen::MatrixX4i& T);

  struct Hit {
    int tet = -1;                ///< containing tet (or the nearest one when outside all)
    Eigen::Vector4d barycentric; ///< of the point in that tet, clamped to [0, 1] and summing to 1
    double outside = 0;          ///< how far outside the tet the point was: -min barycentric, 0 if inside
  };
  /// The tet containing p; when p lies outside every tet by rounding (on the boundary), the tet
  /// it is least outside of among those whose bucket it falls in, or among the neighbouring buckets.
  Hit locate(const Eigen::Vector3d& p) const;

 private:
  Eigen::Vector4d barycentric(int t, const Eigen::Vector3d& p) const;
  Eigen::Vector3i bucket(const Eigen::Vector3d& p) const;
  const Eigen::MatrixX3d& V_;
  const Eigen::MatrixX4i& T_;
  Eigen::Vector3d lo_;
  double size_ = 1;
  Eigen::Vector3i dims_;
  std::vector<int> start_, items_;  // compressed bucket lists
};

}  // namespace polyhex
