#pragma once
// The initial polycube of the surface stage: a voxelization of the normalized surface, at the finest
// uniform resolution whose polycube fits the corner budget, or else simplified to the budget by
// removing lattice planes while the genus holds.
#include <string>

#include "core/mesh.h"
#include "surface/polycube_domain.h"
#include "surface/voxel_set.h"

namespace polyhex {

/// A similarity: local = R^T (world - center) / scale.
struct Frame {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double scale = 1;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::MatrixX3d to_local(const Eigen::MatrixX3d& X) const;
  Eigen::MatrixX3d to_world(const Eigen::MatrixX3d& X) const;
};

/// Centres the bounding box at the origin with its longest side 1; with `align`, first rotates the
/// principal axes of the surface (area-weighted second moments of its triangles) onto the
/// coordinate axes, the largest along x. A voxel polycube of a shape that is not aligned with the
/// axes zigzags.
Frame normalizing_frame(const TriMesh& surface, bool align);

struct PolycubeSeedOptions {
  int corner_budget = 60;  ///< at most this many polycube corners
  bool align = true;       ///< rotate to principal axes first
  int max_cells = 48;      ///< finest uniform grid tried, in cells along the longest side
  bool simplify = true;    ///< remove lattice planes when no uniform grid fits the budget
};

struct PolycubeSeed {
  Frame frame;             ///< local = frame.to_local(surface.V); voxels and domain are local
  VoxelSet voxels;
  PolycubeDomain domain;
  int cells = 0;           ///< the uniform grid it started from, cells along the longest side
  int corners_before = 0;  ///< corners of that grid's polycube, before simplification
  int planes_removed = 0;
  double volume_error = 0; ///< volume of (polycube xor voxelized surface) / volume of the voxelized surface
};

/// @param genus  the genus the polycube must have (the surface's)
/// @throws MeshingError when no grid up to max_cells keeps the genus as one closed 2-manifold, or
///         when the budget cannot be met (the message gives the smallest corner count reached).
PolycubeSeed seed_polycube(const TriMesh& surface, int genus, const PolycubeSeedOptions& opt = {});

}  // namespace polyhex
