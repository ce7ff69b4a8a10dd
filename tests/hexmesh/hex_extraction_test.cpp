#include "hexmesh/hex_extraction.h"

#include <gtest/gtest.h>

#include "hexmesh/hex_quality.h"
#include "support/test_support.h"
#include "volume/tetrahedralize.h"

namespace polyhex {
namespace {

TEST(HexExtraction, QuantizationIsMonotoneAndHitsIntegers) {
  Eigen::MatrixX3d corners(4, 3);
  corners << 0, 0, 0, 2, 1, 1, 0.5, 0.3, 1, 2, 0, 0.04;
  const Quantization q = quantize(corners, 0.25);
  EXPECT_EQ(q.ticks[0], (std::vector<int>{0, 2, 8}));
  EXPECT_EQ(q.ticks[1], (std::vector<int>{0, 1, 4}));  // 0.3 / 0.25 rounds to 1; 0.7 / 0.25 to 3
  EXPECT_EQ(q.ticks[2], (std::vector<int>{0, 1, 5}));  // a short segment still gets one cell
  const Eigen::MatrixX3d Q = q.apply(corners);
  EXPECT_LT((Q - Q.array().round().matrix()).cwiseAbs().maxCoeff(), 1e-12);
  double last = -1;
  for (double x = 0; x <= 2; x += 0.01) {
    const double y = q.apply(Eigen::Vector3d(x, 0, 0)).x();
    EXPECT_GT(y, last);
    last = y;
  }
}

TEST(HexExtraction, BoxUnderAnAffineMapGivesAPerfectGrid) {
  const TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 1, 1));
  const TetMesh tets = tetrahedralize(box);
  // The box is its own polycube; quantized at 0.25 its grid is 8 x 4 x 4.
  Eigen::MatrixX4i Q(6, 4);
  Eigen::VectorXi axis(6);
  // Facets of the box as quads (corner ids as in box_surface: bit 0 = x, bit 1 = y, bit 2 = z).
  Q << 0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5;
  axis << 5, 4, 3, 2, 1, 0;
  const Quantization q = quantize(box.V, 0.25);
  const Eigen::MatrixX3d corners = q.apply(box.V);
  const HexExtraction ext = extract_hexes(corners, Q, axis, tets, q.apply(tets.V));
  EXPECT_EQ(ext.hex.H.rows(), 8 * 4 * 4);
  EXPECT_LT(ext.max_outside, 1e-9);
  const QualityReport r = quality_report(scaled_jacobians(ext.hex));
  EXPECT_NEAR(r.min, 1.0, 1e-9);
  EXPECT_LT((ext.hex.V - ext.grid.V * 0.25).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(hex_boundary(ext.hex.H).rows(), 2 * (8 * 4 + 8 * 4 + 4 * 4));
}

TEST(HexExtraction, BoundaryOfAGridIsItsSurface) {
  const HexMesh g = test::hex_grid(3);
  const Eigen::MatrixX4i B = hex_boundary(g.H);
  EXPECT_EQ(B.rows(), 6 * 9);
  // Outward: each quad's normal points away from the grid's centre.
  for (Eigen::Index q = 0; q < B.rows(); ++q) {
    const Eigen::Vector3d a = g.V.row(B(q, 0)), b = g.V.row(B(q, 1)), d = g.V.row(B(q, 3));
    const Eigen::Vector3d c = (g.V.row(B(q, 0)) + g.V.row(B(q, 2))).transpose() / 2;
    EXPECT_GT((b - a).cross(d - a).dot(c - Eigen::Vector3d::Constant(1.5)), 0);
  }
}

}  // namespace
}  // namespace polyhex
