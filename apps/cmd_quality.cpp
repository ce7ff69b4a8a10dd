#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>

#include "commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "hexmesh/hex_quality.h"
#include "io/mesh_io.h"
#include "report.h"

namespace polyhex::app {

Command add_quality(CLI::App& app, const GlobalOptions& g) {
  auto* sub = app.add_subcommand("quality", "scaled Jacobian report of a hex mesh (verdict's definition, 9 samples)");
  struct Args {
    std::string path;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("MESH", args->path, "hex mesh (.vtu .vtk .mesh .msh)")->required();
  sub->add_flag("--json", args->json, "one JSON object on stdout");
  return {sub, [args, &g] {
            Progress progress(g.quiet);
            progress.stage("read");
            VolumeMesh m = read_volume_mesh(args->path);
            if (m.H.rows() == 0)
              throw InvalidInput(args->path + ": contains no hexahedra (" + std::to_string(m.T.rows()) + " tetrahedra)");
            progress.stage("quality");
            const HexMesh hexes{m.V, m.H};
            const Eigen::VectorXd sj = scaled_jacobians(hexes);
            const QualityReport q = quality_report(sj);
            const WorstHex worst = worst_hex(hexes, sj);
            progress.done();
            if (args->json) {
              nlohmann::json j = {{"path", args->path},
                                  {"cells", q.cells},
                                  {"min_scaled_jacobian", q.min},
                                  {"mean_scaled_jacobian", q.mean},
                                  {"max_scaled_jacobian", q.max},
                                  {"stdev_scaled_jacobian", q.stdev},
                                  {"inverted", q.inverted},
                                  {"histogram", q.histogram},
                                  {"worst_hex", worst_hex_json(worst)}};
              if (m.T.rows()) j["ignored_tetrahedra"] = m.T.rows();
              std::cout << j.dump(2) << "\n";
            } else {
              std::printf("%s: %d hexes\n  scaled Jacobian min %.6f  mean %.6f  max %.6f  stdev %.6f\n  inverted %d\n",
                          args->path.c_str(), q.cells, q.min, q.mean, q.max, q.stdev, q.inverted);
              std::printf("  worst hex %ld at (%g, %g, %g)\n", static_cast<long>(worst.index), worst.centre.x(),
                          worst.centre.y(), worst.centre.z());
              for (int b = 0; b < 10; ++b)
                std::printf("  [%5.2f, %5.2f%c %d\n", -1.0 + 0.2 * b, -0.8 + 0.2 * b, b == 9 ? ']' : ')', q.histogram[b]);
            }
            return 0;
          }};
}

}  // namespace polyhex::app
