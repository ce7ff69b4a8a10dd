#pragma once
// Hex quality: the scaled Jacobian of verdict (the code behind VTK's vtkMeshQuality), and a report.
#include <array>
#include <vector>

#include "core/mesh.h"

namespace polyhex {

/// The 8 corner frames of a hex in VTK_HEXAHEDRON order, as verdict's scaled Jacobian samples
/// them: the corner, then its neighbours along the three local axes (xi, eta, zeta), so that a
/// positive hex has positive determinants at all of them.
inline constexpr int kHexCornerFrames[8][4] = {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                               {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}};
/// The 12 edges of a hex in VTK_HEXAHEDRON order.
inline constexpr int kHexEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                         {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

/// Scaled Jacobian of one hex (VTK_HEXAHEDRON order): the minimum over the 8 corners and the
/// centre of det[e1 e2 e3] / (|e1||e2||e3|), as verdict computes it. A hex with a zero-length
/// edge at a sample (which verdict scores as DBL_MAX) scores -1 here. Range [-1, 1].
double hex_scaled_jacobian(const Eigen::Matrix<double, 8, 3>& corners);

/// Scaled Jacobian of every hex: #H.
Eigen::VectorXd scaled_jacobians(const HexMesh& mesh);

struct QualityReport {
  int cells = 0;
  double min = 0, mean = 0, max = 0, stdev = 0;  ///< of the scaled Jacobian (population stdev)
  int inverted = 0;                              ///< cells with scaled Jacobian <= 0
  std::array<int, 10> histogram{};               ///< counts over [-1, 1] in 10 equal bins (1 in the last)
};

/// Summary statistics of per-cell scaled Jacobians.
QualityReport quality_report(const Eigen::VectorXd& scaled_jacobian);

/// Where the worst hex is, for users to find it: the first hex of lowest scaled Jacobian.
struct WorstHex {
  Eigen::Index index = -1;                             ///< -1 for a mesh without hexes
  double scaled_jacobian = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();    ///< mean of its 8 vertices
};
/// @param scaled_jacobian  #H, as scaled_jacobians(mesh) gives it
/// @throws InvalidInput if scaled_jacobian does not have #H entries
WorstHex worst_hex(const HexMesh& mesh, const Eigen::VectorXd& scaled_jacobian);

}  // namespace polyhex
