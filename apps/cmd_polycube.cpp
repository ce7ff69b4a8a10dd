#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/progress.h"
#include "io/mesh_io.h"
#include "polyhex/version.h"
#include "report.h"
#include "surface/polycube_map.h"

namespace polyhex::app {

Command add_polycube(CLI::App& app, const GlobalOptions& g) {
  auto* sub = app.add_subcommand("polycube", "the surface stage: polycube domain under a corner budget and the surface map");
  struct Args {
    std::string path, dir, seed_grids;
    double seed_dilation = PolycubeMapOptions{}.seed_dilation;
    double protrusion_power = PolycubeMapOptions{}.staircase_distance_power;
    int corners = 60;
    double alpha = 1.0, optimize_seconds = PolycubeMapOptions{}.max_seconds;
    int optimize_rounds = PolycubeMapOptions{}.max_iterations;
    bool no_optimize = false, no_align = false;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("SURFACE", args->path, "closed surface (.obj .off .stl .ply)")->required();
  sub->add_option("-o,--output", args->dir, "output directory (created if missing)")->required();
  sub->add_option("--corners", args->corners, "corner budget")->capture_default_str()->check(CLI::Range(8, 100000));
  sub->add_option("--alpha", args->alpha, "weight of the area term of the domain optimization")->capture_default_str();
  sub->add_option("--optimize-rounds", args->optimize_rounds, "rounds of domain and corner optimization at most")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--optimize-seconds", args->optimize_seconds,
                  "safety cap on the corner optimization's time (rounds and evaluations decide otherwise)")
      ->capture_default_str();
  sub->add_flag("--no-optimize", args->no_optimize, "skip the optimization (Algorithm 1)");
  sub->add_flag("--no-align", args->no_align, "do not rotate to principal axes before voxelizing");
  add_seed_grids_option(sub, args->seed_grids);
  add_seed_dilation_option(sub, args->seed_dilation);
  add_protrusion_power_option(sub, args->protrusion_power);
  sub->footer(
      "Writes DIR/domain.vtp, DIR/surface_map.vtp and DIR/report.json (CONTRACT.md).");
  return {sub, [args, &g] {
            Progress progress(g.quiet);
            const ValidatedInput in = read_validated(args->path, progress);
            check_output_directory(args->dir);
            progress.stage("polycube map");
            PolycubeMapOptions opt =
                surface_stage_options(args->corners, args->no_align, args->no_optimize, args->alpha, args->optimize_rounds);
            opt.max_seconds = args->optimize_seconds;
            if (!args->seed_grids.empty()) {
              opt.seed_starts = parse_seed_grids(args->seed_grids);
              opt.simplified_seed_starts.clear();
            }
            opt.seed_dilation = args->seed_dilation;
            opt.staircase_distance_power = args->protrusion_power;
            const PolycubeMap m = polycube_map(in.surface, in.report.genus[0], opt);
            progress.stage("write");
            ensure_directory(args->dir);
            write_surface_stage(args->dir, m);
            nlohmann::json report = {
                {"polyhex_version", kVersion},
                {"input", input_json(args->path, in)},
                {"polycube", polycube_json(m, args->corners)},
                {"surface_map", surface_map_json(m, in.report.vertices)},
                {"timings_s", {{"polycube", m.seconds_domain}, {"layout", m.seconds_layout}, {"surface_map", m.seconds_map},
                               {"domain_optimization", m.seconds_domain_optimization},
                               {"map_optimization", m.seconds_corner_optimization},
                               {"total", progress.total_seconds()}}},
                {"peak_rss_mb", peak_rss_mb()}};
            report["polycube"]["aligned"] = opt.align;
            report["surface_map"]["alpha"] = args->alpha;
            write_json(args->dir + "/report.json", report);
            progress.done();
            return 0;
          }};
}

}  // namespace polyhex::app
