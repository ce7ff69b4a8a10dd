#include "untangle.h"

#include <chrono>

#include "core/progress.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "barrier_energy.h"
#include "harmonic_map.h"
#include "lbfgs.h"
#include "tet_laplacian.h"

namespace polyhex {

double untangle_initial_eps(std::vector<double>& nonpositive) {
  // A fifth of the det J that 10% of the inverted tets fall below: the barrier is sharp for most
  // of them from the start, and a few wildly inverted ones (slivers under a stretched boundary,
  // det J -10^4 on the bunny) do not blunt it for all.
  double eps = 1e-6;
  if (!nonpositive.empty()) {
    const auto q = nonpositive.begin() + static_cast<std::ptrdiff_t>(nonpositive.size() / 10);
    std::nth_element(nonpositive.begin(), q, nonpositive.end());
    eps = std::max(eps, 0.2 * std::abs(*q));
  }
  return eps;
}

double untangle_next_eps(double E, double E_prev, double min_det, double eps, double min_sigma) {
  // Paper, section 4: aim chi(min det, eps_next) at (1 - sigma) chi(min det, eps), sigma measuring
  // how much this iteration still gained (at least min_sigma); once every det exceeds that target
  // eps can vanish.
  const double sigma = std::max(1 - E / E_prev, min_sigma);
  const double mu = (1 - sigma) * untangle_chi(min_det, eps);
  return min_det < mu ? 2 * std::sqrt(mu * (mu - min_det)) : 1e-10;
}

namespace {

void check_inputs(const TetMesh& mesh, const Eigen::MatrixX3d& image) {
  if (image.rows() != mesh.V.rows())
    throw InvalidInput("untangle: image has " + std::to_string(image.rows()) + " rows for " +
                       std::to_string(mesh.V.rows()) + " vertices");
  for (Eigen::Index v = 0; v < image.rows(); ++v)
    if (!image.row(v).allFinite()) throw InvalidInput("untangle: image of vertex " + std::to_string(v) + " is not finite");
  check_tet_indices(mesh);
}

BarrierReference make_reference(const TetMesh& mesh, const Eigen::MatrixX3d& image, const UntangleOptions& opt) {
  // Regular tet of unit edge: volume sqrt(2)/12.
  static const double kRegularVolume = std::sqrt(2.0) / 12;
  Eigen::Matrix3d regular;
  regular.col(0) << 1, 0, 0;
  regular.col(1) << 0.5, std::sqrt(3.0) / 2, 0;
  regular.col(2) << 0.5, std::sqrt(3.0) / 6, std::sqrt(2.0 / 3.0);

  const Eigen::Index n = mesh.T.rows();
  std::vector<Eigen::Matrix3d> R(static_cast<size_t>(n));
  std::vector<double> vol(static_cast<size_t>(n));
  double total = 0;
  for (Eigen::Index t = 0; t < n; ++t) {
    const Eigen::Matrix3d E = tet_edge_matrix(mesh.V, mesh.T, t);
    const double v = E.determinant() / 6;
    if (!(v > 0)) throw InvalidInput("untangle: reference tet " + std::to_string(t) + " has non-positive volume");
    R[static_cast<size_t>(t)] = opt.reference == ReferenceShape::Input ? E : std::cbrt(v / kRegularVolume) * regular;
    vol[static_cast<size_t>(t)] = v;
    total += vol[static_cast<size_t>(t)];
  }
  const double image_volume = opt.normalize_volume ? image_volumes(mesh, image).sum() : 0.0;
  // Scaling all references by s multiplies every J by 1/s; choose s so that sum w_t det J_t = sum w_t.
  const double s = image_volume > 0 ? std::cbrt(image_volume / total) : 1.0;
  BarrierReference ref;
  ref.Rinv.resize(static_cast<size_t>(n));
  ref.weight.resize(static_cast<size_t>(n));
  for (size_t t = 0; t < static_cast<size_t>(n); ++t) {
    ref.Rinv[t] = (s * R[t]).inverse();
    ref.weight[t] = s * s * s * vol[t];
  }
  ref.pack();
  return ref;
}

}  // namespace

UntangleEnergy untangle_energy(const TetMesh& mesh, const Eigen::MatrixX3d& image, double eps,
                               const UntangleOptions& opt) {
  check_inputs(mesh, image);
  if (!(eps > 0)) throw InvalidInput("untangle: eps must be positive, got " + std::to_string(eps));
  const BarrierReference ref = make_reference(mesh, image, opt);
  UntangleEnergy out;
  out.value = barrier_energy(mesh.T, ref, image, eps, opt.lambda, &out.gradient, &out.min_det);
  return out;
}

namespace {

// The untangling proper, over tets T (any set: they may overlap) with references `ref`.
UntangleResult run(const Eigen::MatrixX4i& T, const BarrierReference& ref, const Eigen::MatrixX3d& image,
                   const std::vector<char>& is_fixed, const UntangleOptions& opt, const Preconditioner& given_precondition,
                   const std::vector<Eigen::Matrix3d>* moves = nullptr) {
  if (is_fixed.size() != static_cast<size_t>(image.rows()))
    throw InvalidInput("untangle: " + std::to_string(is_fixed.size()) + " fixed flags for " +
                       std::to_string(image.rows()) + " vertices");
  if (moves && moves->size() != static_cast<size_t>(image.rows()))
    throw InvalidInput("untangle: " + std::to_string(moves->size()) + " move projectors for " +
                       std::to_string(image.rows()) + " vertices");
  UntangleResult result;
  result.image = image;
  double min_det = 0;
  barrier_energy(T, ref, image, 1, opt.lambda, nullptr, &min_det, &result.inverted_before);
  std::vector<Eigen::Index> free_vertices;
  for (Eigen::Index v = 0; v < image.rows(); ++v)
    if (!is_fixed[static_cast<size_t>(v)]) free_vertices.push_back(v);

  Eigen::MatrixX3d& X = result.image;  // fixed rows are never written
  Eigen::MatrixX3d G;
  auto scatter = [&](const Eigen::VectorXd& x) {
    for (size_t i = 0; i < free_vertices.size(); ++i) X.row(free_vertices[i]) = x.segment<3>(3 * static_cast<Eigen::Index>(i));
  };
  Eigen::VectorXd x(3 * static_cast<Eigen::Index>(free_vertices.size()));
  for (size_t i = 0; i < free_vertices.size(); ++i) x.segment<3>(3 * static_cast<Eigen::Index>(i)) = X.row(free_vertices[i]);
  // Restricted moves: every gradient and every preconditioned direction is projected, so that
  // the L-BFGS iterates stay in x0 + the product of the subspaces.
  auto restrict = [&](Eigen::VectorXd& g) {
    if (!moves) return;
    for (size_t i = 0; i < free_vertices.size(); ++i)
      g.segment<3>(3 * static_cast<Eigen::Index>(i)) =
          (*moves)[static_cast<size_t>(free_vertices[i])] * g.segment<3>(3 * static_cast<Eigen::Index>(i));
  };
  Preconditioner precondition = given_precondition;
  if (moves && given_precondition)
    precondition = [&](Eigen::VectorXd& g) {
      restrict(g);
      given_precondition(g);
      restrict(g);
    };

  double eps = opt.initial_eps;
  if (!(opt.initial_eps > 0)) {
    std::vector<double> negative;
    for (Eigen::Index t = 0; t < T.rows(); ++t) {
      const double D = (tet_edge_matrix(X, T, t) * ref.Rinv[static_cast<size_t>(t)]).determinant();
      if (D <= 0) negative.push_back(D);
    }
    eps = untangle_initial_eps(negative);
  }
  LbfgsOptions lbfgs;
  lbfgs.max_iterations = opt.max_inner;
  lbfgs.memory = opt.lbfgs_memory;
  lbfgs.f_tolerance = opt.inner_tolerance;
  lbfgs.g_tolerance = opt.inner_tolerance;
  // First trial step: a tenth of a typical edge of the image.
  lbfgs.first_step = 0.1 * bounding_box_diagonal(image) / std::cbrt(std::max<double>(1, static_cast<double>(T.rows())));

  const auto start = std::chrono::steady_clock::now();
  // The iterate with the fewest inverted tets is the one returned: eps can grow back, and the last
  // iterate is not always the best (the bracket's volume map in its principal frame ended with
  // 14,165 inverted tets after passing 3,665).
  int fewest_inverted = result.inverted_before, stalled = 0, last_inverted = result.inverted_before;
  double first_E = 0;
  int fold_free_outer = 0;  // outer iterations that ended without an inverted tet
  Eigen::MatrixX3d best = X;
  if (!free_vertices.empty()) {
    for (int outer = 0; outer < opt.max_outer && seconds_since(start) < opt.max_seconds; ++outer) {
      const Objective objective = [&](const Eigen::VectorXd& y, Eigen::VectorXd& grad) {
        scatter(y);
        const double E = barrier_energy(T, ref, X, eps, opt.lambda, &G, nullptr);
        for (size_t i = 0; i < free_vertices.size(); ++i) grad.segment<3>(3 * static_cast<Eigen::Index>(i)) = G.row(free_vertices[i]);
        restrict(grad);
        return E;
      };
      const double E_prev = barrier_energy(T, ref, X, eps, opt.lambda, nullptr, nullptr);
      lbfgs.max_iterations = opt.max_inner_folded > 0 && last_inverted > 0 ? opt.max_inner_folded : opt.max_inner;
      const LbfgsResult r = minimize_lbfgs(objective, x, lbfgs, precondition);
      x = r.x;
      scatter(x);
      result.inner_iterations += r.iterations;
      ++result.iterations;
      result.eps = eps;
      const double E = barrier_energy(T, ref, X, eps, opt.lambda, nullptr, &min_det);
      if (min_det > 0) ++fold_free_outer;
      if (min_det > 0 && (std::abs(E_prev - E) <= opt.energy_tolerance * std::abs(E) ||
                          (opt.max_fold_free_outer > 0 && fold_free_outer >= opt.max_fold_free_outer))) {
        last_inverted = 0;
        break;
      }
      int inverted = 0;
      barrier_energy(T, ref, X, eps, opt.lambda, nullptr, nullptr, &inverted);
      last_inverted = inverted;
      const bool progress = inverted < fewest_inverted && fewest_inverted - inverted >= opt.min_outer_progress * fewest_inverted;
      if (inverted < fewest_inverted) {
        fewest_inverted = inverted;
        best = X;
      }
      if (progress) {
        stalled = 0;
      } else if (inverted > 0 && ++stalled >= opt.max_stalled_outer) {
        break;  // the same tets stay inverted: a configuration the fixed vertices lock
      }
      if (outer == 0) first_E = E;
      if (inverted > 0 && opt.max_energy_growth > 0 && E > opt.max_energy_growth * first_E) break;  // locked too
      eps = untangle_next_eps(E, E_prev, min_det, eps, opt.min_sigma);
    }
  }
  if (last_inverted > fewest_inverted) X = best;
  barrier_energy(T, ref, X, std::max(eps, 1e-300), opt.lambda, nullptr, &result.min_det, &result.inverted_after);
  return result;
}

}  // namespace

UntangleResult untangle(const TetMesh& mesh, const Eigen::MatrixX3d& image, const std::vector<char>& is_fixed,
                        const UntangleOptions& opt, const Preconditioner& precondition) {
  check_inputs(mesh, image);
  UntangleResult result = run(mesh.T, make_reference(mesh, image, opt), image, is_fixed, opt, precondition);
  // As documented: counted on the image volumes, as count_inverted() does.
  result.inverted_before = count_inverted(mesh, image);
  result.inverted_after = count_inverted(mesh, result.image);
  return result;
}

UntangleResult untangle_near_inverted(const TetMesh& mesh, const Eigen::MatrixX3d& image,
                                      const std::vector<char>& is_fixed, int rings, const UntangleOptions& opt) {
  check_inputs(mesh, image);
  const Eigen::Index n = mesh.V.rows(), nt = mesh.T.rows();
  if (is_fixed.size() != static_cast<size_t>(n))
    throw InvalidInput("untangle: " + std::to_string(is_fixed.size()) + " fixed flags for " + std::to_string(n) +
                       " vertices");
  std::vector<std::vector<int>> vertex_tets(static_cast<size_t>(n));
  for (Eigen::Index t = 0; t < nt; ++t)
    for (int k = 0; k < 4; ++k) vertex_tets[static_cast<size_t>(mesh.T(t, k))].push_back(static_cast<int>(t));
  // The vertices of the inverted tets, then `rings` rings around them.
  std::vector<char> near(static_cast<size_t>(n), 0);
  std::vector<int> front;
  auto reach = [&](int v, std::vector<int>& into) {
    if (!near[static_cast<size_t>(v)]) near[static_cast<size_t>(v)] = 1, into.push_back(v);
  };
  for (Eigen::Index t = 0; t < nt; ++t)
    if (tet_edge_matrix(image, mesh.T, t).determinant() <= 0)
      for (int k = 0; k < 4; ++k) reach(mesh.T(t, k), front);
  for (int r = 0; r < rings && !front.empty(); ++r) {
    std::vector<int> next;
    for (int v : front)
      for (int t : vertex_tets[static_cast<size_t>(v)])
        for (int k = 0; k < 4; ++k) reach(mesh.T(t, k), next);
    front = std::move(next);
  }
  auto moves = [&](int v) { return near[static_cast<size_t>(v)] && !is_fixed[static_cast<size_t>(v)]; };
  // The tets with a moving vertex, over their own vertices; the others of them stay.
  TetMesh local;
  std::vector<int> local_of(static_cast<size_t>(n), -1), global;
  std::vector<Eigen::Index> tets;
  for (Eigen::Index t = 0; t < nt; ++t)
    if (moves(mesh.T(t, 0)) || moves(mesh.T(t, 1)) || moves(mesh.T(t, 2)) || moves(mesh.T(t, 3))) tets.push_back(t);
  UntangleResult result;
  result.image = image;
  result.inverted_before = result.inverted_after = count_inverted(mesh, image);
  if (tets.empty()) return result;
  local.T.resize(static_cast<Eigen::Index>(tets.size()), 4);
  for (size_t i = 0; i < tets.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      const int v = mesh.T(tets[i], k);
      if (local_of[static_cast<size_t>(v)] < 0) local_of[static_cast<size_t>(v)] = static_cast<int>(global.size()), global.push_back(v);
      local.T(static_cast<Eigen::Index>(i), k) = local_of[static_cast<size_t>(v)];
    }
  const auto m = static_cast<Eigen::Index>(global.size());
  local.V.resize(m, 3);
  Eigen::MatrixX3d local_image(m, 3);
  std::vector<char> local_fixed(global.size(), 0);
  std::vector<int> fixed;
  for (Eigen::Index i = 0; i < m; ++i) {
    const int v = global[static_cast<size_t>(i)];
    local.V.row(i) = mesh.V.row(v);
    local_image.row(i) = image.row(v);
    local_fixed[static_cast<size_t>(i)] = !moves(v);
    if (local_fixed[static_cast<size_t>(i)]) fixed.push_back(static_cast<int>(i));
  }
  const HarmonicMap laplacian(local, Eigen::Map<const Eigen::VectorXi>(fixed.data(), static_cast<Eigen::Index>(fixed.size())));
  const UntangleResult u = untangle(local, local_image, local_fixed, opt, laplacian.preconditioner());
  for (Eigen::Index i = 0; i < m; ++i) result.image.row(global[static_cast<size_t>(i)]) = u.image.row(i);
  result.iterations = u.iterations;
  result.inner_iterations = u.inner_iterations;
  result.min_det = u.min_det;
  result.eps = u.eps;
  result.inverted_after = count_inverted(mesh, result.image);
  return result;
}

UntangleResult untangle_near_first(const TetMesh& mesh, const Eigen::MatrixX3d& image, const std::vector<char>& is_fixed,
                                   int rings, const UntangleOptions& opt, const Preconditioner& precondition) {
  if (rings <= 0) return untangle(mesh, image, is_fixed, opt, precondition);
  // A fold that the fixed ring locks is given up as soon as E grows by a quarter (max_energy_growth).
  // The volume maps of the bench at 10,000 cells (a throwaway trace): where the local untangling
  // succeeds, E grew by 13% at most (bunny, 73,389 of 109,919 tets; kitten 3.7%, spot 4%, 3holes
  // 5%, two-torus none); where it fails, E passed 25% long before the local untangling stopped at
  // twice its first value (the bound before) or on the stall rule: fandisk after 7 of its 19 outer
  // iterations (31 s of local untangling in all), horse 7 of 18, goathead 8 of 12, armadillo 3
  // of 7, rockerarm 2 of 3. The whole untangling that follows a failed local one starts from
  // `image`, so its result does not depend on when the local one gave up.
  UntangleOptions local = opt;
  if (!(local.max_energy_growth > 0)) local.max_energy_growth = 1.25;
  // The cap on folded outer iterations is the whole untangling's: a local one that succeeds is
  // short anyway, and capped it gave spot's hexes at 20,000 cells min 0.219 / 0.295 / 0.302 over
  // three copies moved by round-off (bench/spread.sh) against 0.300 / 0.301 / 0.305.
  local.max_inner_folded = 0;
  const UntangleResult near = untangle_near_inverted(mesh, image, is_fixed, rings, local);
  if (near.inverted_after == 0) return near;
  // From the start, not from the local result: armadillo's volume map (380,179 tets, 15,030
  // inverted) kept 1,004 inverted when the whole untangling went on from where the local one
  // stopped, none from the start.
  UntangleResult all = untangle(mesh, image, is_fixed, opt, precondition);
  all.iterations += near.iterations;
  all.inner_iterations += near.inner_iterations;
  return all;
}

UntangleResult untangle(const Eigen::MatrixX4i& tets, const std::vector<Eigen::Matrix3d>& reference,
                        const Eigen::MatrixX3d& image, const std::vector<char>& is_fixed, const UntangleOptions& opt,
                        const Preconditioner& precondition, const std::vector<Eigen::Matrix3d>* moves) {
  if (reference.size() != static_cast<size_t>(tets.rows()))
    throw InvalidInput("untangle: " + std::to_string(reference.size()) + " references for " +
                       std::to_string(tets.rows()) + " tets");
  TetMesh indices;  // for the index and finiteness checks only
  indices.V = image;
  indices.T = tets;
  check_inputs(indices, image);
  const Eigen::Index n = tets.rows();
  BarrierReference ref;
  ref.Rinv.resize(static_cast<size_t>(n));
  ref.weight.resize(static_cast<size_t>(n));
  double total = 0, image_volume = 0;
  for (Eigen::Index t = 0; t < n; ++t) {
    const double v = reference[static_cast<size_t>(t)].determinant() / 6;
    if (!(v > 0)) throw InvalidInput("untangle: reference " + std::to_string(t) + " has non-positive volume");
    total += v;
    image_volume += tet_edge_matrix(image, tets, t).determinant() / 6;
  }
  const double s = opt.normalize_volume && image_volume > 0 ? std::cbrt(image_volume / total) : 1.0;
  for (size_t t = 0; t < static_cast<size_t>(n); ++t) {
    ref.Rinv[t] = (s * reference[t]).inverse();
    ref.weight[t] = s * s * s * reference[t].determinant() / 6;
  }
  ref.pack();
  return run(tets, ref, image, is_fixed, opt, precondition, moves);
}

}  // namespace polyhex
