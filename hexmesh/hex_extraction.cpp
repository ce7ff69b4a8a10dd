#include "hex_extraction.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "core/axis.h"
#include "core/error.h"
#include "hexmesh/grid_density.h"
#include "hexmesh/tet_locator.h"

namespace polyhex {

Eigen::Vector3d Quantization::apply(const Eigen::Vector3d& x) const {
  Eigen::Vector3d q;
  for (int a = 0; a < 3; ++a) {
    const auto& b = knots[a];
    const auto& t = values[a];
    size_t i = static_cast<size_t>(std::upper_bound(b.begin(), b.end(), x[a]) - b.begin());
    i = std::clamp<size_t>(i, 1, b.size() - 1);
    const double s = (x[a] - b[i - 1]) / (b[i] - b[i - 1]);
    q[a] = t[i - 1] + s * (t[i] - t[i - 1]);
  }
  return q;
}

Eigen::MatrixX3d Quantization::apply(const Eigen::MatrixX3d& X) const {
  Eigen::MatrixX3d Y(X.rows(), 3);
  for (Eigen::Index i = 0; i < X.rows(); ++i) Y.row(i) = apply(Eigen::Vector3d(X.row(i).transpose())).transpose();
  return Y;
}

Quantization quantize(const Eigen::MatrixX3d& corners, double cell_size, const std::array<AxisDensity, 3>* density) {
  if (!(cell_size > 0)) throw InvalidInput("quantize: cell size must be positive");
  Quantization q;
  const double diag = bounding_box_diagonal(corners);
  for (int a = 0; a < 3; ++a) {
    std::vector<double> c(corners.col(a).data(), corners.col(a).data() + corners.rows());
    std::sort(c.begin(), c.end());
    for (double x : c)
      if (q.breaks[a].empty() || x - q.breaks[a].back() > 1e-12 * diag) q.breaks[a].push_back(x);
    if (q.breaks[a].size() < 2) throw MeshingError("quantize: the polycube is flat along an axis");
    const std::vector<double>& b = q.breaks[a];
    // A uniform density spaces the axis as none does (and bit for bit so).
    const AxisDensity* d = density ? &(*density)[static_cast<size_t>(a)] : nullptr;
    if (d && std::all_of(d->bins.begin(), d->bins.end(), [&](double v) { return v == d->bins.front(); })) d = nullptr;
    q.ticks[a] = {0};
    q.knots[a] = {b.front()};
    q.values[a] = {0.0};
    for (size_t i = 1; i < b.size(); ++i) {
      const double length = d ? d->integral(b[i - 1], b[i]) : b[i] - b[i - 1];
      const int cells = std::max(1, static_cast<int>(std::lround(length / cell_size)));
      const int from = q.ticks[a].back();
      if (d)  // the cells spread as the density's integral grows along the segment
        for (double e : d->edges_within(b[i - 1], b[i])) {
          if (e - q.knots[a].back() <= 1e-9 * diag || b[i] - e <= 1e-9 * diag) continue;
          q.knots[a].push_back(e);
          q.values[a].push_back(from + cells * d->integral(b[i - 1], e) / length);
        }
      q.ticks[a].push_back(from + cells);
      q.knots[a].push_back(b[i]);
      q.values[a].push_back(from + cells);
    }
  }
  return q;
}

double quad_volume(const Eigen::MatrixX3d& V, const Eigen::MatrixX4i& Q) {
  double v = 0;
  for (Eigen::Index f = 0; f < Q.rows(); ++f)
    for (int k : {1, 2}) {
      const Eigen::Vector3d a = V.row(Q(f, 0)), b = V.row(Q(f, k)), c = V.row(Q(f, k + 1));
      v += a.dot(b.cross(c)) / 6.0;
    }
  return v;
}

double cell_size_for(double volume, int cells) {
  if (cells <= 0 || !(volume > 0)) throw InvalidInput("cell size: need a positive cell count and volume");
  return std::cbrt(volume / cells);
}

HexExtraction extract_hexes(const Eigen::MatrixX3d& corners, const Eigen::MatrixX4i& Q, const Eigen::VectorXi& axis,
                            const TetMesh& tets, const Eigen::MatrixX3d& image) {
  const Eigen::Vector3i lo = corners.colwise().minCoeff().array().round().cast<int>();
  const Eigen::Vector3i hi = corners.colwise().maxCoeff().array().round().cast<int>();
  // Inside test of a cell centre: parity of the X facets crossed by a ray towards +x.
  struct Slab {
    double x, y0, y1, z0, z1;
  };
  std::vector<Slab> xfacets;
  for (Eigen::Index f = 0; f < Q.rows(); ++f) {
    if (label_axis(axis[f]) != 0) continue;
    Eigen::RowVector3d a = corners.row(Q(f, 0)), b = a;
    for (int k = 1; k < 4; ++k) a = a.cwiseMin(corners.row(Q(f, k))), b = b.cwiseMax(corners.row(Q(f, k)));
    xfacets.push_back({a.x(), a.y(), b.y(), a.z(), b.z()});
  }
  auto inside = [&](double x, double y, double z) {
    int crossings = 0;
    for (const Slab& s : xfacets) crossings += s.x > x && y > s.y0 && y < s.y1 && z > s.z0 && z < s.z1;
    return crossings % 2 == 1;
  };
  std::unordered_map<long long, int> vertex_id;
  std::vector<Eigen::Vector3i> grid_vertices;
  const Eigen::Vector3i span = hi - lo + Eigen::Vector3i::Ones();
  auto vid = [&](int i, int j, int k) {
    const long long key = (i - lo.x()) + static_cast<long long>(span.x()) * ((j - lo.y()) + static_cast<long long>(span.y()) * (k - lo.z()));
    auto [it, fresh] = vertex_id.emplace(key, static_cast<int>(grid_vertices.size()));
    if (fresh) grid_vertices.emplace_back(i, j, k);
    return it->second;
  };
  std::vector<std::array<int, 8>> cells;
  for (int k = lo.z(); k < hi.z(); ++k)
    for (int j = lo.y(); j < hi.y(); ++j)
      for (int i = lo.x(); i < hi.x(); ++i)
        if (inside(i + 0.5, j + 0.5, k + 0.5))
          cells.push_back({vid(i, j, k), vid(i + 1, j, k), vid(i + 1, j + 1, k), vid(i, j + 1, k), vid(i, j, k + 1),
                           vid(i + 1, j, k + 1), vid(i + 1, j + 1, k + 1), vid(i, j + 1, k + 1)});
  if (cells.empty()) throw MeshingError("hex extraction: no cell inside the quantized polycube");
  HexExtraction out;
  out.grid.V.resize(static_cast<Eigen::Index>(grid_vertices.size()), 3);
  for (size_t v = 0; v < grid_vertices.size(); ++v) out.grid.V.row(static_cast<Eigen::Index>(v)) = grid_vertices[v].cast<double>().transpose();
  out.grid.H.resize(static_cast<Eigen::Index>(cells.size()), 8);
  for (size_t c = 0; c < cells.size(); ++c)
    for (int k = 0; k < 8; ++k) out.grid.H(static_cast<Eigen::Index>(c), k) = cells[c][k];
  out.hex.H = out.grid.H;
  out.hex.V.resize(out.grid.V.rows(), 3);
  const TetLocator locator(image, tets.T);
  for (Eigen::Index v = 0; v < out.grid.V.rows(); ++v) {
    const TetLocator::Hit hit = locator.locate(out.grid.V.row(v).transpose());
    out.max_outside = std::max(out.max_outside, hit.outside);
    Eigen::RowVector3d x = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 4; ++k) x += hit.barycentric[k] * tets.V.row(tets.T(hit.tet, k));
    out.hex.V.row(v) = x;
  }
  return out;
}

Eigen::MatrixX4i hex_boundary(const HexArray& H) {
  // The six faces of a VTK hexahedron, counter-clockwise seen from outside.
  constexpr int kFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  std::unordered_map<std::string, std::pair<std::array<int, 4>, int>> faces;
  for (Eigen::Index h = 0; h < H.rows(); ++h)
    for (const auto& f : kFaces) {
      std::array<int, 4> q = {H(h, f[0]), H(h, f[1]), H(h, f[2]), H(h, f[3])};
      std::array<int, 4> s = q;
      std::sort(s.begin(), s.end());
      const std::string key(reinterpret_cast<const char*>(s.data()), sizeof s);
      auto [it, fresh] = faces.emplace(key, std::pair{q, 0});
      ++it->second.second;
    }
  std::vector<std::array<int, 4>> out;
  for (const auto& [key, entry] : faces)
    if (entry.second == 1) out.push_back(entry.first);
  std::sort(out.begin(), out.end());
  Eigen::MatrixX4i B(static_cast<Eigen::Index>(out.size()), 4);
  for (size_t i = 0; i < out.size(); ++i)
    for (int k = 0; k < 4; ++k) B(static_cast<Eigen::Index>(i), k) = out[i][k];
  return B;
}

TriMesh quad_triangles(const Eigen::MatrixX3d& V, const Eigen::MatrixX4i& Q) {
  TriMesh out;
  out.V = V;
  out.F.resize(2 * Q.rows(), 3);
  for (Eigen::Index q = 0; q < Q.rows(); ++q) {
    out.F.row(2 * q) << Q(q, 0), Q(q, 1), Q(q, 2);
    out.F.row(2 * q + 1) << Q(q, 0), Q(q, 2), Q(q, 3);
  }
  return out;
}

std::vector<std::vector<int>> vertex_hexes(const HexMesh& mesh) {
  std::vector<std::vector<int>> out(mesh.V.rows());
  for (Eigen::Index h = 0; h < mesh.H.rows(); ++h)
    for (int k = 0; k < 8; ++k) out[mesh.H(h, k)].push_back(static_cast<int>(h));
  return out;
}

std::vector<char> hexes_near(const HexMesh& mesh, const std::vector<char>& seeds, int rings) {
  if (seeds.size() != static_cast<size_t>(mesh.H.rows()))
    throw InvalidInput("hexes_near: " + std::to_string(seeds.size()) + " flags for " + std::to_string(mesh.H.rows()) +
                       " hexes");
  const auto hexes = vertex_hexes(mesh);
  std::vector<char> near = seeds;
  std::vector<int> front;
  for (size_t h = 0; h < seeds.size(); ++h)
    if (seeds[h]) front.push_back(static_cast<int>(h));
  for (int ring = 0; ring < rings && !front.empty(); ++ring) {
    std::vector<int> next;
    for (int h : front)
      for (int k = 0; k < 8; ++k)
        for (int g : hexes[mesh.H(h, k)])
          if (!near[g]) near[g] = 1, next.push_back(g);
    front = std::move(next);
  }
  return near;
}

}  // namespace polyhex
