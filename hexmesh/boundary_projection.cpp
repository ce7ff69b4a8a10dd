#include "boundary_projection.h"

#include <algorithm>
#include <string>

#include "core/error.h"
#include "core/parallel.h"
#include "core/exact_geometry.h"
#include "hexmesh/hex_extraction.h"

namespace polyhex {
namespace {

// Closest points on the surface near a given one: a breadth-first walk over the triangles.
class LocalSurface {
 public:
  explicit LocalSurface(const TriMesh& s)
      : s_(s), offset_(s.V.rows() + 1, 0), normal_(s.F.rows(), 3), centre_(s.F.rows(), 3), radius_(s.F.rows()) {
    for (Eigen::Index i = 0; i < s.F.size(); ++i) ++offset_[s.F.data()[i] + 1];
    for (size_t v = 1; v < offset_.size(); ++v) offset_[v] += offset_[v - 1];
    faces_.resize(s.F.size());
    std::vector<int> fill(offset_.begin(), offset_.end() - 1);
    for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
      for (int k = 0; k < 3; ++k) faces_[fill[s.F(f, k)]++] = static_cast<int>(f);
      const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a);
      normal_.row(f) = n.norm() > 0 ? Eigen::RowVector3d(n.normalized().transpose()) : Eigen::RowVector3d::Zero();
      const Eigen::Vector3d m = (a + b + c) / 3;
      centre_.row(f) = m.transpose();
      radius_[f] = std::max({(a - m).norm(), (b - m).norm(), (c - m).norm()});
    }
    // Grown far beyond the rounding of the distances, so that the spheres never decide wrongly.
    const double slack = s.V.rows() > 0 ? 1e-9 * (s.V.colwise().maxCoeff() - s.V.colwise().minCoeff()).norm() : 0;
    for (double& r : radius_) r += slack;
  }

  Eigen::Vector3d normal(int f) const { return normal_.row(f).transpose(); }

  Eigen::Vector3d closest_on(int f, const Eigen::Vector3d& p) const {
    const Eigen::Vector3d a = s_.V.row(s_.F(f, 0)), b = s_.V.row(s_.F(f, 1)), c = s_.V.row(s_.F(f, 2));
    const Eigen::Vector3d w = closest_barycentric(p, a, b, c);
    return w[0] * a + w[1] * b + w[2] * c;
  }

  /// What one walk marks and queues: one per thread.
  struct Walk {
    explicit Walk(const LocalSurface& s)
        : stamp(static_cast<size_t>(s.s_.F.rows()), 0), vertex_stamp(static_cast<size_t>(s.s_.V.rows()), 0) {}
    std::vector<int> stamp, vertex_stamp, queue;
    int tick = 0;
  };

  /// The closest point to p (and its triangle) among the triangles whose normal has a positive
  /// dot product with `side`, reached from f0 through triangles within `reach` of x0.
  std::pair<Eigen::Vector3d, int> project(const Eigen::Vector3d& p, int f0, const Eigen::Vector3d& x0, double reach,
                                          const Eigen::Vector3d& side, Walk& walk) const {
    const int tick = ++walk.tick;
    std::vector<int>& queue = walk.queue;
    std::vector<int>& stamp = walk.stamp;
    queue.assign(1, f0);
    stamp[f0] = tick;
    Eigen::Vector3d best = closest_on(f0, p);
    int best_face = f0;
    double best_distance = (best - p).squaredNorm();
    // The closest points are computed only where a triangle's bounding sphere (centroid, farthest
    // vertex) cannot decide: the same result, a fraction of the work.
    for (size_t head = 0; head < queue.size() && static_cast<int>(head) < kMaxVisited; ++head) {
      const int f = queue[head];
      if (f != f0 && normal(f).dot(side) > 0) {
        const double below = std::max(0.0, (centre_.row(f).transpose() - p).norm() - radius_[f]);
        if (below * below < best_distance) {
          const Eigen::Vector3d q = closest_on(f, p);
          const double d = (q - p).squaredNorm();
          if (d < best_distance) best = q, best_face = f, best_distance = d;
        }
      }
      const double centre_distance = (centre_.row(f).transpose() - x0).norm();
      if (centre_distance - radius_[f] > reach) continue;
      if (centre_distance + radius_[f] > reach && (closest_on(f, x0) - x0).norm() > reach) continue;
      // The triangles around each vertex are queued at the first triangle within reach that has
      // it; at the next ones they are all queued already (so the queue is the one of scanning
      // them again, in the same order, without the scans).
      for (int k = 0; k < 3; ++k) {
        const int v = s_.F(f, k);
        if (walk.vertex_stamp[static_cast<size_t>(v)] == tick) continue;
        walk.vertex_stamp[static_cast<size_t>(v)] = tick;
        for (int i = offset_[v]; i < offset_[v + 1]; ++i)
          if (stamp[faces_[i]] != tick) {
            stamp[faces_[i]] = tick;
            queue.push_back(faces_[i]);
          }
      }
    }
    return {best, best_face};
  }

 private:
  static constexpr int kMaxVisited = 4000;
  const TriMesh& s_;
  std::vector<int> offset_, faces_;
  Eigen::MatrixX3d normal_, centre_;
  std::vector<double> radius_;
};

// Per vertex of the boundary quads of `mesh`: the quads and the edge neighbours.
struct BoundaryStar {
  Eigen::MatrixX4i B;
  std::vector<std::vector<int>> quads, neighbours;
  BoundaryStar(const HexArray& H, Eigen::Index vertices) : B(hex_boundary(H)), quads(vertices), neighbours(vertices) {
    for (Eigen::Index q = 0; q < B.rows(); ++q)
      for (int k = 0; k < 4; ++k) {
        const int v = B(q, k);
        quads[v].push_back(static_cast<int>(q));
        for (int w : {B(q, (k + 1) % 4), B(q, (k + 3) % 4)})
          if (std::find(neighbours[v].begin(), neighbours[v].end(), w) == neighbours[v].end()) neighbours[v].push_back(w);
      }
  }
  // Sum over the quads of v of twice their area along their outward normal.
  Eigen::Vector3d side(const Eigen::MatrixX3d& V, int v) const {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (int q : quads[v]) n += quad_normal(V, q);
    return n;
  }
  Eigen::Vector3d quad_normal(const Eigen::MatrixX3d& V, int q) const {
    const Eigen::Vector3d a = V.row(B(q, 0)), b = V.row(B(q, 1)), c = V.row(B(q, 2)), d = V.row(B(q, 3));
    return (c - a).cross(d - b);
  }
  double mean_edge(const Eigen::MatrixX3d& V, int v) const {
    double edge = 0;
    for (int w : neighbours[v]) edge += (V.row(w) - V.row(v)).norm();
    return edge / static_cast<double>(neighbours[v].size());
  }
};

}  // namespace

struct BoundaryProjector::Impl {
  Impl(const TriMesh& surface, const HexArray& H, Eigen::Index vertices)
      : local(surface), projector(surface), star(H, vertices), vertex_count(vertices) {}
  LocalSurface local;
  SurfaceProjector projector;
  BoundaryStar star;
  Eigen::Index vertex_count;
};

BoundaryProjector::BoundaryProjector(const TriMesh& surface, const HexMesh& mesh)
    : impl_(std::make_unique<Impl>(surface, mesh.H, mesh.V.rows())) {}

BoundaryProjector::~BoundaryProjector() = default;

void BoundaryProjector::project_back(HexMesh& mesh, const std::vector<int>& vertices, const Eigen::MatrixX3d& from,
                                     const Eigen::MatrixX3d* side) const {
  if (mesh.V.rows() != impl_->vertex_count || from.rows() != mesh.V.rows() || (side && side->rows() != mesh.V.rows()))
    throw InvalidInput("project_back: " + std::to_string(mesh.V.rows()) + " vertices and " +
                       std::to_string(from.rows()) + " positions for a projector built for " +
                       std::to_string(impl_->vertex_count));
  const BoundaryStar& star = impl_->star;
  for (int v : vertices)
    if (v < 0 || v >= mesh.V.rows() || star.quads[v].empty())
      throw InvalidInput("project_back: vertex " + std::to_string(v) + " is not on the boundary");
  // Each vertex on its own (it reads `from`, `side` and its own moved position only): in
  // parallel blocks, the same result as one after the other.
  const long n = static_cast<long>(vertices.size()), blocks = n >= 256 ? 8 : 1;
  std::vector<Eigen::Vector3d> landed(vertices.size());
  parallel_blocks(blocks, [&](long b) {
    LocalSurface::Walk walk(impl_->local);
    for (long i = n * b / blocks; i < n * (b + 1) / blocks; ++i) {
      const int v = vertices[static_cast<size_t>(i)];
      const Eigen::Vector3d x0 = from.row(v).transpose(), p = mesh.V.row(v).transpose();
      const int f0 = impl_->projector.closest_face(x0);
      const double reach = 2 * (p - x0).norm() + star.mean_edge(from, v);
      landed[static_cast<size_t>(i)] = impl_->local.project(p, f0, x0, reach, star.side(side ? *side : from, v), walk).first;
    }
  });
  for (size_t i = 0; i < vertices.size(); ++i) mesh.V.row(vertices[i]) = landed[i].transpose();
  // No vertex onto another of its quads: those go back where they were, until none is left.
  auto on_a_quad_vertex = [&](int v) {
    const double tiny = 1e-9 * star.mean_edge(from, v);
    for (int q : star.quads[v])
      for (int k = 0; k < 4; ++k)
        if (star.B(q, k) != v && (mesh.V.row(v) - mesh.V.row(star.B(q, k))).norm() <= tiny) return true;
    return false;
  };
  for (bool collapsed = true; collapsed;) {
    collapsed = false;
    for (int v : vertices)
      if (mesh.V.row(v) != from.row(v) && on_a_quad_vertex(v)) {
        mesh.V.row(v) = from.row(v);
        collapsed = true;
      }
  }
}

Eigen::Vector3d BoundaryProjector::normal_at(const Eigen::Vector3d& p) const {
  return impl_->local.normal(impl_->projector.closest_face(p));
}

}  // namespace polyhex
