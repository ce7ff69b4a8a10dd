#pragma once
// The initial polycube of the surface stage: a voxelization of the normalized surface, at the finest
// uniform resolution whose polycube fits the corner budget, or else simplified to the budget by
// removing lattice planes while the genus holds.
#include <string>
#include <vector>

#include "core/mesh.h"
#include "surface/level_set.h"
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

/// How well the surface faces the axes of frame R: the area-weighted mean over its triangles of
/// max_a |n . R e_a| (1 when every triangle faces an axis, about 0.83 for a sphere in any frame).
double axis_alignment(const TriMesh& surface, const Eigen::Matrix3d& R);

/// Centres the bounding box at the origin with its longest side 1; with `align`, first rotates the
/// principal axes of the surface (area-weighted second moments of its triangles) onto the
/// coordinate axes, the largest along x, unless the surface is a part modelled along the input's
/// own axes: axis_alignment() at least kPartAlignment there and higher than in the principal frame
/// (fandisk 0.961 in its own frame, 0.869 in the principal one; hex mesh at 10,000 cells: 24
/// inverted instead of 48, bench/peers.md). Organic shapes score 0.83-0.90 in either frame, and their own frame,
/// although often a little higher, gave worse hex meshes (spot mean scaled Jacobian 0.829 instead
/// of 0.876, bunny Hausdorff 0.099 instead of 0.078). A voxel polycube of a shape that is not
/// aligned with the axes zigzags.
Frame normalizing_frame(const TriMesh& surface, bool align);
inline constexpr double kPartAlignment = 0.95;

struct PolycubeSeedOptions {
  int corner_budget = 60;  ///< at most this many polycube corners
  bool align = true;       ///< rotate to principal axes first
  int max_cells = 48;      ///< finest uniform grid tried, in cells along the longest side
  bool simplify = true;    ///< remove lattice planes when no uniform grid fits the budget
  /// When even simplification cannot meet the budget: false throws; true takes the polycube with
  /// the fewest corners reached (the hex stage, where the budget is a means, not the goal:
  /// 3holes needs 64 corners, fertility 234).
  bool exceed_budget = false;
  /// Uniform grids (cells along the longest side) not to start from: polycube_map() excludes the
  /// grid of a seed whose layout could not be traced and seeds again.
  std::vector<int> excluded_cells;
  /// > 0: start from the uniform grid of this many cells along the longest side (or the next
  /// finer one that keeps the genus as one 2-manifold) and simplify it to the budget, instead of
  /// the finest grid that fits the budget as it is.
  int start_cells = 0;
  /// No twisted block (is_twisted) in the voxel sets: one cell filled where repair would leave one,
  /// no staircase move that makes one. false: twisted corners are kept (the polycube of before).
  bool untwist = true;
  /// voxelize()'s dilation for every grid tried, in cells: 0 keeps the cells whose centre is inside,
  /// 0.3 also those within 0.3 cells outside, so that thin parts (fandisk's fin) keep a block.
  double dilation = 0;
  /// StaircaseOptions::distance_power of the local moves: 0 counts every cell they change alike;
  /// 2 counts each by its distance squared, so that they flatten staircases before they cut off
  /// legs, ears and horns (--protrusion-power; README, the surface stage).
  double staircase_distance_power = 0;
};

struct PolycubeSeed {
  Frame frame;             ///< local = frame.to_local(surface.V); voxels and domain are local
  VoxelSet voxels;
  PolycubeDomain domain;
  int cells = 0;           ///< the uniform grid it started from, cells along the longest side
  double dilation = 0;     ///< PolycubeSeedOptions::dilation it was voxelized with
  double staircase_distance_power = 0;  ///< PolycubeSeedOptions::staircase_distance_power it was made with
  int corners_before = 0;  ///< corners of that grid's polycube, before simplification
  int staircase_moves = 0;  ///< local moves of simplify_staircases()
  int planes_removed = 0;   ///< lattice planes removed after them, where they could not meet the budget
  double volume_error = 0; ///< volume of (polycube xor voxelized surface) / volume of the voxelized surface
};

/// What every seed of one surface shares: the normalizing frame, the surface in it and its signed
/// distance field, finer than every grid tried (the costly part).
struct SeedField {
  Frame frame;
  TriMesh local;  ///< the surface in the frame
  LevelSet distance;
  Eigen::AlignedBox3d box;  ///< of `local`
};
/// Uses opt.align and opt.max_cells.
SeedField seed_field(const TriMesh& surface, const PolycubeSeedOptions& opt = {});

/// @param genus  the genus the polycube must have (the surface's)
/// @throws MeshingError when no grid up to max_cells keeps the genus as one closed 2-manifold, or
///         when the budget cannot be met and !opt.exceed_budget (the message gives the smallest
///         corner count reached).
PolycubeSeed seed_polycube(const TriMesh& surface, int genus, const PolycubeSeedOptions& opt = {});
/// The same from a field made by seed_field() with the same align and max_cells.
PolycubeSeed seed_polycube(const SeedField& field, int genus, const PolycubeSeedOptions& opt = {});

}  // namespace polyhex
