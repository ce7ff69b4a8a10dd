#include "topology.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <unordered_map>

namespace polyhex {
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

}  // namespace

EdgeTopology edge_topology(const Eigen::MatrixX3i& F) {
  struct HalfEdge {
    int lo, hi, face;
    bool forward;
  };
  std::vector<HalfEdge> half(3 * F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      half[3 * f + k] = {std::min(a, b), std::max(a, b), static_cast<int>(f), a < b};
    }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return std::tie(x.lo, x.hi, x.face) < std::tie(y.lo, y.hi, y.face);
  });
  EdgeTopology out;
  std::vector<std::array<int, 2>> edges;
  for (size_t i = 0; i < half.size();) {
    size_t j = i;
    int forward = 0;
    while (j < half.size() && half[j].lo == half[i].lo && half[j].hi == half[i].hi) forward += half[j++].forward;
    edges.push_back({half[i].lo, half[i].hi});
    out.face_count.push_back(static_cast<int>(j - i));
    out.forward_count.push_back(forward);
    out.first_face.push_back(half[i].face);
    i = j;
  }
  out.E.resize(static_cast<Eigen::Index>(edges.size()), 2);
  for (size_t e = 0; e < edges.size(); ++e) out.E.row(static_cast<Eigen::Index>(e)) << edges[e][0], edges[e][1];
  return out;
}

Components face_components(const Eigen::MatrixX3i& F, int vertex_count) {
  UnionFind uf(vertex_count);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    uf.unite(F(f, 0), F(f, 1));
    uf.unite(F(f, 0), F(f, 2));
  }
  Components out;
  out.face_component.resize(F.rows());
  std::vector<int> label(vertex_count, -1);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    int& l = label[uf.find(F(f, 0))];
    if (l < 0) l = out.count++;
    out.face_component[f] = l;
  }
  return out;
}

std::vector<int> euler_characteristics(const Eigen::MatrixX3i& F, const EdgeTopology& edges,
                                       const Components& components) {
  std::vector<int> chi(components.count, 0);
  std::unordered_map<int, int> vertex_component;
  vertex_component.reserve(F.rows() * 2);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int c = components.face_component[f];
    chi[c] += 1;
    for (int k = 0; k < 3; ++k)
      if (vertex_component.emplace(F(f, k), c).second) chi[c] += 1;
  }
  for (Eigen::Index e = 0; e < edges.E.rows(); ++e) chi[components.face_component[edges.first_face[e]]] -= 1;
  return chi;
}

std::vector<int> non_manifold_vertices(const Eigen::MatrixX3i& F) {
  // The link of a manifold vertex is one cycle: the opposite edges of its triangles, joined at
  // their ends, form exactly one connected component.
  struct Corner {
    int v, a, b;
  };
  std::vector<Corner> corners(3 * F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) corners[3 * f + k] = {F(f, k), F(f, (k + 1) % 3), F(f, (k + 2) % 3)};
  std::sort(corners.begin(), corners.end(), [](const Corner& x, const Corner& y) { return x.v < y.v; });
  std::vector<int> out;
  std::vector<int> ids;
  for (size_t i = 0; i < corners.size();) {
    size_t j = i;
    while (j < corners.size() && corners[j].v == corners[i].v) ++j;
    ids.clear();
    for (size_t k = i; k < j; ++k) {
      ids.push_back(corners[k].a);
      ids.push_back(corners[k].b);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    UnionFind uf(static_cast<int>(ids.size()));
    auto local = [&](int x) { return static_cast<int>(std::lower_bound(ids.begin(), ids.end(), x) - ids.begin()); };
    int parts = static_cast<int>(ids.size());
    for (size_t k = i; k < j; ++k) {
      const int a = uf.find(local(corners[k].a)), b = uf.find(local(corners[k].b));
      if (a != b) {
        uf.unite(a, b);
        --parts;
      }
    }
    if (parts > 1) out.push_back(corners[i].v);
    i = j;
  }
  return out;
}

}  // namespace polyhex
