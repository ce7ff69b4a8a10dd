#include "hexmesh/grid_density.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "hexmesh/hex_extraction.h"
#include "volume/tet_grid.h"

namespace polyhex {
namespace {

TEST(GridDensity, IntegralSumsTheBinsAndExtendsTheEnds) {
  AxisDensity d;
  d.lo = 0;
  d.hi = 3;
  d.bins = {1, 2, 4};
  EXPECT_NEAR(d.integral(0, 3), 7, 1e-12);
  EXPECT_NEAR(d.integral(0.5, 1.5), 0.5 + 1, 1e-12);
  EXPECT_NEAR(d.integral(-1, 0.5), 1 + 0.5, 1e-12);
  EXPECT_NEAR(d.integral(2.5, 4), 2 + 4, 1e-12);
  EXPECT_NEAR(d.integral(1.2, 1.2), 0, 1e-12);
  EXPECT_EQ(d.edges_within(0.5, 2.5), (std::vector<double>{1, 2}));
  EXPECT_TRUE(d.edges_within(1, 2).empty());
}

TEST(GridDensity, AnAffineMapHasUniformDensity) {
  const TetMesh tets = test::tet_grid(6);
  const Eigen::MatrixX3d image = tets.V * Eigen::Vector3d(2, 0.5, 1).asDiagonal();
  const auto density = grid_density(tets, image, 1.0);
  for (const AxisDensity& d : density) {
    EXPECT_EQ(d.bins.size(), static_cast<size_t>(std::lround(d.hi - d.lo)));  // bins of one cell
    for (double v : d.bins) EXPECT_EQ(v, 1.0);  // exactly
  }
  EXPECT_EQ(density_volume_factor(tets, image, density), 1.0);
  // A uniform density quantizes as none does, bit for bit.
  const Eigen::MatrixX3d corners = image.topRows(image.rows() / 2);
  const Quantization with = quantize(corners, 0.7, &density), without = quantize(corners, 0.7);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(with.knots[static_cast<size_t>(a)], without.knots[static_cast<size_t>(a)]);
    EXPECT_EQ(with.values[static_cast<size_t>(a)], without.values[static_cast<size_t>(a)]);
  }
}

// tet_grid(8) with x beyond 4 compressed 4 times in the image: the solid is 4 times as long per
// unit of image there. Densities unsmoothed, on bins of 0.5 image units: 8 over [0, 4], 2 over
// [4, 5].
struct CompressedBox {
  TetMesh tets = test::tet_grid(8);
  Eigen::MatrixX3d image = compressed(tets.V);
  GridDensityOptions opt = unsmoothed();
  static Eigen::MatrixX3d compressed(Eigen::MatrixX3d X) {
    for (Eigen::Index v = 0; v < X.rows(); ++v)
      if (X(v, 0) > 4) X(v, 0) = 4 + (X(v, 0) - 4) / 4;
    return X;
  }
  static GridDensityOptions unsmoothed() {
    GridDensityOptions o;
    o.smoothing = 0;
    o.bin = 0.5;
    return o;
  }
};

TEST(GridDensity, FollowsTheCompressionOfTheMap) {
  CompressedBox box;
  const TetMesh& tets = box.tets;
  const Eigen::MatrixX3d& image = box.image;
  GridDensityOptions& opt = box.opt;
  opt.max_ratio = 100;
  const auto density = grid_density(tets, image, 1.0, opt);
  const AxisDensity& x = density[0];
  ASSERT_EQ(x.bins.size(), 10u);
  // The volume-weighted mean is 1: 4 / 5 of the image has density d, 1 / 5 has 4 d.
  for (int b = 0; b < 8; ++b) EXPECT_NEAR(x.bins[static_cast<size_t>(b)], 5.0 / 8, 1e-9);
  for (int b = 8; b < 10; ++b) EXPECT_NEAR(x.bins[static_cast<size_t>(b)], 5.0 / 2, 1e-9);
  for (int a = 1; a < 3; ++a)
    for (double v : density[static_cast<size_t>(a)].bins) EXPECT_NEAR(v, 1, 1e-9);
  // The clamp and the floor act before the scaling, around the mean of 1 and 4 (1.6).
  opt.max_ratio = 2;  // 4 clamped to 3.2
  const AxisDensity clamped = grid_density(tets, image, 1.0, opt)[0];
  EXPECT_NEAR(clamped.bins.back() / clamped.bins.front(), 3.2, 1e-9);
  opt.max_ratio = 100;
  opt.floor = 1.5;  // 1 raised to 2.4, 4 above it stays
  const auto floored = grid_density(tets, image, 1.0, opt);
  EXPECT_NEAR(floored[0].bins.back() / floored[0].bins.front(), 4 / 2.4, 1e-9);
  for (double v : floored[1].bins) EXPECT_NEAR(v, 1, 1e-9);  // uniform axes stay uniform
}

TEST(GridDensity, QuantizedWithItTheGridIsUniformInTheSolid) {
  const CompressedBox box;
  const TetMesh& tets = box.tets;
  const Eigen::MatrixX3d& image = box.image;
  const auto density = grid_density(tets, image, 1.0, box.opt);
  // The polycube is the image's box with a corner where the compression starts.
  Eigen::MatrixX3d corners(3, 3);
  corners << 0, 0, 0, 4, 4, 4, 5, 8, 8;
  const double h = 0.5;
  const Quantization uniform = quantize(corners, h);
  EXPECT_EQ(uniform.ticks[0], (std::vector<int>{0, 8, 10}));  // 2 cells for 4 units of the solid
  const Quantization q = quantize(corners, h * std::cbrt(density_volume_factor(tets, image, density)), &density);
  // As many cells per unit of the solid on both sides: 4 units each.
  ASSERT_EQ(q.ticks[0].size(), 3u);
  EXPECT_EQ(q.ticks[0][1] - q.ticks[0][0], q.ticks[0][2] - q.ticks[0][1]);
  EXPECT_EQ(q.ticks[1], (std::vector<int>{0, q.ticks[1][1], q.ticks[1][2]}));
  EXPECT_EQ(q.ticks[1][2] - q.ticks[1][1], q.ticks[1][1]);
  // Corners on integers, the map increasing, and the knots' values at the breaks the ticks.
  const Eigen::MatrixX3d Q = q.apply(corners);
  EXPECT_LT((Q - Q.array().round().matrix()).cwiseAbs().maxCoeff(), 1e-12);
  for (int a = 0; a < 3; ++a)
    for (size_t i = 1; i < q.knots[static_cast<size_t>(a)].size(); ++i) {
      EXPECT_GT(q.knots[static_cast<size_t>(a)][i], q.knots[static_cast<size_t>(a)][i - 1]);
      EXPECT_GT(q.values[static_cast<size_t>(a)][i], q.values[static_cast<size_t>(a)][i - 1]);
    }
  // Pulled back, the image's grid lines fall evenly in the solid: x of the solid as a function of
  // the quantized image is linear, 8 units over the ticks' span.
  const Eigen::MatrixX3d quantized = q.apply(image);
  const double span = q.ticks[0].back();
  for (Eigen::Index v = 0; v < tets.V.rows(); ++v) EXPECT_NEAR(quantized(v, 0) / span * 8, tets.V(v, 0), 1e-9);
}

TEST(GridDensity, RejectsBadInput) {
  const TetMesh tets = test::tet_grid(2);
  EXPECT_THROW(grid_density(tets, tets.V.topRows(3), 1.0), InvalidInput);
  EXPECT_THROW(grid_density(tets, tets.V, 0.0), InvalidInput);
}

}  // namespace
}  // namespace polyhex
