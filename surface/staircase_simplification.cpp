#include "staircase_simplification.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace polyhex {
namespace {

// What the 2x2x2 block of cells around a lattice point says about the boundary there. Bit
// dx + 2 dy + 4 dz of a configuration is the cell at offset (dx, dy, dz) from the point's lower
// neighbour cell.
struct PointTables {
  std::array<char, 256> corner{};    // on the boundary, neither flat nor a straight crease
  std::array<char, 256> critical{};  // an edge- or vertex-critical configuration (not well-composed)
  std::array<int, 256> chi4{};       // 4 x the point's share of the boundary's Euler characteristic
};

PointTables make_tables() {
  PointTables t;
  for (int cfg = 0; cfg < 256; ++cfg) {
    auto bit = [&](const std::array<int, 3>& o) { return (cfg >> (o[0] + 2 * o[1] + 4 * o[2])) & 1; };
    const bool boundary = cfg != 0 && cfg != 255;
    int edges = 0, faces = 0;
    bool invariant[3] = {true, true, true};
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      for (int p = 0; p < 2; ++p)
        for (int q = 0; q < 2; ++q) {
          std::array<int, 3> lo{}, hi{};
          lo[b] = hi[b] = p;
          lo[c] = hi[c] = q;
          hi[a] = 1;
          if (bit(lo) != bit(hi)) {
            invariant[a] = false;
            ++faces;  // the lattice face between the two cells, through this point
          }
        }
      // The four cells around the lattice edge from this point along -a (s = 0) or +a (s = 1).
      for (int s = 0; s < 2; ++s) {
        int f[2][2];
        for (int p = 0; p < 2; ++p)
          for (int q = 0; q < 2; ++q) {
            std::array<int, 3> o{};
            o[a] = s;
            o[b] = p;
            o[c] = q;
            f[p][q] = bit(o);
          }
        const int in = f[0][0] + f[0][1] + f[1][0] + f[1][1];
        edges += in != 0 && in != 4;
      }
    }
    t.corner[cfg] = boundary && !invariant[0] && !invariant[1] && !invariant[2];
    t.critical[cfg] = is_critical(cfg);
    t.chi4[cfg] = 4 * boundary - 2 * edges + faces;
  }
  return t;
}

const PointTables& tables() {
  static const PointTables t = make_tables();
  return t;
}

// The block of the eight cells around lattice point (i, j, k).
int configuration(const VoxelSet& v, int i, int j, int k) { return block_configuration(v, i - 1, j - 1, k - 1); }

// A move: the cells that change and the value they take.
struct Move {
  std::vector<long long> cells;
  char value = 0;
};

// Chebyshev distance, in cells, from cell p to the nearest cell of `set`, searched shell by shell
// up to `cap` (returned when none is nearer).
int chebyshev_distance(const VoxelSet& set, const Eigen::Vector3i& p, int cap) {
  for (int r = 1; r < cap; ++r)
    for (int dz = -r; dz <= r; ++dz)
      for (int dy = -r; dy <= r; ++dy) {
        const bool face = std::abs(dz) == r || std::abs(dy) == r;  // else only dx = -r and r are on the shell
        for (int dx = -r; dx <= r; dx += face ? 1 : 2 * r)
          if (set.at(p.x() + dx, p.y() + dy, p.z() + dz)) return r;
      }
  return cap;
}

class Simplifier {
 public:
  Simplifier(VoxelSet& v, const VoxelSet& reference, double power)
      : v_(v), ref_(reference), power_(power) {
    const Eigen::Vector3i p = v_.dims + Eigen::Vector3i::Ones();
    stamp_.assign(static_cast<size_t>(p.prod()), 0);
  }

  // The planar regions of the boundary, each as the cells behind its faces, with its direction.
  std::vector<std::pair<int, std::vector<long long>>> regions() const {
    const Eigen::Vector3i& n = v_.dims;
    std::vector<int> seen(v_.inside.size() * 6, 0);
    std::vector<std::pair<int, std::vector<long long>>> out;
    std::vector<std::array<int, 3>> stack;
    auto face = [&](int i, int j, int k, int d) {
      return v_.at(i, j, k) && !v_.at(i + kCellFace[d][0], j + kCellFace[d][1], k + kCellFace[d][2]);
    };
    for (int k = 0; k < n.z(); ++k)
      for (int j = 0; j < n.y(); ++j)
        for (int i = 0; i < n.x(); ++i)
          for (int d = 0; d < 6; ++d) {
            if (!face(i, j, k, d) || seen[static_cast<size_t>(v_.index(i, j, k) * 6 + d)]) continue;
            std::vector<long long> cells;
            seen[static_cast<size_t>(v_.index(i, j, k) * 6 + d)] = 1;
            stack.push_back({i, j, k});
            while (!stack.empty()) {
              const auto c = stack.back();
              stack.pop_back();
              cells.push_back(v_.index(c[0], c[1], c[2]));
              for (int e = 0; e < 6; ++e) {
                if (e / 2 == d / 2) continue;
                const int a = c[0] + kCellFace[e][0], b = c[1] + kCellFace[e][1], g = c[2] + kCellFace[e][2];
                if (!face(a, b, g, d)) continue;
                int& s = seen[static_cast<size_t>(v_.index(a, b, g) * 6 + d)];
                if (s) continue;
                s = 1;
                stack.push_back({a, b, g});
              }
            }
            std::sort(cells.begin(), cells.end());
            out.emplace_back(d, std::move(cells));
          }
    return out;
  }

  struct Effect {
    bool valid = false;
    int corners_removed = 0;
    double mismatch_change = 0;
  };

  // The weight of cell c mismatched: 1 unweighted; else its distance to what it should belong to,
  // to the power: to the reference for a cell of the set outside it, to the set (as it is now) for
  // a cell of the reference outside the set.
  double weight(long long c) const {
    if (!(power_ > 0)) return 1;
    const VoxelSet& to = ref_.inside[static_cast<size_t>(c)] ? v_ : ref_;
    return std::pow(static_cast<double>(chebyshev_distance(to, v_.cell(c), kCap)), power_);
  }

  // What applying the move would do, without applying it.
  Effect evaluate(const Move& m) {
    Effect e;
    ++epoch_;
    points_.clear();
    const Eigen::Vector3i& n = v_.dims;
    // Cells the move matches give back their weight before it; those it mismatches cost theirs
    // after it (below, with the move applied).
    for (long long c : m.cells)
      if (ref_.inside[static_cast<size_t>(c)] == m.value) e.mismatch_change -= weight(c);
    for (long long c : m.cells) {
      const Eigen::Vector3i p = v_.cell(c);
      for (int q = 0; q < 8; ++q) {
        const int a = p.x() + (q & 1), b = p.y() + ((q >> 1) & 1), g = p.z() + ((q >> 2) & 1);
        const size_t id = static_cast<size_t>(a + (n.x() + 1) * (b + static_cast<long long>(n.y() + 1) * g));
        if (stamp_[id] == epoch_) continue;
        stamp_[id] = epoch_;
        points_.push_back({a, b, g});
      }
    }
    const PointTables& t = tables();
    int corners_before = 0, chi_before = 0;
    for (const auto& p : points_) {
      const int cfg = configuration(v_, p[0], p[1], p[2]);
      corners_before += t.corner[cfg];
      chi_before += t.chi4[cfg];
    }
    for (long long c : m.cells) v_.inside[static_cast<size_t>(c)] = m.value;
    for (long long c : m.cells)
      if (ref_.inside[static_cast<size_t>(c)] != m.value) e.mismatch_change += weight(c);
    int corners_after = 0, chi_after = 0;
    bool critical = false;
    for (const auto& p : points_) {
      const int cfg = configuration(v_, p[0], p[1], p[2]);
      corners_after += t.corner[cfg];
      chi_after += t.chi4[cfg];
      critical |= t.critical[cfg] != 0;
    }
    for (long long c : m.cells) v_.inside[static_cast<size_t>(c)] = !m.value;
    e.valid = !critical && chi_after == chi_before;
    e.corners_removed = corners_before - corners_after;
    return e;
  }

 private:
  static constexpr int kCap = 16;  // distances searched up to this many cells
  VoxelSet& v_;
  const VoxelSet& ref_;
  double power_ = 0;
  std::vector<int> stamp_;
  int epoch_ = 0;
  std::vector<std::array<int, 3>> points_;
};

long long count_mismatch(const VoxelSet& v, const VoxelSet& reference) {
  long long m = 0;
  for (size_t c = 0; c < v.inside.size(); ++c) m += (v.inside[c] != 0) != (reference.inside[c] != 0);
  return m;
}

}  // namespace

int geometric_corners(const VoxelSet& voxels) {
  const PointTables& t = tables();
  int corners = 0;
  for (int k = 0; k <= voxels.dims.z(); ++k)
    for (int j = 0; j <= voxels.dims.y(); ++j)
      for (int i = 0; i <= voxels.dims.x(); ++i) corners += t.corner[configuration(voxels, i, j, k)];
  return corners;
}

StaircaseResult simplify_staircases(VoxelSet& voxels, const VoxelSet& reference, int genus,
                                    const StaircaseOptions& opt) {
  if (reference.dims != voxels.dims)
    throw InvalidInput("simplify_staircases: the reference lattice differs from the set's");
  StaircaseResult result;
  Simplifier simplifier(voxels, reference, opt.distance_power);
  const Eigen::Vector3i& n = voxels.dims;
  auto interior = [&](long long c) {
    const Eigen::Vector3i p = voxels.cell(c);
    return (p.array() >= 1).all() && (p.array() + 2 <= n.array()).all();
  };
  int geometric = geometric_corners(voxels);
  long long count = voxels.count();
  // The domain of the current set, built only once the geometric corners (fewer) meet the budget.
  bool domain_current = false;
  auto update_domain = [&] {
    result.domain = polycube_domain(voxels);
    result.corners = static_cast<int>(result.domain.V.rows());
    domain_current = true;
  };
  result.corners = std::numeric_limits<int>::max();
  if (geometric <= opt.corner_budget) update_domain();
  while (result.corners > opt.corner_budget && result.moves < opt.max_moves) {
    struct Candidate {
      double score;
      Move move;
      int removed;
    };
    std::vector<Candidate> candidates;
    for (auto& [d, cells] : simplifier.regions()) {
      const long long step = kCellFace[d][0] + n.x() * (kCellFace[d][1] + static_cast<long long>(n.y()) * kCellFace[d][2]);
      Move push{cells, 0}, pull{cells, 1};
      bool inside_grid = true;
      for (long long& c : pull.cells) {
        c += step;
        inside_grid &= interior(c);
      }
      for (Move* m : {&push, &pull}) {
        if (m == &pull && !inside_grid) continue;
        const auto e = simplifier.evaluate(*m);
        if (!e.valid || e.corners_removed <= 0) continue;
        candidates.push_back({e.mismatch_change / e.corners_removed, std::move(*m), e.corners_removed});
      }
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
    bool applied = false;
    for (const Candidate& c : candidates) {
      // A slab pushed in whole leaves nothing, and nothing has the Euler characteristic of a torus.
      const long long after = count + (c.move.value ? 1 : -1) * static_cast<long long>(c.move.cells.size());
      if (after <= 0) continue;
      for (long long cell : c.move.cells) voxels.inside[static_cast<size_t>(cell)] = c.move.value;
      // One component, no cavity, well-composed (and no twisted block, with opt.untwist):
      // repairing changes nothing. The local Euler characteristic held, so the genus did too.
      VoxelSet copy = voxels;
      repair_topology(copy, opt.untwist);
      if (copy.inside == voxels.inside) {
        applied = true;
        count = after;
        geometric -= c.removed;
        break;
      }
      for (long long cell : c.move.cells) voxels.inside[static_cast<size_t>(cell)] = !c.move.value;
    }
    if (!applied) break;
    ++result.moves;
    domain_current = false;
    if (geometric <= opt.corner_budget) update_domain();
  }
  if (!domain_current) update_domain();
  if (result.domain.genus != genus)
    throw MeshingError("staircase simplification: internal error, the voxel set lost its genus");
  result.mismatch = count_mismatch(voxels, reference);
  return result;
}

}  // namespace polyhex
