#include "hex_optimization.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include <Eigen/SparseCore>
#include <string>

#include "core/cholesky_solver.h"
#include "core/error.h"
#include "core/exact_geometry.h"
#include "hexmesh/boundary_projection.h"
#include "hexmesh/hex_extraction.h"
#include "hexmesh/hex_quality.h"
#include "hexmesh/quad_smoothing.h"
#include "hexmesh/surface_fidelity.h"

namespace polyhex {
namespace {

double hex_sj(const HexMesh& m, int h) {
  Eigen::Matrix<double, 8, 3> X;
  for (int k = 0; k < 8; ++k) X.row(k) = m.V.row(m.H(h, k));
  return hex_scaled_jacobian(X);
}

// Hex corners (of the 8 per hex) whose frame has a non-positive determinant, as untangle_hexes()
// counts them.
int inverted_corners(const HexMesh& m) {
  int count = 0;
  for (Eigen::Index h = 0; h < m.H.rows(); ++h)
    for (const auto& frame : kHexCornerFrames) {
      Eigen::Matrix3d E;
      for (int k = 0; k < 3; ++k) E.col(k) = (m.V.row(m.H(h, frame[k + 1])) - m.V.row(m.H(h, frame[0]))).transpose();
      count += E.determinant() <= 0;
    }
  return count;
}

// Hex h ends below both its scaled Jacobian before and floor, or inverted where it was not.
bool is_harmed(const HexMesh& m, Eigen::Index h, const Eigen::VectorXd& before, double floor) {
  const double sj = hex_sj(m, static_cast<int>(h));
  return (sj < before[h] && sj < floor) || (sj <= 0 && before[h] > 0);
}

double min_sj(const HexMesh& m, const std::vector<int>& hexes) {
  double q = 1;
  for (int h : hexes) q = std::min(q, hex_sj(m, h));
  return q;
}

// The mean length of the edges at vertex v of its hexes `star`, each edge counted once per hex.
double mean_edge_at(const HexMesh& m, const std::vector<int>& star, int v) {
  double edge = 0;
  int count = 0;
  for (int h : star)
    for (const auto& e : kHexEdges)
      if (m.H(h, e[0]) == v || m.H(h, e[1]) == v) {
        edge += (m.V.row(m.H(h, e[0])) - m.V.row(m.H(h, e[1]))).norm();
        ++count;
      }
  return edge / std::max(count, 1);
}

// The quality of a vertex's hexes as smoothing ranks it: fewer inverted first, then a higher worst
// scaled Jacobian (raising the worst alone can invert two others).
struct VertexQuality {
  int inverted = 0;
  double worst = 1;
  bool better_than(const VertexQuality& o) const {
    return inverted < o.inverted || (inverted == o.inverted && worst > o.worst + 1e-12);
  }
};
VertexQuality vertex_quality(const HexMesh& m, const std::vector<int>& hexes) {
  VertexQuality q;
  for (int h : hexes) {
    const double sj = hex_sj(m, h);
    q.inverted += sj <= 0;
    q.worst = std::min(q.worst, sj);
  }
  return q;
}

}  // namespace

Padding pad(const HexMesh& mesh, double depth) {
  const Eigen::MatrixX4i B = hex_boundary(mesh.H);
  Padding out;
  out.mesh = mesh;
  std::vector<int> outer(mesh.V.rows(), -1);
  std::vector<Eigen::Vector3d> normal(mesh.V.rows(), Eigen::Vector3d::Zero());
  std::vector<double> length(mesh.V.rows(), 0.0);
  std::vector<int> count(mesh.V.rows(), 0);
  int n = static_cast<int>(mesh.V.rows());
  for (Eigen::Index q = 0; q < B.rows(); ++q) {
    const Eigen::Vector3d a = mesh.V.row(B(q, 0)), b = mesh.V.row(B(q, 1)), c = mesh.V.row(B(q, 2)), d = mesh.V.row(B(q, 3));
    const Eigen::Vector3d nq = (c - a).cross(d - b);  // twice the area, outward
    for (int k = 0; k < 4; ++k) {
      const int v = B(q, k);
      if (outer[v] < 0) outer[v] = n++;
      normal[v] += nq;
      length[v] += (mesh.V.row(B(q, (k + 1) % 4)) - mesh.V.row(v)).norm();
      ++count[v];
    }
  }
  out.mesh.V.conservativeResize(n, 3);
  out.on_boundary.assign(n, 0);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    if (outer[v] >= 0) {
      out.mesh.V.row(outer[v]) = mesh.V.row(v);
      out.on_boundary[outer[v]] = 1;
    }
  const Eigen::Index old_hexes = mesh.H.rows();
  out.mesh.H.conservativeResize(old_hexes + B.rows(), 8);
  for (Eigen::Index q = 0; q < B.rows(); ++q)
    out.mesh.H.row(old_hexes + q) << B(q, 0), B(q, 1), B(q, 2), B(q, 3), outer[B(q, 0)], outer[B(q, 1)], outer[B(q, 2)],
        outer[B(q, 3)];
  // Move the whole old boundary inward at once (a vertex alone cannot: its padding hexes also
  // have the other, unmoved corners), then halve the step of vertices around inverted hexes.
  const auto hexes = vertex_hexes(out.mesh);
  // A step is acceptable when the vertex's hexes stay positive, or no worse than its original
  // hexes were (a hex pulled back flat at a polycube corner cannot be fixed by padding alone).
  const auto original_hexes = vertex_hexes(mesh);
  std::vector<double> floor_sj(mesh.V.rows(), 0.0);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) floor_sj[v] = std::min(0.0, min_sj(mesh, original_hexes[v]));
  std::vector<double> fraction(mesh.V.rows(), 1.0);
  std::vector<Eigen::RowVector3d> step(mesh.V.rows(), Eigen::RowVector3d::Zero());
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    if (outer[v] >= 0 && normal[v].norm() > 0)
      step[v] = -(depth * length[v] / count[v]) * normal[v].normalized().transpose();
  for (int round = 0; round < 8; ++round) {
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
      if (outer[v] >= 0) out.mesh.V.row(v) = mesh.V.row(v) + fraction[v] * step[v];
    bool changed = false;
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
      if (outer[v] >= 0 && fraction[v] > 0 && min_sj(out.mesh, hexes[v]) <= floor_sj[v]) {
        fraction[v] *= 0.5;  // never zero: a padding hex of zero thickness is the worst of all
        changed = true;
      }
    if (!changed) break;
  }
  return out;
}

namespace {

// The direction of the hex edge between corners a and b (VTK_HEXAHEDRON order): 0 for 0-1,
// 2-3 and the same on top, 1 for 1-2, 3-0, 2 for the vertical ones.
int edge_axis(int a, int b) { return a % 4 == b % 4 ? 2 : ((a % 4) ^ (b % 4)) == 1 ? 0 : 1; }

// untangle() over the 8 corner tets of every hex, moving the vertices without `fixed`, each within
// the range of its projector in `moves` when given.
HexUntangling untangle_corners(HexMesh& mesh, const std::vector<char>& fixed, const UntangleOptions& opt,
                               const std::vector<Eigen::Matrix3d>* moves, const HexTargets& target) {
  HexUntangling out;
  if (!target.cube.empty() && target.cube.size() != static_cast<size_t>(mesh.H.rows()))
    throw InvalidInput("untangle_hexes: " + std::to_string(target.cube.size()) + " target flags for " +
                       std::to_string(mesh.H.rows()) + " hexes");
  std::vector<int> index(fixed.size(), -1);
  int free_count = 0;
  for (size_t v = 0; v < fixed.size(); ++v)
    if (!fixed[v]) index[v] = free_count++;
  if (free_count == 0) return out;
  const Eigen::Index nh = mesh.H.rows();
  // Per hex: the mean length of its edges along each of its three directions, and of all 12.
  std::vector<Eigen::Vector3d> along(static_cast<size_t>(nh), Eigen::Vector3d::Zero());
  std::vector<double> length(static_cast<size_t>(nh), 0.0);
  for (Eigen::Index h = 0; h < nh; ++h)
    for (const auto& e : kHexEdges) {
      const double l = (mesh.V.row(mesh.H(h, e[0])) - mesh.V.row(mesh.H(h, e[1]))).norm();
      length[static_cast<size_t>(h)] += l / 12;
      along[static_cast<size_t>(h)][edge_axis(e[0], e[1])] += l / 4;
    }
  // Graph Laplacian of the hex edges over the free vertices (each edge counted once per hex it
  // is in), positive definite when every free vertex is linked to a fixed one; the small diagonal
  // keeps it so when sliding vertices link a whole boundary without one. With box targets an edge
  // weighs (mean edge / mean edge along its direction)^2, as in the Hessian of tr(J^T J): a padding
  // hex a quarter as thick as wide is 16 times as stiff across. (Unweighted, spot's first
  // untangling with box targets needed 25 outer iterations of 200 L-BFGS iterations for the energy
  // that weighted it reaches in 6, and its hex untangling took 186 s instead of 14.)
  std::vector<Eigen::Triplet<double>> triplets;
  if (moves)
    for (int i = 0; i < free_count; ++i) triplets.emplace_back(i, i, 1e-6);
  for (Eigen::Index h = 0; h < nh; ++h)
    for (const auto& e : kHexEdges) {
      const int a = index[static_cast<size_t>(mesh.H(h, e[0]))], b = index[static_cast<size_t>(mesh.H(h, e[1]))];
      double w = 1.0;
      if (target.box(h)) {
        const double l = along[static_cast<size_t>(h)][edge_axis(e[0], e[1])];
        if (l > 0) w = std::pow(length[static_cast<size_t>(h)] / l, 2);
      }
      if (a >= 0) triplets.emplace_back(a, a, w);
      if (b >= 0) triplets.emplace_back(b, b, w);
      if (a >= 0 && b >= 0) {
        triplets.emplace_back(a, b, -w);
        triplets.emplace_back(b, a, -w);
      }
    }
  Eigen::SparseMatrix<double> L(free_count, free_count);
  L.setFromTriplets(triplets.begin(), triplets.end());
  const CholeskySolver solver(L);
  Eigen::MatrixX4i tets(8 * nh, 4);
  std::vector<Eigen::Matrix3d> reference(static_cast<size_t>(8 * nh));
  for (Eigen::Index h = 0; h < nh; ++h)
    for (int c = 0; c < 8; ++c) {
      for (int k = 0; k < 4; ++k) tets(8 * h + c, k) = mesh.H(h, kHexCornerFrames[c][k]);
      Eigen::Matrix3d R = length[static_cast<size_t>(h)] * Eigen::Matrix3d::Identity();
      if (target.box(h))
        for (int k = 0; k < 3; ++k) R(k, k) = along[static_cast<size_t>(h)][edge_axis(kHexCornerFrames[c][0], kHexCornerFrames[c][k + 1])];
      reference[static_cast<size_t>(8 * h + c)] = R;
    }
  const Preconditioner precondition = [&](Eigen::VectorXd& g) { solver.precondition_interleaved(g); };
  const UntangleResult r = untangle(tets, reference, mesh.V, fixed, opt, precondition, moves);
  mesh.V = r.image;
  out.inverted_before = r.inverted_before;
  out.inverted_after = r.inverted_after;
  out.iterations = r.iterations;
  return out;
}

}  // namespace

void check_roles(const char* what, const std::vector<VertexRole>& roles, const HexMesh& mesh) {
  if (roles.size() != static_cast<size_t>(mesh.V.rows()))
    throw InvalidInput(std::string(what) + ": " + std::to_string(roles.size()) + " roles for " +
                       std::to_string(mesh.V.rows()) + " vertices");
}

HexUntangling untangle_hexes(HexMesh& mesh, const std::vector<VertexRole>& roles, const UntangleOptions& opt,
                             const HexTargets& target) {
  check_roles("untangle_hexes", roles, mesh);
  std::vector<char> fixed(roles.size(), 1);
  for (size_t v = 0; v < roles.size(); ++v) fixed[v] = roles[v] != VertexRole::Free;
  return untangle_corners(mesh, fixed, opt, nullptr, target);
}

int put_back_harmed(HexMesh& mesh, const std::vector<VertexRole>& roles, const Eigen::MatrixX3d& origin,
                    const Eigen::VectorXd& before, const PutBackOptions& opt) {
  check_roles("put_back_harmed", roles, mesh);
  if (origin.rows() != mesh.V.rows() || before.size() != mesh.H.rows())
    throw InvalidInput("put_back_harmed: " + std::to_string(origin.rows()) + " positions and " +
                       std::to_string(before.size()) + " scaled Jacobians for " + std::to_string(mesh.V.rows()) +
                       " vertices and " + std::to_string(mesh.H.rows()) + " hexes");
  int put_back = 0;
  std::vector<VertexRole> held = roles;
  for (int pass = 0; pass < opt.passes; ++pass) {
    int reverted = 0;
    for (Eigen::Index h = 0; h < mesh.H.rows(); ++h)
      if (is_harmed(mesh, h, before, opt.floor))
        for (int k = 0; k < 8; ++k) {
          const int v = mesh.H(h, k);
          if (mesh.V.row(v) != origin.row(v)) {
            mesh.V.row(v) = origin.row(v), ++reverted;
            held[v] = VertexRole::Fixed;
          }
        }
    if (reverted == 0) break;
    put_back += reverted;
    untangle_hexes(mesh, held, opt.follow, opt.target);
  }
  // Then the hexes still harmed go back whole, and so do those that this harms in turn: at worst
  // everything is back where it was, where no hex is harmed.
  const auto hexes = vertex_hexes(mesh);
  std::vector<int> check(mesh.H.rows());
  for (Eigen::Index h = 0; h < mesh.H.rows(); ++h) check[h] = static_cast<int>(h);
  while (!check.empty()) {
    std::set<int> next;
    for (int h : check)
      if (is_harmed(mesh, h, before, opt.floor))
        for (int k = 0; k < 8; ++k) {
          const int v = mesh.H(h, k);
          if (mesh.V.row(v) == origin.row(v)) continue;
          mesh.V.row(v) = origin.row(v);
          ++put_back;
          next.insert(hexes[v].begin(), hexes[v].end());
        }
    check.assign(next.begin(), next.end());
  }
  return put_back;
}

HexUntangling slide_hexes(HexMesh& mesh, const std::vector<VertexRole>& roles, const TriMesh& surface,
                          const SlidingOptions& opt) {
  check_roles("slide_hexes", roles, mesh);
  HexUntangling out;
  const Eigen::MatrixX4i B = hex_boundary(mesh.H);
  std::vector<std::vector<int>> fixed_neighbours(mesh.V.rows());
  for (Eigen::Index q = 0; q < B.rows(); ++q)
    for (int k = 0; k < 4; ++k) {
      const int v = B(q, k), w = B(q, (k + 1) % 4);
      if (roles[v] != VertexRole::Fixed || roles[w] != VertexRole::Fixed) continue;
      for (auto [a, b] : {std::pair{v, w}, std::pair{w, v}})
        if (std::find(fixed_neighbours[a].begin(), fixed_neighbours[a].end(), b) == fixed_neighbours[a].end())
          fixed_neighbours[a].push_back(b);
    }
  const BoundaryProjector projector(surface, mesh);
  auto surface_normal = [&](Eigen::Index v) { return projector.normal_at(mesh.V.row(v).transpose()); };
  const Eigen::MatrixX3d origin = mesh.V;
  std::vector<double> leash(mesh.V.rows(), 0.0);
  {
    std::vector<int> count(mesh.V.rows(), 0);
    for (Eigen::Index q = 0; q < B.rows(); ++q)
      for (int k = 0; k < 4; ++k) {
        leash[B(q, k)] += (mesh.V.row(B(q, k)) - mesh.V.row(B(q, (k + 1) % 4))).norm();
        leash[B(q, (k + 1) % 4)] += (mesh.V.row(B(q, k)) - mesh.V.row(B(q, (k + 1) % 4))).norm();
        count[B(q, k)] += 2;
      }
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
      if (count[v] > 0) leash[v] *= opt.leash / count[v];
    // Where the surface bends sharply between neighbouring boundary vertices (tips, ridges) a
    // vertex that slides uncovers the surface it leaves: it stays.
    std::vector<Eigen::Vector3d> normal(mesh.V.rows(), Eigen::Vector3d::Zero());
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
      if (count[v] > 0) normal[v] = surface_normal(v);
    const double cos_bend = std::cos(opt.max_bend_degrees * 3.14159265358979323846 / 180);
    for (Eigen::Index q = 0; q < B.rows(); ++q)
      for (int k = 0; k < 4; ++k) {
        const int v = B(q, k), w = B(q, (k + 1) % 4);
        if (normal[v].dot(normal[w]) < cos_bend) leash[v] = leash[w] = 0;
      }
  }
  for (int round = 0; round < opt.rounds; ++round) {
    std::vector<char> fixed(roles.size(), 0);
    std::vector<Eigen::Matrix3d> moves(roles.size(), Eigen::Matrix3d::Identity());
    std::vector<int> sliding;
    for (size_t v = 0; v < roles.size(); ++v) {
      if (roles[v] != VertexRole::Free && leash[v] == 0) {
        fixed[v] = 1;
      } else if (roles[v] == VertexRole::OnSurface) {
        const Eigen::Vector3d n = surface_normal(static_cast<Eigen::Index>(v));
        moves[v] -= n * n.transpose();
        sliding.push_back(static_cast<int>(v));
      } else if (roles[v] == VertexRole::Fixed && fixed_neighbours[v].size() == 2) {
        // On a polycube edge: along the line of its two neighbours on the edge.
        const Eigen::Vector3d t = (mesh.V.row(fixed_neighbours[v][1]) - mesh.V.row(fixed_neighbours[v][0])).transpose();
        moves[v] = t.normalized() * t.normalized().transpose();
        sliding.push_back(static_cast<int>(v));
      } else if (roles[v] == VertexRole::Fixed) {
        fixed[v] = 1;
      }
    }
    const Eigen::MatrixX3d from = mesh.V;
    UntangleOptions slide = opt.untangle;
    slide.max_outer = 1;
    slide.max_inner = opt.iterations;
    const HexUntangling u = untangle_corners(mesh, fixed, slide, &moves, opt.target);
    if (round == 0) out.inverted_before = u.inverted_before;
    out.iterations += u.iterations;
    for (int v : sliding) {
      const Eigen::RowVector3d d = mesh.V.row(v) - origin.row(v);
      if (d.norm() > leash[v]) mesh.V.row(v) = origin.row(v) + (leash[v] / d.norm()) * d;
    }
    projector.project_back(mesh, sliding, from);
  }
  // The interior follows the boundary: a short untangle, started close to its end.
  UntangleOptions follow = opt.untangle;
  follow.max_outer = std::min(follow.max_outer, 2);
  follow.max_stalled_outer = 1;
  untangle_hexes(mesh, roles, follow, opt.target);
  // Putting the sliding vertices back on a curved surface can fold a thin padding hex the slide
  // had shaped: the vertices of hexes that end worse than they were and worse than opt.floor
  // (harmed) go back where they were and stay there while the others follow.
  // (A tolerance of 0.02 on "worse" raised the mean of goathead 0.780 -> 0.786, horse 0.759 ->
  // 0.761, and lowered spot's minimum 0.130 -> 0.122: not taken.)
  const Eigen::VectorXd before = scaled_jacobians(HexMesh{origin, mesh.H});
  out.reverted += put_back_harmed(mesh, roles, origin, before, {opt.floor, opt.revert_passes, follow, opt.target});
  // A slide that lowers the mean scaled Jacobian (it shapes the corner tets, not the scaled
  // Jacobian itself: on horse the mean went from 0.756 to 0.744) is undone.
  if (scaled_jacobians(mesh).mean() < before.mean()) {
    mesh.V = origin;
    out.undone = true;
  }
  out.inverted_after = inverted_corners(mesh);
  return out;
}

namespace {

// The surface's distances to the hex boundary, for ReleaseOptions::cover.
struct Coverage {
  const TriMesh& surface;
  Eigen::MatrixX4i boundary;
  Eigen::VectorXd distance;
  double tolerance;  // ReleaseOptions::cover times the mean boundary edge length
};

// One release of the region around hex `seed`; true when it lowered the inverted count (sj updated)
// and, with `coverage`, uncovered no surface.
bool release_region(HexMesh& mesh, const std::vector<VertexRole>& roles, const BoundaryProjector& surface, const ReleaseOptions& opt,
                    const std::vector<std::vector<int>>& hexes, int seed, Eigen::VectorXd& sj, int& freed_count,
                    Coverage* coverage) {
  // The region: rings of hexes sharing a vertex, grown from the seed.
  std::vector<int> region{seed}, front{seed};
  std::vector<char> in_region(mesh.H.rows(), 0);
  in_region[seed] = 1;
  for (int ring = 0; ring < opt.rings; ++ring) {
    std::vector<int> next;
    for (int h : front)
      for (int k = 0; k < 8; ++k)
        for (int g : hexes[mesh.H(h, k)])
          if (!in_region[g]) in_region[g] = 1, next.push_back(g);
    region.insert(region.end(), next.begin(), next.end());
    front = std::move(next);
  }
  // The region as its own mesh; a vertex with a hex outside the region stays.
  std::vector<int> local(mesh.V.rows(), -1), global;
  HexMesh part;
  part.H.resize(static_cast<Eigen::Index>(region.size()), 8);
  for (size_t i = 0; i < region.size(); ++i)
    for (int k = 0; k < 8; ++k) {
      const int v = mesh.H(region[i], k);
      if (local[v] < 0) local[v] = static_cast<int>(global.size()), global.push_back(v);
      part.H(static_cast<Eigen::Index>(i), k) = local[v];
    }
  HexTargets targets = opt.target;
  if (!opt.target.cube.empty()) {
    targets.cube.resize(region.size());
    for (size_t i = 0; i < region.size(); ++i) targets.cube[i] = opt.target.cube[static_cast<size_t>(region[i])];
  }
  auto load = [&](const HexMesh& from) {
    part.V.resize(static_cast<Eigen::Index>(global.size()), 3);
    for (size_t i = 0; i < global.size(); ++i) part.V.row(static_cast<Eigen::Index>(i)) = from.V.row(global[i]);
  };
  auto store = [&](HexMesh& to) {
    for (size_t i = 0; i < global.size(); ++i) to.V.row(global[i]) = part.V.row(static_cast<Eigen::Index>(i));
  };
  std::vector<VertexRole> first(global.size(), VertexRole::Fixed), second(global.size(), VertexRole::Fixed);
  std::vector<int> freed;
  for (size_t i = 0; i < global.size(); ++i) {
    const int v = global[i];
    const bool inside = std::all_of(hexes[v].begin(), hexes[v].end(), [&](int h) { return in_region[h] != 0; });
    if (!inside) continue;
    const bool of_inverted = std::any_of(hexes[v].begin(), hexes[v].end(), [&](int h) { return sj[h] <= 0; });
    if (roles[v] == VertexRole::Free) {
      first[i] = second[i] = VertexRole::Free;
    } else if (of_inverted) {
      first[i] = VertexRole::Free;
      freed.push_back(v);
    }
  }
  if (freed.empty()) return false;
  load(mesh);
  {
    // The freed vertices slide in the tangent planes of the surface where they are: they untangle
    // the region staying close to the surface, so putting them back on it changes little. Freed
    // in 3D instead, at 10,000 cells, fandisk kept 20 inverted hexes (now 4), bunny 22 (10), horse
    // 10 (8).
    std::vector<char> fixed(global.size(), 1);
    std::vector<Eigen::Matrix3d> moves(global.size(), Eigen::Matrix3d::Identity());
    for (size_t i = 0; i < global.size(); ++i) {
      if (first[i] != VertexRole::Free) continue;
      fixed[i] = 0;
      if (roles[global[i]] != VertexRole::Free) {
        const Eigen::Vector3d n = surface.normal_at(part.V.row(static_cast<Eigen::Index>(i)).transpose());
        moves[i] -= n * n.transpose();
      }
    }
    untangle_corners(part, fixed, opt.untangle, &moves, targets);
  }
  HexMesh trial = mesh;
  store(trial);
  surface.project_back(trial, freed, mesh.V);  // not across a thin part
  // A freed vertex that slid farther than its edges are long uncovers the surface it left (horse at
  // 10,000 cells: Hausdorff 0.090 of the diagonal with this bound at 1 and 1.5 edge lengths, 0.168
  // at 2 and without it). Too tight, it keeps hexes inverted (goathead 3 at 1, 1 at 2; the sphere
  // of the tests 4 at 1, 0 at 1.5).
  for (int v : freed)
    if ((trial.V.row(v) - mesh.V.row(v)).norm() > opt.max_slide * mean_edge_at(mesh, hexes[v], v)) return false;
  load(trial);
  untangle_hexes(part, second, opt.untangle, targets);  // the interior follows the freed vertices' new positions
  store(trial);
  int change = 0;
  Eigen::VectorXd region_sj(static_cast<Eigen::Index>(region.size()));
  for (size_t i = 0; i < region.size(); ++i) {
    region_sj[static_cast<Eigen::Index>(i)] = hex_sj(trial, region[i]);
    change += (region_sj[static_cast<Eigen::Index>(i)] <= 0) - (sj[region[i]] <= 0);
  }
  if (change >= 0) return false;
  if (coverage && !keeps_surface_covered(coverage->boundary, mesh.V, trial.V, freed, coverage->surface,
                                         coverage->tolerance, coverage->distance))
    return false;
  mesh.V = std::move(trial.V);
  for (size_t i = 0; i < region.size(); ++i) sj[region[i]] = region_sj[static_cast<Eigen::Index>(i)];
  freed_count += static_cast<int>(freed.size());
  return true;
}

}  // namespace

Release release_inverted(HexMesh& mesh, const std::vector<VertexRole>& roles, const TriMesh& surface,
                         const ReleaseOptions& opt) {
  check_roles("release_inverted", roles, mesh);
  Release out;
  Eigen::VectorXd sj = scaled_jacobians(mesh);
  out.inverted_before = static_cast<int>((sj.array() <= 0).count());
  if (out.inverted_before == 0) return out;
  const auto hexes = vertex_hexes(mesh);
  const BoundaryProjector projector(surface, mesh);
  std::optional<Coverage> coverage;
  if (opt.cover >= 0) {
    const Eigen::MatrixX4i boundary = hex_boundary(mesh.H);
    coverage.emplace(Coverage{surface, boundary, distances_to_surface(surface.V, quad_triangles(mesh.V, boundary)),
                              opt.cover * mean_quad_edge(mesh.V, boundary)});
  }
  for (Eigen::Index h = 0; h < mesh.H.rows(); ++h)
    if (sj[h] <= 0)
      out.kept = release_region(mesh, roles, projector, opt, hexes, static_cast<int>(h), sj, out.freed,
                                coverage ? &*coverage : nullptr) || out.kept;
  out.inverted_after = static_cast<int>((sj.array() <= 0).count());
  return out;
}

WorstHexRaise raise_worst_hexes(HexMesh& mesh, const std::vector<VertexRole>& roles, const WorstHexOptions& opt,
                                const TriMesh* surface, const SurfaceProjector* projector) {
  check_roles("raise_worst_hexes", roles, mesh);
  WorstHexRaise out;
  Eigen::VectorXd sj = scaled_jacobians(mesh);
  if (sj.size() == 0) return out;
  out.min_before = out.min_after = sj.minCoeff();
  out.below_before = out.below_after = static_cast<int>((sj.array() < opt.below).count());
  out.inverted_before = out.inverted_after = static_cast<int>((sj.array() <= 0).count());
  if (out.below_before == 0) return out;
  // With a surface, OnSurface vertices move too, on it, under the coverage guard, and so do the
  // Fixed ones with opt.move_fixed.
  std::optional<SurfaceProjector> own;
  if (surface && !projector) projector = &own.emplace(*surface);
  Eigen::MatrixX4i boundary;
  Eigen::VectorXd distance;
  double within = 0;
  if (surface) {
    boundary = hex_boundary(mesh.H);
    const double tolerance = opt.cover_within * bounding_box_diagonal(surface->V);
    distance = surface_fidelity(mesh, *surface, tolerance).surface_distance;
    within = std::min(distance.maxCoeff(), tolerance);
  }
  const Eigen::MatrixX3d origin = mesh.V;
  Eigen::MatrixX3d shadow = surface ? mesh.V : Eigen::MatrixX3d();  // mesh.V but for the step tried
  const auto hexes = vertex_hexes(mesh);
  // Unfolding: the hexes within opt.unfold_rings of the inverted ones.
  std::vector<char> near;
  if (opt.unfold) {
    std::vector<char> inverted(static_cast<size_t>(sj.size()), 0);
    for (Eigen::Index h = 0; h < sj.size(); ++h) inverted[static_cast<size_t>(h)] = sj[h] <= 0;
    near = hexes_near(mesh, inverted, opt.unfold_rings);
  }
  std::vector<Eigen::RowVector3d> directions;
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {1.0, -1.0}) {
      Eigen::RowVector3d d = Eigen::RowVector3d::Zero();
      d[axis] = sign;
      directions.push_back(d);
    }
  for (int corner = 0; corner < 8; ++corner)
    directions.push_back(Eigen::RowVector3d(corner & 1 ? -1 : 1, corner & 2 ? -1 : 1, corner & 4 ? -1 : 1) / std::sqrt(3.0));
  std::vector<double> trial;
  // The Fixed vertices join in a second round of sweeps, from where the others ended: the first
  // round is the pass without them, which the second can only improve on (moving them from the
  // start changed the greedy order: kitten at 10,000 cells 0.172 -> 0.153).
  const int rounds = surface && opt.move_fixed ? 2 : 1;
  for (int round = 0; round < rounds; ++round) {
    for (int sweep = 0; sweep < opt.sweeps; ++sweep) {
      // The vertices that may move of the hexes below opt.below, the vertex of the worst hex first.
      std::vector<std::pair<double, int>> queue;
      std::vector<char> queued(mesh.V.rows(), 0);
      for (Eigen::Index h = 0; h < sj.size(); ++h)
        if (sj[h] < opt.below && (near.empty() || near[static_cast<size_t>(h)]))
          for (int k = 0; k < 8; ++k) {
            const int v = mesh.H(h, k);
            if ((roles[v] == VertexRole::Free || (surface && roles[v] == VertexRole::OnSurface) ||
                 (round == 1 && roles[v] == VertexRole::Fixed)) &&
                !queued[v])
              queued[v] = 1, queue.emplace_back(sj[h], v);
          }
      std::sort(queue.begin(), queue.end());
      int moved = 0;
      for (const auto& entry : queue) {
        const int v = entry.second;
        const std::vector<int>& star = hexes[v];
        double worst = 1;
        for (int h : star) worst = std::min(worst, sj[h]);
        if (worst >= opt.below) continue;  // raised by a neighbour's move in this sweep
        const Eigen::RowVector3d start = mesh.V.row(v);
        const double spacing = mean_edge_at(mesh, star, v);
        double best = worst, sum = 0;
        for (int h : star) sum += sj[h];
        const bool unfold = opt.unfold && worst <= 0;
        Eigen::RowVector3d best_position = start;
        trial.resize(star.size());
        for (double step = 0.25; step >= 1.0 / 32 && best == worst; step *= 0.5)
          for (const auto& d : directions) {
            mesh.V.row(v) = start + step * spacing * d;
            if (roles[v] != VertexRole::Free) {
              const Eigen::RowVector3d p = mesh.V.row(v);
              const Eigen::RowVector3d on = projector->closest(p.transpose()).transpose();
              // Not across a thin part, and at most half an edge from where the pass found it.
              if ((on - p).norm() > step * spacing || (on - origin.row(v)).norm() > 0.5 * spacing) continue;
              mesh.V.row(v) = on;
            }
            double q = 1, trial_sum = 0;
            bool allowed = true;
            for (size_t i = 0; i < star.size() && allowed; ++i) {
              trial[i] = hex_sj(mesh, star[i]);
              q = std::min(q, trial[i]);
              trial_sum += trial[i];
              // A hex at or above the bar stays there; one below it may fall while the worst rises.
              // Unfolding, no hex inverts that was not.
              allowed = unfold ? trial[i] > 0 || sj[star[i]] <= 0
                               : trial[i] >= sj[star[i]] || sj[star[i]] < opt.below || trial[i] >= opt.below;
            }
            if (!unfold && trial_sum < sum) allowed = false;  // the mean never falls
            if (allowed && q > best + 1e-12) best = q, best_position = mesh.V.row(v);
          }
        mesh.V.row(v) = start;
        if (best > worst && roles[v] != VertexRole::Free) {
          shadow.row(v) = best_position;
          if (!keeps_surface_covered(boundary, mesh.V, shadow, {v}, *surface, 0, distance, within)) best_position = start, best = worst;
        }
        mesh.V.row(v) = best_position;
        if (surface) shadow.row(v) = best_position;
        if (best > worst) {
          ++moved;
          for (int h : star) sj[h] = hex_sj(mesh, h);
        }
      }
      out.moves += moved;
      if (moved == 0) break;
    }
  }
  out.min_after = sj.minCoeff();
  out.below_after = static_cast<int>((sj.array() < opt.below).count());
  out.inverted_after = static_cast<int>((sj.array() <= 0).count());
  return out;
}

int smooth(HexMesh& mesh, const std::vector<VertexRole>& roles, const SurfaceProjector* surface,
           const SmoothingOptions& opt) {
  const auto hexes = vertex_hexes(mesh);
  std::vector<std::set<int>> neighbours(mesh.V.rows());
  for (Eigen::Index h = 0; h < mesh.H.rows(); ++h)
    for (const auto& e : kHexEdges) {
      const int a = mesh.H(h, e[0]), b = mesh.H(h, e[1]);
      // A surface vertex is smoothed among its surface neighbours only.
      if (roles[a] != VertexRole::OnSurface || roles[b] != VertexRole::Free) neighbours[a].insert(b);
      if (roles[b] != VertexRole::OnSurface || roles[a] != VertexRole::Free) neighbours[b].insert(a);
    }
  // Surface vertices stay within half their initial neighbour distance of where they started:
  // sliding further along a curved surface pulls the boundary off tips and thin parts.
  const Eigen::MatrixX3d origin = mesh.V;
  std::vector<double> leash(mesh.V.rows(), 0.0);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    for (int w : neighbours[v]) leash[v] += (mesh.V.row(w) - mesh.V.row(v)).norm();
    if (!neighbours[v].empty()) leash[v] *= 0.5 / static_cast<double>(neighbours[v].size());
  }
  int accepted = 0;
  for (int sweep = 0; sweep < opt.sweeps; ++sweep) {
    int moved = 0;
    for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
      if (roles[v] == VertexRole::Fixed || neighbours[v].empty()) continue;
      if (roles[v] == VertexRole::OnSurface && !surface) continue;
      Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
      for (int w : neighbours[v]) centroid += mesh.V.row(w);
      centroid /= static_cast<double>(neighbours[v].size());
      const Eigen::RowVector3d start = mesh.V.row(v);
      const VertexQuality before = vertex_quality(mesh, hexes[v]);
      // Surface vertices of good hexes stay: smoothing them towards their neighbours on a curved
      // surface pulls the boundary off the tips and ridges (goathead: Hausdorff 0.09 -> 0.22).
      if (roles[v] == VertexRole::OnSurface && before.worst >= opt.surface_below) continue;
      double spacing = 0;
      for (int w : neighbours[v]) spacing += (mesh.V.row(w) - start).norm();
      spacing /= static_cast<double>(neighbours[v].size());
      // Where v goes for a tentative position p; false when the surface point closest to p is
      // farther from p than the neighbours are from v (across a thin part, not along the surface).
      auto place = [&](const Eigen::RowVector3d& p) {
        if (roles[v] != VertexRole::OnSurface) {
          mesh.V.row(v) = p;
          return true;
        }
        const Eigen::RowVector3d q = surface->closest(p.transpose()).transpose();
        if ((q - p).norm() > spacing || (q - origin.row(v)).norm() > leash[v]) return false;
        mesh.V.row(v) = q;
        return true;
      };
      // Full step, then shorter ones: keep the first that does not lower the worst hex.
      bool done = false;
      for (double s : {1.0, 0.5, 0.25}) {
        if (place(start + s * (centroid - start)) && vertex_quality(mesh, hexes[v]).better_than(before)) {
          ++moved;
          done = true;
          break;
        }
        mesh.V.row(v) = start;
      }
      // Surface vertices do not search: a step along an axis projected back can land across a
      // thin part (goathead: Hausdorff 0.09 -> 0.18).
      if (done || before.worst >= opt.pattern_below || roles[v] == VertexRole::OnSurface) continue;
      // A bad hex that the centroid does not help: pattern search along the axes, steps of half,
      // a quarter and an eighth of the mean neighbour distance, keeping the best move that raises
      // the worst hex.
      VertexQuality best = before;
      Eigen::RowVector3d best_position = start;
      for (double s : {0.5, 0.25, 0.125}) {
        for (int axis = 0; axis < 6; ++axis) {
          Eigen::RowVector3d p = start;
          p(axis / 2) += (axis % 2 ? -s : s) * spacing;
          if (!place(p)) continue;
          const VertexQuality q = vertex_quality(mesh, hexes[v]);
          if (q.better_than(best)) {
            best = q;
            best_position = mesh.V.row(v);
          }
        }
        if (best.better_than(before)) break;
      }
      mesh.V.row(v) = best_position;
      if (best.better_than(before)) ++moved;
    }
    accepted += moved;
    if (moved == 0) break;
  }
  return accepted;
}

}  // namespace polyhex
