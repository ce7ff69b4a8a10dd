#pragma once
// Putting boundary vertices of a hex mesh that moved off the input surface back on it, near where
// they were: the globally closest surface point can lie across a thin part (an ear, a horn).
#include <memory>
#include <vector>

#include "core/mesh.h"

namespace polyhex {

/// Owns what projecting back needs, built once: the surface's AABB tree and triangle adjacency,
/// and the boundary quads of one hex connectivity.
class BoundaryProjector {
 public:
  /// @param surface  kept by reference: it must outlive the projector
  /// @param mesh     the connectivity project_back() works on (checked by its vertex count)
  BoundaryProjector(const TriMesh& surface, const HexMesh& mesh);
  ~BoundaryProjector();
  /// Puts the given boundary vertices of `mesh`, moved off the surface from their positions in
  /// `from` (on it), at the closest point of the surface among the triangles reached from the
  /// triangle under `from` through triangles within reach of it (twice the move plus the mean
  /// boundary edge), whose normal faces the side of the vertex's boundary quads.
  /// A vertex that lands where a vertex of one of its boundary quads is (within 1e-9 of its mean
  /// boundary edge; at a convex corner of the surface the closest point of many points is the
  /// corner) goes back to `from`: projecting never collapses a quad edge or diagonal (fandisk at
  /// 10,000 cells: two padding hexes with two vertices in one point, scaled Jacobian 1e30 in VTK).
  /// @param from  #mesh.V positions, on the surface for the given vertices
  /// @throws InvalidInput if the sizes are not the ones given at construction or a vertex is not
  ///         on the boundary
  /// @param side  positions whose boundary quads give the side instead of those of `from` (where
  ///        the quads at `from` are folded, their side is the wrong one)
  void project_back(HexMesh& mesh, const std::vector<int>& vertices, const Eigen::MatrixX3d& from,
                    const Eigen::MatrixX3d* side = nullptr) const;
  /// The unit normal of the surface triangle closest to p (zero for a degenerate triangle).
  Eigen::Vector3d normal_at(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace polyhex
