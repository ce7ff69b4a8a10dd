#include "surface/polycube_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>

#include "core/axis.h"
#include "core/error.h"
#include "examples/example_solids.h"
#include "io/surface_io.h"
#include "io/surface_validation.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

// Invariants of a polycube map: every image on its facet's rectangle, no flipped triangle, the
// image area of each facet equal to the facet's area, input vertices unmoved.
void expect_valid_map(const std::string& name, const TriMesh& input, const PolycubeMap& m) {
  SCOPED_TRACE(name);
  const auto& d = m.seed.domain;
  EXPECT_EQ(m.flipped, 0);
  EXPECT_EQ(m.degenerate, 0);
  EXPECT_EQ(degenerate_images(m.surface.F, m.U), 0);
  EXPECT_EQ(m.surface.V.topRows(input.V.rows()), input.V);
  const double diag = bounding_box_diagonal(m.domain_V);
  std::vector<double> image_area(d.Q.rows(), 0.0);
  for (Eigen::Index t = 0; t < m.surface.F.rows(); ++t) {
    const int q = m.layout.face_patch[t];
    const Eigen::Vector3d a = m.U.row(m.surface.F(t, 0)), b = m.U.row(m.surface.F(t, 1)), c = m.U.row(m.surface.F(t, 2));
    image_area[q] += 0.5 * (b - a).cross(c - a).dot(label_normal(d.axis[q]));
    const Eigen::RowVector3d lo = m.domain_V(d.Q.row(q), Eigen::all).colwise().minCoeff();
    const Eigen::RowVector3d hi = m.domain_V(d.Q.row(q), Eigen::all).colwise().maxCoeff();
    for (int k = 0; k < 3; ++k) {
      const Eigen::RowVector3d u = m.U.row(m.surface.F(t, k));
      ASSERT_TRUE(((u.array() >= lo.array() - 1e-9 * diag) && (u.array() <= hi.array() + 1e-9 * diag)).all())
          << "image of vertex " << m.surface.F(t, k) << " off facet " << q;
    }
  }
  for (Eigen::Index q = 0; q < d.Q.rows(); ++q) {
    const double area = (m.domain_V.row(d.Q(q, 1)) - m.domain_V.row(d.Q(q, 0))).norm() *
                        (m.domain_V.row(d.Q(q, 3)) - m.domain_V.row(d.Q(q, 0))).norm();
    EXPECT_NEAR(image_area[q], area, 1e-9 * area) << "facet " << q;
  }
  EXPECT_GE(m.distortion.angle, 1.0);
  EXPECT_GE(m.distortion.area, 1.0);
  std::cout << name << ": " << d.V.rows() << " corners, " << d.Q.rows() << " facets, angle " << m.distortion.angle
            << ", area " << m.distortion.area << ", " << m.seconds_domain + m.seconds_layout + m.seconds_map << " s\n";
}

// The initial map only (Algorithm 1 has its own tests below), or optimized for `seconds`.
PolycubeMapOptions initial_map(int budget) {
  PolycubeMapOptions opt;
  opt.corner_budget = budget;
  opt.optimize = false;
  return opt;
}
PolycubeMapOptions optimized_map(int budget, int rounds) {
  PolycubeMapOptions opt;
  opt.corner_budget = budget;
  opt.max_iterations = rounds;
  return opt;
}

TEST(PolycubeMap, BoxMapsOntoItselfWithDistortionOne) {
  // A box is its own polycube; the map is the identity up to scale.
  const TriMesh cube = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 1, 1));
  const PolycubeMap m = polycube_map(cube, 0, optimized_map(8, 1));
  expect_valid_map("box", cube, m);
  EXPECT_EQ(m.seed.domain.V.rows(), 8);
  EXPECT_NEAR(m.distortion.angle, 1.0, 1e-9);
  EXPECT_NEAR(m.distortion.area, 1.0, 1e-9);
}

TEST(PolycubeMap, SphereMapsOntoACube) {
  const TriMesh s = test::sphere_surface(4);
  const PolycubeMap m = polycube_map(s, 0, optimized_map(8, 1));
  EXPECT_EQ(m.seed.domain.V.rows(), 8);
  expect_valid_map("sphere", s, m);
}

// A latitude-longitude sphere: its poles have `segments` neighbours, past the seven half-edges the
// layout keeps inline per vertex, so its overflow lists are used when patches are flood-filled
// and paths traced across the poles.
TriMesh uv_sphere(int segments, int rings) {
  TriMesh s;
  s.V.resize(2 + segments * (rings - 1), 3);
  s.V.row(0) << 0, 0, 1;
  s.V.row(1) << 0, 0, -1;
  for (int r = 1; r < rings; ++r)
    for (int k = 0; k < segments; ++k) {
      const double theta = M_PI * r / rings, phi = 2 * M_PI * k / segments;
      s.V.row(2 + (r - 1) * segments + k) << std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta);
    }
  auto at = [&](int r, int k) { return 2 + (r - 1) * segments + (k % segments); };
  std::vector<Eigen::RowVector3i> faces;
  for (int k = 0; k < segments; ++k) {
    faces.push_back({0, at(1, k), at(1, k + 1)});
    faces.push_back({1, at(rings - 1, k + 1), at(rings - 1, k)});
    for (int r = 1; r + 1 < rings; ++r) {
      faces.push_back({at(r, k), at(r + 1, k), at(r + 1, k + 1)});
      faces.push_back({at(r, k), at(r + 1, k + 1), at(r, k + 1)});
    }
  }
  s.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) s.F.row(static_cast<Eigen::Index>(f)) = faces[f];
  return s;
}

TEST(PolycubeMap, SphereWithPolesOfHighDegreeMapsOntoACube) {
  const TriMesh s = uv_sphere(40, 24);
  ASSERT_NO_THROW(validated_surface(s, "uv sphere"));
  for (int budget : {8, 20}) {
    const PolycubeMap m = polycube_map(s, 0, initial_map(budget));
    expect_valid_map("uv sphere at " + std::to_string(budget), s, m);
    EXPECT_LE(m.seed.domain.V.rows(), budget);
  }
}

TEST(PolycubeMap, Examples) {
  for (const auto& [name, budget] : {std::pair{"lblock", 20}, std::pair{"torus", 60}}) {
    const TriMesh s = make_example(name, {48});
    const int genus = std::string(name) == "torus" ? 1 : 0;
    const PolycubeMap m = polycube_map(s, genus, initial_map(budget));
    expect_valid_map(name, s, m);
  }
}

// Every benchmark mesh at budgets 8 (genus 0), 20 and 60: a valid map, or a refusal saying which
// larger budget the polycube it found needs.
TEST(PolycubeMap, RealMeshesAtBudgets) {
  POLYHEX_REQUIRE_SHARED();
  const std::pair<const char*, int> meshes[] = {
      {"spot.obj", 0},      {"goathead.obj", 0},  {"horse.off", 0},  {"max-planck.obj", 0},
      {"fandisk.obj", 0},   {"bunny.obj", 0},     {"armadillo.obj", 0}, {"kitten.obj", 1},
      {"rockerarm.obj", 1}, {"two-torus.off", 2}, {"3holes.off", 3},  {"fertility.off", 4}};
  int maps = 0;
  for (const auto& [name, genus] : meshes) {
    const TriMesh s = read_surface(test::shared_mesh(name));
    for (int budget : {8, 20, 60}) {
      if (budget == 8 && genus > 0) continue;
      try {
        const PolycubeMap m = polycube_map(s, genus, initial_map(budget));
        expect_valid_map(std::string(name) + " at " + std::to_string(budget), s, m);
        EXPECT_LE(m.seed.domain.V.rows(), budget);
        EXPECT_EQ(m.seed.domain.genus, genus);
        ++maps;
      } catch (const MeshingError& e) {
        const std::string msg = e.what();
        const auto at = msg.find("the smallest has ");
        ASSERT_NE(at, std::string::npos) << name << " at " << budget << ": " << msg;
        const int smallest = std::stoi(msg.substr(at + 17));
        EXPECT_GT(smallest, budget) << msg;
        EXPECT_GT(genus, 0) << "every genus-0 mesh fits 8 corners (a cube): " << msg;
        if (budget != 60) continue;
        // The budget the refusal names works (3holes 64, fertility 234: the layout of fertility's
        // failed before paths were checked against the domain's cuts).
        const PolycubeMap m = polycube_map(s, genus, initial_map(smallest));
        expect_valid_map(std::string(name) + " at " + std::to_string(smallest), s, m);
        EXPECT_EQ(m.seed.domain.genus, genus);
        ++maps;
      }
    }
  }
  EXPECT_GE(maps, 26);  // measured: all 21 genus-0 cases, kitten, rockerarm and two-torus at 60, 3holes and fertility at their smallest
}

// Where no uniform grid fits the budget, finer grids are simplified too and the seed whose first
// map distorts least is kept: rockerarm at 60 corners (the coarsest grid keeping its hole has 12
// cells and 216 corners).
TEST(PolycubeMap, FinerSeedsCompeteWhereTheBudgetForcesSimplification) {
  POLYHEX_REQUIRE_SHARED();
  const TriMesh s = read_surface(test::shared_mesh("rockerarm.obj"));
  const PolycubeMap m = polycube_map(s, 1, initial_map(60));
  expect_valid_map("rockerarm at 60", s, m);
  ASSERT_GE(m.seed_candidates.size(), 2u);
  int chosen = 0;
  for (const SeedCandidate& c : m.seed_candidates) {
    EXPECT_LE(c.corners, 60);
    chosen += c.chosen;
    if (c.chosen) {
      EXPECT_EQ(c.cells, m.seed.cells);
      EXPECT_EQ(c.angle_distortion, m.initial.angle);
      EXPECT_EQ(c.area_distortion, m.initial.area);
    }
  }
  EXPECT_EQ(chosen, 1);
  double least_angle = m.seed_candidates.front().angle_distortion;
  for (const SeedCandidate& c : m.seed_candidates) least_angle = std::min(least_angle, c.angle_distortion);
  EXPECT_LE(m.initial.angle, PolycubeMapOptions{}.seed_angle_spread * least_angle);
  // The first seed (12 cells) is not admissible: the choice is the admissible seed without dilation
  // of the least angle + area, or a dilated one lower on both.
  const SeedCandidate* plain = nullptr;
  for (const SeedCandidate& c : m.seed_candidates)
    if (c.dilation == 0 && c.angle_distortion <= PolycubeMapOptions{}.seed_angle_spread * least_angle &&
        (!plain || c.angle_distortion + c.area_distortion < plain->angle_distortion + plain->area_distortion))
      plain = &c;
  ASSERT_NE(plain, nullptr);
  if (m.seed.dilation == 0) {
    EXPECT_EQ(m.seed.cells, plain->cells);
  } else {
    EXPECT_LE(m.initial.angle, plain->angle_distortion);
    EXPECT_LE(m.initial.area, plain->area_distortion);
  }
  EXPECT_GT(m.seed.cells, m.seed_candidates.front().cells);  // measured: 20 cells, not 12
  EXPECT_EQ(m.seed.domain.genus, 1);
}

// The seed is not chosen by round-off: fandisk with every vertex moved by up to 1e-9 of its
// diagonal (three draws) keeps the seed of the unmoved surface, although a draw may trace a seed
// that the unmoved one cannot (one traced a 16-cell seed, angle / area 2.93 / 1.47, that won on
// the sum against the 5-cell one, 1.28 / 4.24; its volume map kept 5,624 tets inverted).
TEST(PolycubeMap, FandiskKeepsItsSeedUnderRoundOff) {
  POLYHEX_REQUIRE_SHARED();
  const TriMesh s = read_surface(test::shared_mesh("fandisk.obj"));
  const PolycubeMap unmoved = polycube_map(s, 0, initial_map(60));
  const double diagonal = (s.V.colwise().maxCoeff() - s.V.colwise().minCoeff()).norm();
  for (unsigned draw = 1; draw <= 3; ++draw) {
    std::mt19937 random(draw);
    std::uniform_real_distribution<double> offset(-1e-9 * diagonal, 1e-9 * diagonal);
    TriMesh moved = s;
    for (Eigen::Index v = 0; v < moved.V.rows(); ++v)
      for (int k = 0; k < 3; ++k) moved.V(v, k) += offset(random);
    const PolycubeMap m = polycube_map(moved, 0, initial_map(60));
    double least = m.seed_candidates.front().angle_distortion;
    for (const SeedCandidate& c : m.seed_candidates) least = std::min(least, c.angle_distortion);
    std::cout << "fandisk draw " << draw << ":";
    for (const SeedCandidate& c : m.seed_candidates)
      std::cout << " " << c.cells << " cells " << c.angle_distortion << " / " << c.area_distortion << (c.chosen ? " (chosen)" : "");
    std::cout << "\n";
    EXPECT_LE(m.initial.angle, PolycubeMapOptions{}.seed_angle_spread * least) << "draw " << draw;
    EXPECT_EQ(m.seed.cells, unmoved.seed.cells) << "draw " << draw;
    EXPECT_EQ(m.seed.dilation, unmoved.seed.dilation) << "draw " << draw;
  }
}

// A dilated seed gives fandisk's thin fin a block: its 16-cell dilated seed (angle / area 1.265 /
// 1.218) replaces the 5-cell one (1.280 / 4.242), which no grid without dilation beats, and its
// hexes at 10,000 cells went 0.019 / 0.876 -> 0.081 / 0.936 (min / mean scaled Jacobian),
// Hausdorff 5.05% -> 2.87% of the diagonal. Without dilated seeds the 5-cell one stays.
TEST(PolycubeMap, ADilatedSeedReplacesFandisksWhereItHalvesTheAreaDistortion) {
  POLYHEX_REQUIRE_SHARED();
  const TriMesh s = read_surface(test::shared_mesh("fandisk.obj"));
  const PolycubeMap m = polycube_map(s, 0, initial_map(60));
  expect_valid_map("fandisk at 60", s, m);
  EXPECT_GT(m.seed.dilation, 0);
  PolycubeMapOptions plain_opt = initial_map(60);
  plain_opt.seed_dilation = 0;
  const PolycubeMap plain = polycube_map(s, 0, plain_opt);
  EXPECT_EQ(plain.seed.dilation, 0);
  for (const SeedCandidate& c : plain.seed_candidates) EXPECT_EQ(c.dilation, 0);
  EXPECT_LE(m.initial.angle, plain.initial.angle);
  EXPECT_LE(m.initial.area, PolycubeMapOptions{}.dilated_area_ratio * plain.initial.area);
}

// A grid too coarse for the distance field's narrow band is not dilated, and the report says so:
// armadillo (choice's area distortion 3.58, so dilated seeds are tried) from grids 8 and 12.
TEST(PolycubeMap, AGridTooCoarseForTheBandIsNotDilated) {
  POLYHEX_REQUIRE_SHARED();
  const TriMesh s = read_surface(test::shared_mesh("armadillo.obj"));
  PolycubeMapOptions opt = initial_map(60);
  opt.seed_starts = {8, 12};
  opt.simplified_seed_starts.clear();
  const PolycubeMap m = polycube_map(s, 0, opt);
  expect_valid_map("armadillo at 60", s, m);
  int dilated = 0;
  for (const SeedCandidate& c : m.seed_candidates) {
    EXPECT_FALSE(c.cells == 8 && c.dilation > 0) << "a dilated 8-cell seed";
    dilated += c.dilation > 0;
  }
  EXPECT_GE(dilated, 1);  // measured: the 12-cell one
  ASSERT_EQ(m.rejected_seeds.size(), 1u);
  EXPECT_NE(m.rejected_seeds[0].find("grid of 8 cells dilated"), std::string::npos) << m.rejected_seeds[0];
}

// Holdouts: the boundaries of the livesu2015 hex meshes, which the seeds were not tuned on. The
// dragon (genus 1) failed in the layout at 50, 60 and 80 corners before the paths were checked
// against the domain's cuts.
TEST(PolycubeMap, DragonOfLivesu2015AtBudgets) {
  POLYHEX_REQUIRE_SHARED();
  const std::string path = test::shared_dir() + "/peers/livesu2015/dragon-boundary.off";
  if (!std::ifstream(path)) GTEST_SKIP() << path << " missing";
  const TriMesh s = read_surface(path);
  for (int budget : {50, 60, 80}) {
    const PolycubeMap m = polycube_map(s, 1, initial_map(budget));
    expect_valid_map("dragon at " + std::to_string(budget), s, m);
    EXPECT_EQ(m.seed.domain.genus, 1);
    EXPECT_LE(m.seed.domain.V.rows(), budget);
  }
}

// Holdouts: every boundary of the livesu2015 hex meshes maps at 60 corners, or is refused naming a
// larger budget at which it maps (block 86, dancingchildren 272 at 0262e7e).
TEST(PolycubeMap, Livesu2015BoundariesMapOrNameABudgetThatMaps) {
  POLYHEX_REQUIRE_SHARED();
  const std::pair<const char*, int> meshes[] = {{"armadillo", 0}, {"block", 3},           {"bunny", 0}, {"bust", 0},
                                                {"cap", 0},       {"dancingchildren", 8}, {"dragon", 1}};
  for (const auto& [name, genus] : meshes) {
    const std::string path = test::shared_dir() + "/peers/livesu2015/" + name + "-boundary.off";
    if (!std::ifstream(path)) GTEST_SKIP() << path << " missing";
    const TriMesh s = read_surface(path);
    int budget = 60;
    PolycubeMap m;
    try {
      m = polycube_map(s, genus, initial_map(budget));
    } catch (const MeshingError& e) {
      const std::string msg = e.what();
      const auto at = msg.find("the smallest has ");
      ASSERT_NE(at, std::string::npos) << name << ": " << msg;
      budget = std::stoi(msg.substr(at + 17));
      EXPECT_GT(budget, 60) << msg;
      m = polycube_map(s, genus, initial_map(budget));
    }
    expect_valid_map(std::string(name) + " at " + std::to_string(budget), s, m);
    EXPECT_EQ(m.seed.domain.genus, genus);
    EXPECT_LE(m.seed.domain.V.rows(), budget);
  }
}

// Algorithm 1: every accepted step lowers the energy, neither distortion rises, the angle
// distortion falls, and every invariant of the initial map still holds.
// A first map above the bound is returned as it is, valid but not optimized, and marked tangled.
TEST(PolycubeMap, AFirstMapAboveTheAngleBoundIsNotOptimizedAndMarkedTangled) {
  const TriMesh s = test::sphere_surface(4);
  PolycubeMapOptions opt = optimized_map(8, 1);
  const PolycubeMap free = polycube_map(s, 0, opt);
  EXPECT_FALSE(free.tangled);
  EXPECT_TRUE(free.optimized);
  opt.max_angle_distortion = 0.999 * free.initial.angle;
  const PolycubeMap bound = polycube_map(s, 0, opt);
  expect_valid_map("sphere above the bound", s, bound);
  EXPECT_TRUE(bound.tangled);
  EXPECT_FALSE(bound.optimized);
  EXPECT_EQ(bound.initial.angle, free.initial.angle) << "the same first map";
  EXPECT_EQ(bound.distortion.angle, bound.initial.angle);
  opt.max_angle_distortion = 1.001 * free.initial.angle;
  EXPECT_FALSE(polycube_map(s, 0, opt).tangled);
}

// Fertility's voxel polycube as it is (1,424 corners on 9,000 triangles): the paths find no room
// on the input surface and wind around each other; traced again on the surface refined once, the
// map is valid and far less distorted (measured: angle distortion 53.6 -> 2.58), its surface the
// input's (the input vertices first and unmoved, every vertex added on an input triangle).
TEST(PolycubeMap, ATangledFirstMapIsTracedAgainOnTheRefinedSurface) {
  POLYHEX_REQUIRE_SHARED();
  const TriMesh s = read_surface(test::shared_mesh("fertility.off"));
  PolycubeMapOptions opt = initial_map(1500);
  opt.retrace_angle_distortion = std::numeric_limits<double>::infinity();
  const PolycubeMap coarse = polycube_map(s, 4, opt);
  EXPECT_EQ(coarse.surface_subdivisions, 0);
  EXPECT_GT(coarse.initial.angle, 10);
  opt.retrace_angle_distortion = PolycubeMapOptions{}.retrace_angle_distortion;
  const PolycubeMap m = polycube_map(s, 4, opt);
  expect_valid_map("fertility at 1500", s, m);
  EXPECT_EQ(m.seed.domain.V.rows(), coarse.seed.domain.V.rows()) << "the same polycube";
  EXPECT_EQ(m.surface_subdivisions, 1);
  EXPECT_GE(m.surface.F.rows(), 4 * s.F.rows());
  EXPECT_LT(m.initial.angle, 5);
  EXPECT_LT(m.initial.area, 2);
  EXPECT_FALSE(m.tangled);
  // Every vertex on the input surface: its distance to the closest input triangle.
  const double diag = bounding_box_diagonal(s.V);
  double farthest = 0;
  for (Eigen::Index v = s.V.rows(); v < m.surface.V.rows(); v += 97) {
    const Eigen::Vector3d p = m.surface.V.row(v).transpose();
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index t = 0; t < s.F.rows(); ++t) {
      const Eigen::Vector3d a = s.V.row(s.F(t, 0)), b = s.V.row(s.F(t, 1)), c = s.V.row(s.F(t, 2));
      const Eigen::Vector3d w = closest_barycentric(p, a, b, c);
      best = std::min(best, (w[0] * a + w[1] * b + w[2] * c - p).norm());
    }
    farthest = std::max(farthest, best);
  }
  EXPECT_LT(farthest, 1e-9 * diag);
}

// Fertility at 1,000 corners (990 from its 26-cell grid, simplified): its paths split edge after
// edge; the layout is given up at 100 splits per vertex and corner (it ran out of memory at 6.6
// GB before), with an error that says why, for every grid tried.
TEST(PolycubeMap, PathsThatSplitWithoutEndAreGivenUp) {
  POLYHEX_REQUIRE_SHARED();
  const TriMesh s = read_surface(test::shared_mesh("fertility.off"));
  try {
    polycube_map(s, 4, initial_map(1000));
    FAIL() << "fertility at 1000 corners mapped";
  } catch (const MeshingError& e) {
    EXPECT_NE(std::string(e.what()).find("they wind around each other"), std::string::npos) << e.what();
  }
}

TEST(PolycubeMap, OptimizationLowersEnergyAndDistortionAndKeepsTheMapValid) {
  POLYHEX_REQUIRE_SHARED();
  for (const auto& [name, budget] : {std::pair{"max-planck.obj", 8}, std::pair{"spot.obj", 20}}) {
    SCOPED_TRACE(name);
    const TriMesh s = read_surface(test::shared_mesh(name));
    const PolycubeMap m = polycube_map(s, 0, optimized_map(budget, 2));
    expect_valid_map(std::string(name) + " optimized", s, m);
    ASSERT_TRUE(m.optimized);
    ASSERT_GE(m.energies.size(), 2u) << "no step was accepted";
    for (size_t i = 1; i < m.energies.size(); ++i) EXPECT_LT(m.energies[i], m.energies[i - 1]) << "step " << i;
    EXPECT_EQ(m.energies.front(), m.energy_initial);
    EXPECT_EQ(m.energies.back(), m.energy_final);
    EXPECT_LT(m.distortion.angle, m.initial.angle);
    EXPECT_LE(m.distortion.area, m.initial.area);
    std::cout << name << " at " << budget << ": angle " << m.initial.angle << " -> " << m.distortion.angle << ", area "
              << m.initial.area << " -> " << m.distortion.area << ", energy " << m.energy_initial << " -> "
              << m.energy_final << " in " << m.iterations << " rounds, " << m.corner_stats.evaluations << " evaluations\n";
  }
}

}  // namespace
}  // namespace polyhex
