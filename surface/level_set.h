#pragma once
// Narrow-band signed distance fields on a voxel grid (OpenVDB inside the .cpp): built from a
// function or a closed surface, combined by CSG, and meshed back to a closed triangle surface.
#include <functional>
#include <memory>

#include <Eigen/Geometry>

#include "core/mesh.h"

namespace polyhex {

/// Signed distance (or any function with the same zero set and sign): negative inside.
using DistanceFunction = std::function<double(const Eigen::Vector3d&)>;

class LevelSet {
 public:
  /// Samples `sdf` at the voxel centres of a grid of spacing `voxel_size` covering `box`, keeping
  /// values within `half_width` voxels of the surface. @throws InvalidInput for voxel_size <= 0.
  static LevelSet from_function(const DistanceFunction& sdf, const Eigen::AlignedBox3d& box, double voxel_size,
                                double half_width = 3.0);
  /// Signed distance of the solid bounded by a closed, outward surface.
  static LevelSet from_surface(const TriMesh& surface, double voxel_size, double half_width = 3.0);

  LevelSet(LevelSet&&) noexcept;
  LevelSet& operator=(LevelSet&&) noexcept;
  ~LevelSet();
  LevelSet copy() const;

  /// CSG in place (both on the same voxel size); `other` is consumed.
  void unite(LevelSet&& other);
  void subtract(LevelSet&& other);
  void intersect(LevelSet&& other);

  double voxel_size() const;
  /// Half the narrow band's width in world units: sample() is the signed distance within it.
  double band_width() const;
  /// Trilinearly interpolated values at world positions (#P x 3): the signed distance within the
  /// narrow band, +-(band width) beyond it.
  Eigen::VectorXd sample(const Eigen::MatrixX3d& points) const;
  /// Number of voxels inside the solid (value < 0), narrow band and interior tiles included.
  long long interior_voxel_count() const;
  /// The zero level set as a closed, outward triangle surface (quads split along their shorter
  /// diagonal). @param adaptivity 0 keeps every voxel-scale polygon; up to 1 merges flat regions.
  TriMesh mesh(double adaptivity = 0.0) const;

 private:
  struct Impl;
  explicit LevelSet(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace polyhex
