#include "harmonic_map.h"

#include <chrono>

#include "core/progress.h"

#include <string>
#include <vector>

#include "core/cholesky_solver.h"
#include "core/error.h"
#include "tet_laplacian.h"

namespace polyhex {
namespace {

// Throws SolverError naming a vertex that no chain of tet edges links to a fixed vertex: its
// row of the interior block belongs to a singular (Neumann) component.
void check_connected_to_fixed(const TetMesh& mesh, const std::vector<char>& is_fixed) {
  const int n = static_cast<int>(mesh.V.rows());
  std::vector<std::vector<int>> tets_of(static_cast<size_t>(n));
  for (Eigen::Index t = 0; t < mesh.T.rows(); ++t)
    for (int k = 0; k < 4; ++k) tets_of[static_cast<size_t>(mesh.T(t, k))].push_back(static_cast<int>(t));
  std::vector<char> reached(is_fixed);
  std::vector<int> stack;
  for (int v = 0; v < n; ++v)
    if (is_fixed[static_cast<size_t>(v)]) stack.push_back(v);
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (int t : tets_of[static_cast<size_t>(v)])
      for (int k = 0; k < 4; ++k) {
        const int w = mesh.T(t, k);
        if (!reached[static_cast<size_t>(w)]) {
          reached[static_cast<size_t>(w)] = 1;
          stack.push_back(w);
        }
      }
  }
  for (int v = 0; v < n; ++v)
    if (!reached[static_cast<size_t>(v)])
      throw SolverError("harmonic map: vertex " + std::to_string(v) +
                        " is not connected to any fixed vertex; its image is undetermined");
}

}  // namespace

HarmonicMap::HarmonicMap(const TetMesh& mesh, const Eigen::VectorXi& fixed) : n_(mesh.V.rows()), fixed_(fixed) {
  const Eigen::Index n = n_;
  if (fixed.size() == 0) throw InvalidInput("harmonic map: no fixed vertex");
  std::vector<char> is_fixed(static_cast<size_t>(n), 0);
  for (Eigen::Index i = 0; i < fixed.size(); ++i) {
    const int v = fixed(i);
    if (v < 0 || v >= n)
      throw InvalidInput("harmonic map: fixed(" + std::to_string(i) + ") = " + std::to_string(v) +
                         " is out of range for " + std::to_string(n) + " vertices");
    if (is_fixed[static_cast<size_t>(v)])
      throw InvalidInput("harmonic map: vertex " + std::to_string(v) + " is fixed twice (fixed(" +
                         std::to_string(i) + "))");
    is_fixed[static_cast<size_t>(v)] = 1;
  }
  const Eigen::SparseMatrix<double> K = tet_laplacian(mesh);  // also validates the tets
  if (fixed.size() == n) return;
  check_connected_to_fixed(mesh, is_fixed);

  // Free vertices get consecutive indices; the system is K_ff X = -K_fb B.
  std::vector<int> free_index(static_cast<size_t>(n), -1), fixed_index(static_cast<size_t>(n), -1);
  for (Eigen::Index i = 0; i < fixed.size(); ++i) fixed_index[static_cast<size_t>(fixed(i))] = static_cast<int>(i);
  for (int v = 0; v < n; ++v)
    if (!is_fixed[static_cast<size_t>(v)]) {
      free_index[static_cast<size_t>(v)] = static_cast<int>(free_vertices_.size());
      free_vertices_.push_back(v);
    }
  const Eigen::Index m = static_cast<Eigen::Index>(free_vertices_.size());
  std::vector<Eigen::Triplet<double>> ff, fb;
  ff.reserve(static_cast<size_t>(K.nonZeros()));
  for (Eigen::Index col = 0; col < K.outerSize(); ++col) {
    const int fc = free_index[static_cast<size_t>(col)];
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it) {
      const int fr = free_index[static_cast<size_t>(it.row())];
      if (fr < 0) continue;
      if (fc >= 0)
        ff.emplace_back(fr, fc, it.value());
      else
        fb.emplace_back(fr, fixed_index[static_cast<size_t>(col)], it.value());
    }
  }
  Eigen::SparseMatrix<double> Kff(m, m);
  Kff.setFromTriplets(ff.begin(), ff.end());
  K_fb_.resize(m, fixed.size());
  K_fb_.setFromTriplets(fb.begin(), fb.end());
  const auto start = std::chrono::steady_clock::now();
  solver_ = std::make_unique<CholeskySolver>(Kff);
  factorize_seconds_ = seconds_since(start);
}

HarmonicMap::~HarmonicMap() = default;
HarmonicMap::HarmonicMap(HarmonicMap&&) noexcept = default;
HarmonicMap& HarmonicMap::operator=(HarmonicMap&&) noexcept = default;

Eigen::MatrixX3d HarmonicMap::map(const Eigen::MatrixX3d& values) const {
  if (values.rows() != fixed_.size())
    throw InvalidInput("harmonic map: " + std::to_string(fixed_.size()) + " fixed vertices but " +
                       std::to_string(values.rows()) + " values");
  Eigen::MatrixX3d image(n_, 3);
  for (Eigen::Index i = 0; i < fixed_.size(); ++i) image.row(fixed_(i)) = values.row(i);
  if (!solver_) return image;
  const Eigen::MatrixXd X = solver_->solve(-(K_fb_ * values));
  for (Eigen::Index i = 0; i < X.rows(); ++i) image.row(free_vertices_[static_cast<size_t>(i)]) = X.row(i);
  return image;
}

void HarmonicMap::precondition(Eigen::VectorXd& g) const {
  const Eigen::Index m = static_cast<Eigen::Index>(free_vertices_.size());
  if (g.size() != 3 * m)
    throw InvalidInput("harmonic map: a gradient of " + std::to_string(g.size()) + " values for " +
                       std::to_string(m) + " free vertices");
  if (solver_) solver_->precondition_interleaved(g);
}

Eigen::MatrixX3d harmonic_map(const TetMesh& mesh, const Eigen::VectorXi& fixed, const Eigen::MatrixX3d& values,
                              double* factorize_seconds) {
  if (values.rows() != fixed.size())
    throw InvalidInput("harmonic map: " + std::to_string(fixed.size()) + " fixed vertices but " +
                       std::to_string(values.rows()) + " values");
  const HarmonicMap h(mesh, fixed);
  if (factorize_seconds) *factorize_seconds = h.factorize_seconds();
  return h.map(values);
}

Eigen::VectorXd image_volumes(const TetMesh& mesh, const Eigen::MatrixX3d& image) {
  if (image.rows() != mesh.V.rows())
    throw InvalidInput("image has " + std::to_string(image.rows()) + " rows for " + std::to_string(mesh.V.rows()) +
                       " vertices");
  check_tet_indices(mesh);
  Eigen::VectorXd vol(mesh.T.rows());
  for (Eigen::Index t = 0; t < mesh.T.rows(); ++t)
    vol(t) = tet_signed_volume(image.row(mesh.T(t, 0)), image.row(mesh.T(t, 1)), image.row(mesh.T(t, 2)),
                               image.row(mesh.T(t, 3)));
  return vol;
}

int count_inverted(const TetMesh& mesh, const Eigen::MatrixX3d& image, double min_volume) {
  const Eigen::VectorXd vol = image_volumes(mesh, image);
  return static_cast<int>((vol.array() <= min_volume).count());
}

}  // namespace polyhex
