#pragma once
// Exact geometric predicates on triangles (CGAL's filtered exact predicates inside the .cpp).
#include <memory>
#include <utility>
#include <vector>

#include "mesh.h"

namespace polyhex {

/// True when the three points are exactly collinear (or coincide): a zero-area triangle.
bool collinear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

struct SelfIntersectionOptions {
  size_t max_pairs = 1000;  ///< stop collecting after this many pairs (the count is then a lower bound)
};

/// Pairs of triangles (i < j) that intersect other than in the vertices or the edge they share.
/// Triangles that share one vertex intersect when an edge of one crosses the other; triangles that
/// share an edge intersect when they fold onto each other. Degenerate triangles are skipped.
/// Exact predicates; pairs sorted.
std::vector<std::pair<int, int>> self_intersecting_pairs(const TriMesh& mesh, const SelfIntersectionOptions& opt = {});

/// Distance from each point to the closest point of the surface (AABB tree).
Eigen::VectorXd distances_to_surface(const Eigen::MatrixX3d& points, const TriMesh& surface);

/// Closest points on a triangle surface; owns its AABB tree, built once for many queries.
class SurfaceProjector {
 public:
  explicit SurfaceProjector(const TriMesh& surface);
  ~SurfaceProjector();
  Eigen::Vector3d closest(const Eigen::Vector3d& p) const;
  /// The triangle (index into the surface's F) on which closest(p) lies.
  int closest_face(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace polyhex
