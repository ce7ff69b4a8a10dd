#pragma once
// Improving a pulled-back hex mesh: a padding layer along the boundary and quality-guarded smoothing.
#include <vector>

#include "core/mesh.h"
#include "volume/untangle.h"

namespace polyhex {

/// Pillowing: every boundary vertex is duplicated onto the surface and the original moved inward,
/// and every boundary quad becomes a new hex between them, so that no hex keeps two faces on the
/// surface along a polycube edge. The new vertices are appended; returns which are on the boundary.
struct Padding {
  HexMesh mesh;
  std::vector<char> on_boundary;  ///< #mesh.V
};
/// @param depth  how far inward the old boundary moves, as a fraction of its local edge length
Padding pad(const HexMesh& mesh, double depth = 0.25);

struct SmoothingOptions {
  int sweeps = 30;  ///< passes over the free vertices
  /// Free vertices whose worst hex stays below this after the centroid step also try a pattern
  /// search.
  double pattern_below = 0.3;
  /// Surface vertices move only when their worst hex is below this: on goathead any surface
  /// move of a vertex whose hexes were all positive (0.1 here) raised the Hausdorff distance
  /// from 0.087 to 0.12 of the diagonal (a vertex sliding off a tip).
  double surface_below = 0.0;
};

class SurfaceProjector;

/// Vertex roles in smoothing.
enum class VertexRole : char { Free, Fixed, OnSurface };

struct HexUntangling {
  int inverted_before = 0;  ///< hex corners (of the 8 per hex) with a non-positive Jacobian, before
  int inverted_after = 0;   ///< and after
  int iterations = 0;       ///< outer iterations of untangle()
  int reverted = 0;         ///< slide_hexes() only: vertices put back where they were
  bool undone = false;      ///< slide_hexes() only: the slide lowered the mean scaled Jacobian and was undone
};

/// @throws InvalidInput naming `what` if roles does not have #mesh.V entries
void check_roles(const char* what, const std::vector<VertexRole>& roles, const HexMesh& mesh);

/// What the corners of a hex aim at in untangle_hexes() and the functions built on it.
enum class HexTarget {
  /// The corner of the box whose sides are the hex's mean edge lengths along its three
  /// directions: the scaled Jacobian asks for right angles, not equal sides, and the pulled-back
  /// grid hexes are boxes of the map's aspect (padding hexes a quarter as thick as wide). At 10,000
  /// cells (bench/hex.md) the mean scaled Jacobian rose on all eleven meshes against Cube, by
  /// 0.001 (two-torus) to 0.111 (rockerarm), and bunny and fandisk ended with one inverted hex
  /// (where hex_pipeline() runs again with Cube targets around them, HexTargets).
  Box,
  Cube,  ///< the corner of the cube of the hex's mean edge length
};

/// The targets of every hex: `all`, except the hexes flagged in `cube`, which aim at Cube.
struct HexTargets {
  HexTarget all = HexTarget::Box;
  std::vector<char> cube;  ///< #H flags, or empty (none flagged)
  HexTargets(HexTarget t = HexTarget::Box) : all(t) {}  // NOLINT: a single target converts
  bool box(Eigen::Index h) const { return all == HexTarget::Box && (cube.empty() || !cube[static_cast<size_t>(h)]); }
};

/// Untangles and shapes the hexes by moving the Free vertices (the others stay): untangle() over
/// the 8 corner tets of every hex (corner and its three edge neighbours, the frames of the scaled
/// Jacobian), each aiming at `target` as measured on the hex when it starts, preconditioned by the
/// graph Laplacian of the free vertices (one factorization; for Box targets each edge weighted by
/// (the hex's mean edge / its mean edge along the edge's direction)^2).
/// @param roles  #V
/// @throws InvalidInput if roles does not have #V entries
HexUntangling untangle_hexes(HexMesh& mesh, const std::vector<VertexRole>& roles, const UntangleOptions& opt = {},
                             const HexTargets& targets = {});

struct SlidingOptions {
  int rounds = 2;            ///< slides, each followed by putting the sliding vertices back on the surface; 0: none
  int iterations = 80;       ///< L-BFGS iterations of each slide (one outer iteration of untangle())
  /// A sliding vertex ends at most this many of its mean boundary edge lengths from where it was.
  /// Measured on spot (24,892 hexes, mean scaled Jacobian / Hausdorff over the diagonal, without
  /// the bend rule): 0.25: 0.888 / 0.042, 0.5: 0.896 / 0.047, 1: 0.903 / 0.052; without
  /// sliding 0.879 / 0.036.
  double leash = 1.0;
  /// A vertex where the surface normal turns by more than this to a boundary neighbour's stays:
  /// there a vertex that slides uncovers the tip or ridge it leaves. With it, spot's Hausdorff
  /// distance is the one without sliding (0.036) at 20, 30 and 45 degrees (mean 0.894, 0.898, 0.901).
  double max_bend_degrees = 45;
  /// Rounds of putting back the vertices of the hexes the slide harmed, each followed by
  /// untangle_hexes() of the others. Holding them there (instead of letting them follow) raised
  /// the mean scaled Jacobian of horse 0.756 -> 0.759 and goathead 0.776 -> 0.780, and cut the
  /// slide's time (horse 41 -> 28 s in all).
  int revert_passes = 2;
  /// Scaled Jacobian below which a hex that got worse counts as harmed: the least minimum.
  /// At 0.2 the sphere of the tests went from min 0.333 to 0.283.
  double floor = 0.3;
  /// lambda and time budget of the slides and of the untangle_hexes() after them (those take at
  /// most 2 outer iterations)
  UntangleOptions untangle;
  HexTargets target;  ///< of the slides and the untangles
};

struct PutBackOptions {
  double floor = 0.3;         ///< a hex below its scaled Jacobian before counts as harmed below this
  int passes = 2;             ///< rounds of putting back and holding, each followed by untangle_hexes()
  UntangleOptions follow;     ///< of those untangles
  HexTargets target;
};

/// After a move of the vertices from `origin`: the vertices of every hex harmed by it (its scaled
/// Jacobian now below both `before[h]`, its scaled Jacobian at `origin`, and opt.floor, or
/// inverted where it was not) go back to `origin` and are held (Fixed) while untangle_hexes() lets
/// the others follow, up to opt.passes times; then every vertex of a hex still harmed goes back,
/// and so on for the hexes this harms in turn, until none is (at worst all are back). So no hex
/// ends below both its scaled Jacobian at `origin` and opt.floor.
/// @param roles  #V, the roles of the follow-up untangles before holding
/// @return the vertices put back
/// @throws InvalidInput if roles or origin do not have #V rows or before #H entries
int put_back_harmed(HexMesh& mesh, const std::vector<VertexRole>& roles, const Eigen::MatrixX3d& origin,
                    const Eigen::VectorXd& before, const PutBackOptions& opt = {});

/// untangle_hexes() with the boundary sliding: OnSurface vertices move in the tangent plane of the
/// surface triangle closest to them, Fixed ones with exactly two Fixed neighbours on the boundary
/// (on a polycube edge) along the line of those two, other Fixed ones stay. After each slide the
/// sliding vertices go back on `surface` (BoundaryProjector); then untangle_hexes() with the
/// boundary held puts the interior after them. Then every vertex of the hexes whose scaled
/// Jacobian ends lower than it was and lower than opt.floor, or inverted where it was not (harmed),
/// goes back and is held while untangle_hexes() lets the others follow, up to opt.revert_passes
/// times; then every vertex of a hex still harmed goes back, until none is (`reverted` counts the
/// vertices put back). So no hex ends below both its scaled Jacobian before and opt.floor: sliding
/// never inverts a hex. A slide that lowers the mean scaled Jacobian is undone (`undone`).
/// @param roles  #V; OnSurface vertices must be on the boundary
/// @throws InvalidInput if roles does not have #V entries or an OnSurface vertex is inside
HexUntangling slide_hexes(HexMesh& mesh, const std::vector<VertexRole>& roles, const TriMesh& surface,
                          const SlidingOptions& opt = {});

struct ReleaseOptions {
  int rings = 3;            ///< the region: the inverted hexes and this many rings of hexes around them
  double max_slide = 1.5;   ///< a freed vertex may end at most this many of its mean edge lengths from where it was
  /// >= 0: a region is kept only if no vertex of the surface ends more than this many mean
  /// boundary edge lengths farther from the hex boundary than it was, nor farther than the
  /// farthest was (keeps_surface_covered()).
  /// Horse at 10,000 cells (mean boundary edge 1.1% of the diagonal): a release slid a hoof's
  /// vertices within max_slide and uncovered the hoof (Hausdorff 0.090 -> 0.148 of the diagonal).
  double cover = -1;
  UntangleOptions untangle; ///< of each of the two untangles of the region
  HexTargets target;
};

struct Release {
  int freed = 0;           ///< surface (and feature) vertices freed in the regions kept
  int inverted_before = 0; ///< hexes with scaled Jacobian <= 0 in the whole mesh
  int inverted_after = 0;
  bool kept = false;       ///< some region was kept
};

/// Hexes left inverted after untangle_hexes() and smooth() are locked by their surface vertices.
/// For each inverted hex in turn, a release frees the OnSurface and Fixed vertices of the inverted
/// hexes in the region around it (opt.rings of hexes; everything outside stays), untangles the
/// region with the freed vertices sliding in the tangent planes of `surface` where they are, puts
/// them back on `surface` near where they were (BoundaryProjector),
/// untangles the region's Free vertices again with the freed ones held on the surface, and keeps
/// the result only when fewer of the region's hexes are inverted and no freed vertex slid farther
/// than opt.max_slide of its edge length. Local, so its cost does not grow
/// with the mesh.
/// @param roles  #mesh.V
/// @throws InvalidInput if roles does not have #V entries
Release release_inverted(HexMesh& mesh, const std::vector<VertexRole>& roles, const TriMesh& surface,
                         const ReleaseOptions& opt = {});

struct WorstHexOptions {
  /// The hexes to raise: those below this scaled Jacobian (the least minimum).
  double below = 0.3;
  int sweeps = 20;  ///< passes over their vertices at most (until one moves none)
  /// With a surface: a step of an OnSurface vertex is kept only if no vertex of the surface ends
  /// farther from the hex boundary than it was, unless it stays within this fraction of the
  /// surface's bounding-box diagonal and of the farthest distance before (keeps_surface_covered(),
  /// to one diagonal split of the quads): the Hausdorff distance and the far area at this tolerance
  /// are guarded.
  double cover_within = 0.005;
  /// With a surface, the Fixed vertices (polycube edges and corners near creases, hex_pipeline())
  /// of those hexes move too, as the OnSurface ones do, in a second round of sweeps after the
  /// others have converged (so the result is never below the pass without them). They are held
  /// through the rest of the optimization so that the boundary keeps to the creases; here the
  /// coverage guard bounds how far the surface, creases included, may end from the hex boundary.
  bool move_fixed = true;
  /// A vertex with an inverted hex (scaled Jacobian <= 0) moves under the max-min rule alone: a
  /// step is kept if it raises the least scaled Jacobian of its hexes and inverts none that was
  /// not, whatever it does to their sum and to the bar (the coverage guard and the step rules
  /// stay); the other vertices as without, but only those of the hexes within unfold_rings rings
  /// of the inverted ones. For the hexes left inverted at the end.
  bool unfold = false;
  int unfold_rings = 2;
};

struct WorstHexRaise {
  int moves = 0;                       ///< accepted vertex moves
  int below_before = 0, below_after = 0;  ///< hexes below opt.below
  int inverted_before = 0, inverted_after = 0;  ///< hexes of scaled Jacobian <= 0
  double min_before = 1, min_after = 1;   ///< least scaled Jacobian of the mesh
};

/// Max-min pattern search on the Free vertices of the hexes below opt.below, worst hex first, and
/// with `surface` on their OnSurface vertices too (and on their Fixed ones, opt.move_fixed): each
/// tries steps of a quarter down to a 32nd of its mean edge length along the 6 axis and 8 diagonal
/// directions (an OnSurface or Fixed vertex to the surface point closest to the step, at most half
/// its edge length from where the pass found it)
/// and takes the one that raises the least scaled Jacobian of its hexes most, provided that the
/// sum of their scaled Jacobians does not fall and that none of them at or above opt.below ends
/// below it (those below may fall, but not below the least, which rises); an OnSurface vertex's
/// step also has to keep the surface covered (opt.cover_within). So neither the mesh's minimum nor
/// its mean falls, no hex crosses below opt.below, Fixed vertices stay, and the surface's distance
/// to the hex boundary grows nowhere beyond opt.cover_within as keeps_surface_covered() measures it
/// (to one diagonal split of the quads). `projector` (of `surface`) is built if not given.
/// @param roles  #V
/// @throws InvalidInput if roles does not have #V entries
WorstHexRaise raise_worst_hexes(HexMesh& mesh, const std::vector<VertexRole>& roles, const WorstHexOptions& opt = {},
                                const TriMesh* surface = nullptr, const SurfaceProjector* projector = nullptr);

/// Moves every free vertex towards the centroid of its edge neighbours when that does not lower
/// the lowest scaled Jacobian of its hexes (so an inverted hex can only get better), in sweeps.
/// OnSurface vertices whose worst hex is below opt.surface_below move to the surface point
/// closest to the centroid of their boundary neighbours, under the same rule, so the boundary
/// stays on the input surface (the others stay where the map put them), never farther than half
/// their initial neighbour distance from where they started. A free vertex whose worst hex is
/// below opt.pattern_below and that the centroid does not help tries steps along the six axis
/// directions and takes the best that helps.
/// @param roles  #V
/// @return the number of accepted moves
int smooth(HexMesh& mesh, const std::vector<VertexRole>& roles, const SurfaceProjector* surface,
           const SmoothingOptions& opt = {});

}  // namespace polyhex
