#pragma once
// Relaxing the boundary quads of a hex mesh towards squares on the input surface.
#include <vector>

#include "core/mesh.h"
#include "hexmesh/hex_optimization.h"

namespace polyhex {

struct QuadSmoothingOptions {
  int iterations = 100;        ///< Jacobi sweeps over the moving vertices; 0: none
  double weight = 0.5;         ///< fraction of the way to its target a vertex moves per sweep
  /// A surface edge whose two triangles' normals differ by more than this is a crease. At 30
  /// degrees spot (a smooth but coarse surface) held 214 of its boundary vertices and its mesh
  /// got worse; at 60, 6.
  double crease_degrees = 60;
  /// Boundary vertices closer to a crease than this many mean boundary edge lengths stay.
  double crease_reach = 0.5;
  /// A vertex ends at most this many of its mean boundary edge lengths from where it started.
  /// Around a polycube corner on a smooth surface the quads need room to reach 120 degrees: on
  /// the sphere of the tests at 8 corners the minimum scaled Jacobian was 0.122 at 1, 0.476 at 3.
  double leash = 3.0;
  /// The leash of vertices within crease_leash_reach mean boundary edge lengths of a crease: with
  /// 3 there as well fandisk kept 14 inverted hexes, with 1 none.
  double crease_leash = 1.0;
  double crease_leash_reach = 2.0;
  /// Coverage: a vertex of the surface that ends farther from the boundary quads than it started,
  /// by more than this many mean boundary edge lengths, is uncovered (a tip the quads left); the
  /// moving vertices near it go back and stay, and the others sweep again. <= 0: no such rule.
  double cover = 0.25;
  int cover_rounds = 3;        ///< rounds of putting back and sweeping again, at most
};

/// The boundary vertices of `mesh` within opt.crease_reach mean boundary edge lengths of a crease
/// of `surface` (hash grid over the crease edges).
/// @return #mesh.V flags
std::vector<char> near_creases(const HexMesh& mesh, const TriMesh& surface, const QuadSmoothingOptions& opt = {});

struct QuadSmoothing {
  int moved = 0;      ///< vertices that moved and stayed moved
  int held = 0;       ///< OnSurface vertices that stayed because they are near a crease
  int uncovered = 0;  ///< surface vertices found uncovered, summed over the rounds
  int put_back = 0;   ///< vertices that went back for coverage
};

/// Moves every OnSurface vertex of `mesh` that is not near a crease towards the mean of the
/// corners it would have in the best-fitting square of each of its boundary quads (centroid,
/// normal and the least-squares size and turn of the four corners), opt.weight of the way per
/// sweep and at most opt.leash from where it started, and puts it back on `surface` near where
/// it was (BoundaryProjector). The rules that keep a grid as it is (centroid of the neighbours,
/// parallelogram completion) leave a sheared grid sheared: they are affine invariant, this one
/// is not. Then the coverage rule (opt.cover). Only the boundary moves; the hexes behind it are
/// left to untangle_hexes().
/// @param roles  #mesh.V
/// @throws InvalidInput if roles does not have #V entries
QuadSmoothing smooth_boundary_quads(HexMesh& mesh, const std::vector<VertexRole>& roles, const TriMesh& surface,
                                    const QuadSmoothingOptions& opt = {});

/// Mean edge length of the quads B at positions V (0 without quads).
double mean_quad_edge(const Eigen::MatrixX3d& V, const Eigen::MatrixX4i& B);

/// The coverage rule of smooth_boundary_quads() and untangle_boundary_quads(): the vertices of
/// `surface` farther from the quads B at V than `covered` (their distances at the start) by more
/// than `slack`, and which of `candidates` lie within that distance plus `edge` of one of them.
struct Uncovering {
  int uncovered = 0;       ///< surface vertices
  std::vector<char> near;  ///< #V flags: candidates near an uncovered surface vertex
};
Uncovering uncovering(const Eigen::MatrixX3d& V, const Eigen::MatrixX4i& B, const TriMesh& surface,
                      const Eigen::VectorXd& covered, double slack, double edge, const std::vector<int>& candidates);

/// Puts back at `start` the boundary vertices that moved from it within `rings` rings of hexes
/// around the hexes whose scaled Jacobian is <= 0: where the smoothed boundary leaves hexes that
/// untangle_hexes() cannot unfold, the boundary the map gave is the better start.
/// @return the vertices put back
/// @throws InvalidInput if start does not have #mesh.V rows
int put_back_near_inverted(HexMesh& mesh, const Eigen::MatrixX3d& start, int rings);

}  // namespace polyhex
