#pragma once
// Combinatorial structure of triangle meshes, derived on demand from F and kept by the caller.
#include <vector>

#include "mesh.h"

namespace polyhex {

/// Undirected edges of a triangle mesh with their incidence.
struct EdgeTopology {
  Eigen::MatrixX2i E;             ///< #E x 2 vertex indices, E(e,0) < E(e,1)
  std::vector<int> face_count;    ///< #E number of triangles using edge e
  std::vector<int> forward_count; ///< #E number of those that traverse it as E(e,0) -> E(e,1)
  std::vector<int> first_face;    ///< #E the lowest-numbered triangle using edge e
};

/// All undirected edges of F, sorted lexicographically.
EdgeTopology edge_topology(const Eigen::MatrixX3i& F);

/// Connected components of the triangles (two triangles are connected when they share a vertex).
struct Components {
  int count = 0;
  std::vector<int> face_component;  ///< #F component of each triangle, 0..count-1, in order of first face
};
Components face_components(const Eigen::MatrixX3i& F, int vertex_count);

/// Per component: Euler characteristic V - E + F over the vertices, edges and faces it uses.
std::vector<int> euler_characteristics(const Eigen::MatrixX3i& F, const EdgeTopology& edges,
                                       const Components& components);

/// Vertices whose incident triangles do not form a single fan (a pinch or a bow-tie).
/// Meaningful on edge-manifold meshes; returns them in increasing order.
std::vector<int> non_manifold_vertices(const Eigen::MatrixX3i& F);

}  // namespace polyhex
