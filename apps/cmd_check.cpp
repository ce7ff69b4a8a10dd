#include <nlohmann/json.hpp>

#include <iostream>

#include "commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "io/surface_io.h"
#include "io/surface_validation.h"

namespace polyhex::app {

namespace {

nlohmann::json report_json(const std::string& path, const SurfaceReport& r) {
  nlohmann::json j;
  j["path"] = path;
  j["vertices"] = r.vertices;
  j["triangles"] = r.triangles;
  j["components"] = r.components;
  if (r.genus.size() == 1) j["genus"] = r.genus[0];
  else j["genus"] = r.genus;
  j["closed"] = r.closed;
  j["manifold"] = r.manifold;
  j["oriented"] = r.oriented;
  j["outward"] = r.outward;
  j["finite"] = r.finite;
  j["degenerate_triangles"] = r.degenerate_triangles;
  j["duplicate_triangles"] = r.duplicate_triangles;
  j["self_intersections"] = r.self_intersections;
  j["boundary_edges"] = r.boundary_edges;
  j["non_manifold_edges"] = r.non_manifold_edges;
  j["non_manifold_vertices"] = r.non_manifold_vertices;
  j["misoriented_edges"] = r.misoriented_edges;
  j["unreferenced_vertices"] = r.unreferenced_vertices;
  j["signed_volume"] = r.signed_volume;
  j["problems"] = r.problems;
  j["warnings"] = r.warnings;
  j["valid"] = r.valid();
  return j;
}

}  // namespace

Command add_check(CLI::App& app, const GlobalOptions& g) {
  auto* sub = app.add_subcommand("check", "validate and describe a closed triangle surface");
  struct Args {
    std::string path;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("SURFACE", args->path, "surface (.obj .off .stl .ply)")->required();
  sub->add_flag("--json", args->json, "one JSON object on stdout");
  sub->footer("Exit 0 when the surface is valid, 2 when not (the first problem on stderr).");
  return {sub, [args, &g] {
            Progress progress(g.quiet);
            TriMesh mesh;
            try {
              progress.stage("read");
              mesh = read_surface(args->path);
            } catch (const Error& e) {
              if (args->json) std::cout << nlohmann::json{{"path", args->path}, {"valid", false}, {"error", e.what()}} << "\n";
              throw;
            }
            progress.stage("validate");
            const SurfaceReport r = inspect_surface(mesh, args->path);
            progress.done();
            if (args->json) {
              std::cout << report_json(args->path, r).dump(2) << "\n";
            } else {
              std::cout << args->path << ": " << r.vertices << " vertices, " << r.triangles << " triangles, "
                        << r.components << (r.components == 1 ? " component" : " components") << ", genus";
              for (int gval : r.genus) std::cout << " " << gval;
              std::cout << "\n  closed " << (r.closed ? "yes" : "no") << ", manifold " << (r.manifold ? "yes" : "no")
                        << ", oriented " << (r.oriented ? "yes" : "no") << ", outward " << (r.outward ? "yes" : "no")
                        << "\n  degenerate " << r.degenerate_triangles << ", duplicate " << r.duplicate_triangles
                        << ", self-intersecting pairs " << r.self_intersections << "\n  "
                        << (r.valid() ? "valid" : "INVALID") << "\n";
            }
            for (const auto& w : r.warnings) Progress::warn(w);
            if (!r.valid()) {
              std::cerr << "polyhex: invalid input: " << r.problems.front() << "\n";
              return 2;
            }
            return 0;
          }};
}

}  // namespace polyhex::app
