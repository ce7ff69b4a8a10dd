#include "volume/harmonic_map.h"

#include <gtest/gtest.h>

#include <random>

#include "core/cholesky_solver.h"
#include "core/error.h"
#include "support/test_support.h"
#include "tet_grid.h"
#include "volume/tet_laplacian.h"
#include "volume/tetrahedralize.h"

namespace polyhex {
namespace {

Eigen::VectorXi boundary_indices(const TetMesh& m) {
  const std::vector<int> b = boundary_vertices(m);
  return Eigen::Map<const Eigen::VectorXi>(b.data(), static_cast<Eigen::Index>(b.size()));
}

Eigen::MatrixX3d rows_of(const Eigen::MatrixX3d& X, const Eigen::VectorXi& idx) {
  Eigen::MatrixX3d out(idx.size(), 3);
  for (Eigen::Index i = 0; i < idx.size(); ++i) out.row(i) = X.row(idx(i));
  return out;
}

// Every interior vertex lands where the affine map A x + b sends it, on `m`.
void expect_affine_reproduced(const TetMesh& m) {
  Eigen::Matrix3d A;
  A << 1.5, 0.3, -0.2, 0.1, 0.8, 0.4, -0.3, 0.2, 1.1;
  const Eigen::RowVector3d b(0.25, -1, 2);
  const Eigen::MatrixX3d affine = (m.V * A.transpose()).rowwise() + b;
  const Eigen::VectorXi fixed = boundary_indices(m);
  ASSERT_LT(fixed.size(), m.V.rows()) << "the mesh needs interior vertices";
  const Eigen::MatrixX3d image = harmonic_map(m, fixed, rows_of(affine, fixed));
  ASSERT_EQ(image.rows(), m.V.rows());
  EXPECT_LE((image - affine).cwiseAbs().maxCoeff(), 1e-9);
  for (Eigen::Index i = 0; i < fixed.size(); ++i) EXPECT_EQ(image.row(fixed(i)), affine.row(fixed(i)));
}

TEST(HarmonicMap, GridReproducesAnAffineMap) { expect_affine_reproduced(test::tet_grid(5, 0.3)); }

TEST(HarmonicMap, TetGenBoxReproducesAnAffineMap) {
  // A box with subdivided faces so that TetGen may add interior points under a volume bound.
  const TetMesh grid = test::tet_grid(4, 0.25);
  const TriMesh surface{grid.V, boundary_faces(grid)};
  const TetMesh m = tetrahedralize(surface, {0.002});
  expect_affine_reproduced(m);
}

TEST(HarmonicMap, OneFactorizationAndADiscretelyHarmonicResult) {
  const TetMesh m = tetrahedralize(test::sphere_surface(3), {0.005});
  const Eigen::VectorXi fixed = boundary_indices(m);
  Eigen::MatrixX3d values = rows_of(m.V, fixed);
  for (Eigen::Index i = 0; i < values.rows(); ++i) values.row(i) /= values.row(i).cwiseAbs().maxCoeff();
  const long before = CholeskySolver::factorization_count();
  const Eigen::MatrixX3d image = harmonic_map(m, fixed, values);
  EXPECT_EQ(CholeskySolver::factorization_count() - before, 1);
  // The rows of K at the free vertices vanish on the image: it minimizes the Dirichlet energy.
  const Eigen::SparseMatrix<double> K = tet_laplacian(m);
  const Eigen::MatrixXd residual = K * image;
  std::vector<char> is_fixed(static_cast<size_t>(m.V.rows()), 0);
  for (Eigen::Index i = 0; i < fixed.size(); ++i) is_fixed[static_cast<size_t>(fixed(i))] = 1;
  const double scale = Eigen::MatrixXd(K).cwiseAbs().maxCoeff();
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    if (!is_fixed[static_cast<size_t>(v)]) {
      EXPECT_LE(residual.row(v).cwiseAbs().maxCoeff(), 1e-10 * scale) << v;
    }
  // Harmonic coordinates satisfy the maximum principle: interior images inside the cube.
  EXPECT_LE(image.cwiseAbs().maxCoeff(), 1 + 1e-12);
}

TEST(HarmonicMap, NothingToSolveWhenEverythingIsFixed) {
  const TetMesh m = test::tet_grid(1);
  Eigen::VectorXi fixed(8);
  fixed << 7, 6, 5, 4, 3, 2, 1, 0;
  const Eigen::MatrixX3d values = Eigen::MatrixX3d::Random(8, 3);
  const long before = CholeskySolver::factorization_count();
  const Eigen::MatrixX3d image = harmonic_map(m, fixed, values);
  EXPECT_EQ(CholeskySolver::factorization_count(), before);
  EXPECT_EQ(rows_of(image, fixed), values);
}

TEST(HarmonicMap, RejectsBadFixedSets) {
  const TetMesh m = test::tet_grid(2);
  const Eigen::VectorXi none;
  EXPECT_THROW(harmonic_map(m, none, Eigen::MatrixX3d(0, 3)), InvalidInput);
  Eigen::VectorXi out_of_range(2);
  out_of_range << 0, 27;
  EXPECT_THROW(harmonic_map(m, out_of_range, Eigen::MatrixX3d::Zero(2, 3)), InvalidInput);
  out_of_range << -1, 0;
  EXPECT_THROW(harmonic_map(m, out_of_range, Eigen::MatrixX3d::Zero(2, 3)), InvalidInput);
  Eigen::VectorXi duplicate(3);
  duplicate << 0, 5, 0;
  EXPECT_THROW(harmonic_map(m, duplicate, Eigen::MatrixX3d::Zero(3, 3)), InvalidInput);
  Eigen::VectorXi ok(2);
  ok << 0, 5;
  EXPECT_THROW(harmonic_map(m, ok, Eigen::MatrixX3d::Zero(3, 3)), InvalidInput) << "values row count";
}

TEST(HarmonicMap, UnconnectedVertexIsASolverError) {
  // The grid plus a separate tet that no fixed vertex reaches.
  TetMesh m = test::tet_grid(2);
  const Eigen::Index n = m.V.rows();
  m.V.conservativeResize(n + 4, 3);
  m.V.bottomRows(4) << 5, 0, 0, 6, 0, 0, 5, 1, 0, 5, 0, 1;
  m.T.conservativeResize(m.T.rows() + 1, 4);
  m.T.bottomRows(1) << static_cast<int>(n), static_cast<int>(n) + 1, static_cast<int>(n) + 2, static_cast<int>(n) + 3;
  Eigen::VectorXi fixed(1);
  fixed << 0;
  EXPECT_THROW(harmonic_map(m, fixed, Eigen::MatrixX3d::Zero(1, 3)), SolverError);
  // A vertex in no tet at all.
  TetMesh lone = test::tet_grid(2);
  lone.V.conservativeResize(lone.V.rows() + 1, 3);
  lone.V.bottomRows(1) << 9, 9, 9;
  EXPECT_THROW(harmonic_map(lone, fixed, Eigen::MatrixX3d::Zero(1, 3)), SolverError);
}

TEST(HarmonicMap, CountInverted) {
  const TetMesh m = test::tet_grid(2);
  EXPECT_EQ(count_inverted(m, m.V), 0);
  Eigen::MatrixX3d mirrored = m.V;
  mirrored.col(0) *= -1;
  EXPECT_EQ(count_inverted(m, mirrored), m.T.rows());
  Eigen::MatrixX3d flat = m.V;
  flat.col(2).setZero();
  EXPECT_EQ(count_inverted(m, flat), m.T.rows()) << "zero volume counts";
  // Every grid tet has volume 1/6.
  EXPECT_EQ(count_inverted(m, m.V, 0.2), m.T.rows());
  EXPECT_EQ(count_inverted(m, m.V, 0.1), 0);
  EXPECT_THROW(count_inverted(m, Eigen::MatrixX3d::Zero(3, 3)), InvalidInput);
}

}  // namespace
}  // namespace polyhex
