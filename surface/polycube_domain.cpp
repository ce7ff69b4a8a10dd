#include "polycube_domain.h"

#include <algorithm>
#include <array>
#include <deque>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "core/axis.h"
#include "core/error.h"

namespace polyhex {
namespace {

using Point = std::array<int, 3>;
using Cell2 = std::pair<int, int>;

struct Region {
  int label = 0;        // outward axis label
  int a = 0, b = 1, c = 2;  // normal axis and the two in-plane axes (b x c = a)
  int w = 0;            // lattice coordinate of the plane along a
  std::set<Cell2> squares;        // unit squares by lower-left (u, v) = (p[b], p[c])
  std::set<Cell2> cut_u, cut_v;   // interior cut edges: (x, y)-(x+1, y) and (x, y)-(x, y+1)
  bool has(int u, int v) const { return squares.count({u, v}) != 0; }
  Point point(int u, int v) const {
    Point p;
    p[a] = w;
    p[b] = u;
    p[c] = v;
    return p;
  }
};

struct PointHash {
  size_t operator()(const Point& p) const {
    return std::hash<long long>()((static_cast<long long>(p[0]) * 73856093) ^ (static_cast<long long>(p[1]) * 19349663) ^
                                  (static_cast<long long>(p[2]) * 83492791));
  }
};

class LayoutBuilder {
 public:
  explicit LayoutBuilder(const VoxelSet& v) : v_(v) {
    collect_regions();
    for (size_t r = 0; r < regions_.size(); ++r)
      for (const auto& [u, w] : regions_[r].squares)
        for (int du = 0; du <= 1; ++du)
          for (int dv = 0; dv <= 1; ++dv) {
            auto& list = incident_[regions_[r].point(u + du, w + dv)];
            if (std::find(list.begin(), list.end(), static_cast<int>(r)) == list.end()) list.push_back(static_cast<int>(r));
          }
  }

  PolycubeDomain build() {
    // Corners of the surface: lattice points where three or more normal directions meet.
    for (const auto& [p, list] : incident_) {
      std::set<int> labels;
      for (int r : list) labels.insert(regions_[r].label);
      if (labels.size() >= 3)
        for (int r : list) work_.push_back({r, p});
    }
    while (!work_.empty()) {
      const auto [r, p] = work_.front();
      work_.pop_front();
      resolve(r, p);
    }
    return extract();
  }

 private:
  void collect_regions() {
    constexpr int face[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    std::map<std::array<int, 4>, int> owner;  // (label, w, u, v) -> region, filled by flood fill
    std::map<std::array<int, 4>, bool> squares;
    for (int k = 0; k < v_.dims.z(); ++k)
      for (int j = 0; j < v_.dims.y(); ++j)
        for (int i = 0; i < v_.dims.x(); ++i) {
          if (!v_.at(i, j, k)) continue;
          for (int d = 0; d < 6; ++d) {
            if (v_.at(i + face[d][0], j + face[d][1], k + face[d][2])) continue;
            const int a = d / 2, b = (a + 1) % 3, c = (a + 2) % 3;
            const Point p = {i, j, k};
            squares[{d, p[a] + (d % 2 == 0 ? 1 : 0), p[b], p[c]}] = true;
          }
        }
    if (squares.empty()) throw MeshingError("polycube domain: the voxel set is empty");
    for (const auto& [key, unused] : squares) {
      if (owner.count(key)) continue;
      Region reg;
      reg.label = key[0];
      reg.a = key[0] / 2;
      reg.b = (reg.a + 1) % 3;
      reg.c = (reg.a + 2) % 3;
      reg.w = key[1];
      const int id = static_cast<int>(regions_.size());
      std::deque<std::array<int, 4>> queue = {key};
      owner[key] = id;
      while (!queue.empty()) {
        const auto q = queue.front();
        queue.pop_front();
        reg.squares.insert({q[2], q[3]});
        for (const auto& [du, dv] : {Cell2{1, 0}, Cell2{-1, 0}, Cell2{0, 1}, Cell2{0, -1}}) {
          const std::array<int, 4> n = {q[0], q[1], q[2] + du, q[3] + dv};
          if (squares.count(n) && !owner.count(n)) {
            owner[n] = id;
            queue.push_back(n);
          }
        }
      }
      regions_.push_back(std::move(reg));
    }
  }

  // Makes point p of region r a corner of all the rectangles around it, cutting chords from it.
  void resolve(int r, const Point& p) {
    Region& R = regions_[r];
    const int u = p[R.b], v = p[R.c];
    const bool s00 = R.has(u - 1, v - 1), s10 = R.has(u, v - 1), s01 = R.has(u - 1, v), s11 = R.has(u, v);
    const int n = s00 + s10 + s01 + s11;
    std::vector<std::pair<int, int>> directions;
    if (n == 2 && s00 != s11) {
      // A straight boundary: cut perpendicular to it, into the region.
      if (s01 && s11) directions = {{0, 1}};
      else if (s00 && s10) directions = {{0, -1}};
      else if (s10 && s11) directions = {{1, 0}};
      else directions = {{-1, 0}};
    } else if (n == 3) {
      // Reflex corner: both of its boundary edges continue into the region, or the facet on the
      // far side of a single cut would have p inside one of its sides.
      if (!s11) directions = {{-1, 0}, {0, -1}};
      else if (!s00) directions = {{1, 0}, {0, 1}};
      else if (!s10) directions = {{-1, 0}, {0, 1}};
      else directions = {{1, 0}, {0, -1}};
    }
    // Otherwise p is interior, a convex corner, or where two squares touch at a corner: nothing to cut.
    for (const auto& [du, dv] : directions)
      if (!is_cut(R, u, v, du, dv)) chord(r, u, v, du, dv);
  }

  // Whether the lattice edge from (x, y) one step along (du, dv) is already cut.
  static bool is_cut(const Region& R, int x, int y, int du, int dv) {
    if (du != 0) return R.cut_u.count({du > 0 ? x : x - 1, y}) != 0;
    return R.cut_v.count({x, dv > 0 ? y : y - 1}) != 0;
  }

  static bool interior_step(const Region& R, int x, int y, int du, int dv) {
    if (du != 0) {
      const int sx = du > 0 ? x : x - 1;
      return R.has(sx, y - 1) && R.has(sx, y);
    }
    const int sy = dv > 0 ? y : y - 1;
    return R.has(x - 1, sy) && R.has(x, sy);
  }

  void chord(int r, int x, int y, int du, int dv) {
    Region& R = regions_[r];
    while (interior_step(R, x, y, du, dv)) {
      if (du != 0) R.cut_u.insert({du > 0 ? x : x - 1, y});
      else R.cut_v.insert({x, dv > 0 ? y : y - 1});
      x += du;
      y += dv;
    }
    // The chord ends on the boundary: the point becomes a corner of the neighbouring regions.
    const Point end = R.point(x, y);
    for (int other : incident_[end])
      if (other != r) work_.push_back({other, end});
  }

  PolycubeDomain extract() {
    std::map<Point, int> corner_id;
    std::vector<Point> corners;
    std::vector<std::array<int, 4>> facets;
    std::vector<int> labels;
    auto id = [&](const Point& p) {
      auto [it, fresh] = corner_id.emplace(p, static_cast<int>(corners.size()));
      if (fresh) corners.push_back(p);
      return it->second;
    };
    struct Rect {
      int region, u0, v0, u1, v1;
    };
    std::vector<Rect> rects;
    for (size_t r = 0; r < regions_.size(); ++r) {
      const Region& R = regions_[r];
      std::set<Cell2> seen;
      for (const Cell2& start : R.squares) {
        if (seen.count(start)) continue;
        int u0 = start.first, u1 = start.first + 1, v0 = start.second, v1 = start.second + 1;
        long long count = 0;
        std::deque<Cell2> queue = {start};
        seen.insert(start);
        while (!queue.empty()) {
          const auto [x, y] = queue.front();
          queue.pop_front();
          ++count;
          u0 = std::min(u0, x), u1 = std::max(u1, x + 1), v0 = std::min(v0, y), v1 = std::max(v1, y + 1);
          // Neighbours across an edge that is not a cut.
          const std::array<std::pair<Cell2, bool>, 4> next = {{{{x + 1, y}, !R.cut_v.count({x + 1, y})},
                                                                {{x - 1, y}, !R.cut_v.count({x, y})},
                                                                {{x, y + 1}, !R.cut_u.count({x, y + 1})},
                                                                {{x, y - 1}, !R.cut_u.count({x, y})}}};
          for (const auto& [cell, open] : next)
            if (open && R.squares.count(cell) && seen.insert(cell).second) queue.push_back(cell);
        }
        if (count != static_cast<long long>(u1 - u0) * (v1 - v0))
          throw MeshingError("polycube domain: a facet of plane " + std::to_string(R.w) + " is not a rectangle");
        rects.push_back({static_cast<int>(r), u0, v0, u1, v1});
      }
    }
    for (const Rect& q : rects) {
      const Region& R = regions_[q.region];
      std::array<Point, 4> c = {R.point(q.u0, q.v0), R.point(q.u1, q.v0), R.point(q.u1, q.v1), R.point(q.u0, q.v1)};
      if (label_sign(R.label) < 0) std::swap(c[1], c[3]);
      facets.push_back({id(c[0]), id(c[1]), id(c[2]), id(c[3])});
      labels.push_back(R.label);
    }
    // Conformity: no corner strictly inside a facet side.
    std::set<std::pair<int, int>> edges;
    for (const auto& f : facets)
      for (int n = 0; n < 4; ++n) {
        const Point& p = corners[f[n]];
        const Point& q = corners[f[(n + 1) % 4]];
        edges.insert(std::minmax(f[n], f[(n + 1) % 4]));
        int axis = 0;
        while (p[axis] == q[axis]) ++axis;
        Point m = p;
        const int step = q[axis] > p[axis] ? 1 : -1;
        for (m[axis] += step; m[axis] != q[axis]; m[axis] += step)
          if (corner_id.count(m))
            throw MeshingError("polycube domain: corner inside a facet side (non-conforming layout)");
      }
    PolycubeDomain d;
    d.lattice.resize(static_cast<Eigen::Index>(corners.size()), 3);
    d.V.resize(static_cast<Eigen::Index>(corners.size()), 3);
    for (size_t i = 0; i < corners.size(); ++i) {
      d.lattice.row(static_cast<Eigen::Index>(i)) << corners[i][0], corners[i][1], corners[i][2];
      d.V.row(static_cast<Eigen::Index>(i)) = v_.lattice_point(corners[i][0], corners[i][1], corners[i][2]).transpose();
    }
    d.Q.resize(static_cast<Eigen::Index>(facets.size()), 4);
    d.axis.resize(static_cast<Eigen::Index>(facets.size()));
    for (size_t f = 0; f < facets.size(); ++f) {
      for (int n = 0; n < 4; ++n) d.Q(static_cast<Eigen::Index>(f), n) = facets[f][n];
      d.axis[static_cast<Eigen::Index>(f)] = labels[f];
    }
    d.E.resize(static_cast<Eigen::Index>(edges.size()), 2);
    Eigen::Index e = 0;
    for (const auto& [a, b] : edges) d.E.row(e++) << a, b;
    d.genus = quad_genus(d.Q);
    return d;
  }

  const VoxelSet& v_;
  std::vector<Region> regions_;
  std::unordered_map<Point, std::vector<int>, PointHash> incident_;
  std::deque<std::pair<int, Point>> work_;
};

}  // namespace

PolycubeDomain polycube_domain(const VoxelSet& voxels) {
  if (!is_well_composed(voxels)) throw MeshingError("polycube domain: the voxel set is not well-composed");
  return LayoutBuilder(voxels).build();
}

}  // namespace polyhex
