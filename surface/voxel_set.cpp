#include "voxel_set.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>

#include "core/axis.h"
#include "core/error.h"
#include "surface/level_set.h"

namespace polyhex {

long long VoxelSet::count() const { return std::count(inside.begin(), inside.end(), 1); }

VoxelSet VoxelSet::uniform(const Eigen::Vector3i& n, const Eigen::Vector3d& origin, double cell) {
  VoxelSet v;
  v.dims = n;
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i <= n[a]; ++i) v.planes[a].push_back(origin[a] + cell * i);
  v.inside.assign(static_cast<size_t>(n.cast<long long>().prod()), 0);
  return v;
}

VoxelSet voxelize(const LevelSet& distance, const Eigen::AlignedBox3d& box, double cell, double dilation) {
  if (!(cell > 0) || box.isEmpty()) throw InvalidInput("voxelize: cell size must be positive and the box non-empty");
  if (!(dilation >= 0) || dilation * cell >= distance.band_width())
    throw InvalidInput("voxelize: the dilation must be non-negative and within the level set's narrow band");
  const Eigen::Vector3i first = (box.min() / cell).array().floor().cast<int>() - 1;
  const Eigen::Vector3i last = (box.max() / cell).array().ceil().cast<int>();
  const Eigen::Vector3i dims = last - first + Eigen::Vector3i::Ones();
  if (dims.cast<double>().prod() > double(1 << 27))
    throw InvalidInput("voxelize: " + std::to_string(dims.x()) + " x " + std::to_string(dims.y()) + " x " +
                       std::to_string(dims.z()) + " cells is too fine a grid");
  VoxelSet v = VoxelSet::uniform(dims, first.cast<double>() * cell, cell);
  Eigen::MatrixX3d centres(static_cast<Eigen::Index>(v.inside.size()), 3);
  for (int k = 0; k < dims.z(); ++k)
    for (int j = 0; j < dims.y(); ++j)
      for (int i = 0; i < dims.x(); ++i)
        centres.row(v.index(i, j, k)) = ((first + Eigen::Vector3i(i, j, k)).cast<double>().array() + 0.5) * cell;
  const Eigen::VectorXd d = distance.sample(centres);
  for (int k = 0; k < dims.z(); ++k)
    for (int j = 0; j < dims.y(); ++j)
      for (int i = 0; i < dims.x(); ++i) {
        const bool border = i == 0 || j == 0 || k == 0 || i == dims.x() - 1 || j == dims.y() - 1 || k == dims.z() - 1;
        v.set(i, j, k, !border && d[v.index(i, j, k)] < dilation * cell);  // the outermost layer stays empty
      }
  return v;
}

VoxelSet voxelize(const TriMesh& surface, double cell) {
  const Eigen::AlignedBox3d box(surface.V.colwise().minCoeff().transpose(), surface.V.colwise().maxCoeff().transpose());
  return voxelize(LevelSet::from_surface(surface, 0.25 * cell), box, cell);
}

namespace {

// Labels the 6-connected components of cells whose flag equals `value`; returns the count.
int label_components(const VoxelSet& v, bool value, std::vector<int>& label) {
  label.assign(v.inside.size(), -1);
  int count = 0;
  std::deque<std::array<int, 3>> queue;
  for (int k = 0; k < v.dims.z(); ++k)
    for (int j = 0; j < v.dims.y(); ++j)
      for (int i = 0; i < v.dims.x(); ++i) {
        if (static_cast<bool>(v.inside[v.index(i, j, k)]) != value || label[v.index(i, j, k)] >= 0) continue;
        label[v.index(i, j, k)] = count;
        queue.push_back({i, j, k});
        while (!queue.empty()) {
          const auto c = queue.front();
          queue.pop_front();
          for (const auto& d : kCellFace) {
            const int a = c[0] + d[0], b = c[1] + d[1], e = c[2] + d[2];
            if (a < 0 || b < 0 || e < 0 || a >= v.dims.x() || b >= v.dims.y() || e >= v.dims.z()) continue;
            const long long n = v.index(a, b, e);
            if (static_cast<bool>(v.inside[n]) != value || label[n] >= 0) continue;
            label[n] = count;
            queue.push_back({a, b, e});
          }
        }
        ++count;
      }
  return count;
}

// Adds cells to break every critical configuration found in one sweep; returns how many.
long long break_critical(VoxelSet& v) {
  long long added = 0;
  // Edge-critical: the four cells around a lattice edge alternate in/out.
  for (int axis = 0; axis < 3; ++axis) {
    const int b = (axis + 1) % 3, c = (axis + 2) % 3;
    for (int k = 0; k < v.dims.z(); ++k)
      for (int j = 0; j < v.dims.y(); ++j)
        for (int i = 0; i < v.dims.x(); ++i) {
          std::array<int, 3> p = {i, j, k};
          if (p[b] + 1 >= v.dims[b] || p[c] + 1 >= v.dims[c]) continue;
          auto cell = [&](int db, int dc) {
            std::array<int, 3> q = p;
            q[b] += db;
            q[c] += dc;
            return q;
          };
          const auto q00 = cell(0, 0), q11 = cell(1, 1), q10 = cell(1, 0), q01 = cell(0, 1);
          const bool a00 = v.at(q00[0], q00[1], q00[2]), a11 = v.at(q11[0], q11[1], q11[2]);
          const bool a10 = v.at(q10[0], q10[1], q10[2]), a01 = v.at(q01[0], q01[1], q01[2]);
          if (a00 == a11 && a10 == a01 && a00 != a10) {
            const auto& fill = a00 ? q10 : q00;
            v.set(fill[0], fill[1], fill[2], true);
            ++added;
          }
        }
  }
  // Vertex-critical: in a 2x2x2 block only two antipodal cells are in (or only two are out).
  for (int k = 0; k + 1 < v.dims.z(); ++k)
    for (int j = 0; j + 1 < v.dims.y(); ++j)
      for (int i = 0; i + 1 < v.dims.x(); ++i) {
        const int cfg = block_configuration(v, i, j, k);
        const int in = __builtin_popcount(static_cast<unsigned>(cfg));
        if (in != 2 && in != 6) continue;
        auto f = [cfg](int n) { return (cfg >> n) & 1; };
        for (int n = 0; n < 4; ++n) {
          const int m = 7 - n;  // antipode
          const bool pair_in = in == 2 && f(n) && f(m), pair_out = in == 6 && !f(n) && !f(m);
          if (!pair_in && !pair_out) continue;
          // Fill a cell next to n: for a pair of in-cells this joins them; for a pair of out-cells, fill n.
          const int fill = pair_in ? (n ^ 1) : n;
          v.set(i + (fill & 1), j + ((fill >> 1) & 1), k + ((fill >> 2) & 1), true);
          ++added;
          break;
        }
      }
  return added;
}

}  // namespace

bool is_critical(int cfg) {
  if (cfg < 0 || cfg > 255) return false;
  auto bit = [&](int n) { return (cfg >> n) & 1; };
  const int in = __builtin_popcount(static_cast<unsigned>(cfg));
  for (int n = 0; n < 4; ++n) {
    const int pair = (1 << n) | (1 << (7 - n));
    if ((in == 2 && cfg == pair) || (in == 6 && (~cfg & 255) == pair)) return true;
  }
  // A checkerboard on one of the block's six faces (four cells around a lattice edge).
  for (int a = 0; a < 3; ++a)
    for (int side = 0; side < 2; ++side) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      auto at = [&](int p, int q) { return bit((side << a) | (p << b) | (q << c)); };
      if (at(0, 0) == at(1, 1) && at(0, 1) == at(1, 0) && at(0, 0) != at(0, 1)) return true;
    }
  return false;
}

int block_configuration(const VoxelSet& v, int i, int j, int k) {
  int cfg = 0;
  for (int n = 0; n < 8; ++n) cfg |= v.at(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1)) << n;
  return cfg;
}

namespace {

// Per 2x2x2 configuration: twisted (is_twisted), and the cell to fill to untwist it.
struct TwistTables {
  std::array<char, 256> twisted{};
  std::array<int, 256> fill{};  // the first empty cell whose filling leaves no twisted or critical block
};

TwistTables make_twist_tables() {
  TwistTables t;
  for (int cfg = 0; cfg < 256; ++cfg) {
    if (__builtin_popcount(static_cast<unsigned>(cfg)) != 4) continue;
    for (int a = 0; a < 3 && !t.twisted[cfg]; ++a) {
      // The lattice face between the cells below and above the plane through the centre, in
      // quadrant (p, q): +1 facing +a (the cell below in), -1 facing -a, 0 no face.
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      int face[2][2];
      for (int p = 0; p < 2; ++p)
        for (int q = 0; q < 2; ++q) {
          const int below = (cfg >> ((p << b) | (q << c))) & 1, above = (cfg >> ((1 << a) | (p << b) | (q << c))) & 1;
          face[p][q] = below - above;
        }
      for (int d = 0; d < 2; ++d) {
        const int f1 = face[0][d], f2 = face[1][1 - d], e1 = face[0][1 - d], e2 = face[1][d];
        if (f1 != 0 && f1 == -f2 && e1 == 0 && e2 == 0) t.twisted[cfg] = 1;
      }
    }
  }
  for (int cfg = 0; cfg < 256; ++cfg) {
    t.fill[cfg] = -1;
    if (!t.twisted[cfg]) continue;
    for (int n = 0; n < 8 && t.fill[cfg] < 0; ++n) {
      const int after = cfg | (1 << n);
      if (after != cfg && !t.twisted[after] && !is_critical(after)) t.fill[cfg] = n;
    }
  }
  return t;
}

const TwistTables& twist_tables() {
  static const TwistTables t = make_twist_tables();
  return t;
}

// Fills one cell of every twisted block found in one sweep; returns how many.
long long break_twisted(VoxelSet& v) {
  const TwistTables& t = twist_tables();
  long long added = 0;
  for (int k = 0; k + 1 < v.dims.z(); ++k)
    for (int j = 0; j + 1 < v.dims.y(); ++j)
      for (int i = 0; i + 1 < v.dims.x(); ++i) {
        const int cfg = block_configuration(v, i, j, k);
        if (!t.twisted[cfg]) continue;
        const int n = t.fill[cfg];
        v.set(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1), true);
        ++added;
      }
  return added;
}

}  // namespace

bool is_twisted(int configuration) {
  return configuration >= 0 && configuration < 256 && twist_tables().twisted[configuration] != 0;
}

int twisted_blocks(const VoxelSet& v) {
  int count = 0;
  for (int k = 0; k + 1 < v.dims.z(); ++k)
    for (int j = 0; j + 1 < v.dims.y(); ++j)
      for (int i = 0; i + 1 < v.dims.x(); ++i) count += is_twisted(block_configuration(v, i, j, k));
  return count;
}

bool is_well_composed(const VoxelSet& voxels) {
  VoxelSet copy = voxels;
  return break_critical(copy) == 0;
}

VoxelRepair repair_topology(VoxelSet& v, bool untwist) {
  VoxelRepair r;
  for (int round = 0; round < 1000; ++round) {
    std::vector<int> label;
    // Largest inside component.
    const int n = label_components(v, true, label);
    if (n > 1) {
      std::vector<long long> size(n, 0);
      for (int l : label)
        if (l >= 0) ++size[l];
      const int keep = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
      for (size_t c = 0; c < label.size(); ++c)
        if (label[c] >= 0 && label[c] != keep) v.inside[c] = 0;
      r.components_removed += n - 1;
    }
    // Cavities: outside components other than the one touching the border (cell 0 is outside).
    label_components(v, false, label);
    const int outer = label[0];
    for (size_t c = 0; c < label.size(); ++c)
      if (label[c] >= 0 && label[c] != outer) {
        v.inside[c] = 1;
        ++r.cavity_cells;
      }
    const long long added = break_critical(v);
    r.critical_cells += added;
    if (added > 0) continue;
    const long long untwisted = untwist ? break_twisted(v) : 0;
    r.twisted_cells += untwisted;
    if (untwisted == 0) return r;
  }
  throw MeshingError("voxel topology repair did not converge");
}

VoxelBoundary voxel_boundary(const VoxelSet& v) {
  std::map<std::array<int, 3>, int> ids;
  std::vector<std::array<int, 3>> points;
  std::vector<std::array<int, 4>> quads;
  std::vector<int> labels;
  auto id = [&](const std::array<int, 3>& p) {
    auto [it, fresh] = ids.emplace(p, static_cast<int>(points.size()));
    if (fresh) points.push_back(p);
    return it->second;
  };
  for (int k = 0; k < v.dims.z(); ++k)
    for (int j = 0; j < v.dims.y(); ++j)
      for (int i = 0; i < v.dims.x(); ++i) {
        if (!v.at(i, j, k)) continue;
        for (int d = 0; d < 6; ++d) {
          if (v.at(i + kCellFace[d][0], j + kCellFace[d][1], k + kCellFace[d][2])) continue;
          const int a = d / 2, b = (a + 1) % 3, c = (a + 2) % 3;
          std::array<int, 3> base = {i, j, k};
          if (d % 2 == 0) base[a] += 1;
          std::array<std::array<int, 3>, 4> corner;
          const int ob[4] = {0, 1, 1, 0}, oc[4] = {0, 0, 1, 1};
          for (int n = 0; n < 4; ++n) {
            corner[n] = base;
            corner[n][b] += ob[n];
            corner[n][c] += oc[n];
          }
          if (d % 2 == 1) std::swap(corner[1], corner[3]);
          quads.push_back({id(corner[0]), id(corner[1]), id(corner[2]), id(corner[3])});
          labels.push_back(axis_label(a, d % 2 == 0 ? 1 : -1));
        }
      }
  VoxelBoundary out;
  out.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t p = 0; p < points.size(); ++p)
    out.V.row(static_cast<Eigen::Index>(p)) = v.lattice_point(points[p][0], points[p][1], points[p][2]).transpose();
  out.Q.resize(static_cast<Eigen::Index>(quads.size()), 4);
  out.axis.resize(static_cast<Eigen::Index>(quads.size()));
  for (size_t q = 0; q < quads.size(); ++q) {
    for (int n = 0; n < 4; ++n) out.Q(static_cast<Eigen::Index>(q), n) = quads[q][n];
    out.axis[static_cast<Eigen::Index>(q)] = labels[q];
  }
  return out;
}

int quad_genus(const Eigen::MatrixX4i& Q) {
  std::vector<std::pair<int, int>> edges;
  std::vector<int> vertices;
  for (Eigen::Index q = 0; q < Q.rows(); ++q)
    for (int n = 0; n < 4; ++n) {
      edges.emplace_back(std::minmax(Q(q, n), Q(q, (n + 1) % 4)));
      vertices.push_back(Q(q, n));
    }
  std::sort(edges.begin(), edges.end());
  std::sort(vertices.begin(), vertices.end());
  const long long E = std::unique(edges.begin(), edges.end()) - edges.begin();
  const long long V = std::unique(vertices.begin(), vertices.end()) - vertices.begin();
  const long long chi = V - E + Q.rows();
  return static_cast<int>((2 - chi) / 2);
}

}  // namespace polyhex
