#include <iostream>

#include "commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "examples/example_solids.h"
#include "io/surface_io.h"
#include "io/surface_validation.h"

namespace polyhex::app {

Command add_example(CLI::App& app, const GlobalOptions& g) {
  std::string names;
  for (const auto& e : example_solids()) names += "\n  " + e.name + " (genus " + std::to_string(e.genus) + "): " + e.description;
  auto* sub = app.add_subcommand("example", "write a bundled example solid (generated, closed) as a surface");
  struct Args {
    std::string name, out;
    int resolution = 64;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("NAME", args->name, "example name")->required();
  sub->add_option("-o,--output", args->out, "surface file (.obj .off .stl .ply .vtp)")->required();
  sub->add_option("--resolution", args->resolution, "voxels along the longest side")->capture_default_str();
  sub->footer("Examples:" + names);
  return {sub, [args, &g] {
            Progress progress(g.quiet);
            progress.stage("generate " + args->name);
            const TriMesh mesh = make_example(args->name, {args->resolution});
            progress.stage("validate");
            const TriMesh valid = validated_surface(mesh, args->name);
            progress.stage("write");
            write_surface(args->out, valid);
            progress.done();
            if (!g.quiet)
              std::cerr << "polyhex: wrote " << args->out << " (" << valid.V.rows() << " vertices, " << valid.F.rows()
                        << " triangles)\n";
            return 0;
          }};
}

}  // namespace polyhex::app
