#include "volume/untangle.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "core/cholesky_solver.h"
#include "core/error.h"
#include "support/test_support.h"
#include "tet_grid.h"
#include "volume/harmonic_map.h"
#include "volume/presplit.h"
#include "volume/tet_laplacian.h"
#include "volume/tetrahedralize.h"

namespace polyhex {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::vector<char> boundary_flags(const TetMesh& m) {
  std::vector<char> f(static_cast<size_t>(m.V.rows()), 0);
  for (int v : boundary_vertices(m)) f[static_cast<size_t>(v)] = 1;
  return f;
}

void expect_fixed_rows_identical(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b, const std::vector<char>& fixed) {
  for (size_t v = 0; v < fixed.size(); ++v)
    if (fixed[v]) {
      const Eigen::Index i = static_cast<Eigen::Index>(v);
      ASSERT_TRUE(a(i, 0) == b(i, 0) && a(i, 1) == b(i, 1) && a(i, 2) == b(i, 2)) << "fixed vertex " << v << " moved";
    }
}

// Central differences of E against the analytic gradient, at the rows `vertices` (all when empty).
void expect_gradient_matches_finite_differences(const TetMesh& m, const Eigen::MatrixX3d& image, double eps,
                                                const UntangleOptions& opt, std::vector<Eigen::Index> vertices = {}) {
  const UntangleEnergy e = untangle_energy(m, image, eps, opt);
  ASSERT_EQ(e.gradient.rows(), m.V.rows());
  if (vertices.empty())
    for (Eigen::Index v = 0; v < m.V.rows(); ++v) vertices.push_back(v);
  Eigen::MatrixX3d fd(static_cast<Eigen::Index>(vertices.size()), 3), analytic(fd.rows(), 3);
  const double h = 1e-6;
  for (size_t i = 0; i < vertices.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const Eigen::Index v = vertices[i];
      analytic(static_cast<Eigen::Index>(i), c) = e.gradient(v, c);
      Eigen::MatrixX3d plus = image, minus = image;
      plus(v, c) += h;
      minus(v, c) -= h;
      fd(static_cast<Eigen::Index>(i), c) = (untangle_energy(m, plus, eps, opt).value - untangle_energy(m, minus, eps, opt).value) / (2 * h);
    }
  const double scale = analytic.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0);
  EXPECT_LE((fd - analytic).cwiseAbs().maxCoeff(), 1e-5 * scale) << "eps " << eps;
}

TEST(Untangle, GradientMatchesFiniteDifferences) {
  // A small random mesh (a jittered 2 x 2 x 2 grid) and a jittered image of it with inverted tets.
  // Without normalization E is a function of the image alone, so every component can be compared.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  TetMesh m = test::tet_grid(2);
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    for (int c = 0; c < 3; ++c) m.V(v, c) += 0.15 * U(rng);
  ASSERT_EQ(count_inverted(m, m.V), 0);
  Eigen::MatrixX3d image = m.V;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    for (int c = 0; c < 3; ++c) image(v, c) = 1.3 * image(v, c) + 0.6 * U(rng);
  EXPECT_GT(count_inverted(m, image), 0);
  for (ReferenceShape shape : {ReferenceShape::Input, ReferenceShape::Regular})
    for (double eps : {1.0, 0.05}) {
      UntangleOptions opt;
      opt.reference = shape;
      opt.normalize_volume = false;
      expect_gradient_matches_finite_differences(m, image, eps, opt);
      // Normalized by the image volume, which the interior vertex does not change.
      opt.normalize_volume = true;
      expect_gradient_matches_finite_differences(m, image, eps, opt, {test::grid_vertex(2, 1, 1, 1)});
    }
}

TEST(Untangle, EnergyOfTheIdentityMap) {
  // J = I on every tet: E = volume * (3 / chi(1)^(2/3) + lambda * 2 / chi(1)).
  const TetMesh m = test::tet_grid(2, 0.5);
  const double eps = 0.1, chi1 = (1 + std::sqrt(1 + eps * eps)) / 2;
  UntangleOptions opt;
  opt.reference = ReferenceShape::Input;
  const UntangleEnergy e = untangle_energy(m, m.V, eps, opt);
  EXPECT_NEAR(e.value, test::total_volume(m) * (3 / std::pow(chi1, 2.0 / 3.0) + opt.lambda * 2 / chi1), 1e-12);
  EXPECT_NEAR(e.min_det, 1, 1e-12);
  // Normalization: the image scaled by 2 has the same energy as the identity.
  const UntangleEnergy scaled = untangle_energy(m, 2 * m.V, eps, opt);
  EXPECT_NEAR(scaled.value, 8 * e.value, 1e-10);
  EXPECT_NEAR(scaled.min_det, 1, 1e-12);
}

TEST(Untangle, EnergyOfAMirroredMapDownToATinyEps) {
  // J = diag(-1, 1, 1) on every tet: det J = -1, chi = eps^2 / (2 (sqrt(eps^2 + 1) + 1)), from
  // 0.2 down to 1e-18, exact to rounding (no cancellation in chi where D < 0).
  const TetMesh m = test::tet_grid(1);
  Eigen::MatrixX3d mirrored = m.V;
  mirrored.col(0) *= -1;
  UntangleOptions opt;
  opt.reference = ReferenceShape::Input;
  opt.normalize_volume = false;
  for (double eps : {1.0, 1e-3, 1e-6, 1e-9}) {
    const double chi = eps * eps / (2 * (std::sqrt(eps * eps + 1) + 1));
    const double expected = test::total_volume(m) * (3 / std::pow(chi, 2.0 / 3.0) + opt.lambda * 2 / chi);
    const UntangleEnergy e = untangle_energy(m, mirrored, eps, opt);
    EXPECT_NEAR(e.value / expected, 1, 1e-12) << "eps " << eps;
    EXPECT_NEAR(e.min_det, -1, 1e-12);
  }
}

TEST(Untangle, UnfoldsAVertexPushedThroughItsNeighbours) {
  const int n = 4;
  const TetMesh m = test::tet_grid(n);
  const std::vector<char> fixed = boundary_flags(m);
  Eigen::MatrixX3d image = m.V;
  image.row(test::grid_vertex(n, 1, 1, 1)) << 3.2, 2.9, 3.1;  // through (2,2,2) and beyond
  image.row(test::grid_vertex(n, 2, 2, 1)) << 0.6, 0.4, 3.4;
  const int before = count_inverted(m, image);
  ASSERT_GT(before, 10);
  const UntangleResult r = untangle(m, image, fixed);
  std::cout << "folded grid: " << m.T.rows() << " tets, inverted " << r.inverted_before << " -> " << r.inverted_after
            << " in " << r.iterations << " outer / " << r.inner_iterations << " L-BFGS iterations, min det J "
            << r.min_det << "\n";
  EXPECT_EQ(r.inverted_before, before);
  EXPECT_EQ(r.inverted_after, 0);
  EXPECT_EQ(count_inverted(m, r.image), 0);
  EXPECT_GT(r.min_det, 0);
  expect_fixed_rows_identical(r.image, image, fixed);
}

// A 5^3 grid of [0, 1]^3, its boundary fixed and its free vertices scattered at random inside the
// cube (a fixed seed).
struct ScrambledGrid {
  TetMesh m;
  std::vector<char> fixed;
  Eigen::MatrixX3d image;
};
ScrambledGrid scrambled_grid() {
  ScrambledGrid g{test::tet_grid(5, 0.2), {}, {}};
  g.fixed = boundary_flags(g.m);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.05, 0.95);
  g.image = g.m.V;
  for (Eigen::Index v = 0; v < g.m.V.rows(); ++v)
    if (!g.fixed[static_cast<size_t>(v)]) g.image.row(v) << U(rng), U(rng), U(rng);
  return g;
}

TEST(Untangle, UnfoldsARandomlyScrambledInterior) {
  const auto [m, fixed, image] = scrambled_grid();
  const UntangleResult r = untangle(m, image, fixed);
  std::cout << "scrambled grid: " << m.T.rows() << " tets, inverted " << r.inverted_before << " -> "
            << r.inverted_after << " in " << r.iterations << " outer / " << r.inner_iterations << " L-BFGS iterations\n";
  EXPECT_GT(r.inverted_before, m.T.rows() / 10);
  EXPECT_EQ(r.inverted_after, 0);
  expect_fixed_rows_identical(r.image, image, fixed);
}

// Once fold-free, an untangling whose energy keeps falling by more than energy_tolerance (here 0)
// stops after max_fold_free_outer outer iterations without an inverted tet: each one more costs
// exactly one more outer iteration, and the result stays fold-free.
TEST(Untangle, StopsAfterTheGivenNumberOfFoldFreeOuterIterations) {
  const auto [m, fixed, image] = scrambled_grid();
  UntangleOptions opt;
  opt.max_inner = 20;
  opt.energy_tolerance = 0;
  opt.max_outer = 40;
  const UntangleResult uncapped = untangle(m, image, fixed, opt);
  opt.max_fold_free_outer = 1;
  const UntangleResult first = untangle(m, image, fixed, opt);
  opt.max_fold_free_outer = 3;
  const UntangleResult third = untangle(m, image, fixed, opt);
  std::cout << "fold-free after " << first.iterations << " outer iterations; uncapped " << uncapped.iterations << "\n";
  for (const UntangleResult* r : {&uncapped, &first, &third}) EXPECT_EQ(r->inverted_after, 0);
  EXPECT_EQ(third.iterations, first.iterations + 2);
  EXPECT_GT(uncapped.iterations, third.iterations);
  expect_fixed_rows_identical(third.image, image, fixed);
}

// max_inner_folded caps the L-BFGS iterations of the outer iterations that start with tets
// inverted; those that start fold-free run up to max_inner.
TEST(Untangle, FoldedOuterIterationsTakeAtMostMaxInnerFolded) {
  const auto [m, fixed, image] = scrambled_grid();
  UntangleOptions opt;
  opt.max_inner = 60;
  opt.max_inner_folded = 7;
  opt.energy_tolerance = 0;
  opt.max_outer = 1;
  const UntangleResult one = untangle(m, image, fixed, opt);  // starts folded
  ASSERT_GT(one.inverted_after, 0);
  EXPECT_LE(one.inner_iterations, 7);
  opt.max_outer = 200;
  opt.max_fold_free_outer = 1;
  const UntangleResult folded = untangle(m, image, fixed, opt);
  ASSERT_EQ(folded.inverted_after, 0);
  EXPECT_LE(folded.inner_iterations, 7 * folded.iterations);
  // From the fold-free result: its outer iterations are not capped at 7.
  opt.max_outer = 1;
  const UntangleResult polish = untangle(m, folded.image, fixed, opt);
  EXPECT_EQ(polish.inverted_after, 0);
  EXPECT_GT(polish.inner_iterations, 7);
  EXPECT_LE(polish.inner_iterations, 60);
}

// With few L-BFGS steps per outer iteration the count of inverted tets creeps down; an outer
// iteration that lowers it by less than min_outer_progress of the fewest so far counts as stalled,
// and the iterate with the fewest is the one returned.
TEST(Untangle, ACountThatCreepsDownCountsAsStalled) {
  const auto [m, fixed, image] = scrambled_grid();
  UntangleOptions slow;
  slow.max_inner = 5;
  slow.max_outer = 200;
  slow.max_stalled_outer = 1;
  UntangleOptions impatient = slow;
  impatient.min_outer_progress = 0.2;
  const UntangleResult patient = untangle(m, image, fixed, slow), r = untangle(m, image, fixed, impatient);
  std::cout << "scrambled grid, 5 L-BFGS steps per outer iteration: inverted " << patient.inverted_before << " -> "
            << patient.inverted_after << " in " << patient.iterations << " outer iterations; with min_outer_progress 0.2 -> "
            << r.inverted_after << " in " << r.iterations << "\n";
  EXPECT_EQ(patient.inverted_after, 0);
  EXPECT_LT(r.iterations, patient.iterations);
  EXPECT_GT(r.inverted_after, 0) << "stopped before the end";
  EXPECT_LT(r.inverted_after, r.inverted_before);
  EXPECT_EQ(count_inverted(m, r.image), r.inverted_after);
  expect_fixed_rows_identical(r.image, image, fixed);
}

// The pipeline of the volume stage on a ball: tetrahedralize, presplit, harmonic map with the
// boundary projected radially onto [-1,1]^3 (p / max |p_i|), untangle. Returns the result.
UntangleResult expect_ball_mapped_onto_the_cube(const TetrahedralizeOptions& topt, const char* name,
                                               const UntangleOptions& uopt = {}) {
  const auto t0 = Clock::now();
  const TetMesh tets = tetrahedralize(test::sphere_surface(3), topt);
  const PresplitResult split = presplit(tets);
  const TetMesh& m = split.mesh;
  const double t_mesh = seconds_since(t0);
  const std::vector<int> b = boundary_vertices(m);
  EXPECT_EQ(b.size(), 258u);
  Eigen::VectorXi fixed(static_cast<Eigen::Index>(b.size()));
  Eigen::MatrixX3d values(fixed.size(), 3);
  for (size_t i = 0; i < b.size(); ++i) {
    const Eigen::Index k = static_cast<Eigen::Index>(i);
    fixed(k) = b[i];
    const Eigen::RowVector3d p = m.V.row(b[i]);
    values.row(k) = p / p.cwiseAbs().maxCoeff();
  }
  const auto t1 = Clock::now();
  const long factorizations = CholeskySolver::factorization_count();
  const Eigen::MatrixX3d harmonic = harmonic_map(m, fixed, values);
  const double t_harmonic = seconds_since(t1);
  EXPECT_EQ(CholeskySolver::factorization_count() - factorizations, split.mesh.V.rows() > 258 ? 1 : 0);
  // Without the presplit, for comparison (all vertices may be fixed then: nothing to solve).
  const Eigen::MatrixX3d unsplit = harmonic_map(tets, fixed, values);

  std::vector<char> is_fixed(static_cast<size_t>(m.V.rows()), 0);
  for (int v : b) is_fixed[static_cast<size_t>(v)] = 1;
  const auto t2 = Clock::now();
  const UntangleResult r = untangle(m, harmonic, is_fixed, uopt);
  const double t_untangle = seconds_since(t2);
  std::cout << name << ": " << tets.T.rows() << " tets, " << tets.V.rows() - 258 << " interior vertices ("
            << count_inverted(tets, unsplit) << " tets flat or inverted by the harmonic map without presplit)\n"
            << name << ": presplit " << split.split_edges << " edges + " << split.split_tets << " tets -> "
            << m.T.rows() << " tets, " << m.V.rows() << " vertices\n"
            << name << ": inverted after harmonic map " << r.inverted_before << ", after untangle "
            << r.inverted_after << " (" << r.iterations << " outer / " << r.inner_iterations
            << " L-BFGS iterations, min det J " << r.min_det << ")\n"
            << name << ": tetrahedralize+presplit " << t_mesh << " s, harmonic map " << t_harmonic
            << " s, untangle " << t_untangle << " s\n";
  EXPECT_EQ(r.inverted_after, 0);
  EXPECT_EQ(count_inverted(m, r.image), 0);
  expect_fixed_rows_identical(r.image, harmonic, is_fixed);
  for (Eigen::Index i = 0; i < fixed.size(); ++i) EXPECT_EQ(r.image.row(fixed(i)), values.row(i));
  // The image fills the polyhedron spanned by the projected boundary: its volume is unchanged.
  const double volume = image_volumes(m, r.image).sum();
  EXPECT_NEAR(volume, image_volumes(m, harmonic).sum(), 1e-9);
  EXPECT_GT(volume, 7.5);
  return r;
}

TEST(Untangle, BallOntoTheCube) {
  const UntangleResult r = expect_ball_mapped_onto_the_cube({}, "ball");
  RecordProperty("inverted_before", r.inverted_before);
  RecordProperty("inverted_after", r.inverted_after);
}

TEST(Untangle, CoarseBallOntoTheCube) {
  // No quality bound: TetGen adds no interior point, every interior vertex comes from the presplit,
  // and the harmonic map inverts many tets.
  TetrahedralizeOptions topt;
  topt.radius_edge = 0;
  const UntangleResult r = expect_ball_mapped_onto_the_cube(topt, "coarse ball");
  RecordProperty("inverted_before", r.inverted_before);
  RecordProperty("inverted_after", r.inverted_after);
  EXPECT_GT(r.inverted_before, 0) << "the test should exercise the untangling";
}

// The hex stage's volume map stops polishing sooner (lenient_volume(): energy tolerance 1e-3): its
// map is still fold-free, after fewer outer iterations.
TEST(Untangle, ALooserEnergyToleranceStopsSoonerStillFoldFree) {
  TetrahedralizeOptions topt;
  topt.radius_edge = 0;
  UntangleOptions loose;
  loose.energy_tolerance = 1e-3;
  const UntangleResult tight = expect_ball_mapped_onto_the_cube(topt, "coarse ball, tolerance 1e-5");
  const UntangleResult r = expect_ball_mapped_onto_the_cube(topt, "coarse ball, tolerance 1e-3", loose);
  EXPECT_LT(r.iterations, tight.iterations);
}

// A fold in one corner of a grid under an affine map: only the vertices near it move, and the fold
// is gone; so also where the local untangling is followed by the whole one (untangle_near_first).
TEST(Untangle, NearInvertedMovesOnlyTheVerticesNearTheFold) {
  const int n = 10, rings = 2;
  const TetMesh m = test::tet_grid(n);
  const std::vector<char> fixed = boundary_flags(m);
  Eigen::Matrix3d A;
  A << 1.2, 0.1, 0, 0, 0.9, 0.2, 0.1, 0, 1.1;
  Eigen::MatrixX3d image = m.V * A.transpose();
  const int v = test::grid_vertex(n, 2, 2, 2);
  image.row(v) = image.row(test::grid_vertex(n, 3, 3, 3)) + 0.3 * (image.row(test::grid_vertex(n, 3, 3, 3)) - image.row(v));
  const int before = count_inverted(m, image);
  ASSERT_GT(before, 5);
  const UntangleResult r = untangle_near_inverted(m, image, fixed, rings);
  EXPECT_EQ(r.inverted_before, before);
  EXPECT_EQ(r.inverted_after, 0);
  EXPECT_EQ(count_inverted(m, r.image), 0);
  expect_fixed_rows_identical(r.image, image, fixed);
  // The inverted tets lie within the cells around (2,2,2) and (3,3,3): vertices more than rings + 2
  // cells from both (Chebyshev) cannot be near them.
  int moved = 0;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const int w = test::grid_vertex(n, i, j, k);
        const bool changed = r.image.row(w) != image.row(w);
        moved += changed;
        if (std::max({std::abs(i - 2), std::abs(j - 2), std::abs(k - 2)}) > rings + 2 &&
            std::max({std::abs(i - 3), std::abs(j - 3), std::abs(k - 3)}) > rings + 2) {
          EXPECT_FALSE(changed) << "vertex (" << i << "," << j << "," << k << ") moved";
        }
      }
  EXPECT_GT(moved, 0);
  EXPECT_LT(moved, static_cast<int>(m.V.rows()) / 4);
  const UntangleResult whole = untangle_near_first(m, image, fixed, rings, {}, {});
  EXPECT_EQ(whole.inverted_after, 0);
  EXPECT_EQ(whole.image, r.image) << "the local untangling left nothing for the whole one";
}

TEST(Untangle, ValidMapStaysValid) {
  const TetMesh m = test::tet_grid(3);
  const std::vector<char> fixed = boundary_flags(m);
  UntangleOptions opt;
  opt.reference = ReferenceShape::Input;
  const UntangleResult r = untangle(m, m.V, fixed, opt);
  EXPECT_EQ(r.inverted_before, 0);
  EXPECT_EQ(r.inverted_after, 0);
  EXPECT_LE((r.image - m.V).cwiseAbs().maxCoeff(), 1e-6) << "the identity minimizes E for Input references";
  const UntangleResult regular = untangle(m, m.V, fixed);
  EXPECT_EQ(regular.inverted_after, 0);
  expect_fixed_rows_identical(regular.image, m.V, fixed);
}

TEST(Untangle, ImpossibleMapIsReportedNotThrown) {
  // One tet, all vertices fixed and flat: nothing can be done, and the result says so.
  const TetMesh m = test::tet_grid(1);
  Eigen::MatrixX3d flat = m.V;
  flat.col(2).setZero();
  const UntangleResult r = untangle(m, flat, std::vector<char>(8, 1));
  EXPECT_EQ(r.inverted_before, 6);
  EXPECT_EQ(r.inverted_after, 6);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.image, flat);
}

// A boundary folded onto itself locks inverted tets whatever the interior does; the result is
// the iterate with the fewest, never more than the input had.
TEST(Untangle, ALockedMapEndsNoWorseThanItStarted) {
  const TetMesh m = test::tet_grid(4);
  const std::vector<char> fixed = boundary_flags(m);
  Eigen::MatrixX3d folded = m.V;
  const double mid = 0.5 * (m.V.col(0).maxCoeff() + m.V.col(0).minCoeff());
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    if (fixed[static_cast<size_t>(v)] && m.V(v, 0) > mid) folded(v, 0) = 2 * mid - m.V(v, 0) + 0.1 * (m.V(v, 0) - mid);
  for (int stalled : {1, 8}) {
    UntangleOptions opt;
    opt.max_stalled_outer = stalled;
    const UntangleResult r = untangle(m, folded, fixed, opt);
    EXPECT_GT(r.inverted_before, 0);
    EXPECT_LE(r.inverted_after, r.inverted_before);
    expect_fixed_rows_identical(r.image, folded, fixed);
  }
  // Where the local untangling leaves tets inverted, untangle_near_first() is the whole untangle()
  // from the same start.
  const UntangleResult whole = untangle(m, folded, fixed);
  const UntangleResult near_first = untangle_near_first(m, folded, fixed, 1, {}, {});
  EXPECT_EQ(near_first.image, whole.image);
  EXPECT_EQ(near_first.inverted_after, whole.inverted_after);
  EXPECT_GT(near_first.iterations, whole.iterations) << "the local attempt ran first";
  // A locked fold's energy grows without bound as eps shrinks: max_energy_growth gives up sooner
  // than the stall rule, on the same iterate or one no worse than the start.
  UntangleOptions growth;
  growth.max_energy_growth = 2;
  const UntangleResult given_up = untangle(m, folded, fixed, growth);
  std::cout << "locked fold: " << whole.iterations << " outer iterations, " << given_up.iterations
            << " with max_energy_growth 2; inverted " << whole.inverted_before << " -> " << whole.inverted_after << ", "
            << given_up.inverted_after << "\n";
  EXPECT_LT(given_up.iterations, whole.iterations);
  EXPECT_LE(given_up.inverted_after, given_up.inverted_before);
  expect_fixed_rows_identical(given_up.image, folded, fixed);
}

// Vertices restricted to a plane and to a line move only within them, and the rest untangles.
TEST(Untangle, RestrictedMovesStayInTheirSubspaces) {
  const int n = 4;
  const TetMesh m = test::tet_grid(n);
  const std::vector<char> fixed = boundary_flags(m);
  Eigen::MatrixX3d image = m.V;
  const int in_plane = test::grid_vertex(n, 1, 1, 1), on_line = test::grid_vertex(n, 2, 2, 2);
  image.row(test::grid_vertex(n, 2, 1, 1)) << 0.7, 1.2, 1.1;  // folded over in_plane
  image.row(in_plane) << 1.6, 0.8, 1;
  image.row(on_line) << 2.5, 2.5, 2;
  ASSERT_GT(count_inverted(m, image), 0);
  std::vector<Eigen::Matrix3d> moves(static_cast<size_t>(m.V.rows()), Eigen::Matrix3d::Identity());
  const Eigen::Vector3d normal = Eigen::Vector3d(1, -2, 3).normalized(), line = Eigen::Vector3d(1, 1, 0).normalized();
  moves[static_cast<size_t>(in_plane)] -= normal * normal.transpose();
  moves[static_cast<size_t>(on_line)] = line * line.transpose();
  std::vector<Eigen::Matrix3d> reference(static_cast<size_t>(m.T.rows()));
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    for (int k = 0; k < 3; ++k) reference[static_cast<size_t>(t)].col(k) = (m.V.row(m.T(t, k + 1)) - m.V.row(m.T(t, 0))).transpose();
  for (bool preconditioned : {false, true}) {
    Preconditioner precondition;
    std::vector<int> fixed_vertices;
    for (size_t v = 0; v < fixed.size(); ++v)
      if (fixed[v]) fixed_vertices.push_back(static_cast<int>(v));
    const HarmonicMap harmonic(m, Eigen::Map<const Eigen::VectorXi>(fixed_vertices.data(), static_cast<Eigen::Index>(fixed_vertices.size())));
    if (preconditioned) precondition = harmonic.preconditioner();
    const UntangleResult r = untangle(m.T, reference, image, fixed, {}, precondition, &moves);
    EXPECT_EQ(r.inverted_after, 0) << preconditioned;
    const Eigen::Vector3d d_plane = (r.image.row(in_plane) - image.row(in_plane)).transpose();
    const Eigen::Vector3d d_line = (r.image.row(on_line) - image.row(on_line)).transpose();
    EXPECT_GT(d_plane.norm(), 0.05) << preconditioned;
    EXPECT_LE(std::abs(d_plane.dot(normal)), 1e-10) << preconditioned;
    EXPECT_LE((d_line - line * line.dot(d_line)).norm(), 1e-10) << preconditioned;
    expect_fixed_rows_identical(r.image, image, fixed);
  }
  moves.pop_back();
  EXPECT_THROW(untangle(m.T, reference, image, fixed, {}, {}, &moves), InvalidInput);
}

TEST(Untangle, RejectsBadInput) {
  const TetMesh m = test::tet_grid(1);
  EXPECT_THROW(untangle(m, m.V, std::vector<char>(7, 0)), InvalidInput);
  EXPECT_THROW(untangle(m, Eigen::MatrixX3d::Zero(3, 3), std::vector<char>(8, 0)), InvalidInput);
  Eigen::MatrixX3d nan = m.V;
  nan(2, 1) = std::nan("");
  EXPECT_THROW(untangle(m, nan, std::vector<char>(8, 0)), InvalidInput);
  EXPECT_THROW(untangle_energy(m, m.V, 0), InvalidInput);
  TetMesh inverted = m;
  std::swap(inverted.T(0, 0), inverted.T(0, 1));
  EXPECT_THROW(untangle(inverted, m.V, std::vector<char>(8, 0)), InvalidInput);
}

}  // namespace
}  // namespace polyhex
