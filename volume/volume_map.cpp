#include "volume_map.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <string>

#include "core/cholesky_solver.h"
#include "core/error.h"
#include "core/exact_geometry.h"
#include "harmonic_map.h"
#include "locked_refinement.h"
#include "presplit.h"
#include "tet_laplacian.h"
#include "tetrahedralize.h"

namespace polyhex {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double mean_edge_length(const TriMesh& m) {
  double sum = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) sum += (m.V.row(m.F(f, k)) - m.V.row(m.F(f, (k + 1) % 3))).norm();
  return m.F.rows() > 0 ? sum / (3.0 * static_cast<double>(m.F.rows())) : 0;
}

struct RegionSplit {
  TetMesh mesh;
  Eigen::VectorXi region;
  int split_edges = 0, split_faces = 0, split_tets = 0;
};

// presplit() on each region alone, so that the internal facets count as boundary: a tet or an
// interior edge with all its vertices on an inner surface is as crushed by the map as one on the
// outer surface. Only vertices interior to a region are added, so the regions still conform.
RegionSplit presplit_regions(const TetMesh& mesh, const Eigen::VectorXi& region) {
  std::map<int, std::vector<int>> tets_of;
  for (Eigen::Index t = 0; t < mesh.T.rows(); ++t) tets_of[region(t)].push_back(static_cast<int>(t));
  RegionSplit out;
  if (tets_of.size() == 1) {
    PresplitResult p = presplit(mesh);
    out.mesh = std::move(p.mesh);
    out.region = Eigen::VectorXi::Constant(out.mesh.T.rows(), region.size() > 0 ? region(0) : 0);
    out.split_edges = p.split_edges;
    out.split_faces = p.split_faces;
    out.split_tets = p.split_tets;
    return out;
  }
  std::vector<Eigen::RowVector3d> added;
  std::vector<Eigen::RowVector4i> tets;
  std::vector<int> labels;
  const int n = static_cast<int>(mesh.V.rows());
  for (const auto& [label, ids] : tets_of) {
    std::vector<int> local(static_cast<size_t>(n), -1), global;
    TetMesh sub;
    sub.T.resize(static_cast<Eigen::Index>(ids.size()), 4);
    for (size_t i = 0; i < ids.size(); ++i)
      for (int k = 0; k < 4; ++k) {
        const int v = mesh.T(ids[i], k);
        if (local[static_cast<size_t>(v)] < 0) {
          local[static_cast<size_t>(v)] = static_cast<int>(global.size());
          global.push_back(v);
        }
        sub.T(static_cast<Eigen::Index>(i), k) = local[static_cast<size_t>(v)];
      }
    sub.V.resize(static_cast<Eigen::Index>(global.size()), 3);
    for (size_t i = 0; i < global.size(); ++i) sub.V.row(static_cast<Eigen::Index>(i)) = mesh.V.row(global[i]);
    const PresplitResult p = presplit(sub);
    out.split_edges += p.split_edges;
    out.split_faces += p.split_faces;
    out.split_tets += p.split_tets;
    for (Eigen::Index v = sub.V.rows(); v < p.mesh.V.rows(); ++v) {
      global.push_back(n + static_cast<int>(added.size()));
      added.push_back(p.mesh.V.row(v));
    }
    for (Eigen::Index t = 0; t < p.mesh.T.rows(); ++t) {
      Eigen::RowVector4i q;
      for (int k = 0; k < 4; ++k) q(k) = global[static_cast<size_t>(p.mesh.T(t, k))];
      tets.push_back(q);
      labels.push_back(label);
    }
  }
  out.mesh.V.resize(n + static_cast<Eigen::Index>(added.size()), 3);
  out.mesh.V.topRows(n) = mesh.V;
  for (size_t i = 0; i < added.size(); ++i) out.mesh.V.row(n + static_cast<Eigen::Index>(i)) = added[i];
  out.mesh.T.resize(static_cast<Eigen::Index>(tets.size()), 4);
  out.region.resize(static_cast<Eigen::Index>(tets.size()));
  for (size_t t = 0; t < tets.size(); ++t) {
    out.mesh.T.row(static_cast<Eigen::Index>(t)) = tets[t];
    out.region(static_cast<Eigen::Index>(t)) = labels[t];
  }
  return out;
}

// Tetrahedralized solid (with region labels) + boundary images of its first rows -> the map.
VolumeMap finish_map(RegionTetMesh solid, const TriMesh& all_surfaces, const Eigen::MatrixX3d& all_images,
                     const VolumeMapOptions& opt, VolumeMap map) {
  auto t0 = Clock::now();
  map.dropped_slivers = solid.dropped_slivers;
  map.needle_edges = solid.needle_edges;
  RegionSplit split = presplit_regions(solid.mesh, solid.region);
  map.tets = std::move(split.mesh);
  map.region = std::move(split.region);
  map.split_edges = split.split_edges;
  map.split_faces = split.split_faces;
  map.split_tets = split.split_tets;
  map.seconds_presplit = seconds_since(t0);

  // Harmonic map with the surfaces' images fixed (and vertices in no tet, which keep their place).
  t0 = Clock::now();
  const Eigen::Index n = map.tets.V.rows();
  std::vector<char> is_fixed(static_cast<size_t>(n), 0), used(static_cast<size_t>(n), 0);
  for (Eigen::Index f = 0; f < all_surfaces.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) is_fixed[static_cast<size_t>(all_surfaces.F(f, k))] = 1;
  for (Eigen::Index t = 0; t < map.tets.T.rows(); ++t)
    for (int k = 0; k < 4; ++k) used[static_cast<size_t>(map.tets.T(t, k))] = 1;
  std::vector<int> fixed;
  for (Eigen::Index v = 0; v < n; ++v) {
    if (!used[static_cast<size_t>(v)]) is_fixed[static_cast<size_t>(v)] = 1;
    if (is_fixed[static_cast<size_t>(v)]) fixed.push_back(static_cast<int>(v));
  }
  Eigen::MatrixX3d values(static_cast<Eigen::Index>(fixed.size()), 3);
  for (size_t i = 0; i < fixed.size(); ++i) {
    const int v = fixed[i];
    if (v < all_images.rows() && used[static_cast<size_t>(v)]) values.row(static_cast<Eigen::Index>(i)) = all_images.row(v);
    else values.row(static_cast<Eigen::Index>(i)) = map.tets.V.row(v);
  }
  try {
    map.harmonic = std::make_shared<const HarmonicMap>(
        map.tets, Eigen::Map<const Eigen::VectorXi>(fixed.data(), static_cast<Eigen::Index>(fixed.size())));
  } catch (const InvalidInput& e) {
    // A flat tet here is TetGen's or the presplit's (a sliver at a sharp feature), not the user's.
    throw MeshingError(std::string("volume map: the tetrahedralization has a flat tet (") + e.what() + ")");
  }
  map.seconds_factorize = map.harmonic->factorize_seconds();
  map.image = map.harmonic->map(values);
  map.seconds_factorize_and_solve = seconds_since(t0);

  // Untangling with the same factorization as its preconditioner: no second one.
  t0 = Clock::now();
  const int before = count_inverted(map.tets, map.image);
  if (before > 0) {
    UntangleResult u =
        untangle_near_first(map.tets, map.image, is_fixed, opt.local_rings, opt.untangle, map.harmonic->preconditioner());
    map.untangle_iterations = u.iterations;
    map.untangle_inner_iterations = u.inner_iterations;
    // With the folded outer iterations capped, an untangling can end where L-BFGS finds no step
    // any more (volmap of rockerarm onto its twisted polycube with a cap of 100: 3,753 -> 2,641
    // inverted after the first outer iteration, then 0 or 1 steps in each of the next 8; 0 left
    // uncapped): where more tets stay inverted than the refinement below takes on, the whole
    // untangling runs again from the harmonic map without the cap, as it did before there was one
    // (the local attempt, never capped, failed already).
    if (opt.untangle.max_inner_folded > 0 && u.inverted_after > opt.max_refine_inverted) {
      UntangleOptions uncapped = opt.untangle;
      uncapped.max_inner_folded = 0;
      UntangleResult again = untangle(map.tets, map.image, is_fixed, uncapped, map.harmonic->preconditioner());
      map.untangle_iterations += again.iterations;
      map.untangle_inner_iterations += again.inner_iterations;
      if (again.inverted_after < u.inverted_after) u = std::move(again);
    }
    map.image = u.image;
  }
  map.seconds_untangle = seconds_since(t0);
  map.inverted_before = before;
  map.inverted_after = before > 0 ? count_inverted(map.tets, map.image) : 0;
  map.inverted_before_refinement = map.inverted_after;

  // Tets the untangling leaves inverted are locked by their fixed neighbours: refined around
  // (locked_refinement.h) and the whole map untangled again, preconditioned by the factorization
  // of the refined mesh (another matrix): the map to refine is a whole untangling's (the local one
  // failed), and its refined copy untangled locally instead gave fandisk at 10,000 cells 2
  // inverted hexes, not 0. A round is kept only if fewer tets end inverted than
  // before it (its halves count one each); else the map stays as it was and no round follows.
  for (int round = 0; round < opt.max_refine_rounds && map.inverted_after > 0 &&
                     map.inverted_after <= opt.max_refine_inverted;
       ++round) {
    t0 = Clock::now();
    LockedRefinement refined = refine_around_inverted(map.tets, map.image, map.region, is_fixed);
    if (refined.split_edges == 0) break;  // every vertex of the inverted tets is fixed
    std::vector<char> refined_fixed = is_fixed;
    refined_fixed.resize(static_cast<size_t>(refined.tets.V.rows()), 0);
    std::shared_ptr<const HarmonicMap> harmonic;
    try {
      harmonic = std::make_shared<const HarmonicMap>(
          refined.tets, Eigen::Map<const Eigen::VectorXi>(fixed.data(), static_cast<Eigen::Index>(fixed.size())));
    } catch (const InvalidInput&) {
      break;  // a half too flat for cotangent weights: the map stays as it was
    }
    const UntangleResult u = untangle(refined.tets, refined.image, refined_fixed, opt.untangle, harmonic->preconditioner());
    map.untangle_iterations += u.iterations;
    map.untangle_inner_iterations += u.inner_iterations;
    map.seconds_refine += seconds_since(t0);
    if (u.inverted_after >= map.inverted_after) break;
    map.tets = std::move(refined.tets);
    map.region = std::move(refined.region);
    map.image = u.image;
    map.harmonic = std::move(harmonic);
    is_fixed = std::move(refined_fixed);
    map.inverted_after = u.inverted_after;
    map.refined_edges += refined.split_edges;
    ++map.refine_rounds;
  }
  if (map.inverted_after > opt.max_inverted_fraction * static_cast<double>(map.tets.T.rows())) {
    if (opt.on_failure) opt.on_failure(map);
    throw MeshingError("volume map: " + std::to_string(map.inverted_after) + " of " +
                       std::to_string(map.tets.T.rows()) + " image tets remain inverted after untangling (" +
                       std::to_string(before) + " before)");
  }
  return map;
}

double automatic_max_volume(const TriMesh& all_surfaces) {
  // Regular tets of three surface edge lengths: TetGen's radius-edge bound grades them from the
  // surface size, and the interior needs no more for the map (a surface-sized bound tripled the
  // tets and the untangling time: spot 117K tets and 60 s).
  const double l = 3 * mean_edge_length(all_surfaces);
  return l * l * l / (6.0 * std::sqrt(2.0));
}

void check_images(const TriMesh& surface, const Eigen::MatrixX3d& image, const std::string& which) {
  if (image.rows() != surface.V.rows())
    throw InvalidInput("volume map: " + which + " has " + std::to_string(surface.V.rows()) + " vertices but " +
                       std::to_string(image.rows()) + " boundary images");
  if (!image.allFinite()) throw InvalidInput("volume map: " + which + " has non-finite boundary images");
}

}  // namespace

double winding_number(const TriMesh& surface, const Eigen::Vector3d& p) {
  // Van Oosterom & Strackee: tan(omega / 2) = a.(b x c) / (|a||b||c| + (a.b)|c| + (b.c)|a| + (c.a)|b|).
  double sum = 0;
  for (Eigen::Index f = 0; f < surface.F.rows(); ++f) {
    const Eigen::Vector3d a = surface.V.row(surface.F(f, 0)).transpose() - p;
    const Eigen::Vector3d b = surface.V.row(surface.F(f, 1)).transpose() - p;
    const Eigen::Vector3d c = surface.V.row(surface.F(f, 2)).transpose() - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2 * std::atan2(num, den);
  }
  return sum / (4 * M_PI);
}

std::vector<int> nesting_parents(const std::vector<TriMesh>& surfaces) {
  const size_t k = surfaces.size();
  std::vector<double> volume(k);
  for (size_t i = 0; i < k; ++i) volume[i] = signed_volume(surfaces[i]);
  std::vector<int> parent(k, -1);
  for (size_t i = 0; i < k; ++i) {
    if (surfaces[i].F.rows() == 0) continue;
    const Eigen::Vector3d p = surfaces[i].V.row(surfaces[i].F(0, 0)).transpose();
    for (size_t j = 0; j < k; ++j)
      if (j != i && surfaces[j].F.rows() > 0 && winding_number(surfaces[j], p) > 0.5 &&
          (parent[i] < 0 || volume[j] < volume[static_cast<size_t>(parent[i])]))
        parent[i] = static_cast<int>(j);
  }
  return parent;
}

VolumeMap map_volume(const TriMesh& surface, const Eigen::MatrixX3d& boundary_image, const VolumeMapOptions& opt) {
  check_images(surface, boundary_image, "the surface");
  VolumeMap map;
  TetrahedralizeOptions topt;
  topt.max_volume = opt.max_volume > 0 ? opt.max_volume : automatic_max_volume(surface);
  const auto t0 = Clock::now();
  RegionTetMesh solid = tetrahedralize_regions(surface, Eigen::MatrixX3d(0, 3), Eigen::VectorXi(0), topt);
  map.seconds_tetrahedralize = seconds_since(t0);
  return finish_map(std::move(solid), surface, boundary_image, opt, std::move(map));
}

VolumeMap map_nested_volume(const std::vector<TriMesh>& surfaces, const std::vector<Eigen::MatrixX3d>& boundary_images,
                            const VolumeMapOptions& opt) {
  const size_t k = surfaces.size();
  if (k == 0) throw InvalidInput("volume map: no surface");
  if (boundary_images.size() != k)
    throw InvalidInput("volume map: " + std::to_string(k) + " surfaces but " + std::to_string(boundary_images.size()) +
                       " boundary image arrays");
  for (size_t i = 0; i < k; ++i) {
    check_images(surfaces[i], boundary_images[i], "surface " + std::to_string(i));
    if (surfaces[i].F.rows() == 0) throw InvalidInput("volume map: surface " + std::to_string(i) + " is empty");
  }

  // The union, vertices surface after surface; which surface each triangle comes from.
  TriMesh all;
  Eigen::MatrixX3d all_images;
  std::vector<int> face_surface;
  {
    Eigen::Index nv = 0, nf = 0;
    for (const auto& s : surfaces) {
      nv += s.V.rows();
      nf += s.F.rows();
    }
    all.V.resize(nv, 3);
    all.F.resize(nf, 3);
    all_images.resize(nv, 3);
    nv = nf = 0;
    for (size_t i = 0; i < k; ++i) {
      all.V.middleRows(nv, surfaces[i].V.rows()) = surfaces[i].V;
      all_images.middleRows(nv, surfaces[i].V.rows()) = boundary_images[i];
      all.F.middleRows(nf, surfaces[i].F.rows()) = surfaces[i].F.array() + static_cast<int>(nv);
      face_surface.insert(face_surface.end(), static_cast<size_t>(surfaces[i].F.rows()), static_cast<int>(i));
      nv += surfaces[i].V.rows();
      nf += surfaces[i].F.rows();
    }
  }
  SelfIntersectionOptions sopt;
  sopt.max_pairs = 1;
  const auto pairs = self_intersecting_pairs(all, sopt);
  if (!pairs.empty()) {
    const int a = face_surface[static_cast<size_t>(pairs[0].first)], b = face_surface[static_cast<size_t>(pairs[0].second)];
    throw InvalidInput("volume map: surfaces " + std::to_string(a) + " and " + std::to_string(b) +
                       " intersect (triangles " + std::to_string(pairs[0].first) + " and " +
                       std::to_string(pairs[0].second) + " of their union)");
  }

  const std::vector<int> parent = nesting_parents(surfaces);
  for (size_t i = 1; i < k; ++i) {
    int root = static_cast<int>(i);
    while (parent[static_cast<size_t>(root)] >= 0) root = parent[static_cast<size_t>(root)];
    if (root != 0) throw InvalidInput("volume map: surface " + std::to_string(i) + " is not inside surface 0");
  }
  if (parent[0] >= 0) throw InvalidInput("volume map: surface 0 lies inside surface " + std::to_string(parent[0]));

  // A point of each region i: just inside a large triangle of surfaces[i], outside its children.
  Eigen::MatrixX3d region_points(static_cast<Eigen::Index>(k), 3);
  Eigen::VectorXi region_labels(static_cast<Eigen::Index>(k));
  for (size_t i = 0; i < k; ++i) {
    const TriMesh& s = surfaces[i];
    std::vector<int> order(static_cast<size_t>(s.F.rows()));
    std::iota(order.begin(), order.end(), 0);
    auto area = [&](int f) {
      return (s.V.row(s.F(f, 1)) - s.V.row(s.F(f, 0))).cross(s.V.row(s.F(f, 2)) - s.V.row(s.F(f, 0))).norm();
    };
    std::sort(order.begin(), order.end(), [&](int a, int b) { return area(a) > area(b); });
    bool found = false;
    for (size_t o = 0; o < std::min<size_t>(order.size(), 64) && !found; ++o) {
      const int f = order[o];
      const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() == 0) continue;
      for (double h : {0.2, 0.05, 0.01}) {
        const Eigen::Vector3d p = (a + b + c) / 3 - h * std::sqrt(n.norm() / 2) * n.normalized();
        bool ok = winding_number(s, p) > 0.5;
        for (size_t j = 0; j < k && ok; ++j)
          if (parent[j] == static_cast<int>(i) && winding_number(surfaces[j], p) > 0.5) ok = false;
        if (ok) {
          region_points.row(static_cast<Eigen::Index>(i)) = p.transpose();
          found = true;
          break;
        }
      }
    }
    if (!found) throw MeshingError("volume map: found no point inside the region of surface " + std::to_string(i));
    region_labels(static_cast<Eigen::Index>(i)) = static_cast<int>(i);
  }

  VolumeMap map;
  TetrahedralizeOptions topt;
  topt.max_volume = opt.max_volume > 0 ? opt.max_volume : automatic_max_volume(all);
  const auto t0 = Clock::now();
  RegionTetMesh solid = tetrahedralize_regions(all, region_points, region_labels, topt);
  map.seconds_tetrahedralize = seconds_since(t0);
  return finish_map(std::move(solid), all, all_images, opt, std::move(map));
}

}  // namespace polyhex
