#pragma once
// The surface stage end to end: polycube domain under a corner budget, the map f: S -> P, and its
// optimization (the thesis's Algorithm 1).
#include <limits>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "surface/corner_optimization.h"
#include "surface/domain_optimization.h"
#include "surface/map_smoothing.h"
#include "surface/patch_map.h"
#include "surface/polycube_seed.h"
#include "surface/surface_layout.h"

namespace polyhex {

/// Triangles per corner of the refined surface a tangled first map is traced again on
/// (PolycubeMapOptions::retrace_angle_distortion).
inline constexpr int kTrianglesPerCorner = 25;

struct PolycubeMapOptions {
  int corner_budget = 60;  ///< --corners
  bool exceed_budget = false;  ///< PolycubeSeedOptions::exceed_budget
  bool align = true;       ///< rotate to principal axes before voxelizing (--no-align)
  bool optimize = true;    ///< run Algorithm 1 (--no-optimize skips it)
  double alpha = 1.0;      ///< weight of the area term (--alpha)
  int max_iterations = 4;  ///< rounds of domain and corner optimization at most (--optimize-rounds)
  double tolerance = 1e-3; ///< stop when no segment of the domain changes by more than this fraction
  bool optimize_corners = true;
  bool smooth = true;      ///< smooth across patch boundaries after the rounds (smooth_across_edges)
  double max_seconds = 300; ///< safety cap: no corner optimization starts or goes on past it (--optimize-seconds)
  /// Voxel grids to seed from at most: when the layout of a seed cannot be traced, or its first
  /// patch maps flip or crush a triangle, the next grid that fits the budget is tried.
  int seed_attempts = 4;
  /// Uniform grids (cells along the longest side) also seeded from, finer than the first seed's,
  /// each simplified to the budget (simplify_staircases, then lattice planes); the seed whose first
  /// map has the lowest angle + area distortion is kept (see seed_angle_spread), unless a dilated
  /// one is clearly better (seed_dilation). Empty: the first seed only.
  std::vector<int> seed_starts = {12, 16};
  /// Tried as well where the first seed had to be simplified (no uniform grid fits the budget).
  std::vector<int> simplified_seed_starts = {20, 24};
  /// PolycubeSeedOptions::dilation of a second seed from each of those grids (0: none), tried
  /// where the choice's area distortion is at least 1 / dilated_area_ratio. A dilated seed
  /// replaces the choice only where its first map's angle distortion is at most the choice's and
  /// its area distortion at most dilated_area_ratio times; among those the lowest angle + area wins.
  double seed_dilation = 0.3;
  double dilated_area_ratio = 0.5;
  /// A seed whose first map's angle distortion exceeds this times the least among the seeds is
  /// not kept (unless none other is left); among the others the lowest angle + area wins.
  double seed_angle_spread = 1.5;
  /// PolycubeSeedOptions::untwist: no twisted corner (voxel_set.h, is_twisted) in the domain.
  bool untwist = true;
  /// PolycubeSeedOptions::staircase_distance_power of every seed (--protrusion-power).
  double staircase_distance_power = 0;
  /// A first map (the chosen seed's, before Algorithm 1) with a higher angle distortion is
  /// returned as it is, without the optimization, which on its split surface takes minutes, and
  /// PolycubeMap::tangled says so: its layout's patch boundaries wind around each other (fertility
  /// at 164 corners: 134.8, its 4,494 vertices split to 381,529). The valid maps of
  /// bench/polycube.md and bench/holdout.md stay below 6. Infinity: every map is optimized.
  double max_angle_distortion = std::numeric_limits<double>::infinity();
  /// A first map with a higher angle distortion is traced again on the surface split into at
  /// least kTrianglesPerCorner triangles per corner (midpoint_subdivision, at least once, at most
  /// 3 times), which replaces it where its angle distortion is lower (PolycubeMap::
  /// surface_subdivisions). Valid maps stay below 6 (max_angle_distortion).
  double retrace_angle_distortion = 10;
  CornerOptimizationOptions corners;
};

/// A seed of polycube_map() with its first map's distortion.
struct SeedCandidate {
  int cells = 0;  ///< the uniform grid it started from
  double dilation = 0;  ///< PolycubeSeedOptions::dilation of its voxelization
  int corners = 0;
  double volume_error = 0;
  double angle_distortion = 0, area_distortion = 0;
  bool chosen = false;
};

struct PolycubeMap {
  PolycubeSeed seed;       ///< the initial domain in the normalized frame (its connectivity is the final one's)
  int seeds_tried = 0;     ///< voxel grids seeded from, this one included (PolycubeMapOptions::seed_attempts)
  bool untwisted = true;   ///< PolycubeMapOptions::untwist as given: no twisted corner in the domain
  std::vector<std::string> rejected_seeds;  ///< why each seed that failed did
  std::vector<SeedCandidate> seed_candidates;  ///< the seeds traced and mapped, the chosen one marked
  SurfaceLayout layout;    ///< the layout on the normalized surface
  TriMesh surface;         ///< the layout's mesh in input coordinates: input vertices first, unmoved
  Eigen::MatrixX3d domain_V;  ///< the final domain's corners in output coordinates (axis-aligned; input scale and centre)
  Eigen::MatrixX3d U;      ///< #surface.V images on the domain, output coordinates
  Distortion distortion;   ///< of the final map, per CONTRACT.md
  Distortion initial;      ///< of the map before the optimization (per-triangle values left empty)
  bool tangled = false;    ///< initial.angle exceeds PolycubeMapOptions::max_angle_distortion: not optimized
  /// > 0: the first map was tangled and the layout was traced again on the surface refined this
  /// many times (PolycubeMapOptions::retrace_angle_distortion); its mesh is the refined one's.
  /// The second tracing and mapping count in seconds_layout and seconds_map, kept or not.
  int surface_subdivisions = 0;
  int flipped = 0;         ///< triangles whose image faces against its facet's axis
  int degenerate = 0;      ///< triangles whose image area is (numerically) zero
  // Algorithm 1
  bool optimized = false;
  int iterations = 0;          ///< rounds run
  double energy_initial = 0, energy_final = 0;  ///< equation 3.8 (normalized frame)
  std::vector<double> energies;                 ///< equation 3.8 initially and after every accepted step
  int domain_steps = 0, corner_steps = 0;       ///< accepted domain and corner optimizations
  CornerOptimizationStats corner_stats;         ///< summed over the rounds
  bool smoothed = false;                        ///< the smoothing was applied (it lowered the distortion)
  double angle_before_smoothing = 0, area_before_smoothing = 0;
  double seconds_domain = 0, seconds_layout = 0, seconds_map = 0;
  double seconds_domain_optimization = 0, seconds_corner_optimization = 0;
};

/// No image triangle of U (a map of `layout`) flipped or crushed.
bool map_is_valid(const SurfaceLayout& layout, const PolycubeDomain& d, const Eigen::MatrixX3d& U);

/// The distortion of map U of `layout` (normalized `frame`) as the contract defines it: `surface`
/// in input coordinates onto the domain at the input's centre and scale.
Distortion output_distortion(const TriMesh& surface, const Frame& frame, const SurfaceLayout& layout,
                             const Eigen::MatrixX3d& U);

/// The final smoothing across patch boundaries (smooth_across_edges), blended with maps.U so that
/// nothing flips, the angle distortion falls below `current`'s and the area distortion stays at
/// most max_area: maps.U and `current` are replaced where such a blend exists (then true).
bool smooth_map(const TriMesh& surface, const Frame& frame, const SurfaceLayout& layout, const PolycubeDomain& domain,
                PatchMapResult& maps, Distortion& current, double max_area);

/// @param surface  a validated, outward, closed surface of one component
/// @param genus    its genus
/// @throws MeshingError (no polycube within the budget, a layout that does not match, ...)
PolycubeMap polycube_map(const TriMesh& surface, int genus, const PolycubeMapOptions& opt = {});

}  // namespace polyhex
