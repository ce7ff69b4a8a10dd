#include "needle_split.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <unordered_set>

namespace polyhex {
namespace {

using Tet = std::array<int, 4>;

// Twice the area over the longest edge squared: 0 for collinear vertices, sqrt(3)/2 for equilateral.
double flatness(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return longest > 0 ? (b - a).cross(c - a).norm() / longest : 0;
}

struct Needle {
  int u, v, w;  // uv the longest edge
};

// The needle faces of `tets`, one per long edge, in edge order (deterministic).
std::vector<Needle> needles(const Eigen::MatrixX3d& V, const std::vector<Tet>& tets, double needle) {
  std::vector<std::pair<std::uint64_t, Needle>> found;
  std::unordered_set<std::uint64_t> seen;
  for (const Tet& q : tets)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> f{};
      for (int j = 0, k = 0; j < 4; ++j)
        if (j != skip) f[static_cast<size_t>(k++)] = q[static_cast<size_t>(j)];
      if (flatness(V.row(f[0]), V.row(f[1]), V.row(f[2])) > needle) continue;
      int k = 0;
      double longest = -1;
      for (int j = 0; j < 3; ++j) {
        const double l = (V.row(f[static_cast<size_t>(j)]) - V.row(f[static_cast<size_t>((j + 1) % 3)])).squaredNorm();
        if (l > longest) {
          longest = l;
          k = j;
        }
      }
      Needle n{f[static_cast<size_t>(k)], f[static_cast<size_t>((k + 1) % 3)], f[static_cast<size_t>((k + 2) % 3)]};
      if (n.u > n.v) std::swap(n.u, n.v);
      const std::uint64_t key = (static_cast<std::uint64_t>(n.u) << 32) | static_cast<std::uint32_t>(n.v);
      if (seen.insert(key).second) found.emplace_back(key, n);
    }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Needle> out;
  out.reserve(found.size());
  for (const auto& [key, n] : found) out.push_back(n);
  return out;
}

bool has(const Tet& q, int v) { return std::find(q.begin(), q.end(), v) != q.end(); }

}  // namespace

NeedleSplit split_needle_edges(TetMesh& mesh, const NeedleSplitOptions& opt) {
  std::vector<Tet> tets(static_cast<size_t>(mesh.T.rows()));
  for (Eigen::Index t = 0; t < mesh.T.rows(); ++t)
    for (int k = 0; k < 4; ++k) tets[static_cast<size_t>(t)][static_cast<size_t>(k)] = mesh.T(t, k);
  NeedleSplit out;
  out.parent.resize(tets.size());
  std::iota(out.parent.begin(), out.parent.end(), 0);
  auto relative_volume = [&](const Tet& q) {
    return tet_relative_volume(mesh.V.row(q[0]), mesh.V.row(q[1]), mesh.V.row(q[2]), mesh.V.row(q[3]));
  };

  for (int pass = 0; pass < opt.max_passes; ++pass) {
    const std::vector<Needle> found = needles(mesh.V, tets, opt.needle);
    if (found.empty()) break;
    std::vector<std::vector<int>> tets_of(static_cast<size_t>(mesh.V.rows()));
    for (size_t t = 0; t < tets.size(); ++t)
      for (int v : tets[t]) tets_of[static_cast<size_t>(v)].push_back(static_cast<int>(t));
    // Rings that share a tet wait for the next pass, and so does an edge whose two ends are both in
    // a ring split in this pass (the new tets there may contain it and are not in tets_of).
    std::vector<char> gone(tets.size(), 0), dirty(static_cast<size_t>(mesh.V.rows()), 0);
    std::vector<Tet> added;
    std::vector<int> added_parent;
    int split = 0;
    for (const Needle& n : found) {
      if (dirty[static_cast<size_t>(n.u)] && dirty[static_cast<size_t>(n.v)]) continue;
      std::vector<int> ring;
      for (int t : tets_of[static_cast<size_t>(n.u)])
        if (has(tets[static_cast<size_t>(t)], n.v)) ring.push_back(t);
      if (std::any_of(ring.begin(), ring.end(), [&](int t) { return gone[static_cast<size_t>(t)] != 0; })) continue;
      std::vector<Tet> made;
      std::vector<int> made_parent;
      bool ok = true;
      for (int t : ring) {
        const Tet& q = tets[static_cast<size_t>(t)];
        if (has(q, n.w)) continue;  // on the needle face: flat, removed
        for (int replaced : {n.u, n.v}) {
          Tet r = q;
          *std::find(r.begin(), r.end(), replaced) = n.w;
          ok = ok && relative_volume(r) > opt.flat;
          made.push_back(r);
          made_parent.push_back(out.parent[static_cast<size_t>(t)]);
        }
      }
      if (!ok) continue;
      for (int t : ring) {
        gone[static_cast<size_t>(t)] = 1;
        for (int v : tets[static_cast<size_t>(t)]) dirty[static_cast<size_t>(v)] = 1;
        out.removed_tets += has(tets[static_cast<size_t>(t)], n.w);
      }
      added.insert(added.end(), made.begin(), made.end());
      added_parent.insert(added_parent.end(), made_parent.begin(), made_parent.end());
      ++split;
    }
    if (split == 0) break;
    out.edges += split;
    std::vector<Tet> next;
    std::vector<int> next_parent;
    next.reserve(tets.size() + added.size());
    for (size_t t = 0; t < tets.size(); ++t)
      if (!gone[t]) {
        next.push_back(tets[t]);
        next_parent.push_back(out.parent[t]);
      }
    next.insert(next.end(), added.begin(), added.end());
    next_parent.insert(next_parent.end(), added_parent.begin(), added_parent.end());
    tets = std::move(next);
    out.parent = std::move(next_parent);
  }

  std::vector<std::vector<int>> tets_of(static_cast<size_t>(mesh.V.rows()));
  for (size_t t = 0; t < tets.size(); ++t)
    for (int v : tets[t]) tets_of[static_cast<size_t>(v)].push_back(static_cast<int>(t));
  std::unordered_set<int> with_needle;
  for (const Needle& n : needles(mesh.V, tets, opt.needle))
    for (int t : tets_of[static_cast<size_t>(n.u)])
      if (has(tets[static_cast<size_t>(t)], n.v) && has(tets[static_cast<size_t>(t)], n.w)) with_needle.insert(t);
  out.left = static_cast<int>(with_needle.size());
  mesh.T.resize(static_cast<Eigen::Index>(tets.size()), 4);
  for (size_t t = 0; t < tets.size(); ++t)
    for (int k = 0; k < 4; ++k) mesh.T(static_cast<Eigen::Index>(t), k) = tets[t][static_cast<size_t>(k)];
  return out;
}

}  // namespace polyhex
