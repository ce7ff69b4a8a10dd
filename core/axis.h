#pragma once
// The axis labels of polycube facets (CONTRACT.md: 0..5 = +X, -X, +Y, -Y, +Z, -Z).
#include <Eigen/Core>

namespace polyhex {

/// Label of the outward direction `sign` (+1 or -1) along coordinate axis `axis` (0, 1, 2).
constexpr int axis_label(int axis, int sign) { return 2 * axis + (sign > 0 ? 0 : 1); }
/// Coordinate axis (0, 1, 2) of a label.
constexpr int label_axis(int label) { return label / 2; }
/// +1 or -1: the sign of a label's direction.
constexpr int label_sign(int label) { return label % 2 == 0 ? 1 : -1; }
/// The unit outward normal of a label.
inline Eigen::Vector3d label_normal(int label) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[label_axis(label)] = label_sign(label);
  return n;
}

}  // namespace polyhex
