#include "hexmesh/hex_quality.h"

#include <gtest/gtest.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkHexahedron.h>
#include <vtkMeshQuality.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>

#include <random>

#include "core/error.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

// VTK's own verdict-based scaled Jacobian of every hex: the independent reference.
Eigen::VectorXd vtk_scaled_jacobians(const HexMesh& m) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) pts->InsertNextPoint(m.V(v, 0), m.V(v, 1), m.V(v, 2));
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(pts);
  for (Eigen::Index h = 0; h < m.H.rows(); ++h) {
    vtkIdType ids[8];
    for (int k = 0; k < 8; ++k) ids[k] = m.H(h, k);
    grid->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
  }
  vtkNew<vtkMeshQuality> q;
  q->SetInputData(grid);
  q->SetHexQualityMeasureToScaledJacobian();
  q->Update();
  auto* a = vtkDoubleArray::SafeDownCast(vtkDataSet::SafeDownCast(q->GetOutput())->GetCellData()->GetArray("Quality"));
  Eigen::VectorXd out(m.H.rows());
  for (Eigen::Index h = 0; h < m.H.rows(); ++h) out[h] = a->GetValue(h);
  return out;
}

TEST(HexQuality, UnitCubeIsPerfect) {
  const HexMesh cube = test::unit_hex();
  EXPECT_DOUBLE_EQ(scaled_jacobians(cube)[0], 1.0);
  const QualityReport r = quality_report(scaled_jacobians(test::hex_grid(3)));
  EXPECT_EQ(r.cells, 27);
  EXPECT_DOUBLE_EQ(r.min, 1.0);
  EXPECT_DOUBLE_EQ(r.stdev, 0.0);
  EXPECT_EQ(r.inverted, 0);
  EXPECT_EQ(r.histogram[9], 27);
}

TEST(HexQuality, MatchesVtkMeshQualityOnDistortedHexes) {
  HexMesh m = test::hex_grid(6);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.45, 0.45);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    for (int c = 0; c < 3; ++c) m.V(v, c) += jitter(rng);
  // Affine maps too: shear and anisotropic scale.
  Eigen::Matrix3d A;
  A << 2, 0.7, 0, 0, 0.5, 0.3, 0.1, 0, 1.5;
  m.V = m.V * A.transpose();
  const Eigen::VectorXd ours = scaled_jacobians(m), theirs = vtk_scaled_jacobians(m);
  int inverted = 0;
  for (Eigen::Index h = 0; h < ours.size(); ++h) {
    EXPECT_NEAR(ours[h], theirs[h], 1e-9) << "hex " << h;
    inverted += ours[h] <= 0;
  }
  EXPECT_GT(inverted, 0) << "the jitter should invert some hexes, so that the test covers negative values";
  EXPECT_LT(inverted, ours.size());
}

TEST(HexQuality, InvertedAndDegenerateHexesScoreNonPositive) {
  HexMesh m = test::unit_hex();
  HexMesh mirrored = m;
  mirrored.V.col(0) *= -1;  // a mirror image: every Jacobian negative
  EXPECT_DOUBLE_EQ(scaled_jacobians(mirrored)[0], -1.0);
  HexMesh collapsed = m;
  collapsed.V.row(1) = collapsed.V.row(0);  // zero-length edge: verdict says DBL_MAX, we say -1
  EXPECT_DOUBLE_EQ(scaled_jacobians(collapsed)[0], -1.0);
  const QualityReport r = quality_report(Eigen::Vector3d(-1.0, 0.0, 1.0));
  EXPECT_EQ(r.inverted, 2);
  EXPECT_EQ(r.histogram[0], 1);
  EXPECT_EQ(r.histogram[5], 1);
  EXPECT_EQ(r.histogram[9], 1);
  EXPECT_NEAR(r.stdev, std::sqrt(2.0 / 3.0), 1e-15);
}

TEST(HexQuality, WorstHexIsTheFirstLowestWithItsCentre) {
  HexMesh m = test::hex_grid(3);  // 27 unit hexes
  const Eigen::Index h = 13;      // the middle one
  // Its corner 6 pulled through the hex, past corner 0: the hex folds; its neighbours too.
  m.V.row(m.H(h, 6)) = m.V.row(m.H(h, 0)) - 0.25 * (m.V.row(m.H(h, 6)) - m.V.row(m.H(h, 0)));
  const Eigen::VectorXd sj = scaled_jacobians(m);
  const WorstHex w = worst_hex(m, sj);
  EXPECT_EQ(w.scaled_jacobian, sj.minCoeff());
  EXPECT_LE(w.scaled_jacobian, 0);
  for (Eigen::Index i = 0; i < w.index; ++i) EXPECT_GT(sj[i], w.scaled_jacobian) << i;
  Eigen::Vector3d expected = Eigen::Vector3d::Zero();
  for (int k = 0; k < 8; ++k) expected += m.V.row(m.H(w.index, k)).transpose() / 8;
  EXPECT_LT((w.centre - expected).norm(), 1e-15);
  // Ties go to the first: a grid of equal hexes names hex 0.
  const HexMesh g = test::hex_grid(2);
  EXPECT_EQ(worst_hex(g, scaled_jacobians(g)).index, 0);
  EXPECT_EQ(worst_hex(HexMesh{}, Eigen::VectorXd()).index, -1);
  EXPECT_THROW(worst_hex(g, Eigen::VectorXd::Ones(3)), InvalidInput);
}

}  // namespace
}  // namespace polyhex
