#include "surface_validation.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"
#include "core/exact_geometry.h"
#include "core/progress.h"
#include "core/topology.h"

namespace polyhex {
namespace {

std::string tri(const TriMesh& m, Eigen::Index f) {
  return "triangle " + std::to_string(f) + " (vertices " + std::to_string(m.F(f, 0)) + ", " + std::to_string(m.F(f, 1)) +
         ", " + std::to_string(m.F(f, 2)) + ")";
}

}  // namespace

SurfaceReport inspect_surface(const TriMesh& m, const std::string& name, const ValidationOptions& opt) {
  SurfaceReport r;
  r.vertices = static_cast<int>(m.V.rows());
  r.triangles = static_cast<int>(m.F.rows());
  auto problem = [&](const std::string& what) { r.problems.push_back(name + ": " + what); };
  if (m.F.rows() == 0) {
    problem("no triangles");
    return r;
  }
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.F(f, k) < 0 || m.F(f, k) >= m.V.rows()) {
        problem(tri(m, f) + " references vertex " + std::to_string(m.F(f, k)) + " of " + std::to_string(m.V.rows()));
        return r;
      }
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    if (!m.V.row(v).allFinite()) {
      r.finite = false;
      problem("vertex " + std::to_string(v) + " has a non-finite coordinate");
      return r;
    }

  std::vector<char> used(m.V.rows(), 0);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[m.F(f, k)] = 1;
  r.unreferenced_vertices = static_cast<int>(std::count(used.begin(), used.end(), 0));
  if (r.unreferenced_vertices)
    r.warnings.push_back(name + ": " + std::to_string(r.unreferenced_vertices) + " vertices are used by no triangle");

  // Degenerate (repeated index or exactly zero area) and duplicate triangles.
  std::string first_degenerate;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    if (a == b || b == c || a == c || collinear(m.V.row(a), m.V.row(b), m.V.row(c))) {
      if (r.degenerate_triangles++ == 0) first_degenerate = tri(m, f) + " is degenerate (zero area)";
    }
  }
  std::vector<std::pair<std::array<int, 3>, int>> sorted(m.F.rows());
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    std::array<int, 3> key = {m.F(f, 0), m.F(f, 1), m.F(f, 2)};
    std::sort(key.begin(), key.end());
    sorted[f] = {key, static_cast<int>(f)};
  }
  std::sort(sorted.begin(), sorted.end());
  std::string first_duplicate;
  for (size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i].first == sorted[i - 1].first && r.duplicate_triangles++ == 0)
      first_duplicate = tri(m, sorted[i].second) + " duplicates triangle " + std::to_string(sorted[i - 1].second);

  // Edges: boundary, non-manifold, orientation.
  const EdgeTopology edges = edge_topology(m.F);
  std::string first_boundary, first_nonmanifold, first_misoriented;
  for (Eigen::Index e = 0; e < edges.E.rows(); ++e) {
    const int n = edges.face_count[e];
    const std::string edge = "edge (" + std::to_string(edges.E(e, 0)) + ", " + std::to_string(edges.E(e, 1)) + ") of " +
                             tri(m, edges.first_face[e]);
    if (n == 1 && r.boundary_edges++ == 0) first_boundary = edge + " is a boundary edge: the surface is not closed";
    if (n > 2 && r.non_manifold_edges++ == 0)
      first_nonmanifold = edge + " is shared by " + std::to_string(n) + " triangles (non-manifold)";
    if (n == 2 && edges.forward_count[e] != 1 && r.misoriented_edges++ == 0)
      first_misoriented = edge + " is traversed twice in the same direction: inconsistent orientation";
  }
  const std::vector<int> pinched = r.non_manifold_edges == 0 ? non_manifold_vertices(m.F) : std::vector<int>{};
  r.non_manifold_vertices = static_cast<int>(pinched.size());
  r.closed = r.boundary_edges == 0;
  r.manifold = r.non_manifold_edges == 0 && r.non_manifold_vertices == 0;
  r.oriented = r.misoriented_edges == 0 && r.non_manifold_edges == 0;

  const Components comps = face_components(m.F, static_cast<int>(m.V.rows()));
  r.components = comps.count;
  for (int chi : euler_characteristics(m.F, edges, comps)) r.genus.push_back((2 - chi) / 2);

  if (r.degenerate_triangles == 0 && opt.self_intersections) {
    const auto pairs = self_intersecting_pairs(m, {opt.max_reported_pairs});
    r.self_intersections = static_cast<int>(pairs.size());
    if (!pairs.empty())
      r.problems.push_back(name + ": " + tri(m, pairs[0].first) + " intersects " + tri(m, pairs[0].second) + " (" +
                           std::to_string(pairs.size()) + (pairs.size() >= opt.max_reported_pairs ? "+" : "") +
                           " intersecting pairs)");
  }
  r.signed_volume = signed_volume(m);
  r.outward = r.signed_volume > 0;

  // Order of the problems: the most basic first.
  std::vector<std::string> ordered;
  for (const std::string* p : {&first_degenerate, &first_duplicate, &first_boundary, &first_nonmanifold, &first_misoriented})
    if (!p->empty()) ordered.push_back(name + ": " + *p);
  if (r.non_manifold_vertices)
    ordered.push_back(name + ": vertex " + std::to_string(pinched[0]) +
                      " is non-manifold (its triangles form more than one fan)");
  if (r.closed && r.manifold && r.oriented && std::abs(r.signed_volume) == 0)
    ordered.push_back(name + ": the surface encloses no volume");
  ordered.insert(ordered.end(), r.problems.begin(), r.problems.end());
  r.problems = ordered;
  if (r.valid() && !r.outward)
    r.warnings.push_back(name + ": the surface is inside out (negative volume); it is reoriented outward");
  return r;
}

TriMesh validated_surface(const TriMesh& mesh, const std::string& name, SurfaceReport* report,
                          const ValidationOptions& opt) {
  SurfaceReport r = inspect_surface(mesh, name, opt);
  if (report) *report = r;
  if (!r.valid()) throw InvalidInput(r.problems.front());
  for (const auto& w : r.warnings) Progress::warn(w);
  TriMesh out = mesh;
  if (!r.outward) out.F.col(1).swap(out.F.col(2));
  return out;
}

}  // namespace polyhex
