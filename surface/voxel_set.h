#pragma once
// Voxel sets on a rectilinear lattice: the seed of the polycube domain. Cell (i, j, k) is the box
// [X[i], X[i+1]] x [Y[j], Y[j+1]] x [Z[k], Z[k+1]] between the lattice planes of each axis;
// lattice points are its corners. The planes start uniform and are removed by simplification.
#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "core/mesh.h"

namespace polyhex {

/// The six face neighbours of a cell, in the order of the axis labels (core/axis.h: +X, -X, +Y,
/// -Y, +Z, -Z).
inline constexpr int kCellFace[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

struct VoxelSet {
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();  ///< cells per axis; the outermost layer is kept empty
  std::array<std::vector<double>, 3> planes;  ///< per axis dims[a] + 1 increasing coordinates
  std::vector<char> inside;                   ///< dims.prod() flags, index i + dims.x (j + dims.y k)

  /// An empty set of n cells per axis, unit cells from the origin.
  static VoxelSet uniform(const Eigen::Vector3i& n, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero(),
                          double cell = 1.0);
  Eigen::Vector3d lattice_point(int i, int j, int k) const { return {planes[0][i], planes[1][j], planes[2][k]}; }

  long long index(int i, int j, int k) const { return i + static_cast<long long>(dims.x()) * (j + static_cast<long long>(dims.y()) * k); }
  /// The (i, j, k) of a cell index: the inverse of index().
  Eigen::Vector3i cell(long long c) const {
    return {static_cast<int>(c % dims.x()), static_cast<int>((c / dims.x()) % dims.y()),
            static_cast<int>(c / (static_cast<long long>(dims.x()) * dims.y()))};
  }
  /// False outside the grid.
  bool at(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims.x() && j < dims.y() && k < dims.z() && inside[index(i, j, k)];
  }
  void set(int i, int j, int k, bool value) { inside[index(i, j, k)] = value; }
  long long count() const;
  bool operator==(const VoxelSet&) const = default;
};

class LevelSet;

/// Cells whose centre lies inside the solid (negative `distance`), on the lattice of spacing `cell`
/// through the origin, covering `box` with one empty layer all around. With `dilation` > 0 a cell
/// counts as inside where its centre is within dilation * cell outside the surface as well, so that
/// parts thinner than a cell keep cells; the level set's narrow band must reach that far.
/// @throws InvalidInput for cell <= 0, dilation < 0 or beyond the band, or a grid above 2^27 cells.
VoxelSet voxelize(const LevelSet& distance, const Eigen::AlignedBox3d& box, double cell, double dilation = 0);
/// The same for a closed, outward surface, through a level set of a quarter cell.
VoxelSet voxelize(const TriMesh& surface, double cell);

/// True for a 2x2x2 block of cells (bit dx + 2 dy + 4 dz for the cell at offset (dx, dy, dz)) with
/// four cells in that form a chain along three different axes, a twisted staircase (24 of the 256
/// configurations; the four out are one too). Well-composed, but the boundary through the
/// block's centre point is a saddle of six quarter facets, two of them in one plane with opposite
/// normals, touching only at the point: the solid lies on both sides of that plane there, and a
/// map of a smooth surface onto it folds the solid (kitten at 60 corners: 6 volume-map tets stayed
/// inverted around the surface vertex mapped onto such a corner).
bool is_twisted(int configuration);
/// True for a 2x2x2 configuration (bit order as is_twisted) that is not well-composed: a
/// checkerboard of four cells around one of its lattice edges, or two antipodal cells alone in
/// (or out).
bool is_critical(int configuration);
/// The configuration of the block of cells (i + dx, j + dy, k + dz), dx, dy, dz in {0, 1} (cells
/// outside the grid count as out).
int block_configuration(const VoxelSet& voxels, int i, int j, int k);
/// The twisted blocks (is_twisted) of the set: its twisted corners.
int twisted_blocks(const VoxelSet& voxels);

/// What repair_topology changed.
struct VoxelRepair {
  int components_removed = 0;  ///< 6-connected inside components other than the largest
  long long cavity_cells = 0;  ///< outside cells not connected to the grid border, filled
  long long critical_cells = 0;  ///< cells added to remove edge and vertex contacts
  long long twisted_cells = 0;   ///< cells added to untwist blocks (is_twisted)
};

/// Makes the boundary of the set a closed 2-manifold with one component: keeps the largest
/// 6-connected component, fills cavities, adds cells where two cells (or two empty cells) touch
/// only along an edge or at a vertex (the set becomes well-composed) and, with `untwist`, one cell
/// to each twisted block (is_twisted), repeating until stable.
VoxelRepair repair_topology(VoxelSet& voxels, bool untwist = true);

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
