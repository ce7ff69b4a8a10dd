#include "surface_layout.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <random>
#include <set>
#include <unordered_map>
#include <tuple>
#include <utility>

#include "core/error.h"

namespace polyhex {
namespace {

using Vec = Eigen::Vector3d;

// Half-edges by their first vertex, (second vertex, face) each, in any order: seven in one cache
// line per vertex, the rest (vertices of high degree, as corners get) in an overflow list. The
// corner optimization builds a mesh for every layout it traces, so no allocation per vertex and
// no hashing.
class HalfEdges {
 public:
  void add_vertex() { at_.emplace_back(); }
  int face(int a, int b) const {
    const Slot* x = find(a, b);
    return x ? x->face : -1;
  }
  // Half-edge (a, b) of face f: added, or its face replaced.
  void set(int a, int b, int f) {
    if (Slot* x = find(a, b)) {
      x->face = f;
      return;
    }
    Slots& s = at_[static_cast<size_t>(a)];
    if (s.n < kInline) {
      s.slot[s.n] = {b, f};
    } else {
      if (s.more < 0) s.more = static_cast<int>(overflow_.size()), overflow_.emplace_back();
      overflow_[static_cast<size_t>(s.more)].push_back({b, f});
    }
    ++s.n;
  }
  // Removes half-edge (a, b) if face f has it.
  void erase(int a, int b, int f) {
    Slot* x = find(a, b);
    if (!x || x->face != f) return;
    Slots& s = at_[static_cast<size_t>(a)];
    *x = s.n > kInline ? overflow_[static_cast<size_t>(s.more)].back() : s.slot[s.n - 1];
    if (s.n > kInline) overflow_[static_cast<size_t>(s.more)].pop_back();
    --s.n;
  }

 private:
  static constexpr int kInline = 7;
  struct Slot {
    int to = -1, face = -1;
  };
  struct Slots {
    Slot slot[kInline];
    int n = 0, more = -1;  // half-edges, index in overflow_ of those beyond kInline
  };
  const Slot* find(int a, int b) const {
    const Slots& s = at_[static_cast<size_t>(a)];
    const int inline_count = std::min(s.n, kInline);
    for (int i = 0; i < inline_count; ++i)
      if (s.slot[i].to == b) return &s.slot[i];
    if (s.n > kInline)
      for (const Slot& x : overflow_[static_cast<size_t>(s.more)])
        if (x.to == b) return &x;
    return nullptr;
  }
  Slot* find(int a, int b) { return const_cast<Slot*>(std::as_const(*this).find(a, b)); }
  std::vector<Slots> at_;
  std::vector<std::vector<Slot>> overflow_;
};

// A triangle mesh that can split edges and faces, with directed-edge lookup for one-rings.
class EditableMesh {
 public:
  explicit EditableMesh(const TriMesh& m) {
    for (Eigen::Index v = 0; v < m.V.rows(); ++v) V.push_back(m.V.row(v).transpose());
    vface.assign(V.size(), -1);
    for (size_t v = 0; v < V.size(); ++v) half_.add_vertex();
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) add_face(m.F(f, 0), m.F(f, 1), m.F(f, 2));
  }

  std::vector<Vec> V;
  std::vector<std::array<int, 3>> F;
  std::vector<int> vface;

  int face_of(int a, int b) const { return half_.face(a, b); }
  int add_face(int a, int b, int c) {
    F.push_back({-1, -1, -1});
    set_face(static_cast<int>(F.size()) - 1, a, b, c);
    return static_cast<int>(F.size()) - 1;
  }
  void set_face(int f, int a, int b, int c) {
    auto& t = F[f];
    if (t[0] >= 0)
      for (int k = 0; k < 3; ++k) half_.erase(t[k], t[(k + 1) % 3], f);
    t = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      half_.set(t[k], t[(k + 1) % 3], f);
      vface[t[k]] = f;
    }
  }
  int add_vertex(const Vec& p) {
    V.push_back(p);
    vface.push_back(-1);
    half_.add_vertex();
    return static_cast<int>(V.size()) - 1;
  }
  static int third(const std::array<int, 3>& t, int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (t[k] != a && t[k] != b) return t[k];
    return -1;
  }
  bool has_edge(int a, int b) const { return face_of(a, b) >= 0 || face_of(b, a) >= 0; }
  // Splits edge (a, b) at p (on the edge); returns the new vertex.
  int split_edge(int a, int b, const Vec& p) {
    const int f1 = face_of(a, b), f2 = face_of(b, a);
    const int m = add_vertex(p);
    if (f1 >= 0) {
      const int c = third(F[f1], a, b);
      set_face(f1, a, m, c);
      add_face(m, b, c);
    }
    if (f2 >= 0) {
      const int d = third(F[f2], a, b);
      set_face(f2, b, m, d);
      add_face(m, a, d);
    }
    return m;
  }
  int split_edge(int a, int b) { return split_edge(a, b, 0.5 * (V[a] + V[b])); }
  int split_face(int f, const Vec& p) {
    const auto [a, b, c] = F[f];
    const int m = add_vertex(p);
    set_face(f, a, b, m);
    add_face(b, c, m);
    add_face(c, a, m);
    return m;
  }
  // Neighbours of v, counter-clockwise seen from outside (for a triangle (v, a, b): a, then b).
  std::vector<int> ring(int v) const {
    std::vector<int> out;
    ring(v, out);
    return out;
  }
  // The same into `out` (cleared first), so that a search reuses one buffer.
  void ring(int v, std::vector<int>& out) const {
    out.clear();
    const auto& t = F[vface[v]];
    const int k = t[0] == v ? 0 : t[1] == v ? 1 : 2;
    const int start = t[(k + 1) % 3];
    int cur = start;
    do {
      out.push_back(cur);
      const int f = face_of(v, cur);
      if (f < 0 || out.size() > 10000) throw MeshingError("surface layout: the mesh is not a closed manifold");
      cur = third(F[f], v, cur);
    } while (cur != start);
  }

 private:
  HalfEdges half_;
};

// The mesh edges that paths run along, each with a value, looked up from either end: a few per
// vertex, so a linear search beats a hash map (the corner optimization asks for every edge of the
// mesh at every layout it traces).
class EdgeValues {
 public:
  // The value of edge {a, b}, or nullptr.
  const int* find(int a, int b) const {
    if (static_cast<size_t>(a) >= at_.size()) return nullptr;
    for (const auto& [w, value] : at_[static_cast<size_t>(a)])
      if (w == b) return &value;
    return nullptr;
  }
  bool contains(int a, int b) const { return find(a, b) != nullptr; }
  void set(int a, int b, int value) {
    put(a, b, value);
    put(b, a, value);
  }
  void erase(int a, int b) {
    remove(a, b);
    remove(b, a);
  }

 private:
  void put(int a, int b, int value) {
    if (static_cast<size_t>(a) >= at_.size()) at_.resize(static_cast<size_t>(a) + 1);
    for (auto& [w, v] : at_[static_cast<size_t>(a)])
      if (w == b) {
        v = value;
        return;
      }
    at_[static_cast<size_t>(a)].emplace_back(b, value);
  }
  void remove(int a, int b) {
    if (static_cast<size_t>(a) >= at_.size()) return;
    auto& list = at_[static_cast<size_t>(a)];
    list.erase(std::remove_if(list.begin(), list.end(), [b](const std::pair<int, int>& h) { return h.first == b; }), list.end());
  }
  std::vector<std::vector<std::pair<int, int>>> at_;
};

// Paths that split more edges than this many per vertex of the surface and corner wind around
// each other; the layout is given up before it takes the memory (fertility at --corners 1000, 990
// corners on 4,494 vertices: out of memory at 6.6 GB; tangled layouts split up to 84 per vertex,
// fertility's at 164 corners; valid ones below 2).
constexpr int kMaxSplitsPerVertex = 100;

// Thrown when the paths split more than kMaxSplitsPerVertex: another tracing order does no better.
struct LayoutOverflow : MeshingError {
  using MeshingError::MeshingError;
};

class Tracer {
 public:
  Tracer(const TriMesh& surface, const PolycubeDomain& d, unsigned seed, bool check_cuts)
      : m_(surface),
        d_(d),
        input_vertices_(static_cast<int>(surface.V.rows())),
        max_splits_(static_cast<int>(std::min<Eigen::Index>(kMaxSplitsPerVertex * (surface.V.rows() + d.V.rows()),
                                                             std::numeric_limits<int>::max()))),
        seed_(seed),
        check_cuts_(check_cuts && d.genus > 0) {}

  SurfaceLayout run() {
    insert_corners();
    build_rotations();
    paths_.assign(d_.E.rows(), {});
    // An edge whose path would cut the surface otherwise than the edge cuts the domain (around
    // the wrong side of a handle) waits until the edges traced meanwhile make the cuts agree.
    std::deque<int> queue;
    for (int e : tracing_order()) queue.push_back(e);
    size_t waited = 0;
    while (!queue.empty()) {
      const int e = queue.front();
      queue.pop_front();
      if (trace(e)) {
        waited = 0;
        continue;
      }
      if (++waited > queue.size())
        throw MeshingError("surface layout: every path for polycube edge " + std::to_string(e) + " between corners " +
                           std::to_string(d_.E(e, 0)) + " and " + std::to_string(d_.E(e, 1)) +
                           " cuts the surface otherwise than the edge cuts the polycube");
      queue.push_back(e);
    }
    SurfaceLayout out;
    out.face_patch = verify();
    out.mesh.V.resize(static_cast<Eigen::Index>(m_.V.size()), 3);
    for (size_t v = 0; v < m_.V.size(); ++v) out.mesh.V.row(static_cast<Eigen::Index>(v)) = m_.V[v].transpose();
    out.mesh.F.resize(static_cast<Eigen::Index>(m_.F.size()), 3);
    for (size_t f = 0; f < m_.F.size(); ++f)
      out.mesh.F.row(static_cast<Eigen::Index>(f)) << m_.F[f][0], m_.F[f][1], m_.F[f][2];
    out.corner_vertex = Eigen::Map<Eigen::VectorXi>(corner_vertex_.data(), static_cast<Eigen::Index>(corner_vertex_.size()));
    out.paths = paths_;
    out.split_edges = split_edges_;
    out.split_faces = split_faces_;
    return out;
  }

 private:
  void insert_corners() {
    const int nc = static_cast<int>(d_.V.rows());
    corner_of_.assign(m_.V.size(), -1);
    // Bounding spheres of the triangles: most are too far to need the exact closest point. A split
    // triangle keeps its sphere (its part still lies in it); the triangles a split appends get theirs.
    std::vector<Vec> centre;
    std::vector<double> radius;
    auto add_spheres = [&] {
      for (size_t f = centre.size(); f < m_.F.size(); ++f) {
        const auto& t = m_.F[f];
        const Vec o = (m_.V[t[0]] + m_.V[t[1]] + m_.V[t[2]]) / 3;
        centre.push_back(o);
        radius.push_back(std::max({(m_.V[t[0]] - o).norm(), (m_.V[t[1]] - o).norm(), (m_.V[t[2]] - o).norm()}));
      }
    };
    // The triangles there are before any split, by the grid cell of their sphere's centre: a
    // corner visits the cells outward from its own until no sphere in farther cells can hold a
    // closer point. The triangles that splits append are few and tried one by one.
    add_spheres();
    const size_t grid_faces = m_.F.size();
    Vec lo = Vec::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    double rmax = 0, rsum = 0;
    for (size_t f = 0; f < grid_faces; ++f) {
      lo = lo.cwiseMin(centre[f]);
      hi = hi.cwiseMax(centre[f]);
      rmax = std::max(rmax, radius[f]);
      rsum += radius[f];
    }
    const double h = std::max({2 * rsum / static_cast<double>(std::max<size_t>(grid_faces, 1)),
                               (hi - lo).maxCoeff() / 64, 1e-300});
    std::array<int, 3> dims{};
    for (int k = 0; k < 3; ++k) dims[k] = grid_faces ? static_cast<int>((hi[k] - lo[k]) / h) + 1 : 0;
    auto cell_of = [&](const Vec& x, int k) { return static_cast<int>(std::floor((x[k] - lo[k]) / h)); };
    std::vector<int> cell_start(static_cast<size_t>(dims[0]) * dims[1] * dims[2] + 1, 0), cell_faces(grid_faces);
    auto cell_index = [&](int i, int j, int k) { return (static_cast<size_t>(k) * dims[1] + j) * dims[0] + i; };
    std::vector<size_t> face_cell(grid_faces);
    for (size_t f = 0; f < grid_faces; ++f) {
      face_cell[f] = cell_index(std::min(cell_of(centre[f], 0), dims[0] - 1), std::min(cell_of(centre[f], 1), dims[1] - 1),
                                std::min(cell_of(centre[f], 2), dims[2] - 1));
      ++cell_start[face_cell[f] + 1];
    }
    std::partial_sum(cell_start.begin(), cell_start.end(), cell_start.begin());
    {
      std::vector<int> fill(cell_start.begin(), cell_start.end() - 1);
      for (size_t f = 0; f < grid_faces; ++f) cell_faces[static_cast<size_t>(fill[face_cell[f]]++)] = static_cast<int>(f);
    }
    for (int c = 0; c < nc; ++c) {
      add_spheres();
      const Vec p = d_.V.row(c).transpose();
      int best_f = -1;
      double best = std::numeric_limits<double>::infinity();
      Eigen::Vector3d best_bary = Eigen::Vector3d::Constant(1.0 / 3);
      // The closest point of triangle f, unless its sphere is farther than the closest point so
      // far (lower^2 > best, decided without the square root where the squares leave no doubt: a
      // relative margin far beyond their rounding); among equally close triangles the first, so
      // that the order they are tried in does not matter.
      double reach = std::numeric_limits<double>::infinity();  // sqrt(best)
      auto consider = [&](size_t f) {
        const double d2 = (p - centre[f]).squaredNorm(), r = radius[f] + reach, r2 = r * r;
        if (d2 > r2 * (1 + 1e-9)) return;
        if (!(d2 < r2 * (1 - 1e-9))) {
          const double lower = std::max(0.0, std::sqrt(d2) - radius[f]);
          if (lower * lower > best) return;
        }
        const auto& t = m_.F[f];
        const Eigen::Vector3d w = closest_barycentric(p, m_.V[t[0]], m_.V[t[1]], m_.V[t[2]]);
        const double dist = (w[0] * m_.V[t[0]] + w[1] * m_.V[t[1]] + w[2] * m_.V[t[2]] - p).squaredNorm();
        if (dist < best || (dist == best && static_cast<int>(f) < best_f))
          best = dist, best_f = static_cast<int>(f), best_bary = w, reach = std::sqrt(best);
      };
      const std::array<int, 3> at{cell_of(p, 0), cell_of(p, 1), cell_of(p, 2)};
      int last_shell = 0;  // beyond it every cell of the grid has been visited
      for (int k = 0; k < 3; ++k) last_shell = std::max({last_shell, at[k], dims[k] - 1 - at[k]});
      for (int shell = 0; shell <= last_shell && grid_faces > 0; ++shell) {
        // Points in cells of this shell are at least (shell - 1) h from p; their spheres' surfaces
        // at least that minus rmax.
        if (shell > 1 && (shell - 1) * h - rmax > reach * (1 + 1e-9)) break;
        for (int k = std::max(0, at[2] - shell); k <= std::min(dims[2] - 1, at[2] + shell); ++k)
          for (int j = std::max(0, at[1] - shell); j <= std::min(dims[1] - 1, at[1] + shell); ++j) {
            // On the shell's sides across y and z the whole row of cells, else its two ends.
            const bool whole_row = std::abs(j - at[1]) == shell || std::abs(k - at[2]) == shell;
            for (int i = std::max(0, at[0] - shell); i <= std::min(dims[0] - 1, at[0] + shell);
                 i += whole_row || i != at[0] - shell ? 1 : 2 * shell) {
              if (!whole_row && std::abs(i - at[0]) != shell) continue;
              const size_t cell = cell_index(i, j, k);
              for (int n = cell_start[cell]; n < cell_start[cell + 1]; ++n)
                consider(static_cast<size_t>(cell_faces[static_cast<size_t>(n)]));
            }
          }
      }
      for (size_t f = grid_faces; f < m_.F.size(); ++f) consider(f);
      if (best_f < 0) throw MeshingError("surface layout: corner " + std::to_string(c) + " is not a finite point");
      const auto t = m_.F[best_f];
      const Vec q = best_bary[0] * m_.V[t[0]] + best_bary[1] * m_.V[t[1]] + best_bary[2] * m_.V[t[2]];
      // Snap near a vertex or an edge: no sliver triangles around corners.
      constexpr double snap = 0.1;
      int v = -1;
      const int big = static_cast<int>(std::max_element(best_bary.data(), best_bary.data() + 3) - best_bary.data());
      if (best_bary[big] > 1 - snap && corner_of_[t[big]] < 0) {
        v = t[big];
      } else {
        const int small = static_cast<int>(std::min_element(best_bary.data(), best_bary.data() + 3) - best_bary.data());
        if (best_bary[small] < snap) {
          const int a = t[(small + 1) % 3], b = t[(small + 2) % 3];
          const double s = best_bary[(small + 2) % 3] / (best_bary[(small + 1) % 3] + best_bary[(small + 2) % 3]);
          v = m_.split_edge(a, b, (1 - s) * m_.V[a] + s * m_.V[b]);
          ++split_edges_;
        } else {
          v = m_.split_face(best_f, q);
          ++split_faces_;
        }
        corner_of_.resize(m_.V.size(), -1);
      }
      corner_of_[v] = c;
      corner_vertex_.push_back(v);
    }
    blocked_.assign(m_.V.size(), 0);
    for (int v : corner_vertex_) blocked_[v] = 1;
  }

  // Domain edges around each corner, counter-clockwise seen from outside.
  void build_rotations() {
    for (Eigen::Index e = 0; e < d_.E.rows(); ++e) edge_id_[{d_.E(e, 0), d_.E(e, 1)}] = static_cast<int>(e);
    auto eid = [&](int a, int b) { return edge_id_.at(std::minmax(a, b)); };
    std::vector<std::map<int, int>> next(d_.V.rows());  // at corner c: neighbour corner -> next neighbour corner
    for (Eigen::Index f = 0; f < d_.Q.rows(); ++f)
      for (int k = 0; k < 4; ++k) {
        const int p = d_.Q(f, (k + 3) % 4), c = d_.Q(f, k), n = d_.Q(f, (k + 1) % 4);
        next[c][n] = p;  // for a CCW facet (p, c, n): around c, n then p
      }
    left_facet_.assign(d_.E.rows(), -1);
    right_facet_.assign(d_.E.rows(), -1);
    for (Eigen::Index f = 0; f < d_.Q.rows(); ++f)
      for (int k = 0; k < 4; ++k) {
        const int a = d_.Q(f, k), b = d_.Q(f, (k + 1) % 4);
        (a < b ? left_facet_ : right_facet_)[eid(a, b)] = static_cast<int>(f);
      }
    rotation_.assign(d_.V.rows(), {});
    for (Eigen::Index c = 0; c < d_.V.rows(); ++c) {
      const int start = next[c].begin()->first;
      int cur = start;
      do {
        rotation_[c].push_back(eid(static_cast<int>(c), cur));
        cur = next[c].at(cur);
      } while (cur != start && rotation_[c].size() <= next[c].size());
      if (rotation_[c].size() != next[c].size())
        throw MeshingError("surface layout: the domain is not a manifold at corner " + std::to_string(c));
    }
  }

  // A spanning tree of the domain graph, shortest edges first (Kruskal), then the other edges.
  std::vector<int> tracing_order() const {
    std::vector<int> order(d_.E.rows());
    std::iota(order.begin(), order.end(), 0);
    // Later attempts perturb the lengths: another spanning tree, another order.
    std::mt19937 rng(seed_);
    std::uniform_real_distribution<double> jitter(1.0, seed_ == 0 ? 1.0 : 2.0);
    std::vector<double> lengths(d_.E.rows());
    for (Eigen::Index e = 0; e < d_.E.rows(); ++e)
      lengths[e] = jitter(rng) * (m_.V[corner_vertex_[d_.E(e, 0)]] - m_.V[corner_vertex_[d_.E(e, 1)]]).norm();
    auto length = [&](int e) { return lengths[e]; };
    std::sort(order.begin(), order.end(), [&](int x, int y) { return length(x) < length(y); });
    std::vector<int> parent(d_.V.rows());
    std::iota(parent.begin(), parent.end(), 0);
    std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
    std::vector<int> tree, rest;
    for (int e : order) {
      const int a = find(d_.E(e, 0)), b = find(d_.E(e, 1));
      if (a != b) {
        parent[a] = b;
        tree.push_back(e);
      } else {
        rest.push_back(e);
      }
    }
    tree.insert(tree.end(), rest.begin(), rest.end());
    return tree;
  }

  // The mesh neighbour through which the traced path of edge e leaves corner c.
  int exit_neighbour(int e, int c) const {
    const auto& p = paths_[e];
    return d_.E(e, 0) == c ? p[1] : p[p.size() - 2];
  }

  // Mesh neighbours of corner c's vertex where the path of edge e may leave it: between the paths
  // of the edges before and after e around c that are already traced.
  std::vector<int> sector(int e, int c) const {
    const int v = corner_vertex_[c];
    const std::vector<int> ring = m_.ring(v);
    const auto& rot = rotation_[c];
    const int n = static_cast<int>(rot.size());
    const int at = static_cast<int>(std::find(rot.begin(), rot.end(), e) - rot.begin());
    int pred = -1, succ = -1;
    for (int s = 1; s < n && pred < 0; ++s)
      if (!paths_[rot[(at - s + n) % n]].empty()) pred = rot[(at - s + n) % n];
    for (int s = 1; s < n && succ < 0; ++s)
      if (!paths_[rot[(at + s) % n]].empty()) succ = rot[(at + s) % n];
    if (pred < 0) return ring;
    const int r = static_cast<int>(ring.size());
    const int from = static_cast<int>(std::find(ring.begin(), ring.end(), exit_neighbour(pred, c)) - ring.begin());
    const int to = static_cast<int>(std::find(ring.begin(), ring.end(), exit_neighbour(succ, c)) - ring.begin());
    std::vector<int> out;
    for (int s = 1; s < r; ++s) {
      const int i = (from + s) % r;
      if (i == to) break;
      out.push_back(ring[i]);
    }
    return out;
  }

  // Splits the non-path edges joining two blocked vertices around v, so free vertices separate
  // paths and corners have room for the paths still to leave them.
  void make_room(int v) {
    for (int w : m_.ring(v))
      if (blocked_[w] && !path_edges_.contains(v, w)) split_free(v, w);
    // Link edges of v whose ends are both blocked (the sector between two paths has no free vertex).
    const std::vector<int> ring = m_.ring(v);
    for (size_t i = 0; i < ring.size(); ++i) {
      const int a = ring[i], b = ring[(i + 1) % ring.size()];
      if (blocked_[a] && blocked_[b] && !path_edges_.contains(a, b) && m_.has_edge(a, b)) split_free(a, b);
    }
  }

  void split_free(int a, int b) {
    if (split_edges_ >= max_splits_)
      throw LayoutOverflow("surface layout: the paths split " + std::to_string(split_edges_) +
                           " edges of a surface of " + std::to_string(input_vertices_) + " vertices for " +
                           std::to_string(d_.V.rows()) + " corners: they wind around each other");
    m_.split_edge(a, b);
    blocked_.push_back(0);
    corner_of_.push_back(-1);
    ++split_edges_;
  }

  std::vector<int> shortest(int e) {
    const int ca = d_.E(e, 0), cb = d_.E(e, 1);
    const int a = corner_vertex_[ca], b = corner_vertex_[cb];
    const std::vector<int> from = sector(e, ca), to = sector(e, cb);
    std::vector<char>& targets = target_;  // 1 for the vertices of `to`, reset below
    targets.resize(m_.V.size(), 0);
    for (int t : to)
      if (!blocked_[t]) targets[static_cast<size_t>(t)] = 1;
    std::vector<int> best;
    double best_len = std::numeric_limits<double>::infinity();
    if (std::find(from.begin(), from.end(), b) != from.end() && std::find(to.begin(), to.end(), a) != to.end() &&
        !path_edges_.contains(a, b)) {
      best = {a, b};
      best_len = (m_.V[a] - m_.V[b]).norm();
    }
    // A* towards b: the straight distance to b is a consistent lower bound of what is left (and
    // exactly the last hop from a target).
    // Distances and predecessors of the vertices reached, reset after the search.
    std::vector<double>& dist = dist_;
    std::vector<int>& prev = prev_;
    dist.resize(m_.V.size(), std::numeric_limits<double>::infinity());
    prev.resize(m_.V.size(), -1);
    std::vector<int>& reached = reached_;
    reached.clear();
    auto reach = [&](int v, double l, int from) {
      if (dist[static_cast<size_t>(v)] == std::numeric_limits<double>::infinity()) reached.push_back(v);
      dist[static_cast<size_t>(v)] = l;
      prev[static_cast<size_t>(v)] = from;
    };
    using Item = std::tuple<double, double, int>;  // (dist + straight distance to b, dist, vertex)
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    auto push = [&](int v, double l) { queue.push({l + (m_.V[v] - m_.V[b]).norm(), l, v}); };
    for (int s : from)
      if (!blocked_[s]) {
        const double l = (m_.V[a] - m_.V[s]).norm();
        if (l < dist[static_cast<size_t>(s)]) reach(s, l, a), push(s, l);
      }
    while (!queue.empty()) {
      const auto [fv, dv, v] = queue.top();
      queue.pop();
      if (dv > dist[v]) continue;
      if (fv >= best_len) break;
      if (targets[static_cast<size_t>(v)]) {
        const double total = dv + (m_.V[v] - m_.V[b]).norm();
        if (total < best_len) {
          best_len = total;
          best = {b};
          for (int x = v; x != a; x = prev[x]) best.push_back(x);
          best.push_back(a);
          std::reverse(best.begin(), best.end());
        }
      }
      m_.ring(v, ring_);
      for (int w : ring_) {
        if (blocked_[w]) continue;
        const double l = dv + (m_.V[v] - m_.V[w]).norm();
        if (l < dist[static_cast<size_t>(w)]) {
          reach(w, l, v);
          push(w, l);
        }
      }
    }
    for (int v : reached) dist[static_cast<size_t>(v)] = std::numeric_limits<double>::infinity();
    for (int t : to) targets[static_cast<size_t>(t)] = 0;
    return best;
  }

  // Traces edge e; false (nothing traced) when the shortest path and its alternatives all cut
  // the surface otherwise than the domain. The alternatives avoid the interior of the paths
  // rejected before them: the way around the other side.
  bool trace(int e) {
    const int a = corner_vertex_[d_.E(e, 0)], b = corner_vertex_[d_.E(e, 1)];
    std::vector<int> path = shortest(e);
    for (int attempt = 0; path.empty() && attempt < 3; ++attempt) {
      make_room(a);
      make_room(b);
      path = shortest(e);
    }
    if (path.empty())
      throw MeshingError("surface layout: no path for polycube edge " + std::to_string(e) + " between corners " +
                         std::to_string(d_.E(e, 0)) + " and " + std::to_string(d_.E(e, 1)) +
                         " respects the paths already traced");
    std::vector<int> avoided;
    for (int alternative = 0; !path.empty(); ++alternative) {
      paths_[e] = path;
      for (size_t i = 0; i + 1 < path.size(); ++i) path_edges_.set(path[i], path[i + 1], 2 * e + (path[i] < path[i + 1]));
      if (!check_cuts_ || traced_ + 1 < d_.V.rows() || cuts_agree(e)) break;
      for (size_t i = 0; i + 1 < path.size(); ++i) path_edges_.erase(path[i], path[i + 1]);
      paths_[e].clear();
      if (alternative == 2) {
        path.clear();
        break;
      }
      for (size_t i = 1; i + 1 < path.size(); ++i)
        if (!blocked_[path[i]]) blocked_[path[i]] = 1, avoided.push_back(path[i]);
      path = shortest(e);
    }
    for (int v : avoided) blocked_[v] = 0;
    if (path.empty()) return false;
    ++traced_;
    for (int v : path) blocked_[v] = 1;
    for (int v : path) make_room(v);
    return true;
  }

  // Triangles connected across non-path edges: the component of each, and their number. across[3 f
  // + k]: the face across the edge from corner k to k + 1 of face f (-1 for none), or -2 where that
  // edge is on a path.
  int surface_components(const std::vector<int>& across, std::vector<int>& component) const {
    const int nf = static_cast<int>(m_.F.size());
    component.assign(nf, -1);
    int count = 0;
    for (int s = 0; s < nf; ++s) {
      if (component[s] >= 0) continue;
      std::vector<int> stack = {s};
      component[s] = count;
      while (!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        for (int k = 0; k < 3; ++k) {
          const int g = across[static_cast<size_t>(3 * f + k)];
          if (g >= 0 && component[g] < 0) component[g] = count, stack.push_back(g);
        }
      }
      ++count;
    }
    return count;
  }

  // With the path of e just added: the paths cut the surface as the traced edges cut the domain.
  // Either e joins two sides of one domain region and its path two sides of one surface region,
  // or e splits a domain region and its path splits a surface region into parts bounded by the
  // same sides of the same edges. The two sides of the path grow at once, a triangle at a time,
  // until they meet or one has no more room, so the cost is that of the smaller part. Not checked
  // (it holds) while the traced edges are the spanning tree, nor on a domain of genus 0, where
  // every cycle separates both.
  bool cuts_agree(int e) const {
    // The domain: facets connected across untraced edges.
    const int nq = static_cast<int>(d_.Q.rows());
    auto domain_region = [&](int from) {
      std::vector<char> in(nq, 0);
      std::vector<int> stack = {from};
      in[from] = 1;
      while (!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        for (int k = 0; k < 4; ++k) {
          const int g_e = edge_id_.at(std::minmax(d_.Q(f, k), d_.Q(f, (k + 1) % 4)));
          if (!paths_[g_e].empty()) continue;  // a traced edge bounds the region
          const int g = left_facet_[g_e] == f ? right_facet_[g_e] : left_facet_[g_e];
          if (!in[g]) in[g] = 1, stack.push_back(g);
        }
      }
      return in;
    };
    const std::vector<char> left_region = domain_region(left_facet_[e]);
    const bool domain_splits = !left_region[right_facet_[e]];
    // The surface: the two sides of the path grown in turns.
    const auto& p = paths_[e];
    const int start[2] = {m_.face_of(p[0], p[1]), m_.face_of(p[1], p[0])};
    std::vector<char> side(m_.F.size(), 0);
    std::deque<int> front[2];
    std::vector<int> part[2];
    for (int s = 0; s < 2; ++s) side[start[s]] = static_cast<char>(s + 1), front[s].push_back(start[s]), part[s].push_back(start[s]);
    int exhausted = -1;
    while (exhausted < 0) {
      for (int s = 0; s < 2 && exhausted < 0; ++s) {
        if (front[s].empty()) {
          exhausted = s;
          break;
        }
        const int f = front[s].front();
        front[s].pop_front();
        for (int k = 0; k < 3; ++k) {
          const int u = m_.F[f][k], v = m_.F[f][(k + 1) % 3];
          if (path_edges_.contains(u, v)) continue;
          const int g = m_.face_of(v, u);
          if (g < 0) continue;
          if (side[g] == 0) {
            side[g] = static_cast<char>(s + 1);
            front[s].push_back(g);
            part[s].push_back(g);
          } else if (side[g] != s + 1) {
            return !domain_splits;  // the sides meet: the path does not split its region
          }
        }
      }
    }
    if (!domain_splits) return false;
    // The part cut off: the sides of the paths around it, against those of the traced edges
    // around its domain region (left of e for the first side, right for the second).
    std::set<std::pair<int, int>> around_surface, around_domain;
    for (int f : part[exhausted])
      for (int k = 0; k < 3; ++k) {
        const int u = m_.F[f][k], v = m_.F[f][(k + 1) % 3];
        const int* value = path_edges_.find(u, v);
        if (!value) continue;
        const bool forward = (*value & 1) == (u < v);  // the path runs u -> v: f is on its left
        around_surface.insert({*value / 2, forward ? 0 : 1});
      }
    const std::vector<char> region = exhausted == 0 ? left_region : domain_region(right_facet_[e]);
    for (int f = 0; f < nq; ++f) {
      if (!region[f]) continue;
      for (int k = 0; k < 4; ++k) {
        const int g_e = edge_id_.at(std::minmax(d_.Q(f, k), d_.Q(f, (k + 1) % 4)));
        if (!paths_[g_e].empty()) around_domain.insert({g_e, left_facet_[g_e] == f ? 0 : 1});
      }
    }
    return around_surface == around_domain;
  }

  // Patches: triangles connected across non-path edges. Each must be a disk whose boundary runs
  // through its facet's corners in the facet's order.
  Eigen::VectorXi verify() const {
    const int nf = static_cast<int>(m_.F.size());
    Eigen::VectorXi patch = Eigen::VectorXi::Constant(nf, -1);
    std::vector<int> across(3 * static_cast<size_t>(nf));
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const int u = m_.F[f][k], v = m_.F[f][(k + 1) % 3];
        across[static_cast<size_t>(3 * f + k)] = path_edges_.contains(u, v) ? -2 : m_.face_of(v, u);
      }
    std::vector<int> component;
    const int count = surface_components(across, component);
    if (count != d_.Q.rows())
      throw MeshingError("surface layout: the paths cut the surface into " + std::to_string(count) +
                         " patches, the polycube has " + std::to_string(d_.Q.rows()) + " facets");
    // Facets by their cyclic corner sequence, started at the smallest corner.
    auto canonical = [](std::vector<int> s) {
      std::rotate(s.begin(), std::min_element(s.begin(), s.end()), s.end());
      return s;
    };
    std::map<std::vector<int>, int> facet_of;
    for (Eigen::Index f = 0; f < d_.Q.rows(); ++f)
      facet_of[canonical({d_.Q(f, 0), d_.Q(f, 1), d_.Q(f, 2), d_.Q(f, 3)})] = static_cast<int>(f);
    std::vector<std::unordered_map<int, int>> next(count);  // boundary: vertex -> next vertex
    // Euler characteristic of each patch: its faces, distinct vertices and distinct edges (an edge
    // counted from its one half-edge in the patch, or from the smaller end when both are in it).
    std::vector<long long> faces(count, 0), verts(count, 0), edges(count, 0);
    std::vector<int> counted_in(m_.V.size(), -1);  // patch whose vertex count has the vertex
    std::vector<int> first(static_cast<size_t>(count) + 1, 0), order(static_cast<size_t>(nf));
    for (int f = 0; f < nf; ++f) ++first[static_cast<size_t>(component[f]) + 1];
    std::partial_sum(first.begin(), first.end(), first.begin());
    for (int f = 0; f < nf; ++f) order[static_cast<size_t>(first[static_cast<size_t>(component[f])]++)] = f;  // by patch, then f
    for (int f : order) {
      const int c = component[f];
      ++faces[c];
      for (int k = 0; k < 3; ++k) {
        const int u = m_.F[f][k], v = m_.F[f][(k + 1) % 3];
        if (counted_in[static_cast<size_t>(u)] != c) counted_in[static_cast<size_t>(u)] = c, ++verts[c];
        // Across a path the face is in another patch, or in this one: the edge counts once
        // either way, from its smaller end when both of its faces are in the patch.
        const int a = across[static_cast<size_t>(3 * f + k)];
        const int g = a == -2 ? m_.face_of(v, u) : a;
        if (g < 0 || component[g] != c || u < v) ++edges[c];
        if (a == -2) {
          if (next[c].count(u)) throw MeshingError("surface layout: a patch boundary touches itself");
          next[c][u] = v;
        }
      }
    }
    std::vector<char> used(d_.Q.rows(), 0);
    std::vector<int> comp_facet(count, -1);
    for (int c = 0; c < count; ++c) {
      if (verts[c] - edges[c] + faces[c] != 1)
        throw MeshingError("surface layout: patch " + std::to_string(c) + " is not a disk");
      std::vector<int> corners;
      if (next[c].empty()) throw MeshingError("surface layout: patch " + std::to_string(c) + " has no boundary");
      const int start = next[c].begin()->first;
      int cur = start;
      size_t steps = 0;
      do {
        if (corner_of_[cur] >= 0) corners.push_back(corner_of_[cur]);
        auto it = next[c].find(cur);
        if (it == next[c].end()) throw MeshingError("surface layout: a patch boundary is not closed");
        cur = it->second;
        ++steps;
      } while (cur != start && steps <= next[c].size());
      if (cur != start || steps != next[c].size())
        throw MeshingError("surface layout: the boundary of patch " + std::to_string(c) + " is not one loop");
      auto it = facet_of.find(canonical(corners));
      if (it == facet_of.end() || used[it->second])
        throw MeshingError("surface layout: patch " + std::to_string(c) + " does not match a polycube facet");
      used[it->second] = 1;
      comp_facet[c] = it->second;
    }
    for (int f = 0; f < nf; ++f) patch[f] = comp_facet[component[f]];
    return patch;
  }

  EditableMesh m_;
  const PolycubeDomain& d_;
  std::vector<int> corner_vertex_, corner_of_;
  std::vector<char> blocked_;
  std::vector<std::vector<int>> rotation_;
  std::map<std::pair<int, int>, int> edge_id_;      // domain edge by its corners, smaller first
  std::vector<int> left_facet_, right_facet_;      // facet with the edge from E(e,0) to E(e,1) in its order, and the other
  std::vector<std::vector<int>> paths_;
  EdgeValues path_edges_;  // 2 e + 1 if the path of e runs from the smaller end, 2 e if not
  std::vector<double> dist_;    // shortest(): infinity but during a search
  std::vector<int> prev_, reached_, ring_;
  std::vector<char> target_;  // shortest(): 0 but during a search
  int split_edges_ = 0, split_faces_ = 0;
  int input_vertices_ = 0, max_splits_ = 0;
  Eigen::Index traced_ = 0;  // edges traced so far
  unsigned seed_;
  bool check_cuts_;
};

}  // namespace

SurfaceLayout trace_layout(const TriMesh& surface, const PolycubeDomain& domain, int attempts) {
  // The tracing order decides which paths come first; on surfaces of higher genus an early path
  // can wind around a handle so that a later one finds no room. Another order usually succeeds.
  // On a domain of higher genus a path can also go around the wrong side of a handle: after the
  // unchecked orders, the same orders again with every path checked against the domain's cuts
  // (cuts_agree; a flood fill per edge, so not first: checking first took kitten's polycube, whose
  // corner optimization traces hundreds of layouts, from 63 to 139 s).
  std::string first_error;
  const int orders = std::max(1, attempts);
  for (int a = 0; a < (domain.genus > 0 ? 2 : 1) * orders; ++a) {
    try {
      return Tracer(surface, domain, static_cast<unsigned>(a % orders), a >= orders).run();
    } catch (const LayoutOverflow&) {
      throw;
    } catch (const MeshingError& e) {
      if (first_error.empty()) first_error = e.what();
    }
  }
  throw MeshingError(first_error + " (" + std::to_string(orders) + " tracing orders tried" +
                     (domain.genus > 0 ? ", unchecked and checked)" : ")"));
}

}  // namespace polyhex
