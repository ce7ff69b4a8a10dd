#include "hexmesh/hex_pipeline.h"

#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "core/error.h"
#include "core/exact_geometry.h"
#include "examples/example_solids.h"
#include "io/surface_io.h"
#include "io/surface_validation.h"
#include "surface/common_polycube.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

double hex_volume(const HexMesh& h) {
  double v = 0;
  const Eigen::MatrixX4i B = hex_boundary(h.H);
  for (Eigen::Index q = 0; q < B.rows(); ++q)
    for (int k : {1, 2}) {
      const Eigen::Vector3d a = h.V.row(B(q, 0)), b = h.V.row(B(q, k)), c = h.V.row(B(q, k + 1));
      v += a.dot(b.cross(c)) / 6.0;
    }
  return v;
}

// Boundary vertices of the hex mesh lie on the input surface.
double max_boundary_distance(const HexMesh& h, const TriMesh& s) {
  const Eigen::MatrixX4i B = hex_boundary(h.H);
  Eigen::MatrixX3d P(B.size(), 3);
  for (Eigen::Index i = 0; i < B.size(); ++i) P.row(i) = h.V.row(B.data()[i]);
  return distances_to_surface(P, s).maxCoeff();
}

void summary(const std::string& name, const TriMesh& s, const HexPipelineResult& r) {
  std::cout << name << ": " << r.quality.cells << " hexes, min SJ " << r.min_scaled_jacobian_extracted << " extracted, "
            << r.quality.min << " final, mean SJ " << r.quality.mean
            << ", inverted " << r.quality.inverted << ", hausdorff " << r.hausdorff_relative << ", volume ratio "
            << hex_volume(r.hexes.hex) / signed_volume(s) << ", tets " << r.volume.tets.T.rows() << " (inverted "
            << r.volume.inverted_before << " -> " << r.volume.inverted_after << ", after quantization "
            << r.inverted_after_quantization << "), folded quad corners " << r.map_quad_untangling.folded_before
            << " on the map's boundary, " << r.folded_quad_corners << " at the end\n";
  for (const RegridRun& g : r.regrid_runs)
    std::cout << "  hex stage at " << g.cells_factor << " times the cells: "
              << (g.failure.empty() ? std::to_string(g.hexes) + " hexes, " + std::to_string(g.inverted) + " inverted, min " +
                                          std::to_string(g.min_scaled_jacobian) + ", mean " + std::to_string(g.mean_scaled_jacobian)
                                    : "failed: " + g.failure)
              << (g.cells_factor == r.cells_factor ? " (kept)" : "") << "\n";
}

// The runs of the hex stage (HexPipelineOptions::regrid_cells): the first at the cell count asked
// for, another only after one that left hexes inverted or failed, and the one kept has the fewest
// inverted hexes of them.
void expect_regrid_runs_consistent(const HexPipelineResult& r) {
  const auto& runs = r.regrid_runs;
  ASSERT_FALSE(runs.empty());
  EXPECT_EQ(runs[0].cells_factor, 1.0);
  bool kept = false;
  for (size_t i = 0; i < runs.size(); ++i) {
    const RegridRun& g = runs[i];
    if (i + 1 < runs.size()) {
      EXPECT_TRUE(!g.failure.empty() || g.inverted > 0) << "run " << i << " left none inverted";
    }
    if (!g.failure.empty()) continue;
    EXPECT_GE(g.inverted, r.quality.inverted) << "run " << i;
    if (g.cells_factor == r.cells_factor) {
      kept = true;
      EXPECT_EQ(g.hexes, r.quality.cells);
      EXPECT_EQ(g.inverted, r.quality.inverted);
      EXPECT_EQ(g.mean_scaled_jacobian, r.quality.mean);
    }
  }
  EXPECT_TRUE(kept) << "no run at the kept cells factor " << r.cells_factor;
}

// The hex mesh fits the surface: its boundary vertices on it, its boundary near all of it, its
// volume the solid's.
void expect_fits_the_surface(const TriMesh& s, const HexPipelineResult& r, double volume_tolerance = 0.02) {
  EXPECT_LT(max_boundary_distance(r.hexes.hex, s), 1e-6 * bounding_box_diagonal(s.V));
  EXPECT_LT(r.hausdorff_relative, 0.01);
  EXPECT_NEAR(hex_volume(r.hexes.hex) / signed_volume(s), 1.0, volume_tolerance);
  EXPECT_EQ(r.volume.untangle_iterations > 0, r.volume.inverted_before > 0);
  // The last unfoldings are kept only where they leave fewer hexes inverted.
  EXPECT_LE(r.last_unfolding_inverted[1], r.last_unfolding_inverted[0]);
  EXPECT_GE(r.last_unfolding_inverted[1], r.quality.inverted) << "the polish after them inverts no hex";
  EXPECT_EQ(r.last_unfoldings_kept > 0, r.last_unfolding_inverted[1] < r.last_unfolding_inverted[0]);
  expect_regrid_runs_consistent(r);
}

TEST(HexPipeline, BoxGivesAPerfectGrid) {
  const TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(2, 1, 1));
  HexPipelineOptions opt;
  opt.corner_budget = 8;
  opt.size = 0.25;
  opt.padding = false;
  const HexPipelineResult r = hex_pipeline(box, 0, opt);
  summary("box", box, r);
  EXPECT_EQ(r.quality.cells, 8 * 4 * 4);
  EXPECT_NEAR(r.quality.min, 1.0, 1e-6);
  EXPECT_LT(max_boundary_distance(r.hexes.hex, box), 1e-9);
}

TEST(HexPipeline, SphereAndExamples) {
  const TriMesh sphere = test::sphere_surface(4);
  HexPipelineOptions opt;
  opt.corner_budget = 8;
  opt.cells = 4000;
  const HexPipelineResult r = hex_pipeline(sphere, 0, opt);
  summary("sphere", sphere, r);
  EXPECT_EQ(r.volume.inverted_after, 0);
  EXPECT_GT(r.quality.cells, 2000);
  EXPECT_EQ(r.quality.inverted, 0) << "padding and guarded smoothing leave no inverted hex";
  // Measured 0.445 / 0.965 (5,614 hexes; 0.479 / 0.949 on the uniform grid, 0.341 / 0.917 before
  // the boundary quads were unfolded and smoothed).
  EXPECT_GT(r.quality.min, 0.2);
  EXPECT_GT(r.quality.mean, 0.9);
  EXPECT_LT(max_boundary_distance(r.hexes.hex, sphere), 1e-6 * bounding_box_diagonal(sphere.V));
  EXPECT_NEAR(hex_volume(r.hexes.hex) / signed_volume(sphere), 1.0, 0.05);

  // The same without the last, sharp-barrier untangling: it raised the mean, inverted nothing and
  // lowered no hex below the floor.
  HexPipelineOptions rough = opt;
  rough.polish_iterations = 0;
  const HexPipelineResult unpolished = hex_pipeline(sphere, 0, rough);
  summary("sphere without the polish", sphere, unpolished);
  EXPECT_GT(r.quality.mean, unpolished.quality.mean);
  EXPECT_LE(r.quality.inverted, unpolished.quality.inverted);
  EXPECT_GE(r.quality.min, std::min(unpolished.quality.min, opt.sliding.floor));

  // The same without sliding: sliding raised the mean (measured 0.946 -> 0.965), inverted nothing,
  // kept the minimum.
  opt.sliding.rounds = 0;
  const HexPipelineResult fixed = hex_pipeline(sphere, 0, opt);
  summary("sphere without sliding", sphere, fixed);
  EXPECT_FALSE(r.sliding.undone);
  EXPECT_GT(r.quality.mean, fixed.quality.mean + 0.015);
  EXPECT_LE(r.quality.inverted, fixed.quality.inverted);
  EXPECT_GE(r.quality.min, std::min(fixed.quality.min, opt.sliding.floor));
  EXPECT_LE(r.hausdorff_relative, 0.005);  // the bar (measured 0.0016 with and without sliding)

  // The map's boundary has quad corners folded on the surface; the final boundary none.
  EXPECT_GT(r.map_quad_untangling.folded_before, 0);  // measured 5
  EXPECT_EQ(r.map_quad_untangling.folded_after, 0);
  EXPECT_EQ(r.folded_quad_corners, 0);
}

}  // namespace
}  // namespace polyhex

namespace polyhex {
namespace {

// A mesh of ../shared/meshes through the whole pipeline at about `cells` hexes, summarized.
struct SharedRun {
  TriMesh s;
  HexPipelineResult r;
};
SharedRun run_shared(const std::string& name, const std::string& file, int genus, int cells) {
  SharedRun run{read_surface(test::shared_mesh(file)), {}};
  HexPipelineOptions opt;
  opt.cells = cells;
  run.r = hex_pipeline(run.s, genus, opt);
  summary(name, run.s, run.r);
  return run;
}

// A real genus-2 mesh through the whole pipeline: no inverted hex, the boundary on the surface.
TEST(HexPipeline, TwoTorusHasNoInvertedHexAndItsBoundaryOnTheSurface) {
  POLYHEX_REQUIRE_SHARED();
  const auto [s, r] = run_shared("two-torus", "two-torus.off", 2, 3000);
  EXPECT_EQ(r.volume.inverted_after, 0);
  EXPECT_GT(r.quality.cells, 3000);
  EXPECT_EQ(r.quality.inverted, 0);
  EXPECT_GT(r.quality.min, 0.2);   // measured 0.531 (0.610 on the uniform grid)
  EXPECT_GT(r.quality.mean, 0.85);  // measured 0.938 (0.934)
  expect_fits_the_surface(s, r);
}

// bunny at the bench's 10,000 cells, on both grids. With cells of one size, padding hexes behind
// boundary quads folded on the surface near its tail, which the coverage rule of the unfolding
// held, are inverted until the last unfoldings (measured 7 before them, 0 after); 12,498 hexes,
// min / mean scaled Jacobian 0.051 / 0.904, Hausdorff 0.0593 of the diagonal, far area 0.090. The
// adaptive grid (the default), with more cells where the map compresses the ears, brings the hex
// boundary closer to their tips: 12,332 hexes, 0.059 / 0.905, 0.0463, 0.075.
TEST(HexPipeline, BunnyHasNoInvertedHexAndTheAdaptiveGridBringsItsEarsCloser) {
  POLYHEX_REQUIRE_SHARED();
  const TriMesh s = read_surface(test::shared_mesh("bunny.obj"));
  HexPipelineOptions opt;
  opt.cells = 10000;
  opt.adaptive_grid = false;
  const HexPipelineResult u = hex_pipeline(s, 0, opt);
  summary("bunny, uniform grid", s, u);
  std::cout << "bunny: inverted hexes before / after the last unfoldings " << u.last_unfolding_inverted[0] << " / "
            << u.last_unfolding_inverted[1] << "\n";
  for (const AxisDensity& d : u.grid_density) EXPECT_TRUE(d.bins.empty());
  opt.adaptive_grid = true;
  const HexPipelineResult r = hex_pipeline(s, 0, opt);
  summary("bunny, adaptive grid", s, r);
  for (const HexPipelineResult* m : {&u, &r}) {
    EXPECT_EQ(m->quality.inverted, 0);
    EXPECT_GT(m->quality.mean, 0.88);
    EXPECT_LT(max_boundary_distance(m->hexes.hex, s), 1e-6 * bounding_box_diagonal(s.V));
    EXPECT_NEAR(hex_volume(m->hexes.hex) / signed_volume(s), 1.0, 0.03);  // measured 0.986, 0.987
    expect_regrid_runs_consistent(*m);
  }
  // The polycube has no room for the tips of the ears; the adaptive grid's cells reach closer.
  EXPECT_LT(u.hausdorff_relative, 0.1);
  EXPECT_LT(r.hausdorff_relative, u.hausdorff_relative - 0.008);
  EXPECT_LT(r.fidelity.far_area_fraction, u.fidelity.far_area_fraction - 0.008);
  EXPECT_NEAR(r.quality.cells, u.quality.cells, 0.05 * u.quality.cells) << "about as many hexes as the uniform grid";
  EXPECT_TRUE(r.adaptive_grid_fallback.empty()) << r.adaptive_grid_fallback;
  // Some bins of the densities refine (the ears), and the corners are quantized onto integers as
  // on the uniform grid.
  double largest = 0;
  for (const AxisDensity& d : r.grid_density)
    for (double v : d.bins) {
      largest = std::max(largest, v);
      EXPECT_GT(v, 0);
    }
  EXPECT_GT(largest, 1.2);
  const Eigen::MatrixX3d corners = r.quantization.apply(r.surface.domain_V);
  EXPECT_LT((corners - corners.array().round().matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

// The boundary of Livesu et al.'s published polycube hex mesh NAME, meshed as bench/peers.sh
// does: at about 1.37 times fewer cells than its `published` hexes (padding adds about that).
struct LivesuRun {
  TriMesh surface;
  HexPipelineResult result;
};
LivesuRun mesh_livesu(const std::string& name, int published) {
  HexPipelineOptions opt;
  SurfaceReport report;
  LivesuRun run;
  run.surface = validated_surface(read_surface(test::shared_dir() + "/peers/livesu2015/" + name + "-boundary.off"), name,
                                  &report);
  opt.cells = published * 100 / 137;
  run.result = hex_pipeline(run.surface, report.genus[0], opt);
  summary(name, run.surface, run.result);
  return run;
}

// No hex inverted, the boundary on the surface, the volume within `volume_tolerance` (measured
// 0.978 for block, 0.979 for cap, 0.977 and 0.982 on the uniform grid; 0.855 for dragon).
void expect_valid_livesu_mesh(const LivesuRun& run, double volume_tolerance = 0.03) {
  const HexPipelineResult& r = run.result;
  EXPECT_EQ(r.quality.inverted, 0);
  EXPECT_LT(max_boundary_distance(r.hexes.hex, run.surface), 1e-6 * bounding_box_diagonal(run.surface.V));
  EXPECT_NEAR(hex_volume(r.hexes.hex) / signed_volume(run.surface), 1.0, volume_tolerance);
  expect_regrid_runs_consistent(r);
}

// Livesu et al.'s block: quantizing the polycube inverts 59 image tets; their whole untangling
// capped at 100 L-BFGS iterations per folded outer iteration (as the volume map's) left 36, more
// than the volume map's 33, and the run failed (exit 3).
TEST(HexPipeline, LivesuBlockMeshesWithTheQuantizedMapUntangledWithoutTheCap) {
  POLYHEX_REQUIRE_SHARED();
  const LivesuRun run = mesh_livesu("block", 2520);
  expect_valid_livesu_mesh(run);
  EXPECT_GT(run.result.quality.min, 0.1);   // measured 0.264 (hexcheck.py; 0.196 on the uniform grid)
  EXPECT_GT(run.result.quality.mean, 0.75);  // measured 0.805 (0.802)
}

// Livesu et al.'s cap: one padding hex was left inverted (-0.010) behind a nearly flat surface
// quad corner, which only a step of a surface vertex that lowers the mean and takes two hexes
// below 0.3 unfolds (the max-min unfolding, max_min_unfold_sweeps).
TEST(HexPipeline, LivesuCapLeavesNoHexInverted) {
  POLYHEX_REQUIRE_SHARED();
  const LivesuRun run = mesh_livesu("cap", 4420);
  expect_valid_livesu_mesh(run);
  EXPECT_GT(run.result.quality.min, 0);     // measured 0.057 (hexcheck.py; 0.020 on the uniform grid)
  EXPECT_GT(run.result.quality.mean, 0.7);  // measured 0.717 (0.722)
  EXPECT_GE(run.result.max_min_unfolding.inverted_before, 1);  // left by worst_hexes' pass
  EXPECT_EQ(run.result.max_min_unfolding.inverted_after, 0);
}

// Livesu et al.'s dragon kept 2 hexes inverted (-0.130) on the grid of 10,225 cells and none on
// that of 0.95 times as many (HexPipelineOptions::regrid_cells). Its volume is 0.855 of the
// solid's: the volume map of its polycube without twisted corners keeps 760 tets inverted, and
// the one with them, which it meshes, has area distortion 48. The adaptive grid's quantization
// leaves 60 image tets inverted at 10,225 cells and 72 at 0.95 times as many (59 allowed), and
// the uniform grid is taken on both: the same hexes as with --uniform-grid.
TEST(HexPipeline, LivesuDragonFallsBackToTheUniformGridAndRegridsToNoInvertedHex) {
  POLYHEX_REQUIRE_SHARED();
  const LivesuRun run = mesh_livesu("dragon", 14009);
  expect_valid_livesu_mesh(run, 0.2);
  EXPECT_GT(run.result.quality.min, 0);  // measured 0.030 (hexcheck.py), 13,578 hexes
  EXPECT_NE(run.result.adaptive_grid_fallback.find("image tets stay inverted after quantizing"), std::string::npos)
      << run.result.adaptive_grid_fallback;
  for (const AxisDensity& d : run.result.grid_density) EXPECT_TRUE(d.bins.empty()) << "the uniform grid's";
  ASSERT_EQ(run.result.regrid_runs.size(), 2u);
  EXPECT_EQ(run.result.regrid_runs[0].inverted, 2);  // as without the adaptive grid
  EXPECT_EQ(run.result.regrid_runs[1].inverted, 0);
}

}  // namespace
}  // namespace polyhex

namespace polyhex {
namespace {

// The bundled example: a CAD-like bracket of genus 2, modelled along its axes, which its polycube
// keeps (frame "input axes"); at 100 corners its polycube needs no simplification.
TEST(HexPipeline, BracketExampleGivesAValidHexMesh) {
  const TriMesh s = make_example("bracket", {});
  HexPipelineOptions opt;
  opt.corner_budget = 100;
  opt.cells = 5000;
  const HexPipelineResult r = hex_pipeline(s, 2, opt);
  summary("bracket", s, r);
  EXPECT_TRUE(r.surface.seed.frame.R.isIdentity());
  EXPECT_EQ(r.surface.seed.planes_removed, 0);
  EXPECT_EQ(r.quality.inverted, 0);
  EXPECT_GT(r.quality.mean, 0.85);
  expect_fits_the_surface(s, r);
}

// Over the corner budget (3holes, genus 3, needs 64): the hex stage takes the fewest corners found.
TEST(HexPipeline, ThreeHolesExceedsTheCornerBudget) {
  POLYHEX_REQUIRE_SHARED();
  const TriMesh s = read_surface(test::shared_mesh("3holes.off"));
  HexPipelineOptions opt;
  opt.cells = 3000;
  const HexPipelineResult r = hex_pipeline(s, 3, opt);
  summary("3holes", s, r);
  EXPECT_GT(r.surface.seed.domain.V.rows(), opt.corner_budget);
  EXPECT_EQ(r.surface.seed.domain.genus, 3);
  EXPECT_LT(max_boundary_distance(r.hexes.hex, s), 1e-6 * bounding_box_diagonal(s.V));
  EXPECT_EQ(r.quality.inverted, 0);
  opt.strict_budget = true;
  EXPECT_THROW(hex_pipeline(s, 3, opt), MeshingError);
}

}  // namespace
}  // namespace polyhex

namespace polyhex {
namespace {

// Two different solids through their common polycube (surface/common_polycube.h): the volume and
// hex stages of each map on one uniform grid give hex meshes of one connectivity, each valid
// and with its boundary on its own surface (measured 3,008 hexes each, min / mean scaled Jacobian
// 0.600 / 0.945 and 0.604 / 0.945).
TEST(HexPipeline, ACommonPolycubeGivesHexMeshesOfOneConnectivity) {
  TriMesh a = test::sphere_surface(4), b = test::sphere_surface(4);
  a.V = a.V * Eigen::Vector3d(1.5, 1.0, 0.6).asDiagonal();
  for (Eigen::Index v = 0; v < b.V.rows(); ++v) b.V(v, 0) *= 1 + 0.3 * std::tanh(b.V(v, 0));  // one end fatter
  b.V = b.V * Eigen::Vector3d(1.3, 1.1, 0.8).asDiagonal();
  const CommonPolycube c = common_polycube({a, b}, 0);
  HexPipelineOptions opt;
  opt.cells = 2000;
  opt.adaptive_grid = false;
  opt.regrid_cells.clear();
  const HexPipelineResult ra = hex_pipeline_on_map(a, surface_map_of(c, 0), opt);
  const HexPipelineResult rb = hex_pipeline_on_map(b, surface_map_of(c, 1), opt);
  summary("common polycube, first", a, ra);
  summary("common polycube, second", b, rb);
  EXPECT_EQ(ra.hexes.hex.H, rb.hexes.hex.H);
  EXPECT_GT(ra.quality.cells, 1500);
  for (const auto& [r, s] : {std::pair{&ra, &a}, std::pair{&rb, &b}}) {
    EXPECT_EQ(r->quality.inverted, 0);
    EXPECT_LT(max_boundary_distance(r->hexes.hex, *s), 1e-6 * bounding_box_diagonal(s->V));
  }
}

}  // namespace
}  // namespace polyhex

