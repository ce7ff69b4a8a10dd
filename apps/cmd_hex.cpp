#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "hexmesh/hex_pipeline.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "polyhex/version.h"
#include "report.h"

namespace polyhex::app {

namespace {

// The volume map's tets with their images (point data `polycube`), regions and which image tets
// are inverted (cell data `inverted`, 1 where the image has volume <= 0).
void write_tets(const std::string& path, const VolumeMap& v) {
  VolumeMesh tets = volume_mesh(v.tets);
  tets.point_data.push_back({"polycube", v.image, false});
  tets.cell_data.push_back({"region", v.region.cast<double>(), true});
  const Eigen::VectorXd inverted = (image_volumes(v.tets, v.image).array() <= 0).cast<double>();
  tets.cell_data.push_back({"inverted", inverted, true});
  write_volume_mesh(path, tets);
}

void write_keep(const std::string& dir, const HexPipelineResult& r, const TriMesh& surface) {
  write_surface_stage(dir, r.surface);
  // Where the hex boundary leaves the input surface, over the bounding-box diagonal.
  write_vtp(dir + "/surface_distance.vtp", surface.V, surface.F,
            {{"distance_to_hex_relative", r.fidelity.surface_distance / bounding_box_diagonal(surface.V), false}}, {});
  write_tets(dir + "/tets.vtu", r.volume);
  // The integer grid on the quantized polycube, with where each of its vertices ended in the solid.
  VolumeMesh grid = volume_mesh(r.hexes.grid);
  grid.point_data.push_back({"solid", r.hexes.hex.V.topRows(r.hexes.grid.V.rows()), false});
  write_volume_mesh(dir + "/grid.vtu", grid);
}

// "3.2%" (one decimal).
std::string percent(double fraction) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << 100 * fraction << "%";
  return out.str();
}

nlohmann::json quad_untangling_json(const QuadUntangling& u) {
  return {{"folded_corners_before", u.folded_before}, {"folded_corners_after", u.folded_after}, {"moved", u.moved},
          {"uncovered_surface_vertices", u.uncovered}, {"held_for_coverage", u.held}};
}

// The pipeline's defaults, for the options' (one object: a temporary in Args drew GCC 12's
// -Wmaybe-uninitialized from inside std::vector).
const HexPipelineOptions kDefaults;

// Per axis the least and largest density of the grid quantized with (1 and 1 with --uniform-grid,
// or where the adaptive grid fell back).
nlohmann::json adaptive_grid_json(const HexPipelineOptions& opt, const HexPipelineResult& r) {
  nlohmann::json least = nlohmann::json::array(), largest = nlohmann::json::array();
  for (const AxisDensity& d : r.grid_density) {
    least.push_back(d.bins.empty() ? 1.0 : *std::min_element(d.bins.begin(), d.bins.end()));
    largest.push_back(d.bins.empty() ? 1.0 : *std::max_element(d.bins.begin(), d.bins.end()));
  }
  return {{"enabled", opt.adaptive_grid},
          {"least_density", least},
          {"largest_density", largest},
          {"fell_back_to_uniform", !r.adaptive_grid_fallback.empty()},
          {"fallback_reason", r.adaptive_grid_fallback}};
}

nlohmann::json regrid_json(const std::vector<RegridRun>& runs) {
  nlohmann::json out = nlohmann::json::array();
  for (const RegridRun& g : runs) {
    nlohmann::json run = {{"cells_factor", g.cells_factor}, {"seconds", g.seconds}};
    if (g.failure.empty()) {
      run["hexes"] = g.hexes;
      run["inverted"] = g.inverted;
      run["min_scaled_jacobian"] = g.min_scaled_jacobian;
      run["mean_scaled_jacobian"] = g.mean_scaled_jacobian;
    } else {
      run["failure"] = g.failure;
    }
    out.push_back(run);
  }
  return out;
}

}  // namespace

Command add_hex(CLI::App& app, const GlobalOptions& g) {
  auto* sub = app.add_subcommand("hex", "the whole pipeline: polycube map, tetrahedralization, volumetric map, hex mesh");
  struct Args {
    std::string path, out, keep, report, quads, seed_grids;
    double seed_dilation = PolycubeMapOptions{}.seed_dilation;
    double protrusion_power = PolycubeMapOptions{}.staircase_distance_power;
    int corners = 60, cells = 20000;
    double size = -1;
    double untangle_seconds = UntangleOptions{}.max_seconds;
    double alpha = 1.0;
    int optimize_rounds = kDefaults.optimize_rounds;
    bool no_align = false, no_padding = false, cube_targets = false, no_sliding = false, strict_corners = false,
         strict_inverted = false, no_regrid = false, uniform_grid = false, adaptive_grid = false;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("SURFACE", args->path, "closed surface (.obj .off .stl .ply)")->required();
  sub->add_option("-o,--output", args->out, "hex mesh (.vtu .vtk .mesh .msh .inp)")->required();
  sub->add_option("--corners", args->corners, "corner budget of the polycube")->capture_default_str()->check(CLI::Range(8, 100000));
  auto* cells = sub->add_option("--cells", args->cells, "about this many hexes")->capture_default_str()->check(CLI::Range(1, 50000000));
  sub->add_option("--size", args->size, "hex edge length, in input units")->excludes(cells)->check(CLI::PositiveNumber);
  sub->add_option("--keep", args->keep, "also write domain.vtp, surface_map.vtp, tets.vtu, grid.vtu, surface_distance.vtp and report.json here");
  sub->add_option("--report", args->report, "write the report (JSON) here");
  sub->add_option("--surface-quads", args->quads, "write the boundary quads of the hex mesh (.vtp)");
  sub->add_flag("--strict-corners", args->strict_corners,
                "exit 3 when no polycube fits the corner budget (default: take the one with the fewest corners found)");
  sub->add_flag("--strict-inverted", args->strict_inverted,
                "exit 3, writing nothing, when hexes stay inverted (default: write them, with a warning naming the worst)");
  sub->add_flag("--no-regrid", args->no_regrid,
                "where hexes stay inverted, do not mesh again at 0.95 and 1.05 times the cell count (default: do, and keep "
                "the mesh with the fewest inverted hexes)");
  auto* uniform = sub->add_flag("--uniform-grid", args->uniform_grid,
                                "cells of one size along each polycube axis (default: more where the map compresses the "
                                "solid, its ears and horns, about as many in all; bench/hex.md has both)");
  sub->add_flag("--adaptive-grid", args->adaptive_grid, "the default grid (it had to be asked for before; kept for the scripts that do)")
      ->excludes(uniform);
  sub->add_flag("--no-align", args->no_align, "do not rotate to principal axes before voxelizing");
  add_seed_grids_option(sub, args->seed_grids);
  add_seed_dilation_option(sub, args->seed_dilation);
  add_protrusion_power_option(sub, args->protrusion_power);
  sub->add_option("--alpha", args->alpha, "weight of the area term of the surface map's optimization")->capture_default_str();
  sub->add_option("--optimize-rounds", args->optimize_rounds,
                  "rounds of Algorithm 1 on the surface map (0: the initial map; see bench/hex.md)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-padding", args->no_padding, "no padding layer along the boundary");
  sub->add_flag("--cube-targets", args->cube_targets,
                "hexes aim at cubes of their mean edge in the optimization (default: boxes of their own sides, with cubes "
                "tried where hexes stay inverted)");
  sub->add_flag("--no-sliding", args->no_sliding, "boundary vertices stay where the map put them (no sliding on the surface)");
  sub->add_option("--untangle-seconds", args->untangle_seconds, "safety cap on each untangling (volume map and hexes); past it the iterate with the fewest inverted elements is kept, and the volume map exits 3 if too many stay inverted")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  return {sub, [args, &g] {
            Progress progress(g.quiet);
            check_output_path(args->out);
            if (!args->keep.empty()) check_output_directory(args->keep);
            const ValidatedInput in = read_validated(args->path, progress);
            progress.stage("pipeline");
            HexPipelineOptions opt;
            opt.corner_budget = args->corners;
            opt.strict_budget = args->strict_corners;
            opt.cells = args->cells;
            opt.size = args->size;
            opt.align = !args->no_align;
            if (!args->seed_grids.empty()) {
              opt.seed_starts = parse_seed_grids(args->seed_grids);
              opt.simplified_seed_starts.clear();
            }
            opt.seed_dilation = args->seed_dilation;
            opt.staircase_distance_power = args->protrusion_power;
            opt.padding = !args->no_padding;
            if (args->cube_targets) opt.target = HexTarget::Cube;
            if (args->no_sliding) opt.sliding.rounds = 0;
            if (args->no_regrid) opt.regrid_cells.clear();
            opt.adaptive_grid = !args->uniform_grid;
            opt.alpha = args->alpha;
            opt.optimize_rounds = args->optimize_rounds;
            opt.volume.untangle.max_seconds = args->untangle_seconds;
            // With --keep, each surface map is written as soon as it is chosen, and a volume map
            // that fails with it: a run that fails in a later stage (or on a tangled map) leaves
            // them to see in ParaView.
            bool kept = false, kept_tets = false;
            // The report of the last surface map tried, which DIR/report.json keeps if a later
            // stage fails (the whole run's report replaces it otherwise).
            nlohmann::json kept_report;
            if (!args->keep.empty()) {
              opt.on_surface_map = [&](const PolycubeMap& m) {
                ensure_directory(args->keep);
                write_surface_stage(args->keep, m);
                std::filesystem::remove(args->keep + "/tets.vtu");  // another surface map's
                kept = true;
                kept_tets = false;
                kept_report = {{"polyhex_version", kVersion},
                               {"input", input_json(args->path, in)},
                               {"polycube", polycube_json(m, args->corners)},
                               {"surface_map", surface_map_json(m, in.report.vertices)}};
              };
              opt.volume.on_failure = [&](const VolumeMap& v) {
                write_tets(args->keep + "/tets.vtu", v);
                kept_tets = true;
              };
            }
            HexPipelineResult r;
            try {
              r = hex_pipeline(in.surface, in.report.genus[0], opt);
            } catch (const MeshingError& e) {
              if (!kept) throw;
              kept_report["error"] = e.what();
              write_json(args->keep + "/report.json", kept_report);
              throw MeshingError(std::string(e.what()) + " (" + args->keep + " has the last surface map tried: domain.vtp, " +
                                 (kept_tets ? "surface_map.vtp and its volume map, tets.vtu with cell data inverted"
                                            : "surface_map.vtp") +
                                 ", and report.json with its polycube and the error)");
            }
            if (r.surface.seed.domain.V.rows() > args->corners)
              progress.warn("no polycube within " + std::to_string(args->corners) + " corners; the one with the fewest (" +
                            std::to_string(r.surface.seed.domain.V.rows()) + ") is used (--strict-corners to fail instead)");
            if (!r.adaptive_grid_fallback.empty())
              progress.warn("the adaptive grid: " + r.adaptive_grid_fallback + "; the uniform grid is used instead");
            if (r.volume.inverted_after > 0)
              progress.warn(std::to_string(r.volume.inverted_after) + " of " + std::to_string(r.volume.tets.T.rows()) +
                            " image tets of the volume map stay inverted (see the hex quality report)");
            const double farthest = r.fidelity.surface_distance.maxCoeff() / bounding_box_diagonal(in.surface.V);
            if (farthest > 2 * opt.fidelity_tolerance) {
              const Eigen::Vector3d& p = r.fidelity.farthest;
              std::ostringstream where;
              where << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
              progress.warn("the surface is up to " + percent(farthest) + " of its diagonal away from the hex boundary, at " +
                            where.str() + "; " + percent(r.fidelity.far_area_fraction) +
                            " of the surface area is farther than " + percent(opt.fidelity_tolerance) +
                            ": thin parts that have no part of the polycube of their own get few hexes, whose flat "
                            "boundary cuts them off (--keep DIR writes surface_distance.vtp to see where)");
            }
            const WorstHex worst = worst_hex(r.hexes.hex, r.scaled_jacobian);
            if (r.quality.inverted > 0) {
              std::ostringstream what;
              what << r.quality.inverted << " of " << r.quality.cells
                   << " hexes stay inverted (scaled Jacobian <= 0); the worst, hex " << worst.index << " at ("
                   << worst.centre.x() << ", " << worst.centre.y() << ", " << worst.centre.z() << "), has "
                   << worst.scaled_jacobian;
              if (r.regrid_runs.size() > 1) {
                what << " (the fewest of " << r.regrid_runs.size() << " grids tried, at";
                for (size_t i = 0; i < r.regrid_runs.size(); ++i) what << (i ? ", " : " ") << r.regrid_runs[i].cells_factor;
                what << " times the cells: this one at " << r.cells_factor << ")";
              }
              if (args->strict_inverted) throw MeshingError("hex optimization: " + what.str());
              progress.warn(what.str() + ": FEM solvers reject inverted elements (cell data scaled_jacobian shows "
                            "them; --strict-inverted exits 3 instead of writing them)");
            }
            progress.stage("write");
            VolumeMesh hex = volume_mesh(r.hexes.hex);
            hex.cell_data.push_back({"scaled_jacobian", r.scaled_jacobian, false});
            write_volume_mesh(args->out, hex);
            if (!args->quads.empty()) write_vtp(args->quads, r.hexes.hex.V, hex_boundary(r.hexes.hex.H));
            const auto cube_hexes = r.targets.all == HexTarget::Cube
                                        ? r.quality.cells
                                        : std::count(r.targets.cube.begin(), r.targets.cube.end(), 1);
            nlohmann::json report = {
                {"polyhex_version", kVersion},
                {"input", input_json(args->path, in)},
                {"polycube", polycube_json(r.surface, args->corners)},
                {"surface_map", surface_map_json(r.surface, in.report.vertices)},
                {"volume_map", volume_map_json(r.volume)},
                {"hex",
                 {{"cells", r.quality.cells}, {"vertices", r.hexes.hex.V.rows()}, {"min_scaled_jacobian", r.quality.min},
                  {"mean_scaled_jacobian", r.quality.mean}, {"inverted", r.quality.inverted},
                  {"worst_hex", worst_hex_json(worst)},
                  {"hausdorff_relative", r.hausdorff_relative},
                  {"far_surface_fraction", r.fidelity.far_area_fraction},
                  {"far_surface_tolerance_relative", opt.fidelity_tolerance},
                  {"farthest_surface_point", {r.fidelity.farthest.x(), r.fidelity.farthest.y(), r.fidelity.farthest.z()}},
                  {"padding", opt.padding},
                  {"targets", r.targets.all == HexTarget::Cube ? "cube" : cube_hexes > 0 ? "mixed" : "box"},
                  {"cube_target_hexes", cube_hexes}, {"cube_targets_tried", r.cube_fallback_runs > 0},
                  {"cube_fallback_runs", r.cube_fallback_runs},
                  {"min_scaled_jacobian_extracted", r.min_scaled_jacobian_extracted},
                  {"inverted_corners_before_untangling", r.untangling.inverted_before},
                  {"inverted_corners_after_untangling", r.untangling.inverted_after},
                  {"quad_smoothing",
                   {{"moved", r.quad_smoothing.moved}, {"held_at_creases", r.quad_smoothing.held},
                    {"uncovered_surface_vertices", r.quad_smoothing.uncovered},
                    {"put_back_for_coverage", r.quad_smoothing.put_back},
                    {"put_back_near_inverted", r.put_back_near_inverted}}},
                  {"quad_untangling",
                   {{"map", quad_untangling_json(r.map_quad_untangling)},
                    {"smoothed", quad_untangling_json(r.smoothed_quad_untangling)},
                    {"last",
                     {{"inverted_hexes_before", r.last_unfolding_inverted[0]},
                      {"inverted_hexes_after", r.last_unfolding_inverted[1]},
                      {"rounds_kept", r.last_unfoldings_kept},
                      {"moved", r.last_unfolding_moved}}},
                    {"folded_corners_at_end", r.folded_quad_corners}}},
                  {"smoothing_moves", r.smoothing_moves},
                  {"released_surface_vertices", r.released_vertices},
                  {"sliding", {{"rounds", opt.sliding.rounds}, {"reverted_vertices", r.sliding.reverted}, {"undone", r.sliding.undone}}},
                  {"polish", {{"iterations", opt.polish_iterations}, {"put_back_vertices", r.polish_put_back}}},
                  {"worst_hexes",
                   {{"below", opt.worst_hexes.below}, {"moves", r.worst_hexes.moves},
                    {"hexes_below_before", r.worst_hexes.below_before}, {"hexes_below_after", r.worst_hexes.below_after},
                    {"min_scaled_jacobian_before", r.worst_hexes.min_before}}},
                  {"max_min_unfolding",
                   {{"moves", r.max_min_unfolding.moves}, {"inverted_before", r.max_min_unfolding.inverted_before},
                    {"inverted_after", r.max_min_unfolding.inverted_after}, {"from_start", r.max_min_unfolded_from_start}}},
                  {"regrid", {{"cells_factor", r.cells_factor}, {"runs", regrid_json(r.regrid_runs)}}},
                  {"adaptive_grid", adaptive_grid_json(opt, r)}}},
                {"timings_s",
                 {{"polycube", r.surface.seconds_domain + r.surface.seconds_layout + r.surface.seconds_map},
                  {"domain_optimization", r.surface.seconds_domain_optimization},
                  {"map_optimization", r.surface.seconds_corner_optimization},
                  {"tetrahedralize", r.volume.seconds_tetrahedralize},
                  {"volume_map", r.volume.seconds_factorize_and_solve + r.volume.seconds_untangle + r.volume.seconds_refine},
                  {"hex_extraction", r.seconds_quantize + r.seconds_extract},
                  {"hex_optimization", r.seconds_optimize},
                  {"hex_quad_smoothing", r.seconds_quad_smoothing},
                  {"hex_quad_untangling", r.seconds_quad_untangling},
                  {"hex_untangling", r.seconds_untangle_hexes},
                  {"hex_sliding", r.seconds_sliding},
                  {"hex_polish", r.seconds_polish},
                  {"hex_worst_hexes", r.seconds_worst_hexes},
                  {"hex_max_min_unfolding", r.seconds_max_min_unfolding},
                  {"hex_stage", r.seconds_hex_stage},
                  {"total", progress.total_seconds()}}},
                {"peak_rss_mb", peak_rss_mb()}};
            report["volume_map"]["inverted_after_quantization"] = r.inverted_after_quantization;
            if (!args->report.empty()) write_json(args->report, report);
            if (!args->keep.empty()) {
              ensure_directory(args->keep);
              write_keep(args->keep, r, in.surface);
              write_json(args->keep + "/report.json", report);
            }
            progress.done();
            return 0;
          }};
}

}  // namespace polyhex::app
