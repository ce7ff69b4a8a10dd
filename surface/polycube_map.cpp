#include "polycube_map.h"

#include <chrono>

#include "core/error.h"
#include "core/progress.h"

namespace polyhex {
PolycubeMap polycube_map(const TriMesh& surface, int genus, const PolycubeMapOptions& opt) {
  PolycubeMap out;
  auto t = std::chrono::steady_clock::now();
  PolycubeSeedOptions seed_opt;
  seed_opt.corner_budget = opt.corner_budget;
  seed_opt.align = opt.align;
  out.seed = seed_polycube(surface, genus, seed_opt);
  out.seconds_domain = seconds_since(t);

  t = std::chrono::steady_clock::now();
  const Frame& frame = out.seed.frame;
  const TriMesh local{frame.to_local(surface.V), surface.F};
  out.layout = trace_layout(local, out.seed.domain);
  out.seconds_layout = seconds_since(t);

  t = std::chrono::steady_clock::now();
  const PatchMapResult maps = map_patches(out.layout, out.seed.domain);
  // Output coordinates: the domain keeps the input's centre and scale but stays axis-aligned, so
  // its facets face along +-X, +-Y, +-Z as the axis labels say.
  auto to_output = [&](const Eigen::MatrixX3d& X) {
    return Eigen::MatrixX3d((X * frame.scale).rowwise() + frame.center.transpose());
  };
  out.domain_V = to_output(out.seed.domain.V);
  out.U = to_output(maps.U);
  out.surface.F = out.layout.mesh.F;
  out.surface.V = frame.to_world(out.layout.mesh.V);
  out.surface.V.topRows(surface.V.rows()) = surface.V;  // the input vertices exactly as given
  out.flipped = flipped_triangles(out.layout, out.seed.domain, maps.U);
  out.distortion = map_distortion(out.surface, out.U);
  out.seconds_map = seconds_since(t);
  out.degenerate = degenerate_images(out.surface.F, out.U);
  if (out.flipped) throw MeshingError("polycube map: " + std::to_string(out.flipped) + " flipped triangles");
  if (out.degenerate)
    throw MeshingError("polycube map: " + std::to_string(out.degenerate) +
                       " triangles are crushed to zero area on the polycube (harmonic crowding in a patch that is "
                       "too small for its part of the surface); a larger --corners budget may help");
  return out;
}

}  // namespace polyhex
