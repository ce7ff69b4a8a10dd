#pragma once
// Local simplification of a voxel polycube (issue #3: "move a facet plane by a cell, merge a step,
// drop a thin slab ... greedily taking the step that costs the least fidelity per corner removed").
// A move takes one planar region of the boundary (coplanar boundary faces joined across their
// edges) and pushes it in by one cell (the cells behind it leave the set) or pulls it out by one
// (the cells in front of it join). Unlike removing a lattice plane, a move changes the set only
// where it acts, so a rounded part keeps its bulk while its staircases flatten.
#include "surface/polycube_domain.h"
#include "surface/voxel_set.h"

namespace polyhex {

struct StaircaseOptions {
  int corner_budget = 60;  ///< stop once the polycube domain has at most this many corners
  int max_moves = 100000;  ///< safety bound on the number of moves
  bool untwist = true;     ///< no move may leave a twisted block (repair_topology's flag, is_twisted)
  /// 0: a move's cost is the change in the count of cells that differ from the reference. > 0: each
  /// such cell counts its distance, in cells (Chebyshev, up to 16), to what it should belong to,
  /// to this power: a cell of the reference outside the set its distance to the set, a cell of the
  /// set outside the reference its distance to the reference. Flattening a staircase costs its
  /// cells at distance 1; cutting off a protrusion L cells long (an ear) about L^(power + 1) / (power + 1).
  double distance_power = 0;
};

struct StaircaseResult {
  int moves = 0;            ///< moves applied
  long long mismatch = 0;   ///< cells whose occupancy differs from the reference afterwards
  PolycubeDomain domain;    ///< polycube_domain() of the result
  int corners = 0;          ///< its corner count
};

/// The lattice points of `voxels` where the boundary is neither flat nor a straight crease: the
/// corners every polycube layout of the set must have (polycube_domain() adds more where it cuts
/// planar regions into rectangles).
int geometric_corners(const VoxelSet& voxels);

/// Simplifies `voxels` in place by moves, each the one with the least increase in mismatch with
/// `reference` (same lattice) per geometric corner removed, among those that keep the boundary one
/// closed, well-composed 2-manifold of `genus` and the outermost layer of cells empty. Stops at
/// the budget (corners of polycube_domain()) or when no move removes a corner.
/// @param voxels  well-composed, one component, no cavity, of genus `genus`
StaircaseResult simplify_staircases(VoxelSet& voxels, const VoxelSet& reference, int genus,
                                    const StaircaseOptions& opt = {});

}  // namespace polyhex
