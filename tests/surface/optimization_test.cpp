// The solvers and the domain energy of the thesis's Algorithm 1.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "surface/derivative_free.h"
#include "surface/domain_optimization.h"
#include "surface/map_energy.h"
#include "surface/map_smoothing.h"
#include "surface/patch_map.h"
#include "surface/polycube_seed.h"
#include "surface/projected_gradient.h"
#include "surface/surface_layout.h"
#include "io/surface_io.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

TEST(ProjectedGradient, SolvesABoundConstrainedQuadraticWithActiveBounds) {
  // f = sum_i c_i (x_i - t_i)^2 + (x_0 - x_1)^2 over 0 <= x <= 1, with targets outside the box.
  const int n = 6;
  Eigen::VectorXd c(n), t(n);
  c << 1, 10, 100, 0.5, 3, 30;
  t << -1, 0.3, 2, 0.7, 1.5, 0.2;
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g = 2 * c.cwiseProduct(x - t);
    g[0] += 2 * (x[0] - x[1]);
    g[1] -= 2 * (x[0] - x[1]);
    return c.dot((x - t).cwiseAbs2()) + (x[0] - x[1]) * (x[0] - x[1]);
  };
  const ProjectedGradientResult r =
      minimize_projected_gradient(f, Eigen::VectorXd::Constant(n, 0.5), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Ones(n));
  ASSERT_TRUE(r.converged);
  // x0 and x1 couple: x0 = max(0, ...) = 0 since its target is below; x1 minimizes 10 (x1 - 0.3)^2 + x1^2.
  Eigen::VectorXd expected(n);
  expected << 0, 3.0 / 11, 1, 0.7, 1, 0.2;
  EXPECT_LT((r.x - expected).lpNorm<Eigen::Infinity>(), 1e-7) << r.x.transpose();
  // The non-monotone search: each accepted value is below the largest of the 10 before it.
  for (size_t k = 1; k < r.accepted.size(); ++k) {
    double reference = r.accepted[k - 1];
    for (size_t j = k > 10 ? k - 10 : 0; j < k; ++j) reference = std::max(reference, r.accepted[j]);
    EXPECT_LT(r.accepted[k], reference);
  }
}

TEST(DerivativeFree, SolvesASmoothTestProblem) {
  // Rosenbrock in 4 dimensions, a box that leaves the minimum (1, 1, 1, 1) inside.
  auto f = [](const Eigen::VectorXd& x) {
    double s = 0;
    for (int i = 0; i + 1 < x.size(); ++i) s += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
    return s;
  };
  DerivativeFreeOptions opt;
  opt.initial_radius = 0.2;
  opt.final_radius = 1e-8;
  opt.max_evaluations = 5000;
  const DerivativeFreeResult r =
      minimize_derivative_free(f, Eigen::VectorXd::Constant(4, -0.5), Eigen::VectorXd::Constant(4, -2),
                               Eigen::VectorXd::Constant(4, 2), opt);
  EXPECT_LT((r.x - Eigen::VectorXd::Ones(4)).norm(), 1e-4) << r.x.transpose();
  EXPECT_LT(r.f, 1e-8);
  EXPECT_LE(r.evaluations, opt.max_evaluations);
}

// The initial map of a real mesh at a budget: domain, layout, patch maps.
struct InitialMap {
  PolycubeDomain domain;
  SurfaceLayout layout;
  PatchMapResult maps;
};
InitialMap initial_map(const std::string& name, int budget) {
  const TriMesh s = read_surface(test::shared_mesh(name));
  PolycubeSeedOptions opt;
  opt.corner_budget = budget;
  const PolycubeSeed seed = seed_polycube(s, 0, opt);
  InitialMap m{seed.domain, {}, {}};
  m.layout = trace_layout(TriMesh{seed.frame.to_local(s.V), s.F}, m.domain);
  m.maps = map_patches(m.layout, m.domain);
  return m;
}

TEST(DomainEnergy, GradientMatchesFiniteDifferences) {
  POLYHEX_REQUIRE_SHARED();
  const InitialMap m = initial_map("spot.obj", 20);
  const DomainEnergy model(m.domain, map_energy(m.layout, static_cast<int>(m.domain.Q.rows()), m.maps.U), 1.0, 100);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> scale(0.6, 1.5);
  Eigen::VectorXd beta = model.initial();
  for (Eigen::Index i = 0; i < beta.size(); ++i) beta[i] *= scale(rng);
  Eigen::VectorXd g;
  model.value(beta, &g);
  for (Eigen::Index i = 0; i < beta.size(); ++i) {
    const double h = 1e-6 * beta[i];
    Eigen::VectorXd a = beta, b = beta;
    a[i] += h;
    b[i] -= h;
    const double fd = (model.value(a, nullptr) - model.value(b, nullptr)) / (2 * h);
    EXPECT_NEAR(g[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "variable " << i;
  }
}

TEST(DomainEnergy, PredictsTheEnergyOfTheMapOntoTheRescaledDomain) {
  // The harmonic map onto a re-scaled rectangle is the re-scaled harmonic map, so the model is
  // exact wherever no patch needed the crowding reweighting.
  POLYHEX_REQUIRE_SHARED();
  const InitialMap m = initial_map("max-planck.obj", 8);
  ASSERT_EQ(m.maps.reweighted_patches, 0);
  const int facets = static_cast<int>(m.domain.Q.rows());
  const MapEnergy e0 = map_energy(m.layout, facets, m.maps.U);
  const DomainEnergy model(m.domain, e0, 1.0, 100);
  EXPECT_NEAR(model.distortion(model.initial()), e0.total(1.0), 1e-9 * e0.total(1.0));
  Eigen::VectorXd beta = model.initial();
  for (Eigen::Index i = 0; i < beta.size(); ++i) beta[i] *= 1 + 0.3 * std::sin(double(i) + 1);
  PolycubeDomain rescaled = m.domain;
  rescaled.V = model.corners(beta);
  const PatchMapResult maps = map_patches(m.layout, rescaled);
  ASSERT_EQ(maps.reweighted_patches, 0);
  EXPECT_EQ(flipped_triangles(m.layout, rescaled, maps.U), 0);
  const double actual = map_energy(m.layout, facets, maps.U).total(1.0);
  EXPECT_NEAR(model.distortion(beta), actual, 1e-9 * actual);
}

TEST(DomainOptimization, LowersTheEnergyAndKeepsTheTotalArea) {
  POLYHEX_REQUIRE_SHARED();
  const InitialMap m = initial_map("max-planck.obj", 8);
  const MapEnergy e0 = map_energy(m.layout, static_cast<int>(m.domain.Q.rows()), m.maps.U);
  const DomainOptimization r = optimize_domain(m.domain, e0);
  EXPECT_LT(r.energy_after, r.energy_before);
  EXPECT_GT(r.iterations, 0);
  auto area = [&](const Eigen::MatrixX3d& V) {
    double a = 0;
    for (Eigen::Index q = 0; q < m.domain.Q.rows(); ++q)
      a += (V.row(m.domain.Q(q, 1)) - V.row(m.domain.Q(q, 0))).norm() * (V.row(m.domain.Q(q, 3)) - V.row(m.domain.Q(q, 0))).norm();
    return a;
  };
  EXPECT_NEAR(area(r.V), area(m.domain.V), 1e-9 * area(m.domain.V));
  // Still a box with the same facets facing the same ways: every facet's corners share its plane.
  for (Eigen::Index q = 0; q < m.domain.Q.rows(); ++q) {
    const int axis = m.domain.axis[q] / 2;
    for (int k = 1; k < 4; ++k) EXPECT_EQ(r.V(m.domain.Q(q, k), axis), r.V(m.domain.Q(q, 0), axis));
  }
}

TEST(MapSmoothing, LowersTheHarmonicEnergyKeepsPathsOnTheirEdgesAndFlipsNothing) {
  POLYHEX_REQUIRE_SHARED();
  const InitialMap m = initial_map("max-planck.obj", 8);
  const int facets = static_cast<int>(m.domain.Q.rows());
  const MapSmoothing r = smooth_across_edges(m.layout, m.domain, m.maps.U, m.maps.cotangent);
  ASSERT_GT(r.free_values, 0);
  EXPECT_EQ(r.flipped, 0);
  EXPECT_EQ(flipped_triangles(m.layout, m.domain, r.U), 0);
  // Each coordinate is the minimizer of its Dirichlet energy over the values it frees.
  const double before = map_energy(m.layout, facets, m.maps.U).harmonic.sum();
  const double after = map_energy(m.layout, facets, r.U).harmonic.sum();
  EXPECT_LT(after, before);
  // Path vertices slide along their edges: the coordinates an edge keeps constant do not move,
  // and the one it spans stays between its corners.
  int moved = 0;
  for (size_t e = 0; e < m.layout.paths.size(); ++e) {
    const Eigen::RowVector3d a = m.domain.V.row(m.domain.E(static_cast<Eigen::Index>(e), 0));
    const Eigen::RowVector3d b = m.domain.V.row(m.domain.E(static_cast<Eigen::Index>(e), 1));
    for (int v : m.layout.paths[e])
      for (int k = 0; k < 3; ++k) {
        if (a[k] == b[k]) EXPECT_EQ(r.U(v, k), a[k]) << "path " << e << " vertex " << v;
        else {
          EXPECT_GE(r.U(v, k), std::min(a[k], b[k]));
          EXPECT_LE(r.U(v, k), std::max(a[k], b[k]));
          moved += r.U(v, k) != m.maps.U(v, k);
        }
      }
  }
  EXPECT_GT(moved, 0);
}

}  // namespace
}  // namespace polyhex
