#pragma once
// How long the solid is per unit of polycube along each axis: the spacing of an adaptive grid.
#include <array>
#include <vector>

#include "core/mesh.h"

namespace polyhex {

/// A positive function of one polycube coordinate, constant on equal bins of [lo, hi] (beyond
/// them, the end bins').
struct AxisDensity {
  double lo = 0, hi = 1;
  std::vector<double> bins;  ///< > 0
  /// The integral over [a, b], a <= b.
  double integral(double a, double b) const;
  /// The bin edges strictly inside (a, b), ascending.
  std::vector<double> edges_within(double a, double b) const;
};

struct GridDensityOptions {
  double bin = 1;         ///< bin width over the cell size
  double power = 1;       ///< of the power mean over each bin's tets
  int smoothing = 2;      ///< passes of (1 2 1) / 4 over the bins
  double max_ratio = 3;   ///< each density clamped to [1 / max_ratio, max_ratio] times its mean
  /// Densities below this many times their mean are raised to it: only the bins where the map
  /// compresses the solid more than that get more cells (0: no floor).
  double floor = 0;
};

/// Per axis a, over bins of the image's extent along a: the power mean, weighted by image volume,
/// of |dX / du_a| over the tets whose image centroid lies in the bin, X the solid and u the
/// polycube (the norm of column a of the Jacobian of the map from each image tet back to its
/// tet: the solid's length per unit of polycube length along a), smoothed, clamped, and scaled
/// so that its mean over the image, weighted by image volume, is 1. Empty bins take the next
/// filled bin's value (the last one's beyond it). An axis whose bins come out equal (to 1e-12)
/// gets exactly 1 in every bin. A grid spaced by it puts more cells where the polycube map compresses
/// the solid (quantize()).
/// @param image      #tets.V x 3, the polycube image of every vertex
/// @param cell_size  the grid's cell size in polycube units (> 0)
/// @throws InvalidInput on sizes that do not match or a cell size <= 0
std::array<AxisDensity, 3> grid_density(const TetMesh& tets, const Eigen::MatrixX3d& image, double cell_size,
                                        const GridDensityOptions& opt = {});

/// The mean over the image tets, weighted by image volume, of the product of the three densities
/// at each centroid: about the factor by which the densities change the hex count of a grid.
double density_volume_factor(const TetMesh& tets, const Eigen::MatrixX3d& image,
                             const std::array<AxisDensity, 3>& density);

}  // namespace polyhex
