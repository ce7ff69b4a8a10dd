#pragma once
// The hex mesh from a volumetric polycube map: the integer grid of a quantized polycube, pulled
// back into the solid through the image tets.
#include <array>
#include <vector>

#include "core/mesh.h"

namespace polyhex {

struct AxisDensity;

/// Per-axis monotone piecewise-linear maps that send the sorted corner coordinates of a polycube
/// to integers, each segment at least one cell, cell counts proportional to length (or, with a
/// density, to its integral).
struct Quantization {
  std::array<std::vector<double>, 3> breaks;  ///< sorted distinct corner coordinates per axis
  std::array<std::vector<int>, 3> ticks;      ///< their integer images, increasing
  /// The maps themselves: per axis the breaks and, with a density, its bin edges between them
  /// (knots), and their images (the ticks at the breaks), both increasing.
  std::array<std::vector<double>, 3> knots, values;
  Eigen::Vector3d apply(const Eigen::Vector3d& x) const;
  Eigen::MatrixX3d apply(const Eigen::MatrixX3d& X) const;
};

/// @param corners    #C x 3 polycube corners
/// @param cell_size  target edge length of a hex in the corners' units (> 0)
/// @param density    null, or per axis the cells per unit length relative to 1 / cell_size
///                   (grid_density()): a segment between corner coordinates gets its integral over
///                   cell_size cells (at least one), spread along it as the integral grows; an
///                   axis whose bins are all equal is spaced as without a density
Quantization quantize(const Eigen::MatrixX3d& corners, double cell_size,
                      const std::array<AxisDensity, 3>* density = nullptr);

/// Volume enclosed by a closed, outward quad surface (the polycube).
double quad_volume(const Eigen::MatrixX3d& V, const Eigen::MatrixX4i& Q);

/// The cell size that gives about `cells` hexes in a polycube of volume `volume`.
double cell_size_for(double volume, int cells);

struct HexExtraction {
  HexMesh hex;                 ///< in the solid, VTK order
  HexMesh grid;                ///< the same hexes on the quantized polycube (integer coordinates)
  double max_outside = 0;      ///< worst barycentric overshoot of a grid vertex located in the image
};

/// The integer cells inside the quantized polycube (Q: outward facets on integer planes), their
/// vertices located in the quantized image tets (`tets` with vertex images `image`, in quantized
/// units) and placed at the same barycentric coordinates in the solid.
HexExtraction extract_hexes(const Eigen::MatrixX3d& quantized_corners, const Eigen::MatrixX4i& Q,
                            const Eigen::VectorXi& axis, const TetMesh& tets, const Eigen::MatrixX3d& image);

/// The boundary faces of a hex mesh (faces used by one hex), outward, as quads.
Eigen::MatrixX4i hex_boundary(const HexArray& H);

/// Each quad of Q split into two triangles along its 0-2 diagonal; all of V is kept.
TriMesh quad_triangles(const Eigen::MatrixX3d& V, const Eigen::MatrixX4i& Q);

/// The hexes around each vertex, ascending.
std::vector<std::vector<int>> vertex_hexes(const HexMesh& mesh);

/// #H flags: the hexes flagged in `seeds` (#H) and those within `rings` rings of them, a ring being
/// the hexes that share a vertex with the previous ones.
std::vector<char> hexes_near(const HexMesh& mesh, const std::vector<char>& seeds, int rings);

}  // namespace polyhex
