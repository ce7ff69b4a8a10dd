#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/progress.h"
#include "io/mesh_io.h"
#include "polyhex/version.h"
#include "report.h"
#include "surface/polycube_map.h"

namespace polyhex::app {

namespace {

nlohmann::json distortion_json(const Distortion& d) {
  return {{"angle_distortion", d.angle}, {"area_distortion", d.area}};
}

void write_outputs(const std::string& dir, const PolycubeMap& m) {
  const auto& d = m.seed.domain;
  Field facet{"facet", Eigen::VectorXd::LinSpaced(d.Q.rows(), 0, static_cast<double>(d.Q.rows() - 1)), true};
  Field axis{"axis", d.axis.cast<double>(), true};
  write_vtp(dir + "/domain.vtp", m.domain_V, d.Q, {}, {facet, axis});
  Field polycube{"polycube", m.U, false};
  Field patch{"patch", m.layout.face_patch.cast<double>(), true};
  Field angle{"angle_distortion", m.distortion.per_triangle_angle, false};
  Field area{"area_distortion", m.distortion.per_triangle_area, false};
  write_vtp(dir + "/surface_map.vtp", m.surface.V, m.surface.F, {polycube}, {patch, angle, area});
}

}  // namespace

Command add_polycube(CLI::App& app, const GlobalOptions& g) {
  auto* sub = app.add_subcommand("polycube", "the surface stage: polycube domain under a corner budget and the surface map");
  struct Args {
    std::string path, dir;
    int corners = 60;
    double alpha = 1.0;
    bool no_optimize = false, no_align = false;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("SURFACE", args->path, "closed surface (.obj .off .stl .ply)")->required();
  sub->add_option("-o,--output", args->dir, "output directory (created if missing)")->required();
  sub->add_option("--corners", args->corners, "corner budget")->capture_default_str()->check(CLI::Range(8, 100000));
  sub->add_option("--alpha", args->alpha, "weight of the area term of the domain optimization")->capture_default_str();
  sub->add_flag("--no-optimize", args->no_optimize, "skip the optimization (Algorithm 1)");
  sub->add_flag("--no-align", args->no_align, "do not rotate to principal axes before voxelizing");
  sub->footer(
      "Writes DIR/domain.vtp, DIR/surface_map.vtp and DIR/report.json (CONTRACT.md).\n"
      "The optimization of the thesis's Algorithm 1 is not implemented yet: the final map is the initial one.");
  return {sub, [args, &g] {
            Progress progress(g.quiet);
            const ValidatedInput in = read_validated(args->path, progress);
            check_output_directory(args->dir);
            progress.stage("polycube map");
            PolycubeMapOptions opt;
            opt.corner_budget = args->corners;
            opt.align = !args->no_align;
            const PolycubeMap m = polycube_map(in.surface, in.report.genus[0], opt);
            progress.stage("write");
            ensure_directory(args->dir);
            write_outputs(args->dir, m);
            const auto& d = m.seed.domain;
            nlohmann::json report = {
                {"polyhex_version", kVersion},
                {"input", {{"path", args->path}, {"vertices", in.report.vertices}, {"triangles", in.report.triangles},
                           {"genus", in.report.genus[0]}}},
                {"polycube",
                 {{"corner_budget", args->corners}, {"corners", d.V.rows()}, {"facets", d.Q.rows()}, {"edges", d.E.rows()},
                  {"genus", d.genus}, {"voxel_cells", m.seed.cells}, {"corners_before_simplification", m.seed.corners_before},
                  {"planes_removed", m.seed.planes_removed}, {"volume_error", m.seed.volume_error},
                  {"aligned", opt.align}}},
                {"surface_map",
                 {{"initial", distortion_json(m.distortion)}, {"final", distortion_json(m.distortion)},
                  {"flipped_triangles", m.flipped}, {"degenerate_images", m.degenerate}, {"iterations", 0}, {"optimized", false}, {"alpha", args->alpha},
                  {"vertices", m.surface.V.rows()}, {"added_vertices", m.surface.V.rows() - in.report.vertices}}},
                {"timings_s", {{"polycube", m.seconds_domain}, {"layout", m.seconds_layout}, {"surface_map", m.seconds_map},
                               {"total", progress.total_seconds()}}},
                {"peak_rss_mb", peak_rss_mb()}};
            write_json(args->dir + "/report.json", report);
            progress.done();
            return 0;
          }};
}

}  // namespace polyhex::app
