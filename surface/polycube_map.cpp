#include "polycube_map.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include "core/error.h"
#include "core/progress.h"
#include "core/subdivision.h"

namespace polyhex {

bool map_is_valid(const SurfaceLayout& layout, const PolycubeDomain& d, const Eigen::MatrixX3d& U) {
  return flipped_triangles(layout, d, U) == 0 && degenerate_images(layout.mesh.F, U) == 0;
}

Distortion output_distortion(const TriMesh& surface, const Frame& frame, const SurfaceLayout& layout,
                             const Eigen::MatrixX3d& U) {
  TriMesh s{frame.to_world(layout.mesh.V), layout.mesh.F};
  s.V.topRows(surface.V.rows()) = surface.V;
  return map_distortion(s, Eigen::MatrixX3d((U * frame.scale).rowwise() + frame.center.transpose()));
}

bool smooth_map(const TriMesh& surface, const Frame& frame, const SurfaceLayout& layout, const PolycubeDomain& domain,
                PatchMapResult& maps, Distortion& current, double max_area) {
  // Smoothing trades area distortion for angle distortion (harmonic maps do not see area): take
  // the blend of the smoothed and the current map, by 1, 1/2, 1/4 or 1/8, that flips nothing and
  // has the lowest angle distortion, below the current one, with the area distortion at most
  // max_area (the initial map's).
  const MapSmoothing smoothed = smooth_across_edges(layout, domain, maps.U, maps.cotangent);
  Eigen::MatrixX3d best;
  for (double t = 1; t >= 0.125 && smoothed.flipped == 0; t /= 2) {
    const Eigen::MatrixX3d U = (1 - t) * maps.U + t * smoothed.U;
    if (!map_is_valid(layout, domain, U)) continue;
    const Distortion dist = output_distortion(surface, frame, layout, U);
    if (dist.angle < current.angle && dist.area <= max_area) {
      best = U;
      current = dist;
    }
  }
  if (best.size() == 0) return false;
  maps.U = best;
  return true;
}

PolycubeMap polycube_map(const TriMesh& surface, int genus, const PolycubeMapOptions& opt) {
  PolycubeMap out;
  out.untwisted = opt.untwist;
  PolycubeSeedOptions seed_opt;
  seed_opt.corner_budget = opt.corner_budget;
  seed_opt.align = opt.align;
  seed_opt.exceed_budget = opt.exceed_budget;
  seed_opt.untwist = opt.untwist;
  seed_opt.staircase_distance_power = opt.staircase_distance_power;
  const auto field_start = std::chrono::steady_clock::now();
  const SeedField field = seed_field(surface, seed_opt);
  out.seconds_domain += seconds_since(field_start);
  // A seed traced and mapped; throws MeshingError where the layout fails or the first maps flip or
  // crush a triangle.
  struct Trial {
    PolycubeSeed seed;
    SurfaceLayout layout;
    PatchMapResult maps;
    Distortion distortion;
    bool over_budget = false;
  };
  auto trial = [&](PolycubeSeed seed, const TriMesh& traced_on) {
    Trial tr;
    tr.seed = std::move(seed);
    tr.over_budget = tr.seed.domain.V.rows() > opt.corner_budget;
    auto t0 = std::chrono::steady_clock::now();
    tr.layout = trace_layout(traced_on, tr.seed.domain);
    out.seconds_layout += seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    tr.maps = map_patches(tr.layout, tr.seed.domain);
    out.seconds_map += seconds_since(t0);
    const int flipped = flipped_triangles(tr.layout, tr.seed.domain, tr.maps.U),
              crushed = degenerate_images(tr.layout.mesh.F, tr.maps.U);
    if (flipped != 0 || crushed != 0)
      throw MeshingError("polycube map: " + std::to_string(flipped) + " flipped and " + std::to_string(crushed) +
                         " crushed triangles (harmonic crowding in a patch that is too small for its part of the "
                         "surface; a larger --corners budget may help)");
    tr.distortion = output_distortion(surface, tr.seed.frame, tr.layout, tr.maps.U);
    return tr;
  };
  auto seed_with = [&](const PolycubeSeedOptions& so) {
    const auto t0 = std::chrono::steady_clock::now();
    PolycubeSeed seed = seed_polycube(field, genus, so);
    out.seconds_domain += seconds_since(t0);
    ++out.seeds_tried;
    return seed;
  };
  auto describe = [&](const Trial& tr) {
    SeedCandidate c;
    c.cells = tr.seed.cells;
    c.dilation = tr.seed.dilation;
    c.corners = static_cast<int>(tr.seed.domain.V.rows());
    c.volume_error = tr.seed.volume_error;
    c.angle_distortion = tr.distortion.angle;
    c.area_distortion = tr.distortion.area;
    return c;
  };
  // First the default rule's seed. The layout of a coarse polycube can fail where a corner
  // projects across a thin part (the livesu2015 dragon, genus 1: traced at budgets 40 and 70, not
  // at 50, 60, 80); another grid gives other corners.
  std::optional<Trial> best;
  for (;;) {
    PolycubeSeed seed;
    try {
      seed = seed_with(seed_opt);
    } catch (const MeshingError&) {
      if (out.rejected_seeds.empty()) throw;
      break;  // no other grid: report why the first seed failed
    }
    const int cells = seed.cells;
    try {
      best = trial(std::move(seed), field.local);
      break;
    } catch (const MeshingError& e) {
      out.rejected_seeds.push_back("grid of " + std::to_string(cells) + " cells: " + e.what());
    }
    if (out.seeds_tried >= opt.seed_attempts) break;
    seed_opt.excluded_cells.push_back(cells);
  }
  if (!best) {
    std::string why = out.rejected_seeds.front();
    if (out.seeds_tried > 1) why += " (and " + std::to_string(out.seeds_tried - 1) + " other voxel grids failed)";
    throw MeshingError(why);
  }
  // Then finer grids simplified to the budget by local moves, more of them where no uniform grid
  // fits it: a voxel polycube of few cells fits the budget as it is but stays far from the surface
  // (goathead: 6 cells along its longest side; from 12 cells its hex mesh's Hausdorff distance
  // 8.7% -> 5.5% of the diagonal and mean scaled Jacobian 0.829 -> 0.860), and the coarsest grid
  // that keeps a small hole leaves the hole one cell wide (rockerarm: 12 cells, and 1,759 image
  // tets of its volume map stayed inverted; from 20 cells none). Keep the seed whose first map has
  // the lowest angle + area distortion, within the budget first.
  // Within the budget first, then by angle + area distortion, lower than `factor` times b's.
  auto better = [](const Trial& a, const Trial& b, double factor) {
    if (a.over_budget != b.over_budget) return b.over_budget;
    return a.distortion.angle + a.distortion.area < factor * (b.distortion.angle + b.distortion.area);
  };
  std::vector<Trial> finer;
  std::vector<SeedCandidate> candidates{describe(*best)};
  std::vector<std::pair<int, double>> seen{{best->seed.cells, best->seed.dilation}};
  std::vector<int> starts = opt.seed_starts;
  if (best->seed.corners_before > opt.corner_budget)
    starts.insert(starts.end(), opt.simplified_seed_starts.begin(), opt.simplified_seed_starts.end());
  // The seed from grid n (simplified to the budget), traced and mapped into `into` unless seen.
  auto seed_from = [&](int n, double dilation, std::vector<Trial>& into) {
    PolycubeSeedOptions so = seed_opt;
    so.excluded_cells.clear();
    so.start_cells = n;
    so.dilation = dilation;
    try {
      PolycubeSeed seed = seed_with(so);
      const std::pair<int, double> key{seed.cells, seed.dilation};
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) return;
      seen.push_back(key);
      Trial tr = trial(std::move(seed), field.local);
      candidates.push_back(describe(tr));
      into.push_back(std::move(tr));
    } catch (const MeshingError& e) {
      out.rejected_seeds.push_back("grid of " + std::to_string(n) + " cells" + (dilation > 0 ? " dilated" : "") +
                                   " simplified: " + e.what());
    }
  };
  const int first_cells = candidates.front().cells;
  for (int n : starts)
    if (n > first_cells) seed_from(n, 0.0, finer);
  // A seed whose angle distortion is far above the least of all is not taken whatever its area
  // distortion: fandisk with every vertex moved by up to 1e-9 of its diagonal traced a 16-cell
  // seed (angle / area 2.93 / 1.47, volume error 0.47) that won on the sum against the 5-cell one
  // (1.28 / 4.24), and its volume map kept 5,624 of 66,007 tets inverted.
  double least_angle = best->distortion.angle;
  for (const Trial& t : finer) least_angle = std::min(least_angle, t.distortion.angle);
  auto admissible = [&](const Trial& t) { return t.distortion.angle <= opt.seed_angle_spread * least_angle; };
  std::optional<Trial> finest;
  for (Trial& t : finer)
    if (admissible(t) && (!finest || better(t, *finest, 1.0))) finest = std::move(t);
  finer.clear();
  // The first seed gives way only to a finer one 2% better: differences below that are noise (a
  // sphere's cubes from 3 and 12 cells: 2.029 and 2.033, the first one's hexes better).
  if (finest && (!admissible(*best) || better(*finest, *best, 0.98))) best = std::move(finest);
  // A dilated voxelization keeps blocks for parts thinner than a cell, which gives seeds that no
  // grid forms otherwise (fandisk's fin). It replaces the choice only where its area distortion is
  // at most dilated_area_ratio times the choice's, its angle distortion not higher: the lower
  // distortions alone do not give better hexes (dilated seed against the choice, angle / area ->
  // min / mean scaled Jacobian, at 10,000 cells unless said): fandisk 1.265 / 1.218 against 1.280
  // / 4.242 -> 0.081 / 0.936 against 0.019 / 0.876, but Livesu's cap at 4,844 hexes 1.509 / 1.508
  // against 1.669 / 1.682 -> -0.629 / 0.557 (7 inverted) against -0.047 / 0.710 (1), bust at
  // 6,219 1.284 / 1.186 against 1.375 / 1.203 -> 0.096 / 0.909 against 0.210 / 0.920, armadillo
  // 1.956 / 3.099 against 1.962 / 3.577 -> 0.019 / 0.746 against 0.037 / 0.766 (bunny and
  // rockerarm, 6.6% and 14.5% lower angle distortion, gained 0.015 and 0.017 mean). The area
  // distortion is at least 1, so below 1 / dilated_area_ratio no dilated seed is tried.
  if (opt.seed_dilation > 0 && opt.dilated_area_ratio * best->distortion.area >= 1) {
    std::vector<Trial> dilated;
    for (int n : starts) {
      if (n <= first_cells) continue;
      if (opt.seed_dilation / n < field.distance.band_width())
        seed_from(n, opt.seed_dilation, dilated);
      else
        out.rejected_seeds.push_back("grid of " + std::to_string(n) + " cells dilated: " +
                                     "the dilation reaches beyond the distance field's narrow band");
    }
    std::optional<Trial> challenger;
    for (Trial& t : dilated) {
      const Distortion &d = t.distortion, &c = best->distortion;
      if ((!t.over_budget || best->over_budget) && d.angle <= c.angle && d.area <= opt.dilated_area_ratio * c.area &&
          (!challenger || better(t, *challenger, 1.0)))
        challenger = std::move(t);
    }
    if (challenger) best = std::move(challenger);
  }
  // A tangled first map: where the surface has few triangles per corner the paths find no room
  // and wind around each other. The chosen polycube is traced again on the surface refined to at
  // least kTrianglesPerCorner triangles per corner (at least once), which keeps its geometry
  // exactly. Fertility (9,000 triangles, genus 4) at --corners 1500 (1,424 corners, its voxel
  // polycube as it is): angle / area distortion 53.6 / 2.54 -> 2.58 / 1.39 refined once, 1.81 /
  // 1.19 twice. At 164 corners (its polycube simplified) 134.8 -> 119.8 once, 110.1 twice: its
  // simplified polycube strays too far from the surface (its corners up to 19% of the diagonal).
  const TriMesh* traced_on = &field.local;
  TriMesh refined;
  if (best->distortion.angle > opt.retrace_angle_distortion) {
    refined = field.local;
    int levels = 0;
    do {
      refined = midpoint_subdivision(refined);
      ++levels;
    } while (refined.F.rows() < kTrianglesPerCorner * best->seed.domain.V.rows() && levels < 3);
    try {
      Trial tr = trial(best->seed, refined);
      if (tr.distortion.angle < best->distortion.angle) {
        best = std::move(tr);
        traced_on = &refined;
        out.surface_subdivisions = levels;
      }
    } catch (const MeshingError& e) {
      out.rejected_seeds.push_back("grid of " + std::to_string(best->seed.cells) + " cells on the surface refined " +
                                   std::to_string(levels) + " times: " + e.what());
    }
  }
  for (SeedCandidate& c : candidates) c.chosen = c.cells == best->seed.cells && c.dilation == best->seed.dilation;
  out.seed_candidates = std::move(candidates);
  out.seed = std::move(best->seed);
  out.layout = std::move(best->layout);
  PolycubeDomain domain = out.seed.domain;
  PatchMapResult maps = std::move(best->maps);
  const TriMesh& local = *traced_on;
  const Frame& frame = out.seed.frame;

  // Output coordinates: the domain keeps the input's centre and scale but stays axis-aligned, so
  // its facets face along +-X, +-Y, +-Z as the axis labels say.
  auto to_output = [&](const Eigen::MatrixX3d& X) {
    return Eigen::MatrixX3d((X * frame.scale).rowwise() + frame.center.transpose());
  };
  auto distortion = [&](const SurfaceLayout& layout, const Eigen::MatrixX3d& U) {
    return output_distortion(surface, frame, layout, U);
  };

  // Algorithm 1: alternate domain and corner optimization while the energy falls and the domain moves.
  const int facets = static_cast<int>(domain.Q.rows());
  MapEnergy energy = map_energy(out.layout, facets, maps.U);
  out.energy_initial = out.energy_final = energy.total(opt.alpha);
  out.energies.push_back(out.energy_final);
  out.initial = distortion(out.layout, maps.U);
  out.initial.per_triangle_angle.resize(0);
  out.initial.per_triangle_area.resize(0);
  out.tangled = out.initial.angle > opt.max_angle_distortion;
  if (opt.optimize && !out.tangled && map_is_valid(out.layout, domain, maps.U)) {
    out.optimized = true;
    Eigen::MatrixX3d corner_points(domain.V.rows(), 3);
    for (Eigen::Index c = 0; c < domain.V.rows(); ++c) corner_points.row(c) = out.layout.mesh.V.row(out.layout.corner_vertex[c]);
    DomainOptimizationOptions dopt;
    dopt.alpha = opt.alpha;
    CornerOptimizationOptions copt = opt.corners;
    Distortion current = out.initial;
    copt.alpha = opt.alpha;
    const auto started = std::chrono::steady_clock::now();
    for (int it = 0; it < opt.max_iterations; ++it) {
      ++out.iterations;
      double change = 0;
      const DomainOptimization step = optimize_domain(domain, energy, dopt);
      out.seconds_domain_optimization += step.seconds;
      // The thesis's energy is not the contract's distortion: a step that lowers E may still raise
      // the angle or the area distortion. Take the longest of the step, its half, quarter and
      // eighth that lowers E and neither distortion.
      for (double fraction = 1; step.energy_after < step.energy_before && fraction >= 0.125; fraction /= 2) {
        PolycubeDomain rescaled = domain;
        rescaled.V = domain.V + fraction * (step.V - domain.V);
        PatchMapResult m = map_patches(out.layout, rescaled);
        const MapEnergy e = map_energy(out.layout, facets, m.U);
        if (!map_is_valid(out.layout, rescaled, m.U) || !(e.total(opt.alpha) < out.energy_final)) continue;
        const Distortion dist = distortion(out.layout, m.U);
        if (dist.angle > current.angle || dist.area > current.area) continue;
        domain = std::move(rescaled);
        maps = std::move(m);
        energy = e;
        current = dist;
        out.energy_final = e.total(opt.alpha);
        change = fraction * step.max_change;
        ++out.domain_steps;
        out.energies.push_back(out.energy_final);
        break;
      }
      const double left = opt.max_seconds - seconds_since(started);
      if (opt.optimize_corners && left > 0) {
        copt.max_seconds = std::min(opt.corners.max_seconds, left);
        CornerOptimization c = optimize_corners(local, domain, corner_points, out.energy_final, current, copt);
        out.seconds_corner_optimization += c.stats.seconds;
        auto& s = out.corner_stats;
        s.variables = c.stats.variables;
        s.evaluations += c.stats.evaluations;
        s.failed_evaluations += c.stats.failed_evaluations;
        s.patches_solved += c.stats.patches_solved;
        s.patches_reused += c.stats.patches_reused;
        s.seconds += c.stats.seconds;
        s.seconds_from_scratch = c.stats.seconds_from_scratch;
        s.seconds_per_evaluation = s.seconds / std::max(1, s.evaluations);
        const Distortion dist = c.improved ? distortion(c.layout, c.maps.U) : current;
        if (c.improved && dist.angle <= current.angle && dist.area <= current.area) {
          current = dist;
          out.layout = std::move(c.layout);
          maps = std::move(c.maps);
          corner_points = c.corner_points;
          energy = map_energy(out.layout, facets, maps.U);
          out.energy_final = energy.total(opt.alpha);
          ++out.corner_steps;
          out.energies.push_back(out.energy_final);
          change = std::max(change, opt.tolerance * 2);  // the domain is worth re-optimizing
        }
      }
      if (change <= opt.tolerance) break;
    }
    out.angle_before_smoothing = current.angle;
    out.area_before_smoothing = current.area;
    if (opt.smooth) out.smoothed = smooth_map(surface, frame, out.layout, domain, maps, current, out.initial.area);
  }

  out.domain_V = to_output(domain.V);
  out.U = to_output(maps.U);
  out.surface.F = out.layout.mesh.F;
  out.surface.V = frame.to_world(out.layout.mesh.V);
  out.surface.V.topRows(surface.V.rows()) = surface.V;  // the input vertices exactly as given
  out.flipped = flipped_triangles(out.layout, domain, maps.U);
  out.distortion = map_distortion(out.surface, out.U);
  out.degenerate = degenerate_images(out.surface.F, out.U);
  if (out.flipped) throw MeshingError("polycube map: " + std::to_string(out.flipped) + " flipped triangles");
  if (out.degenerate)
    throw MeshingError("polycube map: " + std::to_string(out.degenerate) +
                       " triangles are crushed to zero area on the polycube (harmonic crowding in a patch that is "
                       "too small for its part of the surface); a larger --corners budget may help");
  return out;
}

}  // namespace polyhex
