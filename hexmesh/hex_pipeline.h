#pragma once
// The whole pipeline: surface -> polycube map -> volumetric map -> hex mesh.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "hexmesh/grid_density.h"
#include "hexmesh/hex_extraction.h"
#include "hexmesh/hex_optimization.h"
#include "hexmesh/hex_quality.h"
#include "hexmesh/quad_smoothing.h"
#include "hexmesh/quad_untangling.h"
#include "hexmesh/surface_fidelity.h"
#include "surface/polycube_map.h"
#include "volume/volume_map.h"

namespace polyhex {

/// The volume map options of the hex stage: up to 0.1% of the image tets may stay inverted (locked
/// by the boundary; measured: 5 of 51,129 on Max-Planck, 10 of 81,614 on kitten); the hexes
/// pulled back through them are untangled with the others and counted in the quality report.
/// Its untangling stops once fold-free and an outer iteration lowers the energy by less than 0.1%
/// (the volume map alone, volmap, keeps 1e-5): the hexes are untangled and smoothed on their own
/// afterwards, and the polish between (bunny at 10,000 cells: 20 of 32 outer iterations after the
/// last fold, lowering E by 1.2% in all) cost most of the volume map's time. And it stops after 4
/// outer iterations that end fold-free whatever they still gain: that tail depends on round-off
/// (bunny's local untangling at 10,000 cells ran 3 of them; with the round-off of another CHOLMOD
/// configuration, 12, all but the last lowering E by 0.1-0.5%: 4,200 L-BFGS steps instead of
/// 2,325). On the 11 meshes of bench/hex.md at 10,000 cells no untangling of the volume map or
/// after quantizing ran more than 4 (goathead's whole one; bunny's 3 and 3, rockerarm's 3, all
/// others 2 or fewer): none of their hexes changes.
/// Where the local untangling fails, the whole one's outer iterations that start with tets
/// inverted take at most 100 L-BFGS iterations (UntangleOptions::max_inner_folded; 200 once
/// fold-free; untangle_near_first(); the untangling after quantizing the polycube has no such
/// cap, hex_pipeline()): armadillo's whole untangling at 200 and at 100 ends the same
/// outer iterations with 49,960 / 48,563, 30,157 / 30,076 ... 1 / 1 tets inverted and is fold-free
/// after the 9th, in 40.5 s against 15.8 s. Over three copies of horse's surface moved by round-off
/// (bench/spread.sh, 10,000 cells; least / median / largest) its hexes stay within the spread: mean
/// 0.845 / 0.883 / 0.904 -> 0.863 / 0.889 / 0.895, Hausdorff 0.0899 in all three -> 0.0899 /
/// 0.0899 / 0.0956.
inline VolumeMapOptions lenient_volume() {
  VolumeMapOptions v;
  v.max_inverted_fraction = 1e-3;
  v.untangle.energy_tolerance = 1e-3;
  v.untangle.max_fold_free_outer = 4;
  v.untangle.max_inner_folded = 100;
  return v;
}

/// The grid density of the adaptive grid (the default; `hex --uniform-grid` skips it): only the
/// bins that the map compresses more than 1.3 times the mean get more cells, at most twice the
/// mean (without the floor and at 3, bunny's Hausdorff distance fell to 0.0282 of the diagonal,
/// but rockerarm's mean to 0.789 and armadillo's to 0.763).
inline GridDensityOptions adaptive_grid_density() {
  GridDensityOptions g;
  g.floor = 1.3;
  g.max_ratio = 2;
  return g;
}

struct HexPipelineOptions {
  int corner_budget = 60;  ///< --corners
  bool strict_budget = false;  ///< --strict-corners: fail when no polycube fits the budget (else the smallest is taken)
  int cells = 20000;       ///< --cells: about this many hexes (ignored when size > 0)
  double size = -1;        ///< --size: hex edge length in input units
  bool align = true;
  /// PolycubeMapOptions::seed_starts and simplified_seed_starts (--seed-grids sets the first, clears the second)
  std::vector<int> seed_starts = PolycubeMapOptions{}.seed_starts;
  std::vector<int> simplified_seed_starts = PolycubeMapOptions{}.simplified_seed_starts;
  double seed_dilation = PolycubeMapOptions{}.seed_dilation;  ///< PolycubeMapOptions::seed_dilation (--seed-dilation)
  /// PolycubeMapOptions::staircase_distance_power (--protrusion-power)
  double staircase_distance_power = PolycubeMapOptions{}.staircase_distance_power;
  int optimize_rounds = 1;           ///< rounds of Algorithm 1 on the surface map (--optimize-rounds; 0: the initial map)
  double alpha = 1.0;                ///< its area weight (--alpha)
  bool padding = true;     ///< --no-padding skips the boundary layer
  /// PolycubeMapOptions::max_angle_distortion: a tangled surface map fails fast, before the
  /// optimization and the volume stage (fertility: exit 3 after 12 s, not minutes).
  double max_angle_distortion = 10;
  VolumeMapOptions volume = lenient_volume(); ///< tetrahedralization and untangling (--untangle-seconds)
  SlidingOptions sliding;  ///< boundary vertices sliding on the surface after untangling (--no-sliding: rounds 0)
  /// Boundary quads relaxed towards squares before untangling (iterations 0: not), polycube
  /// edge and corner vertices away from creases with them. At 10,000 cells (bench/hex.md, min /
  /// mean scaled Jacobian / inverted hexes, before -> after): spot 0.130 / 0.891 / 0 -> 0.161 /
  /// 0.918 / 0, two-torus 0.036 / 0.937 / 0 -> 0.546 / 0.949 / 0, horse -0.330 / 0.758 / 8 ->
  /// 0.010 / 0.812 / 0, fandisk 4 -> 2 and bunny 15 -> 5 inverted; horse's Hausdorff distance
  /// 0.090 -> 0.104 of the diagonal, the others' within 0.001.
  QuadSmoothingOptions quad_smoothing;
  /// Boundary quad corners folded on the surface unfolded, on the map's boundary and again after the
  /// quad smoothing (rounds 0: not; nor when the quad smoothing is off).
  QuadUntanglingOptions quad_untangling;
  /// At the end, hexes still inverted: the boundary quads around them unfolded with a looser
  /// coverage rule (last_unfolding_cover) and the interior untangled after them, kept if fewer
  /// hexes stay inverted; at most this many times while it is kept.
  int last_unfoldings = 3;
  /// QuadUntanglingOptions::cover of the last unfoldings (mean boundary edge lengths a surface
  /// vertex may end farther from the quads; 0: no rule). Livesu's bunny boundary at --cells 27542
  /// (33,976 hexes): with 0, 1 inverted, min -0.080, mean 0.830, Hausdorff 0.0394 of the diagonal;
  /// with 1, 1 inverted, min -0.063, mean 0.830, Hausdorff 0.0251 (as before the last unfoldings
  /// existed). The meshes of bench/hex.md at 10,000 cells come out the same with either.
  /// Also the releases' rule (ReleaseOptions::cover).
  double last_unfolding_cover = 1.0;
  int put_back_rings = 2;   ///< put_back_near_inverted() after untangling the smoothed mesh
  int put_back_passes = 3;  ///< each followed by untangle_hexes()
  int smoothing_sweeps = 30;
  int release_attempts = 3;          ///< rounds of freeing the surface vertices of hexes left inverted
  /// What the hexes aim at in the untanglings, the release and the sliding (--cube-targets: Cube).
  HexTarget target = HexTarget::Box;
  /// With Box targets, where hexes stay inverted before the max-min unfolding
  /// (max_min_unfold_sweeps): the steps from the interior untangling on again, with Cube targets
  /// on the hexes left inverted and cube_fallback_rings rings of hexes around them (Box on the
  /// others), then, if some still stay inverted, with Cube targets on all; of the meshes made, the
  /// one with the fewest inverted hexes (then the higher mean) is kept.
  bool cube_fallback = true;
  /// At 10,000 cells (bench/hex.md), where the Box run left one inverted hex, min / mean scaled
  /// Jacobian with 4 rings against Cube on all: bunny 0.017 / 0.879 against 0.015 / 0.835 (396 of
  /// 14,080 hexes aim at cubes), fandisk 0.007 / 0.859 against 0.027 / 0.821 (410 of 11,988), none
  /// inverted. With 2 rings (75 hexes) fandisk kept its inverted hex.
  int cube_fallback_rings = 4;
  /// L-BFGS iterations of the last untangling of the free vertices, with a sharp barrier, after
  /// all the others (0: none). At 10,000 cells (bench/hex.md), min / mean scaled Jacobian without
  /// (b23e53a; bunny and fandisk 47b05bd) -> with (ae03fdd): goathead 0.000 / 0.877 -> 0.033 /
  /// 0.895, kitten 0.034 / 0.915 -> 0.034 / 0.926, armadillo 0.042 / 0.752 -> 0.042 / 0.768,
  /// rockerarm 0.078 / 0.850 -> 0.089 / 0.854, spot 0.301 / 0.931 -> 0.306 / 0.937, fandisk
  /// 0.007 / 0.859 -> 0.007 / 0.872; hexes below 0.3 on goathead 333 -> 185, rockerarm 154 -> 99
  /// (a7753f3, before the put-back).
  int polish_iterations = 200;
  /// Last of all, a max-min pattern search on the free and surface vertices of the hexes still
  /// below worst_hexes.below (raise_worst_hexes(); sweeps 0: none): the minimum and the mean
  /// cannot fall, the surface's distance to the hex boundary is guarded.
  WorstHexOptions worst_hexes;
  /// Sweeps of the last step of each run, after worst_hexes: where hexes are still inverted,
  /// raise_worst_hexes() with `unfold`, from where worst_hexes' pass ended and from where it
  /// began, the better kept (0: none). The Cube fallback is tried where hexes were inverted
  /// before it, and the runs are compared after it.
  int max_min_unfold_sweeps = 20;
  /// Where the hex stage (from the quantization of the polycube on) leaves hexes inverted, or
  /// fails: run it again at these multiples of the cell count (the cell size over their cube
  /// roots, with `size` too), in order, until a mesh keeps none; of the meshes made, the one with
  /// the fewest inverted hexes (then the higher mean scaled Jacobian) is kept (empty: no rerun).
  std::vector<double> regrid_cells = {0.95, 1.05};
  /// The polycube quantized with grid_density() (its options `grid_density`): more cells along
  /// each axis where the map compresses the solid, at about the same count (false: cells of one
  /// size, `hex --uniform-grid`). Measured at 20,000 cells (bench/hex.md, a2143e4; min / mean
  /// scaled Jacobian / Hausdorff over the diagonal, uniform -> adaptive): bunny 0.080 / 0.920 /
  /// 0.0502 -> 0.090 / 0.921 / 0.0367 (its ears), goathead 0.093 / 0.878 -> 0.095 / 0.924, horse
  /// 0.890 -> 0.902, rockerarm 0.056 / 0.828 -> 0.086 / 0.830, two-torus 0.403 -> 0.427; but
  /// armadillo 0.070 / 0.792 -> 0.045 / 0.787, 3holes 0.460 -> 0.445, Max-Planck 0.322 -> 0.312
  /// (round-off alone moves the minimum by a few hundredths and goathead's mean by 0.017,
  /// bench/hex.md). Where its quantization leaves more image tets inverted than allowed, the
  /// uniform grid is taken (HexPipelineResult::adaptive_grid_fallback; livesu2015's dragon).
  bool adaptive_grid = true;
  GridDensityOptions grid_density = adaptive_grid_density();
  /// Surface farther than this fraction of the bounding-box diagonal from the hex boundary counts
  /// in SurfaceFidelity::far_area_fraction: the bar on the Hausdorff distance.
  double fidelity_tolerance = 0.005;
  /// Called with each surface map chosen, before its volume stage (and before a tangled one is
  /// refused): `hex --keep DIR` writes it there, so that a run that fails later leaves it to see.
  std::function<void(const PolycubeMap&)> on_surface_map;
};

/// One run of the hex stage (hex_pipeline(), HexPipelineOptions::regrid_cells).
struct RegridRun {
  double cells_factor = 1;   ///< its cell count over the one asked for
  int hexes = 0, inverted = 0;
  double min_scaled_jacobian = 0, mean_scaled_jacobian = 0;
  double seconds = 0;
  std::string failure;       ///< the MeshingError's message where it failed (then no mesh)
};

struct HexPipelineResult {
  /// Surface stage; surface.untwisted is false where the volume map failed on the polycube
  /// without twisted corners and this is the one with them kept, which it did not fail on.
  PolycubeMap surface;
  VolumeMap volume;               ///< tets of the solid and their images on the polycube
  Quantization quantization;
  std::array<AxisDensity, 3> grid_density;  ///< with HexPipelineOptions::adaptive_grid, the densities it was quantized with
  /// With HexPipelineOptions::adaptive_grid, why its quantization failed where the uniform grid was
  /// taken instead (grid_density then empty); empty where it did not fail.
  std::string adaptive_grid_fallback;
  Eigen::MatrixX3d quantized_image;  ///< #volume.tets.V images in quantized (integer grid) units
  int inverted_after_quantization = 0;  ///< image tets inverted by the quantization, before untangling them
  HexExtraction hexes;            ///< hexes.hex is the final mesh (padded and smoothed)
  double min_scaled_jacobian_extracted = 0;  ///< before padding and smoothing
  QuadSmoothing quad_smoothing;   ///< of the boundary quads, before untangling
  QuadUntangling map_quad_untangling;       ///< of the map's boundary quads, before the smoothing
  QuadUntangling smoothed_quad_untangling;  ///< after the smoothing
  int last_unfolding_moved = 0;  ///< OnSurface vertices moved by the kept last unfoldings (last_unfoldings)
  std::array<int, 2> last_unfolding_inverted{0, 0};  ///< inverted hexes before and after them
  int last_unfoldings_kept = 0;
  int folded_quad_corners = 0;    ///< of the final mesh's boundary quads (folded_quad_corners())
  int put_back_near_inverted = 0; ///< smoothed boundary vertices put back around inverted hexes
  double seconds_quad_smoothing = 0;
  double seconds_quad_untangling = 0;  ///< both untangle_boundary_quads()
  HexUntangling untangling;       ///< of the padded hexes' interior, before smoothing
  HexUntangling sliding;          ///< of slide_hexes(), after the untangling
  double seconds_untangle_hexes = 0;  ///< untangle_hexes() of the padded mesh
  double seconds_sliding = 0;         ///< slide_hexes()
  int polish_put_back = 0;            ///< vertices of hexes the last untangling harmed, put back (put_back_harmed())
  double seconds_polish = 0;
  WorstHexRaise worst_hexes;          ///< of raise_worst_hexes(), after the polish
  double seconds_worst_hexes = 0;
  /// Of the last step (max_min_unfold_sweeps) of the run kept; inverted_before: the hexes that
  /// worst_hexes' pass left inverted.
  WorstHexRaise max_min_unfolding;
  bool max_min_unfolded_from_start = false;  ///< the unfolding kept is the one from where worst_hexes' pass began
  double seconds_max_min_unfolding = 0;
  int released_vertices = 0;       ///< surface vertices freed to untangle hexes that stayed inverted
  int smoothing_moves = 0;
  Eigen::VectorXd scaled_jacobian;   ///< per hex
  QualityReport quality;
  double hausdorff_relative = 0;     ///< hex boundary vs input surface, over the input's bounding-box diagonal
  SurfaceFidelity fidelity;          ///< where the hex boundary leaves the surface (HexPipelineOptions::fidelity_tolerance)
  double seconds_quantize = 0, seconds_extract = 0;
  double seconds_optimize = 0;     ///< padding, untangle_hexes(), smoothing, release and sliding
  HexTargets targets;             ///< of the mesh returned
  /// Runs of the steps with Cube targets after the Box run kept inverted hexes (cube_fallback):
  /// 0, 1 (around the inverted hexes) or 2 (then on all hexes).
  int cube_fallback_runs = 0;
  /// Every run of the hex stage, in order: the first at the cell count asked for, then those of
  /// regrid_cells while hexes stayed inverted; cells_factor is the kept one's.
  std::vector<RegridRun> regrid_runs;
  double cells_factor = 1;
  double seconds_hex_stage = 0;  ///< all of its runs
};

/// @param surface  validated, outward, one component; `genus` its genus
/// @throws MeshingError from any stage
HexPipelineResult hex_pipeline(const TriMesh& surface, int genus, const HexPipelineOptions& opt = {});

/// The volume and hex stages of `map`, a surface map of `surface` made elsewhere (the common
/// polycube's surface_map_of()): maps of one domain_V quantized alike (the uniform grid, at one
/// cell count) give hex meshes of one connectivity. The surface-stage options of `opt` are unused.
/// @throws MeshingError from the volume or the hex stage
HexPipelineResult hex_pipeline_on_map(const TriMesh& surface, PolycubeMap map, const HexPipelineOptions& opt = {});

}  // namespace polyhex
