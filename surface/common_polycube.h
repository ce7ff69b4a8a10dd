#pragma once
// One polycube domain for several surfaces of equal genus (thesis chapter 3.5.1, "Intersurface
// Mapping among Multiple Objects via Polycube", figures 3.6 and 3.13): the polycube of the first surface, each surface mapped onto it, the domain and every
// surface's corners optimized for the sum of the maps' energies, and the inter-surface maps
// f_ij = f_j^-1 o f_i composed over the domain.
#include <vector>

#include "core/mesh.h"
#include "surface/polycube_map.h"

namespace polyhex {

/// One surface's map onto the common domain.
struct CommonSurfaceMap {
  /// Its normalized frame, turned so that it faces the first surface's: frame.to_local() puts the
  /// surface where the common domain (normalized) is.
  Frame frame;
  /// Mean distance (normalized frame) between the surface and the first one, both sampled at
  /// vertices, in the turn chosen among the 24 that map axes onto axes (0 for the first surface).
  double alignment_distance = 0;
  TriMesh local;             ///< the surface the layout is traced on, normalized frame
  SurfaceLayout layout;      ///< normalized frame
  PatchMapResult maps;       ///< normalized frame
  Eigen::MatrixX3d corner_points;  ///< #C the corners on `local`
  TriMesh surface;           ///< the layout's mesh in input coordinates, the input vertices first, unmoved
  Eigen::MatrixX3d U;        ///< #surface.V images on the common domain, in CommonPolycube::domain_V's coordinates
  Distortion initial, distortion;  ///< of the map before and after the optimization (CONTRACT.md)
  double energy_initial = 0, energy_final = 0;  ///< equation 3.8 (normalized frame)
  int corner_steps = 0;      ///< accepted corner optimizations
  int flipped = 0, degenerate = 0;
};

struct CommonPolycube {
  /// The first surface's surface stage, unoptimized: its seed gives the domain's connectivity.
  PolycubeMap first;
  PolycubeDomain domain;     ///< the optimized common domain, in the first surface's normalized frame
  Eigen::MatrixX3d domain_V; ///< its corners at the first surface's centre and scale (axis-aligned)
  std::vector<CommonSurfaceMap> maps;  ///< one per surface, in order
  double energy_initial = 0, energy_final = 0;  ///< the sum over the surfaces of equation 3.8
  std::vector<double> energies;  ///< the sum initially and after every accepted step
  bool optimized = false;
  int iterations = 0, domain_steps = 0, corner_steps = 0;
  double seconds_first = 0, seconds_maps = 0, seconds_domain_optimization = 0, seconds_corner_optimization = 0;
};

/// @param surfaces  at least two validated, outward, closed surfaces of one component each and
///                  of genus `genus`, of similar shape: each is placed onto the first by its
///                  normalized frame (bounding box, principal axes) turned by the one of the 24
///                  turns mapping axes onto axes that brings it closest
/// @param opt       the first surface's surface stage (its budget, seeds); with opt.optimize, the
///                  rounds of the thesis's Algorithm 1 (opt.max_iterations, opt.tolerance) run on
///                  the sum of the maps' energies: one domain step for all (the energies of a
///                  facet add up), then each surface's corners, the domain fixed
/// @throws InvalidInput fewer than two surfaces
/// @throws MeshingError the first surface's stage fails, or the domain does not trace on another
CommonPolycube common_polycube(const std::vector<TriMesh>& surfaces, int genus, const PolycubeMapOptions& opt = {});

/// Surface `index`'s map as the surface stage gives it (its layout, mesh, images on domain_V, the
/// common domain), for the volume and hex stages (hex_pipeline_on_map()).
PolycubeMap surface_map_of(const CommonPolycube& c, int index);

/// f_to^-1 o f_from: each vertex of maps[from].surface placed on maps[to].surface (input
/// coordinates) at the point with the same image on the common domain (located in the facet of
/// the vertex's image among the triangles of `to`'s patch there, barycentric).
Eigen::MatrixX3d inter_surface_map(const CommonPolycube& c, int from, int to);

}  // namespace polyhex
