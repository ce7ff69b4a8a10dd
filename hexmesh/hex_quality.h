#pragma once
// Hex quality: the scaled Jacobian of verdict (the code behind VTK's vtkMeshQuality), and a report.
#include <array>
#include <vector>

#include "core/mesh.h"

namespace polyhex {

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

}  // namespace polyhex
