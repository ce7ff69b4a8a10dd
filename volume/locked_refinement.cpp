#include "locked_refinement.h"

#include <algorithm>
#include <array>

#include "core/error.h"
#include "harmonic_map.h"
#include "presplit.h"

namespace polyhex {

LockedRefinement refine_around_inverted(const TetMesh& tets, const Eigen::MatrixX3d& image,
                                        const Eigen::VectorXi& region, const std::vector<char>& is_fixed) {
  if (image.rows() != tets.V.rows() || region.size() != tets.T.rows() ||
      is_fixed.size() != static_cast<size_t>(tets.V.rows()))
    throw InvalidInput("refine_around_inverted: " + std::to_string(tets.V.rows()) + " vertices and " +
                       std::to_string(tets.T.rows()) + " tets, but " + std::to_string(image.rows()) + " images, " +
                       std::to_string(is_fixed.size()) + " fixed flags and " + std::to_string(region.size()) +
                       " labels");
  std::vector<char> locked(is_fixed.size(), 0);
  const Eigen::VectorXd volume = image_volumes(tets, image);
  for (Eigen::Index t = 0; t < tets.T.rows(); ++t)
    if (volume(t) <= 0)
      for (int k = 0; k < 4; ++k)
        if (!is_fixed[static_cast<size_t>(tets.T(t, k))]) locked[static_cast<size_t>(tets.T(t, k))] = 1;
  std::vector<std::array<int, 2>> edges;
  for (Eigen::Index t = 0; t < tets.T.rows(); ++t)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const int a = std::min(tets.T(t, i), tets.T(t, j)), b = std::max(tets.T(t, i), tets.T(t, j));
        if (locked[static_cast<size_t>(a)] || locked[static_cast<size_t>(b)]) edges.push_back({a, b});
      }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  LockedRefinement out;
  if (edges.empty()) {
    out.tets = tets;
    out.image = image;
    out.region = region;
    return out;
  }
  EdgeSplitResult s = split_edges(tets, edges);
  const Eigen::Index n = tets.V.rows();
  out.image.resize(s.mesh.V.rows(), 3);
  out.image.topRows(n) = image;
  for (size_t i = 0; i < edges.size(); ++i)
    out.image.row(n + static_cast<Eigen::Index>(i)) = 0.5 * (image.row(edges[i][0]) + image.row(edges[i][1]));
  out.region.resize(s.mesh.T.rows());
  for (Eigen::Index t = 0; t < out.region.size(); ++t) out.region(t) = region(s.origin[static_cast<size_t>(t)]);
  out.tets = std::move(s.mesh);
  out.split_edges = static_cast<int>(edges.size());
  return out;
}

}  // namespace polyhex
