#include "common_polycube.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/progress.h"
#include "core/subdivision.h"

namespace polyhex {
namespace {

// The 24 rotations that map the coordinate axes onto the coordinate axes (signed permutation
// matrices of determinant 1).
std::vector<Eigen::Matrix3d> axis_turns() {
  std::vector<Eigen::Matrix3d> turns;
  const std::array<std::array<int, 3>, 6> perms = {{{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
      for (int i = 0; i < 3; ++i) Q(i, p[i]) = (signs >> i & 1) ? -1.0 : 1.0;
      if (Q.determinant() > 0) turns.push_back(Q);
    }
  return turns;
}

// At most n rows of X, evenly strided.
Eigen::MatrixX3d sample_rows(const Eigen::MatrixX3d& X, Eigen::Index n) {
  const Eigen::Index stride = std::max<Eigen::Index>(1, (X.rows() + n - 1) / n);
  Eigen::MatrixX3d S((X.rows() + stride - 1) / stride, 3);
  for (Eigen::Index i = 0, k = 0; i < X.rows(); i += stride, ++k) S.row(k) = X.row(i);
  return S;
}

// Mean over the rows of A of the distance to the nearest row of B, and the other way, averaged.
double chamfer(const Eigen::MatrixX3d& A, const Eigen::MatrixX3d& B) {
  auto one_way = [](const Eigen::MatrixX3d& P, const Eigen::MatrixX3d& Q) {
    double sum = 0;
    for (Eigen::Index i = 0; i < P.rows(); ++i) sum += std::sqrt((Q.rowwise() - P.row(i)).rowwise().squaredNorm().minCoeff());
    return sum / static_cast<double>(P.rows());
  };
  return 0.5 * (one_way(A, B) + one_way(B, A));
}

// The facet energies of several maps of one domain added: DomainEnergy is linear in them.
MapEnergy summed(const std::vector<MapEnergy>& energies) {
  MapEnergy sum = energies.front();
  for (size_t i = 1; i < energies.size(); ++i) {
    sum.harmonic += energies[i].harmonic;
    sum.area += energies[i].area;
  }
  return sum;
}

// Traces `domain` on m.local with the corners where they project, maps the patches, checks them.
void first_map(CommonSurfaceMap& m, const PolycubeDomain& domain, size_t index) {
  try {
    m.layout = trace_layout(m.local, domain);
  } catch (const MeshingError& e) {
    throw MeshingError("common polycube: the first surface's polycube does not trace on surface " +
                       std::to_string(index + 1) + ": " + e.what());
  }
  m.maps = map_patches(m.layout, domain);
  const int flipped = flipped_triangles(m.layout, domain, m.maps.U), crushed = degenerate_images(m.layout.mesh.F, m.maps.U);
  if (flipped != 0 || crushed != 0)
    throw MeshingError("common polycube: surface " + std::to_string(index + 1) + "'s map onto the first surface's polycube has " +
                       std::to_string(flipped) + " flipped and " + std::to_string(crushed) +
                       " crushed triangles (the surfaces differ too much in shape for its corners)");
  m.corner_points.resize(domain.V.rows(), 3);
  for (Eigen::Index c = 0; c < domain.V.rows(); ++c) m.corner_points.row(c) = m.layout.mesh.V.row(m.layout.corner_vertex[c]);
}

}  // namespace

CommonPolycube common_polycube(const std::vector<TriMesh>& surfaces, int genus, const PolycubeMapOptions& opt) {
  if (surfaces.size() < 2) throw InvalidInput("common polycube: give at least two surfaces");
  CommonPolycube out;
  auto t = std::chrono::steady_clock::now();
  PolycubeMapOptions first_opt = opt;
  first_opt.optimize = false;  // the joint optimization below replaces the first surface's own
  out.first = polycube_map(surfaces[0], genus, first_opt);
  if (out.first.tangled)
    throw MeshingError("common polycube: the first surface's layout is tangled (angle distortion " +
                       std::to_string(out.first.initial.angle) + "); a larger --corners budget may help");
  out.seconds_first = seconds_since(t);
  t = std::chrono::steady_clock::now();
  out.domain = out.first.seed.domain;
  const Frame& frame0 = out.first.seed.frame;
  const int facets = static_cast<int>(out.domain.Q.rows());

  const std::vector<Eigen::Matrix3d> turns = axis_turns();
  const Eigen::MatrixX3d sample0 = sample_rows(frame0.to_local(surfaces[0].V), 1500);
  out.maps.resize(surfaces.size());
  for (size_t i = 0; i < surfaces.size(); ++i) {
    CommonSurfaceMap& m = out.maps[i];
    if (i == 0) {
      m.frame = frame0;
      m.local = TriMesh{frame0.to_local(surfaces[0].V), surfaces[0].F};
      for (int k = 0; k < out.first.surface_subdivisions; ++k) m.local = midpoint_subdivision(m.local);
      m.layout = out.first.layout;
      m.maps = map_patches(m.layout, out.domain);  // the stage's first map (it keeps U only)
      m.corner_points.resize(out.domain.V.rows(), 3);
      for (Eigen::Index c = 0; c < out.domain.V.rows(); ++c)
        m.corner_points.row(c) = m.layout.mesh.V.row(m.layout.corner_vertex[c]);
      continue;
    }
    // The surface's own normalized frame, turned to face the first surface's.
    const Frame own = normalizing_frame(surfaces[i], opt.align);
    const Eigen::MatrixX3d sample = sample_rows(own.to_local(surfaces[i].V), 1500);
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Matrix3d& Q : turns) {
      const double d = chamfer(sample0, sample * Q.transpose());
      if (d < best) {
        best = d;
        m.frame = own;
        m.frame.R = own.R * Q.transpose();
      }
    }
    m.alignment_distance = best;
    m.local = TriMesh{m.frame.to_local(surfaces[i].V), surfaces[i].F};
    first_map(m, out.domain, i);
  }

  std::vector<MapEnergy> energy(surfaces.size());
  std::vector<Distortion> current(surfaces.size());
  auto total = [&](const std::vector<MapEnergy>& e) {
    double sum = 0;
    for (const MapEnergy& x : e) sum += x.total(opt.alpha);
    return sum;
  };
  for (size_t i = 0; i < surfaces.size(); ++i) {
    CommonSurfaceMap& m = out.maps[i];
    energy[i] = map_energy(m.layout, facets, m.maps.U);
    m.energy_initial = m.energy_final = energy[i].total(opt.alpha);
    current[i] = m.initial = output_distortion(surfaces[i], m.frame, m.layout, m.maps.U);
    m.initial.per_triangle_angle.resize(0);
    m.initial.per_triangle_area.resize(0);
  }
  out.energy_initial = out.energy_final = total(energy);
  out.energies.push_back(out.energy_final);
  out.seconds_maps = seconds_since(t);

  // Algorithm 1 on the sum of the energies: a domain step taken where every map stays valid and
  // the sum of the energies and of the surfaces' angle + area distortions both fall (a compromise
  // between the surfaces may raise one's), then each surface's corners, the domain fixed.
  if (opt.optimize) {
    out.optimized = true;
    DomainOptimizationOptions dopt;
    dopt.alpha = opt.alpha;
    CornerOptimizationOptions copt = opt.corners;
    copt.alpha = opt.alpha;
    auto summed_distortion = [](const std::vector<Distortion>& d) {
      double sum = 0;
      for (const Distortion& x : d) sum += x.angle + x.area;
      return sum;
    };
    const auto started = std::chrono::steady_clock::now();
    for (int it = 0; it < opt.max_iterations; ++it) {
      ++out.iterations;
      double change = 0;
      const DomainOptimization step = optimize_domain(out.domain, summed(energy), dopt);
      out.seconds_domain_optimization += step.seconds;
      for (double fraction = 1; step.energy_after < step.energy_before && fraction >= 0.125; fraction /= 2) {
        PolycubeDomain rescaled = out.domain;
        rescaled.V = out.domain.V + fraction * (step.V - out.domain.V);
        std::vector<PatchMapResult> maps(surfaces.size());
        std::vector<MapEnergy> e(surfaces.size());
        std::vector<Distortion> dist(surfaces.size());
        bool ok = true;
        for (size_t i = 0; i < surfaces.size() && ok; ++i) {
          maps[i] = map_patches(out.maps[i].layout, rescaled);
          ok = map_is_valid(out.maps[i].layout, rescaled, maps[i].U);
          e[i] = map_energy(out.maps[i].layout, facets, maps[i].U);
        }
        if (!ok || !(total(e) < out.energy_final)) continue;
        for (size_t i = 0; i < surfaces.size(); ++i)
          dist[i] = output_distortion(surfaces[i], out.maps[i].frame, out.maps[i].layout, maps[i].U);
        if (summed_distortion(dist) > summed_distortion(current)) continue;
        out.domain = std::move(rescaled);
        for (size_t i = 0; i < surfaces.size(); ++i) out.maps[i].maps = std::move(maps[i]);
        energy = std::move(e);
        current = std::move(dist);
        out.energy_final = total(energy);
        change = fraction * step.max_change;
        ++out.domain_steps;
        out.energies.push_back(out.energy_final);
        break;
      }
      const auto t_corners = std::chrono::steady_clock::now();
      for (size_t i = 0; i < surfaces.size() && opt.optimize_corners; ++i) {
        const double left = opt.max_seconds - seconds_since(started);
        if (left <= 0) break;
        copt.max_seconds = std::min(opt.corners.max_seconds, left);
        CommonSurfaceMap& m = out.maps[i];
        CornerOptimization c =
            optimize_corners(m.local, out.domain, m.corner_points, energy[i].total(opt.alpha), current[i], copt);
        if (!c.improved) continue;
        const Distortion dist = output_distortion(surfaces[i], m.frame, c.layout, c.maps.U);
        if (dist.angle > current[i].angle || dist.area > current[i].area) continue;
        current[i] = dist;
        m.layout = std::move(c.layout);
        m.maps = std::move(c.maps);
        m.corner_points = c.corner_points;
        energy[i] = map_energy(m.layout, facets, m.maps.U);
        ++m.corner_steps;
        ++out.corner_steps;
        out.energy_final = total(energy);
        out.energies.push_back(out.energy_final);
        change = std::max(change, opt.tolerance * 2);  // the domain is worth re-optimizing
      }
      out.seconds_corner_optimization += seconds_since(t_corners);
      if (change <= opt.tolerance) break;
    }
    if (opt.smooth)
      for (size_t i = 0; i < surfaces.size(); ++i)
        smooth_map(surfaces[i], out.maps[i].frame, out.maps[i].layout, out.domain, out.maps[i].maps, current[i],
                   out.maps[i].initial.area);
  }

  // Output coordinates: every map onto the domain at the first surface's centre and scale.
  out.domain_V = (out.domain.V * frame0.scale).rowwise() + frame0.center.transpose();
  for (size_t i = 0; i < surfaces.size(); ++i) {
    CommonSurfaceMap& m = out.maps[i];
    m.energy_final = map_energy(m.layout, facets, m.maps.U).total(opt.alpha);
    m.U = (m.maps.U * frame0.scale).rowwise() + frame0.center.transpose();
    m.surface.F = m.layout.mesh.F;
    m.surface.V = m.frame.to_world(m.layout.mesh.V);
    m.surface.V.topRows(surfaces[i].V.rows()) = surfaces[i].V;  // the input vertices exactly as given
    m.distortion = output_distortion(surfaces[i], m.frame, m.layout, m.maps.U);
    m.flipped = flipped_triangles(m.layout, out.domain, m.maps.U);
    m.degenerate = degenerate_images(m.surface.F, m.maps.U);
    if (m.flipped != 0 || m.degenerate != 0)
      throw MeshingError("common polycube: surface " + std::to_string(i + 1) + "'s map has " + std::to_string(m.flipped) +
                         " flipped and " + std::to_string(m.degenerate) + " crushed triangles");
  }
  out.energy_final = 0;
  for (const CommonSurfaceMap& m : out.maps) out.energy_final += m.energy_final;
  return out;
}

PolycubeMap surface_map_of(const CommonPolycube& c, int index) {
  if (index < 0 || index >= static_cast<int>(c.maps.size())) throw InvalidInput("surface_map_of: no such surface");
  const CommonSurfaceMap& m = c.maps[static_cast<size_t>(index)];
  PolycubeMap out;
  out.seed = c.first.seed;
  out.seed.domain = c.domain;
  out.seed.frame = m.frame;
  out.layout = m.layout;
  out.surface = m.surface;
  out.domain_V = c.domain_V;
  out.U = m.U;
  out.initial = m.initial;
  out.distortion = m.distortion;
  out.optimized = c.optimized;
  out.flipped = m.flipped;
  out.degenerate = m.degenerate;
  out.energy_initial = m.energy_initial;
  out.energy_final = m.energy_final;
  return out;
}

Eigen::MatrixX3d inter_surface_map(const CommonPolycube& c, int from, int to) {
  const int n = static_cast<int>(c.maps.size());
  if (from < 0 || from >= n || to < 0 || to >= n) throw InvalidInput("inter_surface_map: no such surface");
  const CommonSurfaceMap& a = c.maps[static_cast<size_t>(from)];
  const CommonSurfaceMap& b = c.maps[static_cast<size_t>(to)];
  const PolycubeDomain& d = c.domain;
  const Eigen::Index facets = d.Q.rows();
  // Per facet of the domain: its two in-plane axes, and a bucket grid of b's image triangles in it.
  struct Buckets {
    int u = 0, v = 1, n = 1;
    double lo[2] = {0, 0}, size[2] = {1, 1};
    std::vector<std::vector<int>> cells;
  };
  std::vector<Buckets> grid(static_cast<size_t>(facets));
  std::vector<int> count(static_cast<size_t>(facets), 0);
  for (Eigen::Index f = 0; f < b.layout.face_patch.size(); ++f) ++count[static_cast<size_t>(b.layout.face_patch[f])];
  const Eigen::MatrixX3d& UB = b.maps.U;
  for (Eigen::Index k = 0; k < facets; ++k) {
    Buckets& g = grid[static_cast<size_t>(k)];
    const int axis = d.axis[k] / 2;
    g.u = (axis + 1) % 3;
    g.v = (axis + 2) % 3;
    g.n = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(count[static_cast<size_t>(k)]) / 2)));
    double hi[2] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    g.lo[0] = g.lo[1] = std::numeric_limits<double>::infinity();
    for (int q = 0; q < 4; ++q) {
      const Eigen::RowVector3d p = d.V.row(d.Q(k, q));
      g.lo[0] = std::min(g.lo[0], p[g.u]);
      g.lo[1] = std::min(g.lo[1], p[g.v]);
      hi[0] = std::max(hi[0], p[g.u]);
      hi[1] = std::max(hi[1], p[g.v]);
    }
    for (int j = 0; j < 2; ++j) g.size[j] = std::max(hi[j] - g.lo[j], 1e-300) / g.n;
    g.cells.assign(static_cast<size_t>(g.n * g.n), {});
  }
  auto cell_of = [](const Buckets& g, double x, int j) {
    return std::clamp(static_cast<int>(std::floor((x - g.lo[j]) / g.size[j])), 0, g.n - 1);
  };
  for (Eigen::Index f = 0; f < b.layout.mesh.F.rows(); ++f) {
    Buckets& g = grid[static_cast<size_t>(b.layout.face_patch[f])];
    double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    double hi[2] = {-lo[0], -lo[1]};
    for (int q = 0; q < 3; ++q) {
      const Eigen::RowVector3d p = UB.row(b.layout.mesh.F(f, q));
      lo[0] = std::min(lo[0], p[g.u]);
      hi[0] = std::max(hi[0], p[g.u]);
      lo[1] = std::min(lo[1], p[g.v]);
      hi[1] = std::max(hi[1], p[g.v]);
    }
    for (int x = cell_of(g, lo[0], 0); x <= cell_of(g, hi[0], 0); ++x)
      for (int y = cell_of(g, lo[1], 1); y <= cell_of(g, hi[1], 1); ++y)
        g.cells[static_cast<size_t>(x * g.n + y)].push_back(static_cast<int>(f));
  }
  // The facet of each vertex of a: that of any of its triangles (a vertex on a patch boundary has
  // the same image in both).
  std::vector<int> facet_of(static_cast<size_t>(a.layout.mesh.V.rows()), -1);
  for (Eigen::Index f = 0; f < a.layout.mesh.F.rows(); ++f)
    for (int q = 0; q < 3; ++q) facet_of[static_cast<size_t>(a.layout.mesh.F(f, q))] = a.layout.face_patch[f];
  Eigen::MatrixX3d out(a.layout.mesh.V.rows(), 3);
  for (Eigen::Index v = 0; v < a.layout.mesh.V.rows(); ++v) {
    const int k = facet_of[static_cast<size_t>(v)];
    if (k < 0) throw MeshingError("inter_surface_map: vertex " + std::to_string(v) + " of no triangle");
    const Buckets& g = grid[static_cast<size_t>(k)];
    const Eigen::RowVector3d p = a.maps.U.row(v);
    const double px = p[g.u], py = p[g.v];
    // The triangle whose least barycentric coordinate of p is the largest: p's own, or the
    // nearest where round-off puts p just outside every one.
    double best = -std::numeric_limits<double>::infinity();
    Eigen::Vector3d best_w(1, 0, 0);
    Eigen::Index best_f = -1;
    const int cx = cell_of(g, px, 0), cy = cell_of(g, py, 1);
    for (int ring = 0; ring < g.n && best < -1e-9; ++ring) {
      for (int x = std::max(0, cx - ring); x <= std::min(g.n - 1, cx + ring); ++x)
        for (int y = std::max(0, cy - ring); y <= std::min(g.n - 1, cy + ring); ++y) {
          if (std::max(std::abs(x - cx), std::abs(y - cy)) != ring) continue;
          for (int f : g.cells[static_cast<size_t>(x * g.n + y)]) {
            const Eigen::RowVector3d A = UB.row(b.layout.mesh.F(f, 0)), B = UB.row(b.layout.mesh.F(f, 1)),
                                     C = UB.row(b.layout.mesh.F(f, 2));
            const double det = (B[g.u] - A[g.u]) * (C[g.v] - A[g.v]) - (C[g.u] - A[g.u]) * (B[g.v] - A[g.v]);
            if (det == 0) continue;
            const double w1 = ((px - A[g.u]) * (C[g.v] - A[g.v]) - (C[g.u] - A[g.u]) * (py - A[g.v])) / det;
            const double w2 = ((B[g.u] - A[g.u]) * (py - A[g.v]) - (px - A[g.u]) * (B[g.v] - A[g.v])) / det;
            const Eigen::Vector3d w(1 - w1 - w2, w1, w2);
            if (w.minCoeff() > best) {
              best = w.minCoeff();
              best_w = w;
              best_f = f;
            }
          }
        }
    }
    if (best_f < 0) throw MeshingError("inter_surface_map: no triangle of facet " + std::to_string(k));
    const Eigen::Vector3d w = best_w.cwiseMax(0.0) / best_w.cwiseMax(0.0).sum();
    out.row(v) = w[0] * b.surface.V.row(b.surface.F(best_f, 0)) + w[1] * b.surface.V.row(b.surface.F(best_f, 1)) +
                 w[2] * b.surface.V.row(b.surface.F(best_f, 2));
  }
  return out;
}

}  // namespace polyhex
