#pragma once
// The bundled example solids: closed surfaces generated from level sets and CSG, so the project
// ships no third-party mesh.
#include <string>
#include <vector>

#include "core/mesh.h"

namespace polyhex {

struct ExampleInfo {
  std::string name;
  std::string description;
  int genus;
};

/// The names `polyhex example` accepts, with their genus.
std::vector<ExampleInfo> example_solids();

struct ExampleOptions {
  int resolution = 64;  ///< voxels along the longest side of the bounding box
};

/// Generates the named solid as a closed, outward, manifold triangle surface.
/// @throws InvalidInput for an unknown name (listing the known ones) or resolution < 16.
TriMesh make_example(const std::string& name, const ExampleOptions& opt = {});

}  // namespace polyhex
