#pragma once
// Voxel sets on an integer lattice: the seed of the polycube domain. Cell (i, j, k) is the cube
// origin + cell * ([i, i+1] x [j, j+1] x [k, k+1]); lattice points are its corners.
#include <vector>

#include "core/mesh.h"

namespace polyhex {

struct VoxelSet {
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();  ///< cells per axis; the outermost layer is kept empty
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< world position of lattice point (0, 0, 0)
  double cell = 1;                                   ///< edge length of a cell
  std::vector<char> inside;                          ///< dims.prod() flags, index i + dims.x (j + dims.y k)

  long long index(int i, int j, int k) const { return i + static_cast<long long>(dims.x()) * (j + static_cast<long long>(dims.y()) * k); }
  /// False outside the grid.
  bool at(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims.x() && j < dims.y() && k < dims.z() && inside[index(i, j, k)];
  }
  void set(int i, int j, int k, bool value) { inside[index(i, j, k)] = value; }
  long long count() const;
};

/// Cells whose centre lies inside the closed, outward `surface`, on a lattice of spacing `cell`
/// aligned with the coordinate axes, with one empty layer all around.
/// @throws InvalidInput for cell <= 0 or a grid above 2^27 cells.
VoxelSet voxelize(const TriMesh& surface, double cell);

/// What repair_topology changed.
struct VoxelRepair {
  int components_removed = 0;  ///< 6-connected inside components other than the largest
  long long cavity_cells = 0;  ///< outside cells not connected to the grid border, filled
  long long critical_cells = 0;  ///< cells added to remove edge and vertex contacts
};

/// Makes the boundary of the set a closed 2-manifold with one component: keeps the largest
/// 6-connected component, fills cavities, and adds cells where two cells (or two empty cells) touch
/// only along an edge or at a vertex (the set becomes well-composed), repeating until stable.
VoxelRepair repair_topology(VoxelSet& voxels);

/// True when no 2x2 or 2x2x2 block of the set has a critical (edge- or vertex-only) configuration.
bool is_well_composed(const VoxelSet& voxels);

/// The boundary faces of the set as outward unit quads (world coordinates), with axis labels.
struct VoxelBoundary {
  Eigen::MatrixX3d V;  ///< lattice points used, world coordinates
  Eigen::MatrixX4i Q;  ///< #Q x 4, counter-clockwise seen from outside
  Eigen::VectorXi axis;  ///< #Q labels 0..5 (core/axis.h)
};
VoxelBoundary voxel_boundary(const VoxelSet& voxels);

/// Genus of a closed quad surface from its Euler characteristic: (2 - V + E - F) / 2.
int quad_genus(const Eigen::MatrixX4i& Q);

}  // namespace polyhex
