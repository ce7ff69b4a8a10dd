#pragma once
// The surface stage end to end: polycube domain under a corner budget and the map f: S -> P.
#include "core/mesh.h"
#include "surface/patch_map.h"
#include "surface/polycube_seed.h"
#include "surface/surface_layout.h"

namespace polyhex {

struct PolycubeMapOptions {
  int corner_budget = 60;  ///< --corners
  bool align = true;       ///< rotate to principal axes before voxelizing (--no-align)
};

struct PolycubeMap {
  PolycubeSeed seed;       ///< the domain in the normalized frame
  SurfaceLayout layout;    ///< the layout on the normalized surface
  TriMesh surface;         ///< the layout's mesh in input coordinates: input vertices first, unmoved
  Eigen::MatrixX3d domain_V;  ///< the domain's corners in output coordinates (axis-aligned; input scale and centre)
  Eigen::MatrixX3d U;      ///< #surface.V images on the domain, output coordinates
  Distortion distortion;   ///< of the map, per CONTRACT.md
  int flipped = 0;         ///< triangles whose image faces against its facet's axis
  int degenerate = 0;      ///< triangles whose image area is (numerically) zero
  double seconds_domain = 0, seconds_layout = 0, seconds_map = 0;
};

/// @param surface  a validated, outward, closed surface of one component
/// @param genus    its genus
/// @throws MeshingError (no polycube within the budget, a layout that does not match, ...)
PolycubeMap polycube_map(const TriMesh& surface, int genus, const PolycubeMapOptions& opt = {});

}  // namespace polyhex
