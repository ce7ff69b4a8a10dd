#include "commands.h"
#include "core/progress.h"
#include "io/mesh_io.h"

namespace polyhex::app {

Command add_convert(CLI::App& app, const GlobalOptions& g) {
  auto* sub = app.add_subcommand("convert", "a tet or hex mesh from one format to another, by extension");
  struct Args {
    std::string in, out;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("IN", args->in, "input mesh (.vtu .vtk .mesh .msh)")->required();
  sub->add_option("OUT", args->out, "output mesh (.vtu .vtk .mesh .msh .inp)")->required();
  return {sub, [args, &g] {
            Progress progress(g.quiet);
            progress.stage("read");
            const VolumeMesh m = read_volume_mesh(args->in);
            progress.stage("write");
            write_volume_mesh(args->out, m);
            progress.done();
            return 0;
          }};
}

}  // namespace polyhex::app
