#pragma once
// Validation of a closed triangle surface before any pipeline stage uses it.
#include <string>
#include <vector>

#include "core/mesh.h"

namespace polyhex {

/// What `polyhex check` reports. Counts are data; `problems` lists what makes the surface
/// unusable, first problem first, each naming its element.
struct SurfaceReport {
  int vertices = 0, triangles = 0;
  int unreferenced_vertices = 0;
  int components = 0;
  std::vector<int> genus;  ///< per component (meaningful when closed and manifold)
  int boundary_edges = 0, non_manifold_edges = 0, non_manifold_vertices = 0, misoriented_edges = 0;
  int degenerate_triangles = 0, duplicate_triangles = 0, self_intersections = 0;
  bool finite = true, closed = false, manifold = false, oriented = false, outward = false;
  double signed_volume = 0;
  std::vector<std::string> problems;
  std::vector<std::string> warnings;
  bool valid() const { return problems.empty(); }
};

struct ValidationOptions {
  bool self_intersections = true;  ///< run the exact self-intersection test (the costly part)
  size_t max_reported_pairs = 1000;
};

/// Inspects `mesh` fully; never throws for bad geometry (that is data). `name` prefixes messages.
SurfaceReport inspect_surface(const TriMesh& mesh, const std::string& name, const ValidationOptions& opt = {});

/// The surface ready for the pipeline: validated, unreferenced vertices kept (the input vertex order
/// is part of the contract), and reoriented outward with a warning when it is inside out.
/// @throws InvalidInput with the first problem of the report.
TriMesh validated_surface(const TriMesh& mesh, const std::string& name, SurfaceReport* report = nullptr,
                          const ValidationOptions& opt = {});

}  // namespace polyhex
