#include "subdivision.h"

#include <algorithm>
#include <unordered_map>
#include <vector>

namespace polyhex {

TriMesh midpoint_subdivision(const TriMesh& mesh) {
  const Eigen::Index nv = mesh.V.rows(), nf = mesh.F.rows();
  // Midpoint vertex of each undirected edge, numbered in the order the triangles first meet it.
  std::unordered_map<long long, int> midpoint;
  midpoint.reserve(static_cast<size_t>(3 * nf / 2 + 1));
  std::vector<Eigen::Vector3d> added;
  auto mid = [&](int a, int b) {
    const long long key = static_cast<long long>(std::min(a, b)) * nv + std::max(a, b);
    const auto [it, inserted] = midpoint.try_emplace(key, static_cast<int>(nv + static_cast<Eigen::Index>(added.size())));
    if (inserted) added.push_back(0.5 * (mesh.V.row(a) + mesh.V.row(b)).transpose());
    return it->second;
  };
  TriMesh out;
  out.F.resize(4 * nf, 3);
  for (Eigen::Index f = 0; f < nf; ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    out.F.row(4 * f) << a, ab, ca;
    out.F.row(4 * f + 1) << ab, b, bc;
    out.F.row(4 * f + 2) << ca, bc, c;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  out.V.resize(nv + static_cast<Eigen::Index>(added.size()), 3);
  out.V.topRows(nv) = mesh.V;
  for (size_t i = 0; i < added.size(); ++i) out.V.row(nv + static_cast<Eigen::Index>(i)) = added[i].transpose();
  return out;
}

}  // namespace polyhex
