#pragma once
// Polycube mapping optimization (thesis chapter 3.4.2): move the corners on the surface, the
// domain fixed, to lower the map's distortion energy. Each corner moves in a chart of its
// neighbourhood mapped to the unit disk; all 2N chart coordinates are optimized together by the
// derivative-free trust region of derivative_free.h, every evaluation retracing the layout and
// re-mapping the patches.
#include "core/mesh.h"
#include "surface/patch_map.h"
#include "surface/polycube_domain.h"
#include "surface/surface_layout.h"

namespace polyhex {

struct CornerOptimizationOptions {
  double alpha = 1.0;        ///< weight of the area term
  int chart_rings = 20;      ///< C: the chart is at most the C-ring neighbourhood of the corner
  double chart_reach = 0.4;  ///< ... and reaches at most this fraction of the way to the nearest other corner
  double initial_radius = 0.25;  ///< first trust-region radius, in chart units (the chart is the unit disk)
  int max_evaluations = 0;   ///< 0: 2 (2N + 1), the initial quadratic model and as many steps
  double max_seconds = 120;  ///< per call; a safety cap: the evaluation count decides, so results are reproducible
  int trace_attempts = 2;    ///< tracing orders tried per evaluation
};

struct CornerOptimizationStats {
  int variables = 0, evaluations = 0, failed_evaluations = 0;  ///< failed: no layout, or a flipped or crushed triangle
  double seconds = 0;
  double seconds_per_evaluation = 0;  ///< mean cost of one evaluation (layout + patch maps + energy)
  double seconds_from_scratch = 0;    ///< one layout and map of the whole surface, for comparison
  int patches_solved = 0, patches_reused = 0;  ///< patch maps computed and found in the cache
};

struct CornerOptimization {
  bool improved = false;          ///< the energy fell; layout, maps and corner_points are then the new ones
  SurfaceLayout layout;
  PatchMapResult maps;
  Eigen::MatrixX3d corner_points; ///< #C corner positions on the surface
  double energy_before = 0, energy_after = 0;
  CornerOptimizationStats stats;
};

/// @param surface        the input surface (the coordinates of `domain`)
/// @param domain         the polycube (its corner positions are the images)
/// @param corner_points  #C current corner positions on `surface`
/// @param energy         equation 3.8 of the current map
/// @param limit          the result's angle and area distortion (map_distortion) stay at most these
CornerOptimization optimize_corners(const TriMesh& surface, const PolycubeDomain& domain,
                                    const Eigen::MatrixX3d& corner_points, double energy, const Distortion& limit,
                                    const CornerOptimizationOptions& opt = {});

/// The map of `surface` onto `domain` with the corners at `corner_points`: the layout traced
/// through them and the patches mapped. @throws MeshingError as trace_layout and map_patches do.
std::pair<SurfaceLayout, PatchMapResult> map_with_corners(const TriMesh& surface, const PolycubeDomain& domain,
                                                         const Eigen::MatrixX3d& corner_points, int attempts,
                                                         PatchMapCache* cache = nullptr);

}  // namespace polyhex
