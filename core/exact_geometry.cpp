#include "exact_geometry.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace polyhex {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Segment = K::Segment_3;
using Triangle = K::Triangle_3;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int>;

Point point(const Eigen::MatrixX3d& V, int i) { return Point(V(i, 0), V(i, 1), V(i, 2)); }

bool intersect(const TriMesh& m, int f, int g) {
  int shared = 0, fi[3] = {-1, -1, -1}, gi[3] = {-1, -1, -1};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (m.F(f, a) == m.F(g, b)) {
        fi[shared] = a;
        gi[shared] = b;
        ++shared;
      }
  const Point p[3] = {point(m.V, m.F(f, 0)), point(m.V, m.F(f, 1)), point(m.V, m.F(f, 2))};
  const Point q[3] = {point(m.V, m.F(g, 0)), point(m.V, m.F(g, 1)), point(m.V, m.F(g, 2))};
  if (shared == 0) return CGAL::do_intersect(Triangle(p[0], p[1], p[2]), Triangle(q[0], q[1], q[2]));
  if (shared == 1) {
    const Segment opposite_f(p[(fi[0] + 1) % 3], p[(fi[0] + 2) % 3]);
    const Segment opposite_g(q[(gi[0] + 1) % 3], q[(gi[0] + 2) % 3]);
    return CGAL::do_intersect(opposite_f, Triangle(q[0], q[1], q[2])) ||
           CGAL::do_intersect(opposite_g, Triangle(p[0], p[1], p[2]));
  }
  if (shared == 2) {
    const Point& s = p[3 - fi[0] - fi[1]];
    const Point& t = q[3 - gi[0] - gi[1]];
    const Point& a = p[fi[0]];
    const Point& b = p[fi[1]];
    return CGAL::coplanar(a, b, s, t) && CGAL::coplanar_orientation(a, b, s, t) == CGAL::POSITIVE;
  }
  return true;  // the same three vertices: a duplicate triangle
}

}  // namespace

bool collinear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return CGAL::collinear(Point(a.x(), a.y(), a.z()), Point(b.x(), b.y(), b.z()), Point(c.x(), c.y(), c.z()));
}

std::vector<std::pair<int, int>> self_intersecting_pairs(const TriMesh& mesh, const SelfIntersectionOptions& opt) {
  std::vector<Box> boxes;
  boxes.reserve(mesh.F.rows());
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Point a = point(mesh.V, mesh.F(f, 0)), b = point(mesh.V, mesh.F(f, 1)), c = point(mesh.V, mesh.F(f, 2));
    if (mesh.F(f, 0) == mesh.F(f, 1) || mesh.F(f, 1) == mesh.F(f, 2) || mesh.F(f, 0) == mesh.F(f, 2) ||
        CGAL::collinear(a, b, c))
      continue;
    boxes.emplace_back(a.bbox() + b.bbox() + c.bbox(), static_cast<int>(f));
  }
  std::vector<std::pair<int, int>> pairs;
  auto report = [&](const Box& x, const Box& y) {
    if (pairs.size() >= opt.max_pairs) return;
    const int f = std::min(x.info(), y.info()), g = std::max(x.info(), y.info());
    if (intersect(mesh, f, g)) pairs.emplace_back(f, g);
  };
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), report);
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

struct SurfaceProjector::Impl {
  using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
  std::vector<Triangle> triangles;
  Tree tree;
};

SurfaceProjector::SurfaceProjector(const TriMesh& surface) : impl_(std::make_unique<Impl>()) {
  impl_->triangles.reserve(surface.F.rows());
  for (Eigen::Index f = 0; f < surface.F.rows(); ++f)
    impl_->triangles.emplace_back(point(surface.V, surface.F(f, 0)), point(surface.V, surface.F(f, 1)),
                                  point(surface.V, surface.F(f, 2)));
  impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

SurfaceProjector::~SurfaceProjector() = default;

Eigen::Vector3d SurfaceProjector::closest(const Eigen::Vector3d& p) const {
  const Point c = impl_->tree.closest_point(Point(p.x(), p.y(), p.z()));
  return {c.x(), c.y(), c.z()};
}

int SurfaceProjector::closest_face(const Eigen::Vector3d& p) const {
  const auto hit = impl_->tree.closest_point_and_primitive(Point(p.x(), p.y(), p.z()));
  return static_cast<int>(hit.second - impl_->triangles.cbegin());
}

Eigen::VectorXd distances_to_surface(const Eigen::MatrixX3d& points, const TriMesh& surface) {
  const SurfaceProjector projector(surface);
  Eigen::VectorXd d(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d p = points.row(i).transpose();
    d[i] = (projector.closest(p) - p).norm();
  }
  return d;
}

}  // namespace polyhex
