#include "hex_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/progress.h"
#include "core/exact_geometry.h"
#include "hexmesh/boundary_projection.h"
#include "hexmesh/quad_smoothing.h"
#include "volume/harmonic_map.h"
#include "volume/tet_laplacian.h"
#include "volume/untangle.h"

namespace polyhex {
namespace {

// Quantizes r.surface's polycube and r.volume's image at cell size `cell` (with `density`: the
// adaptive grid's), untangling the image tets that inverts: sets r.quantization, r.quantized_image
// and r.inverted_after_quantization, and returns the polycube's corners on the integer grid.
// Throws MeshingError where more image tets stay inverted than the volume map was allowed.
Eigen::MatrixX3d quantize_polycube(HexPipelineResult& r, double cell, const std::array<AxisDensity, 3>* density,
                                   const HexPipelineOptions& opt) {
  r.quantization = quantize(r.surface.domain_V, cell, density);
  Eigen::MatrixX3d corners = r.quantization.apply(r.surface.domain_V).array().round().matrix();
  r.quantized_image = r.quantization.apply(r.volume.image);
  r.inverted_after_quantization = count_inverted(r.volume.tets, r.quantized_image);
  if (r.inverted_after_quantization > 0) {
    // The same fixed vertices as the volume map's, so that its factorization preconditions.
    std::vector<char> fixed(r.volume.tets.V.rows(), 1);
    for (int v : r.volume.harmonic->free_vertices()) fixed[v] = 0;
    UntangleOptions quantized = opt.volume.untangle;
    quantized.max_stalled_outer = 3;  // tets the volume map left inverted stay so
    // Without the volume map's cap on folded outer iterations (lenient_volume()): capped, the
    // whole untangling that follows a failed local one can end where L-BFGS finds no step, and
    // Livesu's block at 1,839 cells failed (exit 3): 59 image tets inverted after quantizing, 36
    // left, more than the volume map's 33; uncapped few enough to go on (3,517 hexes, none
    // inverted). On the meshes of bench/hex.md at 20,000 cells only Max-Planck's hexes change
    // (min / mean scaled Jacobian 0.304 / 0.967 -> 0.322 / 0.968, 39 -> 33 s).
    quantized.max_inner_folded = 0;
    const UntangleResult u = untangle_near_first(r.volume.tets, r.quantized_image, fixed, opt.volume.local_rings, quantized,
                                                 r.volume.harmonic->preconditioner());
    const double allowed =
        std::max<double>(r.volume.inverted_after, opt.volume.max_inverted_fraction * static_cast<double>(r.volume.tets.T.rows()));
    if (u.inverted_after > allowed)
      throw MeshingError("hex extraction: " + std::to_string(u.inverted_after) +
                         " image tets stay inverted after quantizing the polycube (" +
                         std::to_string(r.volume.inverted_after) + " before)");
    r.quantized_image = u.image;
  }
  return corners;
}

// From the quantization on, at cell size h: r.surface and r.volume are set, the rest is filled.
void hex_stage(HexPipelineResult& r, const TriMesh& surface, double h, const HexPipelineOptions& opt) {
  auto t = std::chrono::steady_clock::now();
  const auto& domain = r.surface.seed.domain;
  // With the adaptive grid, more cells where the map compresses the solid, at about the same count.
  // Its warped quantization can invert image tets that the untangling does not recover where the
  // uniform one's are recovered (livesu2015's dragon: 60 stay inverted at 10,225 cells, 72 at 0.95
  // times as many, 59 allowed): the uniform grid is taken then.
  r.grid_density = {};
  r.adaptive_grid_fallback.clear();
  Eigen::MatrixX3d corners;
  bool quantized = false;
  if (opt.adaptive_grid) {
    r.grid_density = grid_density(r.volume.tets, r.volume.image, h, opt.grid_density);
    const double cell = h * std::cbrt(density_volume_factor(r.volume.tets, r.volume.image, r.grid_density));
    try {
      corners = quantize_polycube(r, cell, &r.grid_density, opt);
      quantized = true;
    } catch (const MeshingError& e) {
      r.adaptive_grid_fallback = e.what();
      r.grid_density = {};
    }
  }
  if (!quantized) corners = quantize_polycube(r, h, nullptr, opt);
  r.seconds_quantize = seconds_since(t);

  t = std::chrono::steady_clock::now();
  r.hexes = extract_hexes(corners, domain.Q, domain.axis, r.volume.tets, r.quantized_image);
  r.min_scaled_jacobian_extracted = scaled_jacobians(r.hexes.hex).minCoeff();
  r.seconds_extract = seconds_since(t);
  t = std::chrono::steady_clock::now();
  // Feature vertices: on the grid's boundary where quads of different normals meet (polycube
  // edges and corners). They stay where the map put them; other boundary vertices slide.
  const Eigen::MatrixX4i B0 = hex_boundary(r.hexes.grid.H);
  std::vector<int> normal_of(r.hexes.grid.V.rows(), -1);
  std::vector<char> feature(r.hexes.grid.V.rows(), 0), on_grid_boundary(r.hexes.grid.V.rows(), 0);
  for (Eigen::Index q = 0; q < B0.rows(); ++q) {
    const Eigen::Vector3d a = r.hexes.grid.V.row(B0(q, 0)), b = r.hexes.grid.V.row(B0(q, 1)), d = r.hexes.grid.V.row(B0(q, 3));
    const Eigen::Vector3d n = (b - a).cross(d - a);
    int label = 0;
    n.cwiseAbs().maxCoeff(&label);
    label = 2 * label + (n[label] > 0 ? 0 : 1);
    for (int k = 0; k < 4; ++k) {
      const int v = B0(q, k);
      on_grid_boundary[v] = 1;
      if (normal_of[v] >= 0 && normal_of[v] != label) feature[v] = 1;
      normal_of[v] = label;
    }
  }
  std::vector<VertexRole> roles(r.hexes.hex.V.rows(), VertexRole::Free);
  auto t_untangle = std::chrono::steady_clock::now();
  const Eigen::Index grid_vertices = r.hexes.grid.V.rows();
  if (opt.padding) {
    Padding p = pad(r.hexes.hex);
    r.hexes.hex = std::move(p.mesh);
    // The padding hexes come last, inner face (the grid's boundary) first, outer copies second.
    roles.assign(r.hexes.hex.V.rows(), VertexRole::Free);
    for (Eigen::Index h = r.hexes.hex.H.rows() - B0.rows(); h < r.hexes.hex.H.rows(); ++h)
      for (int k = 0; k < 4; ++k) {
        const int inner = r.hexes.hex.H(h, k), outer = r.hexes.hex.H(h, k + 4);
        roles[outer] = feature[inner] ? VertexRole::Fixed : VertexRole::OnSurface;
      }
  } else {
    for (Eigen::Index v = 0; v < grid_vertices; ++v)
      if (on_grid_boundary[v]) roles[v] = feature[v] ? VertexRole::Fixed : VertexRole::OnSurface;
  }
  const Eigen::MatrixX3d unsmoothed = r.hexes.hex.V;
  // Each inner vertex of a padding hex moved as its outer copy moved since `from`.
  auto carry_inner = [&](const Eigen::MatrixX3d& from) {
    if (!opt.padding) return;
    std::vector<char> carried(r.hexes.hex.V.rows(), 0);
    for (Eigen::Index h = r.hexes.hex.H.rows() - B0.rows(); h < r.hexes.hex.H.rows(); ++h)
      for (int k = 0; k < 4; ++k) {
        const int inner = r.hexes.hex.H(h, k), outer = r.hexes.hex.H(h, k + 4);
        if (carried[inner]) continue;
        carried[inner] = 1;
        r.hexes.hex.V.row(inner) += r.hexes.hex.V.row(outer) - from.row(outer);
      }
  };
  Eigen::MatrixX3d put_back_to = unsmoothed;  // the boundary that put_back_near_inverted() restores
  if (opt.quad_smoothing.iterations > 0) {
    // A polycube edge or corner on a smooth part of the surface is no feature of the solid: its
    // vertices move like the others (on spot the quads along polycube edges, 22 degrees from
    // square on average, stay 22 if they are held, 12 if they move). Near a crease they stay.
    const auto t_quads = std::chrono::steady_clock::now();
    const std::vector<char> near = near_creases(r.hexes.hex, surface, opt.quad_smoothing);
    for (size_t v = 0; v < roles.size(); ++v)
      if (roles[v] == VertexRole::Fixed && !near[v]) roles[v] = VertexRole::OnSurface;
    // Quad corners folded on the surface leave their padding hexes inverted whatever the interior
    // does: they are unfolded on the map's boundary (which the put-back below restores) and again
    // after the smoothing. At 10,000 cells (bench/hex.md), min / mean scaled Jacobian / inverted
    // hexes, without -> with: bunny -0.418 / 0.817 / 5 -> -0.206 / 0.831 / 3 (another run with
    // the same code: -0.111 / 0.827 / 3; the time budgets make runs differ), goathead -0.070 /
    // 0.814 / 1 -> 0.002 / 0.830 / 0, spot 0.161 / 0.918 -> 0.306 / 0.918, fandisk 2 -> 3
    // inverted but Hausdorff 0.092 -> 0.051 of the diagonal, kitten 0.022 -> 0.017. Without the
    // coverage rule bunny lost an ear (Hausdorff 0.078 -> 0.18). The bracket's minimum fell
    // 0.281 -> 0.126 (one padding hex; the next is 0.280), its mean stayed 0.976.
    const auto t_unfold = std::chrono::steady_clock::now();
    r.map_quad_untangling = untangle_boundary_quads(r.hexes.hex, roles, surface, opt.quad_untangling);
    r.seconds_quad_untangling = seconds_since(t_unfold);
    put_back_to = r.hexes.hex.V;
    r.quad_smoothing = smooth_boundary_quads(r.hexes.hex, roles, surface, opt.quad_smoothing);
    const auto t_unfold_again = std::chrono::steady_clock::now();
    r.smoothed_quad_untangling = untangle_boundary_quads(r.hexes.hex, roles, surface, opt.quad_untangling);
    r.seconds_quad_untangling += seconds_since(t_unfold_again);
    // The padding hexes keep their shape: each inner vertex moves with its outer copy (measured
    // with square targets and leash 1: goathead's untangling then started from 568 inverted
    // corners, not 3,373, and the run took 32 s, not 44; fandisk ended with 0 inverted hexes, not 9).
    carry_inner(unsmoothed);
    r.seconds_quad_smoothing = seconds_since(t_quads) - r.seconds_quad_untangling;
  }
  // From here on the hexes aim at opt.target. Where some stay inverted with Box targets, the same
  // steps run again from here with Cube targets, and the result with fewer inverted hexes (then
  // the higher mean scaled Jacobian) is kept. (Releasing the regions around them once more, aiming
  // at cubes, kept no region on bunny or fandisk, the two meshes where it happens.)
  UntangleOptions hex_untangle = opt.volume.untangle;
  hex_untangle.max_fold_free_outer = 0;  // the volume map's cap; the hexes stop on the rules below
  // Nor its cap on the folded outer iterations, measured on the volume map only: the hexes'
  // untanglings also shape them, and where they did less of it the mean fell (the follow-up
  // untanglings below restricted to 4 rings around what moved, tried: at 10,000 cells the mean fell
  // on 8 of the 11 meshes of bench/hex.md, rockerarm 0.851 -> 0.832).
  hex_untangle.max_inner_folded = 0;
  // Corners locked by surface vertices are left to smooth(), release_inverted() and the sliding:
  // stop at the first outer iteration that does not lower their count. Against 3 such iterations,
  // at 10,000 cells with sliding, the quality of the 9 meshes that mesh is the same within the
  // run-to-run noise (mean scaled Jacobian within 0.005, inverted hexes 1 more on horse, 6 fewer
  // on fandisk) and the run is shorter: goathead 44 -> 25 s, horse 65 -> 41 s, fandisk 72 -> 41 s.
  hex_untangle.max_stalled_outer = 1;
  // Nor a count that creeps down (bunny's first untangling at 10,000 cells: 397 -> 224 -> 161 ->
  // 126 -> 111 -> 91 -> 88 -> 78 -> 81 corners over 9 outer iterations of 200 L-BFGS steps, 2 to 3
  // s each: stopped at 111 now, the rest as before), and once fold-free an outer iteration that
  // lowers E by less than 0.1% ends it, as in lenient_volume() (goathead's went on for 12 outer
  // iterations after it was fold-free, E 3,297 -> 3,319, 44 s; spot's 5, E 4.027 -> 4.018).
  // Measured at 10,000 cells (bench/hex.md) with the two, min / mean scaled Jacobian: fandisk
  // 0.000 / 0.864 -> 0.019 / 0.876, kitten 0.106 -> 0.129 / 0.926 -> 0.925, spot 0.309 -> 0.311 /
  // 0.938 -> 0.939, goathead 0.038 -> 0.034 / 0.891 -> 0.892, two-torus 0.463 -> 0.440 / 0.952 ->
  // 0.955, rockerarm 0.077 / 0.840 -> 0.082 / 0.850, bunny 0.035 -> 0.040 / 0.902; and the run:
  // goathead 71 -> 39 s, spot 59 -> 21 s, rockerarm 163 -> 109 s, kitten 55 -> 36 s.
  hex_untangle.min_outer_progress = 0.2;
  hex_untangle.energy_tolerance = 1e-3;
  const SurfaceProjector projector(surface);
  std::vector<char> left_inverted;  // hexes inverted by the last finish() before its max-min unfolding
  auto finish = [&](const HexTargets& target) {
    t_untangle = std::chrono::steady_clock::now();
    r.untangling = untangle_hexes(r.hexes.hex, roles, hex_untangle, target);
    // Where the smoothed boundary leaves hexes inverted, the map's boundary goes back around them
    // and the interior follows: a short untangle, started close to its end.
    UntangleOptions follow = hex_untangle;
    follow.max_outer = std::min(follow.max_outer, 2);
    for (int pass = 0; pass < opt.put_back_passes && opt.quad_smoothing.iterations > 0; ++pass) {
      const int back = put_back_near_inverted(r.hexes.hex, put_back_to, opt.put_back_rings);
      if (back == 0) break;
      r.put_back_near_inverted += back;
      r.untangling.inverted_after = untangle_hexes(r.hexes.hex, roles, follow, target).inverted_after;
    }
    r.seconds_untangle_hexes = seconds_since(t_untangle);
    if (opt.smoothing_sweeps > 0) r.smoothing_moves = smooth(r.hexes.hex, roles, &projector, {opt.smoothing_sweeps});
    // Hexes still inverted are locked by their surface vertices: release them, region by region.
    ReleaseOptions release;
    release.untangle = hex_untangle;
    release.target = target;
    release.cover = opt.last_unfolding_cover;
    for (int attempt = 0; attempt < opt.release_attempts; ++attempt) {
      const Release round = release_inverted(r.hexes.hex, roles, surface, release);
      if (!round.kept) break;
      r.released_vertices += round.freed;
    }
    // Last: from the mesh untangled as far as it goes, so that its guard never lets a hex fold.
    if (opt.sliding.rounds > 0) {
      const auto t_slide = std::chrono::steady_clock::now();
      SlidingOptions sliding = opt.sliding;
      sliding.untangle = hex_untangle;
      sliding.target = target;
      r.sliding = slide_hexes(r.hexes.hex, roles, surface, sliding);
      r.seconds_sliding = seconds_since(t_slide);
    }
    // Hexes still inverted behind boundary quads folded on the surface, which the coverage rule held:
    // the quads around them are unfolded once more with a looser rule, the interior follows, and the
    // result is kept only if fewer hexes stay inverted.
    const auto t_last = std::chrono::steady_clock::now();
    for (int round = 0; round < opt.last_unfoldings && opt.quad_untangling.rounds > 0; ++round) {
      const Eigen::VectorXd sj = scaled_jacobians(r.hexes.hex);
      std::vector<char> seeds(r.hexes.hex.V.rows(), 0);
      int inverted = 0;
      for (Eigen::Index h = 0; h < sj.size(); ++h)
        if (sj[h] <= 0) {
          ++inverted;
          for (int k = 0; k < 8; ++k) seeds[r.hexes.hex.H(h, k)] = 1;
        }
      if (round == 0) r.last_unfolding_inverted = {inverted, inverted};
      if (inverted == 0) break;
      const Eigen::MatrixX3d kept = r.hexes.hex.V;
      QuadUntanglingOptions last = opt.quad_untangling;
      last.cover = opt.last_unfolding_cover;
      const QuadUntangling q = untangle_boundary_quads(r.hexes.hex, roles, surface, last, &seeds);
      carry_inner(kept);
      untangle_hexes(r.hexes.hex, roles, follow, target);
      const int after = static_cast<int>((scaled_jacobians(r.hexes.hex).array() <= 0).count());
      if (after >= inverted) {
        r.hexes.hex.V = kept;
        break;
      }
      r.last_unfolding_inverted[1] = after;
      r.last_unfolding_moved += q.moved;
      ++r.last_unfoldings_kept;
    }
    r.seconds_quad_untangling += seconds_since(t_last);
    // The untanglings above stop once no corner is inverted, with eps still large against the
    // least corners' det J; the sliding runs a sharp barrier but moves the surface vertices under
    // its guards. A last L-BFGS run with a sharp barrier (eps 1e-6) moves the free vertices off
    // the nearly flat corners that are left; the vertices of the hexes it takes below the lowest
    // scaled Jacobian of the mesh before (or below the sliding's floor when all were above it) go
    // back and the others polish again (put_back_harmed()), so the minimum never falls. (With the
    // sliding's floor alone on every hex, armadillo at 10,000 cells put back 2,630 of 16,140
    // vertices and kept none of the gain: mean 0.752 with or without the polish, 0.770 with no
    // guard, its minimum 0.042 -> 0.027.)
    if (opt.polish_iterations > 0) {
      const auto t_polish = std::chrono::steady_clock::now();
      UntangleOptions polish = hex_untangle;
      polish.max_outer = 1;
      polish.max_inner = opt.polish_iterations;
      polish.initial_eps = 1e-6;
      const Eigen::MatrixX3d origin = r.hexes.hex.V;
      const Eigen::VectorXd before = scaled_jacobians(r.hexes.hex);
      untangle_hexes(r.hexes.hex, roles, polish, target);
      const double floor = std::min(before.minCoeff(), opt.sliding.floor);
      r.polish_put_back = put_back_harmed(r.hexes.hex, roles, origin, before, {floor, 2, polish, target});
      r.seconds_polish = seconds_since(t_polish);
    }
    const Eigen::MatrixX3d before_worst = r.hexes.hex.V;
    if (opt.worst_hexes.sweeps > 0) {
      const auto t_worst = std::chrono::steady_clock::now();
      r.worst_hexes = raise_worst_hexes(r.hexes.hex, roles, opt.worst_hexes, &surface, &projector);
      r.seconds_worst_hexes = seconds_since(t_worst);
    }
    // Hexes still inverted: their vertices move under the max-min rule alone, the mean and the
    // bar yielding to the unfolding, the others' as before (raise_worst_hexes() with unfold),
    // from where the bar's pass ended and, again, from where it began; the one with fewer inverted
    // hexes (then the higher mean) is kept. (livesu2015's boundaries as bench/peers.sh meshes them:
    // cap 1 -> 0 inverted hexes and armadillo 5 -> 2, from the end; dragon 5 -> 2, from the start,
    // 3 from the end alone. Over all the hexes below the bar instead of 2 rings around the
    // inverted ones: the same counts, cap's run 27 -> 38 s.) The fallback below knows which hexes
    // the bar's pass left inverted.
    const Eigen::VectorXd sj = scaled_jacobians(r.hexes.hex);
    left_inverted.assign(static_cast<size_t>(sj.size()), 0);
    for (Eigen::Index h = 0; h < sj.size(); ++h) left_inverted[static_cast<size_t>(h)] = sj[h] <= 0;
    r.max_min_unfolding = {};
    r.max_min_unfolded_from_start = false;
    if (opt.max_min_unfold_sweeps > 0 && (sj.array() <= 0).any()) {
      const auto t_unfold = std::chrono::steady_clock::now();
      WorstHexOptions unfold = opt.worst_hexes;
      unfold.unfold = true;
      unfold.sweeps = opt.max_min_unfold_sweeps;
      r.max_min_unfolding = raise_worst_hexes(r.hexes.hex, roles, unfold, &surface, &projector);
      HexMesh again{before_worst, r.hexes.hex.H};
      const WorstHexRaise from_start = raise_worst_hexes(again, roles, unfold, &surface, &projector);
      if (from_start.inverted_after < r.max_min_unfolding.inverted_after ||
          (from_start.inverted_after == r.max_min_unfolding.inverted_after &&
           scaled_jacobians(again).mean() > scaled_jacobians(r.hexes.hex).mean())) {
        r.hexes.hex.V = std::move(again.V);
        r.max_min_unfolding = from_start;
        r.max_min_unfolded_from_start = true;
      }
      r.max_min_unfolding.inverted_before = static_cast<int>((sj.array() <= 0).count());
      r.seconds_max_min_unfolding = seconds_since(t_unfold);
    }
  };
  const bool fallback = opt.cube_fallback && opt.target == HexTarget::Box;
  const HexPipelineResult unfinished = fallback ? r : HexPipelineResult{};
  finish(opt.target);
  r.targets = opt.target;
  // A run that left hexes inverted before its max-min unfolding is tried again with Cube targets,
  // and the meshes are compared as they end, unfolded. (With the unfolding rule in worst_hexes'
  // pass itself and the fallback left to what that leaves inverted, livesu2015's cap kept its box
  // run, none inverted and mean 0.699; now its mixed run, none inverted and 0.722.)
  for (int run = 0; fallback && run < 2; ++run) {
    if (r.max_min_unfolding.inverted_before == 0) break;
    const Eigen::VectorXd sj = scaled_jacobians(r.hexes.hex);
    const auto count = (sj.array() <= 0).count();
    HexTargets targets(HexTarget::Cube);
    if (run == 0) {
      targets.all = HexTarget::Box;
      targets.cube = hexes_near(r.hexes.hex, left_inverted, opt.cube_fallback_rings);
    }
    HexPipelineResult best = std::move(r);
    r = unfinished;
    finish(targets);
    r.targets = std::move(targets);
    const Eigen::VectorXd again = scaled_jacobians(r.hexes.hex);
    const auto again_count = (again.array() <= 0).count();
    if (again_count > count || (again_count == count && again.mean() <= sj.mean())) r = std::move(best);
    r.cube_fallback_runs = run + 1;
  }
  r.seconds_optimize = seconds_since(t);
  r.folded_quad_corners = folded_quad_corners(r.hexes.hex, surface);
  r.scaled_jacobian = scaled_jacobians(r.hexes.hex);
  r.quality = quality_report(r.scaled_jacobian);
  const double diagonal = bounding_box_diagonal(surface.V);
  r.fidelity = surface_fidelity(r.hexes.hex, surface, opt.fidelity_tolerance * diagonal);
  r.hausdorff_relative = r.fidelity.hausdorff / diagonal;
}

// The volume stage of surface map m. A tangled map fails here, before TetGen spends minutes on its
// split surface.
VolumeMap volume_of(const PolycubeMap& m, const TriMesh& surface, const HexPipelineOptions& opt) {
  if (opt.on_surface_map) opt.on_surface_map(m);
  if (m.tangled) {
    char what[160];
    std::snprintf(what, sizeof what, "polycube map: angle distortion %.1f at %d corners (at most %.1f)",
                  m.initial.angle, static_cast<int>(m.domain_V.rows()), opt.max_angle_distortion);
    const std::string refined =
        m.surface_subdivisions == 0 ? ""
        : m.surface_subdivisions == 1 ? ", traced on it refined once"
                                      : ", traced on it refined " + std::to_string(m.surface_subdivisions) + " times";
    throw MeshingError(std::string(what) + ": the layout's patch boundaries wind around each other (it split the " +
                       std::to_string(surface.V.rows()) + " vertices of the surface to " +
                       std::to_string(m.surface.V.rows()) + refined + ")");
  }
  return map_volume(m.surface, m.U, opt.volume);
}

// The hex stage and its regrids, from r.surface and r.volume on.
void hex_stages(HexPipelineResult& r, const TriMesh& surface, const HexPipelineOptions& opt) {
  const double h =
      opt.size > 0 ? opt.size : cell_size_for(quad_volume(r.surface.domain_V, r.surface.seed.domain.Q), opt.cells);
  // The hex stage at h, then, where its mesh keeps hexes inverted (or it fails), again on grids
  // of other cell counts (regrid_cells) until one keeps none; the fewest inverted hexes, then the
  // higher mean scaled Jacobian, are kept. Which hexes stay inverted depends on where the grid
  // falls on the map: livesu2015's armadillo (bench/peers.sh) keeps 2 at 21,850 cells, 0 at
  // 20,800 and 1 at 23,000; dragon 2 at 10,225, 0 at 9,700 and at 10,750.
  std::vector<RegridRun> runs;
  auto run = [&](HexPipelineResult& into, double cells_factor) {
    const auto t0 = std::chrono::steady_clock::now();
    RegridRun g;
    g.cells_factor = cells_factor;
    try {
      hex_stage(into, surface, h / std::cbrt(cells_factor), opt);
      g.hexes = into.quality.cells;
      g.inverted = into.quality.inverted;
      g.min_scaled_jacobian = into.quality.min;
      g.mean_scaled_jacobian = into.quality.mean;
    } catch (const MeshingError& e) {
      g.failure = e.what();
    }
    g.seconds = seconds_since(t0);
    runs.push_back(g);
    return g.failure.empty();
  };
  const auto t_hex = std::chrono::steady_clock::now();
  bool have = run(r, 1.0);
  for (const double f : opt.regrid_cells) {
    if (have && r.quality.inverted == 0) break;
    HexPipelineResult again;  // the hex stage reads r.surface and r.volume and leaves them as they were
    again.surface = r.surface;
    again.volume = r.volume;
    if (!run(again, f)) continue;
    if (!have || again.quality.inverted < r.quality.inverted ||
        (again.quality.inverted == r.quality.inverted && again.quality.mean > r.quality.mean)) {
      r = std::move(again);
      r.cells_factor = f;
      have = true;
    }
  }
  if (!have) throw MeshingError(runs.front().failure);  // every run failed: the first one's reason
  r.regrid_runs = std::move(runs);
  r.seconds_hex_stage = seconds_since(t_hex);
}

}  // namespace

HexPipelineResult hex_pipeline(const TriMesh& surface, int genus, const HexPipelineOptions& opt) {
  HexPipelineResult r;
  PolycubeMapOptions map_opt;
  map_opt.corner_budget = opt.corner_budget;
  map_opt.exceed_budget = !opt.strict_budget;
  map_opt.align = opt.align;
  map_opt.seed_starts = opt.seed_starts;
  map_opt.simplified_seed_starts = opt.simplified_seed_starts;
  map_opt.seed_dilation = opt.seed_dilation;
  map_opt.staircase_distance_power = opt.staircase_distance_power;
  map_opt.optimize = opt.optimize_rounds > 0;
  map_opt.alpha = opt.alpha;
  map_opt.max_iterations = opt.optimize_rounds;
  map_opt.max_angle_distortion = opt.max_angle_distortion;
  r.surface = polycube_map(surface, genus, map_opt);
  try {
    r.volume = volume_of(r.surface, surface, opt);
  } catch (const MeshingError& untwisted) {
    // The polycube without twisted corners is the first choice (a twisted corner locks volume-map
    // tets around it: kitten), but its map can be tangled or its volume map fail where the twisted
    // one's does not (rockerarm at 60 corners: 3,748 of 90,872 tets stay inverted, 2,170 in one
    // cluster; none with its twisted corners kept): that one is tried before giving up.
    map_opt.untwist = false;
    PolycubeMap twisted;
    try {
      twisted = polycube_map(surface, genus, map_opt);
    } catch (const MeshingError&) {
      throw untwisted;
    }
    if (twisted.seed.voxels == r.surface.seed.voxels) throw;  // no twisted corner was removed: the same map
    try {
      r.volume = volume_of(twisted, surface, opt);
    } catch (const MeshingError& e) {
      throw MeshingError(std::string(untwisted.what()) + "; with the polycube's twisted corners kept: " + e.what());
    }
    r.surface = std::move(twisted);
  }

  hex_stages(r, surface, opt);
  return r;
}

HexPipelineResult hex_pipeline_on_map(const TriMesh& surface, PolycubeMap map, const HexPipelineOptions& opt) {
  HexPipelineResult r;
  r.surface = std::move(map);
  r.volume = volume_of(r.surface, surface, opt);
  hex_stages(r, surface, opt);
  return r;
}

}  // namespace polyhex
