#include "presplit.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <set>
#include <string>
#include <unordered_set>
#include <vector>

#include "core/error.h"
#include "tet_laplacian.h"

namespace polyhex {
namespace {

using Tet = std::array<int, 4>;

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// Growing mesh with vertex -> tet incidence, kept exact under the two splits.
struct Work {
  std::vector<Eigen::Vector3d> V;
  std::vector<Tet> T;
  std::vector<std::vector<int>> tets_of;  // per vertex, the tets using it
  std::vector<int> origin;                // per tet, the tet of the input it lies in

  int add_vertex(const Eigen::Vector3d& p) {
    V.push_back(p);
    tets_of.emplace_back();
    return static_cast<int>(V.size()) - 1;
  }
  int add_tet(const Tet& t, int from) {
    T.push_back(t);
    origin.push_back(from);
    const int id = static_cast<int>(T.size()) - 1;
    for (int v : t) tets_of[static_cast<size_t>(v)].push_back(id);
    return id;
  }
  void replace_in_list(int v, int old_tet, int new_tet) {
    auto& list = tets_of[static_cast<size_t>(v)];
    *std::find(list.begin(), list.end(), old_tet) = new_tet;
  }

  // Tet t = (.. a .. b ..) becomes (.. a .. m ..) and a new tet (.. m .. b ..) is appended: replacing
  // one vertex of a tet by a point of the segment towards another keeps the orientation.
  void split_edge(int a, int b) {
    std::vector<int> around;
    for (int t : tets_of[static_cast<size_t>(a)]) {
      const Tet& q = T[static_cast<size_t>(t)];
      if (std::find(q.begin(), q.end(), b) != q.end()) around.push_back(t);
    }
    const int m = add_vertex(0.5 * (V[static_cast<size_t>(a)] + V[static_cast<size_t>(b)]));
    for (int t : around) {
      Tet other = T[static_cast<size_t>(t)];
      for (int& v : other)
        if (v == a) v = m;  // uses b, m and the two others
      for (int& v : T[static_cast<size_t>(t)])
        if (v == b) v = m;  // tet t now uses a, m and the two others
      T.push_back(other);
      origin.push_back(origin[static_cast<size_t>(t)]);
      const int id = static_cast<int>(T.size()) - 1;
      replace_in_list(b, t, id);
      tets_of[static_cast<size_t>(m)].push_back(t);
      for (int v : other)
        if (v != b) tets_of[static_cast<size_t>(v)].push_back(id);
    }
  }

  // The interior face (a b c) gets its centroid m; each of its two tets (a b c x) becomes
  // (m b c x), (a m c x), (a b m x): a vertex of a tet replaced by a point of its own face keeps
  // the orientation.
  void split_face(int a, int b, int c) {
    std::vector<int> around;
    for (int t : tets_of[static_cast<size_t>(a)]) {
      const Tet& q = T[static_cast<size_t>(t)];
      if (std::find(q.begin(), q.end(), b) != q.end() && std::find(q.begin(), q.end(), c) != q.end()) around.push_back(t);
    }
    const int m = add_vertex((V[static_cast<size_t>(a)] + V[static_cast<size_t>(b)] + V[static_cast<size_t>(c)]) / 3);
    for (int t : around) {
      const Tet q = T[static_cast<size_t>(t)];
      bool first = true;
      for (int corner : {a, b, c}) {
        Tet r = q;
        *std::find(r.begin(), r.end(), corner) = m;
        if (first) {  // tet t becomes the copy without a
          auto& list = tets_of[static_cast<size_t>(corner)];
          list.erase(std::find(list.begin(), list.end(), t));
          T[static_cast<size_t>(t)] = r;
          tets_of[static_cast<size_t>(m)].push_back(t);
          first = false;
        } else {
          add_tet(r, origin[static_cast<size_t>(t)]);
        }
      }
    }
  }

  // Tet t = (a b c d) with centroid m becomes (m b c d), (a m c d), (a b m d), (a b c m).
  void split_tet(int t) {
    const Tet q = T[static_cast<size_t>(t)];
    const Eigen::Vector3d c = 0.25 * (V[static_cast<size_t>(q[0])] + V[static_cast<size_t>(q[1])] +
                                      V[static_cast<size_t>(q[2])] + V[static_cast<size_t>(q[3])]);
    const int m = add_vertex(c);
    // Tet t keeps index t as (m b c d): vertex a leaves it.
    auto& list_a = tets_of[static_cast<size_t>(q[0])];
    list_a.erase(std::find(list_a.begin(), list_a.end(), t));
    T[static_cast<size_t>(t)][0] = m;
    tets_of[static_cast<size_t>(m)].push_back(t);
    for (int k = 1; k < 4; ++k) {
      Tet r = q;
      r[static_cast<size_t>(k)] = m;
      add_tet(r, origin[static_cast<size_t>(t)]);
    }
  }
};


// Validated input as a Work mesh.
Work load(const TetMesh& mesh) {
  check_tet_indices(mesh);
  for (Eigen::Index t = 0; t < mesh.T.rows(); ++t)
    if (!(tet_signed_volume(mesh.V.row(mesh.T(t, 0)), mesh.V.row(mesh.T(t, 1)), mesh.V.row(mesh.T(t, 2)),
                            mesh.V.row(mesh.T(t, 3))) > 0))
      throw InvalidInput("presplit: tet " + std::to_string(t) + " has non-positive volume");
  Work w;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) w.add_vertex(mesh.V.row(v).transpose());
  for (Eigen::Index t = 0; t < mesh.T.rows(); ++t)
    w.add_tet({mesh.T(t, 0), mesh.T(t, 1), mesh.T(t, 2), mesh.T(t, 3)}, static_cast<int>(t));
  return w;
}

TetMesh to_mesh(const Work& w) {
  TetMesh m;
  m.V.resize(static_cast<Eigen::Index>(w.V.size()), 3);
  for (size_t v = 0; v < w.V.size(); ++v) m.V.row(static_cast<Eigen::Index>(v)) = w.V[v].transpose();
  m.T.resize(static_cast<Eigen::Index>(w.T.size()), 4);
  for (size_t t = 0; t < w.T.size(); ++t)
    for (int k = 0; k < 4; ++k) m.T(static_cast<Eigen::Index>(t), k) = w.T[t][static_cast<size_t>(k)];
  return m;
}

}  // namespace

PresplitResult presplit(const TetMesh& mesh) {
  std::vector<char> on_boundary(static_cast<size_t>(mesh.V.rows()), 0);
  for (int v : boundary_vertices(mesh)) on_boundary[static_cast<size_t>(v)] = 1;
  std::unordered_set<std::uint64_t> boundary_edges;
  const Eigen::MatrixX3i B = boundary_faces(mesh);
  std::set<std::array<int, 3>> boundary_faces_set;
  for (Eigen::Index f = 0; f < B.rows(); ++f) {
    for (int k = 0; k < 3; ++k) boundary_edges.insert(edge_key(B(f, k), B(f, (k + 1) % 3)));
    std::array<int, 3> sorted{B(f, 0), B(f, 1), B(f, 2)};
    std::sort(sorted.begin(), sorted.end());
    boundary_faces_set.insert(sorted);
  }

  Work w = load(mesh);
  auto boundary = [&](int v) { return static_cast<size_t>(v) < on_boundary.size() && on_boundary[static_cast<size_t>(v)]; };

  PresplitResult result;
  // New vertices are interior, so no split creates a new interior edge or face between boundary
  // vertices; an edge split removes every all-boundary tet around that edge, a face split both tets
  // of the face. The loop therefore ends after one pass of each; it is written as a loop so that
  // this reasoning is checked.
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<std::uint64_t> to_split;
    std::unordered_set<std::uint64_t> seen;
    for (const Tet& q : w.T)
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) {
          const int a = q[static_cast<size_t>(i)], b = q[static_cast<size_t>(j)];
          if (!boundary(a) || !boundary(b)) continue;
          const std::uint64_t key = edge_key(a, b);
          if (boundary_edges.count(key) || !seen.insert(key).second) continue;
          to_split.push_back(key);
        }
    std::sort(to_split.begin(), to_split.end());  // deterministic vertex numbering
    for (std::uint64_t key : to_split) w.split_edge(static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu));
    result.split_edges += static_cast<int>(to_split.size());
    changed |= !to_split.empty();

    // Interior faces with three boundary vertices: if those land on one polycube facet, the
    // two tets on either side of the face cannot both keep their orientation.
    std::vector<std::array<int, 3>> faces;
    {
      std::set<std::array<int, 3>> seen_faces;
      for (const Tet& q : w.T)
        for (int skip = 0; skip < 4; ++skip) {
          std::array<int, 3> f{};
          int k = 0;
          for (int j = 0; j < 4; ++j)
            if (j != skip) f[static_cast<size_t>(k++)] = q[static_cast<size_t>(j)];
          if (!boundary(f[0]) || !boundary(f[1]) || !boundary(f[2])) continue;
          std::sort(f.begin(), f.end());
          if (boundary_faces_set.count(f)) continue;
          if (seen_faces.insert(f).second) faces.push_back(f);
        }
    }
    std::sort(faces.begin(), faces.end());
    for (const auto& f : faces) w.split_face(f[0], f[1], f[2]);
    result.split_faces += static_cast<int>(faces.size());
    changed |= !faces.empty();

    // What is left with four boundary vertices has all its faces on the boundary (a solid of one tet).
    const int tet_count = static_cast<int>(w.T.size());
    for (int t = 0; t < tet_count; ++t) {
      const Tet& q = w.T[static_cast<size_t>(t)];
      if (boundary(q[0]) && boundary(q[1]) && boundary(q[2]) && boundary(q[3])) {
        w.split_tet(t);
        ++result.split_tets;
        changed = true;
      }
    }
  }

  result.mesh = to_mesh(w);
  return result;
}

EdgeSplitResult split_edges(const TetMesh& mesh, const std::vector<std::array<int, 2>>& edges) {
  Work w = load(mesh);
  for (const auto& e : edges) {
    auto is_edge = [&] {
      if (e[0] == e[1] || std::min(e[0], e[1]) < 0 || std::max(e[0], e[1]) >= mesh.V.rows()) return false;
      const auto& around = w.tets_of[static_cast<size_t>(e[0])];
      return std::any_of(around.begin(), around.end(), [&](int t) {
        const Tet& q = w.T[static_cast<size_t>(t)];
        return std::find(q.begin(), q.end(), e[1]) != q.end();
      });
    };
    if (!is_edge())
      throw InvalidInput("split_edges: (" + std::to_string(e[0]) + ", " + std::to_string(e[1]) +
                         ") is not an edge of the mesh");
    w.split_edge(e[0], e[1]);
  }
  EdgeSplitResult out;
  out.mesh = to_mesh(w);
  out.origin = std::move(w.origin);
  return out;
}

}  // namespace polyhex
