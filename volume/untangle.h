#pragma once
// Foldover-free untangling of a tet map with fixed vertices, after Garanzha, Kaporin, Kudryavtseva,
// Protais, Ray, Sokolov, "Foldover-free maps in 50 lines of code", ACM TOG 40(4), SIGGRAPH 2021.
#include <cmath>
#include <vector>

#include "core/mesh.h"
#include "volume/lbfgs.h"

namespace polyhex {

/// What each tet's Jacobian is measured against.
enum class ReferenceShape {
  Input,    ///< the tet of `mesh` itself: the best map is a similarity on every tet
  Regular,  ///< a regular tet of the volume of the tet of `mesh`: the best image tets are regular
};

struct UntangleOptions {
  int max_outer = 100;          ///< outer iterations (each one eps update) at most
  int max_inner = 200;          ///< L-BFGS iterations per outer iteration at most
  /// > 0: at most this many in an outer iteration that starts with tets inverted (max_inner once
  /// one ended fold-free): while eps still shrinks from outer iteration to outer iteration, the
  /// inverted count after each follows eps, not the L-BFGS iterations spent at it (armadillo's
  /// volume map: lenient_volume() in hexmesh/hex_pipeline.h).
  int max_inner_folded = 0;
  double lambda = 0.5;          ///< weight of the volume term against the shape term
  /// Regular by default: Input makes sliver input tets (TetGen without quality bound, presplit
  /// halves) ill-conditioned references; on such a ball mapped onto a cube Input stalled with 4 of
  /// 3446 tets inverted after 100 outer iterations where Regular untangled all in 22.
  ReferenceShape reference = ReferenceShape::Regular;
  bool normalize_volume = true; ///< scale all references so that their total volume is the image's
  /// eps of the first outer iteration (det J is normalized to ~1); <= 0: automatic, a fifth of
  /// |det J| at the 10% quantile of the inverted tets.
  double initial_eps = -1;
  /// Least sigma of the eps update (the paper uses 0.1): each outer iteration shrinks eps by at
  /// least sqrt(1 - min_sigma) while tets are inverted. Measured with the automatic initial eps
  /// and the Laplacian preconditioner (time to no inverted tet): horse at 60 corners 36.7 s with
  /// 0.1, 17.1 s with 0.3, 15.3 s with 0.6; spot at 20 3.5 / 3.1 / 1.8 s; goathead at 20 16.7 /
  /// 7.7 / 4.9 s.
  double min_sigma = 0.6;
  double energy_tolerance = 1e-5;  ///< stop once fold-free and an outer iteration lowers E by less (relative)
  /// > 0: also stop after this many outer iterations that ended fold-free, however much they still
  /// lower E.
  int max_fold_free_outer = 0;
  double inner_tolerance = 1e-9;   ///< L-BFGS stops when a step lowers E by less (relative), or
                                   ///< when max |gradient| fell by this factor
  int lbfgs_memory = 10;        ///< L-BFGS correction pairs
  /// Stop once this many outer iterations in a row did not lower the number of inverted tets
  /// below its fewest so far (tets that the fixed vertices lock stay inverted whatever eps does).
  int max_stalled_outer = 8;
  /// An outer iteration that lowers the count of inverted tets by less than this fraction of the
  /// fewest so far also counts as stalled (0: any decrease is progress).
  double min_outer_progress = 0;
  /// > 0: also stop once tets stay inverted and E exceeds this many times its value after the first
  /// outer iteration. Where a fold can go, E stays of the order of its first value as eps shrinks
  /// (armadillo's volume map: 0.37 -> 0.51 until fold-free); where the fixed vertices lock it, the
  /// inverted tets' terms grow like eps^(-4/3) and E with them while their count still creeps down
  /// (armadillo's local untangling, untangle_near_first(): 0.24 -> 2.9e8 over 36 outer iterations,
  /// min det J -0.133 from the 20th on, 2,593 inverted left), so that the stall rule fires late.
  double max_energy_growth = 0;
  /// Stop after the outer iteration that passes this: a safety cap against a hang on a huge mesh,
  /// far beyond normal runs, so that the iteration counts above decide and runs repeat. (At 60 s
  /// bunny's volume map at 10,000 cells, 12 outer iterations in 62 s here, stopped after 11 or 12
  /// depending on the machine's load, and its hex mesh had 3 or 7 inverted hexes.)
  double max_seconds = 600;
};

/// The pieces of the method that other foldover-free energies share (hexmesh/quad_untangling's 2D
/// one): chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2 (without cancellation for D < 0, where it is
/// tiny and positive: it keeps the energy finite, and huge, on inverted tets),
/// its derivative in D being chi / sqrt(eps^2 + D^2) (*root receives that root); inline, as it is
/// evaluated for every tet at every step;
inline double untangle_chi(double D, double eps, double* root = nullptr) {
  const double s = std::sqrt(eps * eps + D * D);
  if (root) *root = s;
  return D >= 0 ? 0.5 * (D + s) : 0.5 * eps * eps / (s - D);
}
/// the first eps from the non-positive det J (reordered): a fifth of |det J| at their 10% quantile,
/// at least 1e-6;
double untangle_initial_eps(std::vector<double>& nonpositive);
/// the eps after an outer iteration that took the energy from E_prev to E, min_det its least det J
/// (the paper's update, sigma at least min_sigma).
double untangle_next_eps(double E, double E_prev, double min_det, double eps, double min_sigma);

struct UntangleResult {
  Eigen::MatrixX3d image;    ///< #V x 3; rows of fixed vertices copied bit for bit from the input
  int inverted_before = 0;   ///< tets of the input image with signed volume <= 0 (count_inverted)
  int inverted_after = 0;    ///< same for `image`
  int iterations = 0;        ///< outer iterations performed
  int inner_iterations = 0;  ///< L-BFGS iterations of all outer iterations together
  double min_det = 0;        ///< min det J over the tets of `image` (J normalized, see untangle_energy)
  double eps = 0;            ///< eps of the last outer iteration
};

/// Moves the free vertices of `image` to a map without inverted tets, fixed vertices untouched.
/// Minimizes, over the free vertices, E = sum_t w_t [tr(J^T J) / chi(det J)^(2/3)
/// + lambda (det J^2 + 1) / chi(det J)] with chi(D) = (D + sqrt(eps^2 + D^2)) / 2, J the Jacobian of
/// the map from tet t's reference shape to its image and w_t the reference volume, by L-BFGS, and
/// lowers eps between outer iterations from the minimum det J as in the paper, until no tet is
/// inverted and E stalls, or max_outer. With opt.normalize_volume the references are scaled together
/// so that their total volume is the total signed volume of the image (when positive), which makes
/// the weighted average of det J 1 whatever the size of the image; with all boundary vertices fixed
/// that volume does not depend on the free vertices.
/// The image returned is the iterate with the fewest inverted tets (the input included), the last
/// one among equals.
/// A fold-free map need not exist (e.g. a tet whose 4 vertices are fixed on a plane; see
/// presplit()): the result then reports inverted_after > 0; that is not an error.
/// @param mesh      reference tets, positive volume
/// @param image     #V x 3 initial map, finite
/// @param is_fixed  #V flags, nonzero for vertices that must not move
/// @param precondition  optional L-BFGS preconditioner over the free vertices (those without
///        is_fixed, ascending, coordinates of the i-th at 3i..3i+2): HarmonicMap::precondition of
///        the same mesh and fixed set, whose Laplacian is close to the Hessian of the shape term.
///        Measured on the bunny's volume map (60 corners, 108K tets, 5527 inverted): 2182 left after
///        60 s without it, 337 with it (paper's eps schedule, both).
/// @throws InvalidInput on sizes that do not match, non-finite image, bad tets
UntangleResult untangle(const TetMesh& mesh, const Eigen::MatrixX3d& image, const std::vector<char>& is_fixed,
                        const UntangleOptions& opt = {}, const Preconditioner& precondition = {});

/// untangle() of the tets near the inverted ones only: the free vertices within `rings` tet rings
/// of a tet of `image` with signed volume <= 0 move, all others stay, and only the tets with a
/// moving vertex are evaluated, preconditioned by the Laplacian of those tets (a factorization of
/// their size, not the whole mesh's). For a map with a few inverted tets left in a large mesh
/// (bunny's volume map after quantizing the polycube: 3 of 109,919) it costs a fraction of a
/// whole untangle(), which evaluates every tet at every step (there 0.2 s against 24 s).
/// inverted_before/after count over the whole mesh; the image is the whole mesh's (#V x 3);
/// min_det and eps are the local untangle()'s (its references normalized over the tets it
/// evaluates).
/// @throws as untangle()
UntangleResult untangle_near_inverted(const TetMesh& mesh, const Eigen::MatrixX3d& image,
                                      const std::vector<char>& is_fixed, int rings, const UntangleOptions& opt = {});
/// untangle_near_inverted() (without opt.max_inner_folded); where tets stay inverted, untangle()
/// of the whole mesh from `image` instead, with `precondition` (as untangle()'s); iterations of
/// both summed. rings <= 0: untangle() alone. The local attempt gives up once its E passes 1.25
/// times its first value with tets inverted, unless opt.max_energy_growth sets another bound;
/// the result does not depend on when it gives up, only the time does.
UntangleResult untangle_near_first(const TetMesh& mesh, const Eigen::MatrixX3d& image, const std::vector<char>& is_fixed,
                                   int rings, const UntangleOptions& opt, const Preconditioner& precondition);

/// untangle() over any set of tets (they may overlap, as the 8 corner tets of each hex of a hex
/// mesh do) with explicit references: reference[t] is the edge matrix (columns v1 - v0, v2 - v0,
/// v3 - v0, positive determinant) of the shape that tet t should be a rotation of, all scaled
/// together as opt.normalize_volume says. inverted_before/after count the tets with det J <= 0.
/// With `moves` (#V orthogonal projectors, read for the free vertices) a free vertex moves only
/// within the range of its projector: identity for a free one, I - n n^T to slide in the plane of
/// normal n, t t^T along the line of t. The preconditioner is then applied between two
/// projections.
/// @throws InvalidInput on sizes that do not match, indices out of range, non-finite image,
///         references of non-positive determinant
UntangleResult untangle(const Eigen::MatrixX4i& tets, const std::vector<Eigen::Matrix3d>& reference,
                        const Eigen::MatrixX3d& image, const std::vector<char>& is_fixed, const UntangleOptions& opt = {},
                        const Preconditioner& precondition = {}, const std::vector<Eigen::Matrix3d>* moves = nullptr);

/// The energy E minimized by untangle() at `image` for a given eps (with opt.lambda,
/// opt.reference and opt.normalize_volume), with its gradient over all vertices. The gradient is
/// taken with the references held fixed: with normalize_volume it omits the dependence of the
/// normalization on the image volume, which vanishes for the free vertices when the boundary is
/// fixed.
struct UntangleEnergy {
  double value = 0;           ///< E
  Eigen::MatrixX3d gradient;  ///< #V x 3, dE / d image
  double min_det = 0;         ///< min det J over the tets
};
/// @throws InvalidInput like untangle(), or if eps <= 0
UntangleEnergy untangle_energy(const TetMesh& mesh, const Eigen::MatrixX3d& image, double eps,
                               const UntangleOptions& opt = {});

}  // namespace polyhex
