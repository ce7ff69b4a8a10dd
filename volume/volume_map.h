#pragma once
// The volume stage end to end: the solid bounded by one closed surface (or by nested ones) is
// tetrahedralized with its surfaces kept, refined so that no tet is decided by the boundary alone,
// mapped harmonically with the surface images as Dirichlet values, and untangled to a map without
// inverted tets.
#include <functional>
#include <memory>
#include <vector>

#include "core/mesh.h"
#include "volume/harmonic_map.h"
#include "volume/untangle.h"

namespace polyhex {

struct VolumeMap;

struct VolumeMapOptions {
  /// TetGen volume bound; negative: automatic, the volume l^3 / (6 sqrt 2) of the regular tet whose
  /// edge l is three times the mean edge length of the surface triangles (of all surfaces
  /// together); TetGen's radius-edge bound grades the tets up from the surface (it does not refine
  /// the kept surface, see tetrahedralize()).
  double max_volume = -1;
  UntangleOptions untangle;  ///< from volume/untangle.h
  /// The first untangling moves only the free vertices within this many tet rings of the
  /// harmonic map's inverted tets (untangle_near_inverted()); where tets stay inverted, the whole
  /// map is untangled instead (untangle_near_first()). 0: the whole map at once. It takes about as
  /// many iterations as the whole untangling but evaluates only the tets near the folds: bunny's
  /// hex run at 10,000 cells (109,919 tets, 1,256 inverted; 3 rings hold 67% of them) 33 outer /
  /// 6,096 L-BFGS iterations against 32 / 6,099, its volume map 66 s against 108, the whole run 91
  /// to 114 s against 160 (bench/hex.md). volmap sets 0 (cmd_volmap.cpp: there it fails often).
  int local_rings = 3;
  /// Image tets that may stay inverted after untangling, as a fraction of all tets; beyond it
  /// map_volume() throws. 0 for the volume map itself (volmap); the hex stage accepts a few
  /// (hex_pipeline()), reports them, and its hexes are checked on their own.
  double max_inverted_fraction = 0;
  /// Rounds of refinement around the tets the untangling leaves inverted (every edge at a free
  /// vertex of one split at its midpoint), each followed by another untangling and kept only if
  /// fewer tets end inverted; 0: none.
  int max_refine_rounds = 2;
  /// No refinement where more tets than this stay inverted: it frees tets that fixed vertices lock
  /// (fandisk's 1 in its hex run, kitten's 7 -> 2 before its polycube was untwisted), not a map
  /// folded over a region (rockerarm's untwisted polycube: 3,748 tets; Max-Planck's 310 became
  /// 2,029 inverted halves), where its rounds only cost time (two whole untanglings). Beyond it
  /// too, an untangling with UntangleOptions::max_inner_folded runs again without the cap.
  int max_refine_inverted = 64;
  /// Called with the map as it ends where more tets stay inverted than max_inverted_fraction
  /// allows, before map_volume() throws (`hex --keep DIR` writes it to DIR/tets.vtu).
  std::function<void(const VolumeMap&)> on_failure;
};

struct VolumeMap {
  TetMesh tets;               ///< the solid; the first #surface.V vertices are the surface's, unmoved
  Eigen::MatrixX3d image;     ///< #tets.V images (boundary = the given boundary images)
  Eigen::VectorXi region;     ///< #tets.T region label (0 = outermost layer) — all 0 for one surface
  int inverted_before = 0, inverted_after = 0;  ///< image tets with volume <= 0 before/after untangling
  int untangle_iterations = 0, untangle_inner_iterations = 0;  ///< UntangleResult::iterations, inner_iterations (0: none inverted)
  int split_edges = 0, split_faces = 0, split_tets = 0;  ///< presplit() counts
  /// Inverted after the first untangling; the refinement rounds kept after it and the edges they
  /// split (VolumeMapOptions::max_refine_rounds).
  int inverted_before_refinement = 0, refine_rounds = 0, refined_edges = 0;
  int dropped_slivers = 0, needle_edges = 0;  ///< TetGen's output repaired (RegionTetMesh)
  /// The factorized Laplacian of `tets` with the boundary fixed: the untangling's preconditioner,
  /// kept for untangling the same mesh again (after quantization) without factorizing again.
  std::shared_ptr<const HarmonicMap> harmonic;
  double seconds_tetrahedralize = 0, seconds_factorize_and_solve = 0, seconds_untangle = 0;
  /// Parts of the above and the rest of the map, for the speed budget of the issue (the map without
  /// TetGen within 3 factorizations): the factorization alone (included in
  /// seconds_factorize_and_solve, which also counts assembling the Laplacian and solving), and the
  /// presplit.
  double seconds_factorize = 0, seconds_presplit = 0;
  double seconds_refine = 0;  ///< the refinement rounds (with their factorizations and untanglings)
};

/// One closed outward surface with the images of its vertices (on the target): tetrahedralize (surface kept),
/// presplit, harmonic map with the surface images as Dirichlet values (one factorization), untangle
/// near its inverted tets (VolumeMapOptions::local_rings), or, where some stay there, the whole mesh
/// (L-BFGS preconditioned by that factorization), then, where tets stay inverted,
/// refinement around them and untangling again (VolumeMapOptions::max_refine_rounds).
/// Vertices of `surface` that no triangle uses are not constrained.
/// @param surface         closed, manifold, outward, without self-intersection (validated_surface())
/// @param boundary_image  #surface.V x 3 images, a surface without self-intersection (e.g. on a polycube)
/// @throws InvalidInput on sizes that do not match; MeshingError if TetGen fails or untangling
///         leaves more inverted tets than opt.max_inverted_fraction allows; SolverError if the
///         factorization fails.
VolumeMap map_volume(const TriMesh& surface, const Eigen::MatrixX3d& boundary_image, const VolumeMapOptions& opt = {});

/// Nested surfaces: surfaces[0] outermost, the others strictly inside it (nested or side by side), each with its
/// boundary images. The inner surfaces are internal facets of one tetrahedralization; the first
/// sum #surfaces[i].V vertices of `tets` are the surfaces' vertices, surface after surface, unmoved.
/// Region labels: the region of a tet is the index i of the innermost surface that contains it, so 0 is
/// the layer between surfaces[0] and the surfaces directly inside it, and i > 0 the solid inside
/// surfaces[i] minus the surfaces inside that one. Each region is presplit on its own (its boundary
/// being the surfaces that bound it), then one harmonic map with all surfaces as constraints and
/// one untangling. The boundary images must nest as the surfaces do (not checked here; see volmap).
/// @throws InvalidInput when sizes do not match, a surface lies outside surfaces[0] or two surfaces
///         intersect (exact test); MeshingError, SolverError as map_volume().
VolumeMap map_nested_volume(const std::vector<TriMesh>& surfaces, const std::vector<Eigen::MatrixX3d>& boundary_images,
                            const VolumeMapOptions& opt = {});

/// Containment tree of closed outward surfaces that do not intersect: parent[i] is the innermost
/// other surface containing surfaces[i] (decided at one of its vertices), -1 for none.
std::vector<int> nesting_parents(const std::vector<TriMesh>& surfaces);

/// Generalized winding number of the closed surface around point p (1 inside an outward surface,
/// 0 outside), from the solid angles of its triangles.
double winding_number(const TriMesh& surface, const Eigen::Vector3d& p);

}  // namespace polyhex
