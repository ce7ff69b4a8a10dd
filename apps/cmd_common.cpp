// polyhex common: one polycube domain for several surfaces of equal genus, their maps onto it,
// the inter-surface maps between them and a morph (surface/common_polycube.h).
#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "io/mesh_io.h"
#include "polyhex/version.h"
#include "report.h"
#include "hexmesh/hex_pipeline.h"
#include "surface/common_polycube.h"

namespace polyhex::app {
namespace {

nlohmann::json distortion_json(const Distortion& d) {
  return {{"angle_distortion", d.angle}, {"area_distortion", d.area}};
}

}  // namespace

Command add_common(CLI::App& app, const GlobalOptions& g) {
  auto* sub = app.add_subcommand(
      "common", "one polycube domain for several surfaces of equal genus, their maps onto it, inter-surface maps, morph");
  struct Args {
    std::vector<std::string> paths;
    std::string dir;
    int corners = 60, morph = 0, cells = 0;
    int optimize_rounds = PolycubeMapOptions{}.max_iterations;
    double alpha = 1.0;
    bool no_optimize = false, no_align = false;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("SURFACES", args->paths, "closed surfaces (.obj .off .stl .ply), two or more; the first one's polycube")
      ->required()
      ->expected(2, 1000);
  sub->add_option("-o,--output", args->dir, "output directory (created if missing)")->required();
  sub->add_option("--corners", args->corners, "corner budget of the first surface's polycube")
      ->capture_default_str()
      ->check(CLI::Range(8, 100000));
  sub->add_option("--morph", args->morph, "also write K+1 steps of the morph from each surface to the next (.pvd series)")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--hex", args->cells,
                  "also mesh every solid with about N hexes, all of one connectivity: each surface's volume map onto the "
                  "common polycube, quantized alike (cells of one size), pulled back, padded and smoothed")
      ->check(CLI::Range(1, 50000000));
  sub->add_option("--alpha", args->alpha, "weight of the area term of the optimization")->capture_default_str();
  sub->add_option("--optimize-rounds", args->optimize_rounds, "rounds of domain and corner optimization at most")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-optimize", args->no_optimize, "keep the first maps (no joint optimization)");
  sub->add_flag("--no-align", args->no_align, "do not rotate to principal axes before voxelizing");
  sub->footer(
      "Writes DIR/domain.vtp (the common polycube), DIR/surface_map_K.vtp for each surface K = 1, 2, ... (point data "
      "polycube: its image on the common domain), DIR/map_I_J.vtp for each ordered pair (surface I's vertices placed "
      "on surface J, point data source: where they are on I), with --morph DIR/morph_I_J.pvd for each surface and the "
      "next (in surface I's place and size), with --hex N DIR/hex_K.vtu (cell data scaled_jacobian), and "
      "DIR/report.json. The surfaces should be alike in shape: each is placed onto the first by its "
      "bounding box and principal axes.");
  return {sub, [args, &g] {
            Progress progress(g.quiet);
            std::vector<ValidatedInput> in;
            for (const std::string& path : args->paths) in.push_back(read_validated(path, progress));
            for (size_t i = 1; i < in.size(); ++i)
              if (in[i].report.genus[0] != in[0].report.genus[0])
                throw InvalidInput(args->paths[i] + ": genus " + std::to_string(in[i].report.genus[0]) + ", but " +
                                   args->paths[0] + " has genus " + std::to_string(in[0].report.genus[0]) +
                                   ": a common polycube needs surfaces of one genus");
            check_output_directory(args->dir);
            progress.stage("common polycube");
            PolycubeMapOptions opt =
                surface_stage_options(args->corners, args->no_align, args->no_optimize, args->alpha, args->optimize_rounds);
            std::vector<TriMesh> surfaces;
            for (const ValidatedInput& v : in) surfaces.push_back(v.surface);
            CommonPolycube c = common_polycube(surfaces, in[0].report.genus[0], opt);
            const size_t n = c.maps.size();
            // One hex connectivity for all: the grid depends on the common domain and the cell
            // size alone, so no density of one map and no regrid of one mesh. Where a volume map
            // fails on the polycube without twisted corners, the one with them is tried, as `hex`
            // does (the two bunnies: 1,186 of 110,473 image tets of bunny.obj's stayed inverted).
            std::vector<HexPipelineResult> hexes;
            bool twisted = false;
            if (args->cells > 0) {
              HexPipelineOptions hopt;
              hopt.cells = args->cells;
              hopt.adaptive_grid = false;
              hopt.regrid_cells.clear();
              auto mesh_all = [&] {
                hexes.clear();
                for (size_t i = 0; i < n; ++i) {
                  progress.stage("hex mesh " + std::to_string(i + 1));
                  hexes.push_back(hex_pipeline_on_map(surfaces[i], surface_map_of(c, static_cast<int>(i)), hopt));
                }
              };
              try {
                mesh_all();
              } catch (const MeshingError& untwisted) {
                opt.untwist = false;
                progress.stage("common polycube with its twisted corners");
                CommonPolycube with_twists = common_polycube(surfaces, in[0].report.genus[0], opt);
                if (with_twists.first.seed.voxels == c.first.seed.voxels) throw;  // no twisted corner was removed
                c = std::move(with_twists);
                twisted = true;
                try {
                  mesh_all();
                } catch (const MeshingError& e) {
                  throw MeshingError(std::string(untwisted.what()) + "; with the polycube's twisted corners kept: " + e.what());
                }
              }
            }
            progress.stage("inter-surface maps");
            std::vector<std::vector<Eigen::MatrixX3d>> to(n, std::vector<Eigen::MatrixX3d>(n));
            for (size_t i = 0; i < n; ++i)
              for (size_t j = 0; j < n; ++j)
                if (i != j) to[i][j] = inter_surface_map(c, static_cast<int>(i), static_cast<int>(j));
            progress.stage("write");
            ensure_directory(args->dir);
            const auto& d = c.domain;
            write_vtp(args->dir + "/domain.vtp", c.domain_V, d.Q, {},
                      {{"facet", Eigen::VectorXd::LinSpaced(d.Q.rows(), 0, static_cast<double>(d.Q.rows() - 1)), true},
                       {"axis", d.axis.cast<double>(), true}});
            nlohmann::json surfaces_json = nlohmann::json::array();
            for (size_t i = 0; i < n; ++i) {
              const CommonSurfaceMap& m = c.maps[i];
              const std::string k = std::to_string(i + 1);
              write_vtp(args->dir + "/surface_map_" + k + ".vtp", m.surface.V, m.surface.F, {{"polycube", m.U, false}},
                        {{"patch", m.layout.face_patch.cast<double>(), true},
                         {"angle_distortion", m.distortion.per_triangle_angle, false},
                         {"area_distortion", m.distortion.per_triangle_area, false}});
              for (size_t j = 0; j < n; ++j)
                if (j != i)
                  write_vtp(args->dir + "/map_" + k + "_" + std::to_string(j + 1) + ".vtp", to[i][j], m.surface.F,
                            {{"source", m.surface.V, false}});
              if (args->morph > 0 && i + 1 < n) {
                // In surface I's place and size: the next surface carried there by the two
                // normalized frames (a blend of the raw positions is all the larger one).
                const Eigen::MatrixX3d there = m.frame.to_world(c.maps[i + 1].frame.to_local(to[i][i + 1]));
                const std::string stem = args->dir + "/morph_" + k + "_" + std::to_string(i + 2);
                write_morph_series(stem + ".pvd", stem + "_", ".vtp", args->morph, [&](const std::string& path, double t) {
                  write_vtp(path, (1 - t) * m.surface.V + t * there, m.surface.F);
                });
              }
              surfaces_json.push_back({{"path", args->paths[i]},
                                       {"vertices", in[i].report.vertices},
                                       {"triangles", in[i].report.triangles},
                                       {"genus", in[i].report.genus[0]},
                                       {"alignment_distance", m.alignment_distance},
                                       {"layout_vertices", m.surface.V.rows()},
                                       {"initial", distortion_json(m.initial)},
                                       {"final", distortion_json(m.distortion)},
                                       {"energy", {{"initial", m.energy_initial}, {"final", m.energy_final}}},
                                       {"corner_steps", m.corner_steps},
                                       {"flipped_triangles", m.flipped},
                                       {"degenerate_images", m.degenerate}});
            }
            nlohmann::json hex_json = nullptr;
            if (!hexes.empty()) {
              nlohmann::json meshes = nlohmann::json::array();
              bool same = true;
              for (size_t i = 0; i < hexes.size(); ++i) {
                const HexPipelineResult& h = hexes[i];
                same = same && h.hexes.hex.H == hexes[0].hexes.hex.H;
                VolumeMesh mesh = volume_mesh(h.hexes.hex);
                mesh.cell_data.push_back({"scaled_jacobian", h.scaled_jacobian, false});
                write_volume_mesh(args->dir + "/hex_" + std::to_string(i + 1) + ".vtu", mesh);
                meshes.push_back({{"cells", h.quality.cells},
                                  {"min_scaled_jacobian", h.quality.min},
                                  {"mean_scaled_jacobian", h.quality.mean},
                                  {"inverted", h.quality.inverted},
                                  {"hausdorff_relative", h.hausdorff_relative},
                                  {"volume_map_inverted_tets", h.volume.inverted_after}});
                if (h.quality.inverted > 0)
                  progress.warn("hex_" + std::to_string(i + 1) + ".vtu: " + std::to_string(h.quality.inverted) +
                                " hexes stay inverted (no other grid is tried: it would change the connectivity)");
              }
              hex_json = {{"cells_requested", args->cells}, {"same_connectivity", same}, {"meshes", meshes}};
            }
            nlohmann::json report = {
                {"polyhex_version", kVersion},
                {"polycube",
                 {{"corner_budget", args->corners}, {"corners", d.V.rows()}, {"facets", d.Q.rows()}, {"genus", d.genus},
                  {"voxel_cells", c.first.seed.cells}, {"untwisted", !twisted}}},
                {"surfaces", surfaces_json},
                {"optimization",
                 {{"optimized", c.optimized},
                  {"iterations", c.iterations},
                  {"domain_steps", c.domain_steps},
                  {"corner_steps", c.corner_steps},
                  {"energy", {{"initial", c.energy_initial}, {"final", c.energy_final}}},
                  {"alpha", args->alpha}}},
                {"hex", hex_json},
                {"timings_s",
                 {{"first_surface_stage", c.seconds_first},
                  {"maps", c.seconds_maps},
                  {"domain_optimization", c.seconds_domain_optimization},
                  {"corner_optimization", c.seconds_corner_optimization},
                  {"total", progress.total_seconds()}}},
                {"peak_rss_mb", peak_rss_mb()}};
            write_json(args->dir + "/report.json", report);
            progress.done();
            return 0;
          }};
}

}  // namespace polyhex::app
