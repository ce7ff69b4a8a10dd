#include "example_solids.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "surface/level_set.h"

namespace polyhex {
namespace {

using Vec = Eigen::Vector3d;
using Box = Eigen::AlignedBox3d;

// Exact signed distances of the primitives.
DistanceFunction rounded_box(Vec centre, Vec half, double radius) {
  return [=](const Vec& p) {
    const Vec q = (p - centre).cwiseAbs() - (half - Vec::Constant(radius));
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - radius;
  };
}
DistanceFunction cylinder_z(Vec centre, double radius) {
  return [=](const Vec& p) { return (p - centre).head<2>().norm() - radius; };
}
DistanceFunction torus_z(double R, double r) {
  return [=](const Vec& p) { return std::hypot(p.head<2>().norm() - R, p.z()) - r; };
}
DistanceFunction sphere(double r) {
  return [=](const Vec& p) { return p.norm() - r; };
}

struct Recipe {
  ExampleInfo info;
  Box box;  // bounds of the solid
  TriMesh (*build)(const Box& box, double voxel);
};

LevelSet sample(const DistanceFunction& f, const Box& box, double voxel) {
  return LevelSet::from_function(f, box, voxel);
}

TriMesh bracket(const Box& box, double h) {
  // An L-shaped angle bracket: base plate with two bolt holes, an upright flange, a gusset.
  LevelSet solid = sample(rounded_box({0, 0, 0.15}, {2.0, 1.0, 0.15}, 0.06), box, h);
  solid.unite(sample(rounded_box({-1.85, 0, 0.9}, {0.15, 1.0, 0.9}, 0.06), box, h));
  solid.subtract(sample(cylinder_z({0.2, -0.45, 0}, 0.28), box, h));
  solid.subtract(sample(cylinder_z({1.2, 0.45, 0}, 0.28), box, h));
  return solid.mesh();
}

TriMesh lblock(const Box& box, double h) {
  LevelSet solid = sample(rounded_box({0, -0.5, 0}, {1.5, 0.5, 0.5}, 0.15), box, h);
  solid.unite(sample(rounded_box({-1.0, 0.5, 0}, {0.5, 1.5, 0.5}, 0.15), box, h));
  return solid.mesh();
}

TriMesh torus(const Box& box, double h) { return sample(torus_z(1.0, 0.4), box, h).mesh(); }

TriMesh ball(const Box& box, double h) { return sample(sphere(1.0), box, h).mesh(); }

const std::vector<Recipe>& recipes() {
  static const std::vector<Recipe> r = {
      {{"bracket", "angle bracket: base plate with two bolt holes and an upright flange", 2},
       Box(Vec(-2.0, -1.0, 0.0), Vec(2.0, 1.0, 1.8)), bracket},
      {{"lblock", "rounded L-shaped block", 0}, Box(Vec(-1.5, -1.0, -0.5), Vec(1.5, 2.0, 0.5)), lblock},
      {{"torus", "torus, radii 1 and 0.4", 1}, Box(Vec(-1.4, -1.4, -0.4), Vec(1.4, 1.4, 0.4)), torus},
      {{"sphere", "unit sphere", 0}, Box(Vec(-1, -1, -1), Vec(1, 1, 1)), ball},
  };
  return r;
}

}  // namespace

std::vector<ExampleInfo> example_solids() {
  std::vector<ExampleInfo> out;
  for (const auto& r : recipes()) out.push_back(r.info);
  return out;
}

TriMesh make_example(const std::string& name, const ExampleOptions& opt) {
  if (opt.resolution < 16 || opt.resolution > 1024)
    throw InvalidInput("example: resolution must be between 16 and 1024, got " + std::to_string(opt.resolution));
  for (const auto& r : recipes())
    if (r.info.name == name) {
      const double voxel = r.box.sizes().maxCoeff() / opt.resolution;
      Box padded = r.box;
      padded.extend(r.box.min() - Vec::Constant(4 * voxel)).extend(r.box.max() + Vec::Constant(4 * voxel));
      return r.build(padded, voxel);
    }
  std::string known;
  for (const auto& r : recipes()) known += (known.empty() ? "" : ", ") + r.info.name;
  throw InvalidInput("unknown example '" + name + "' (known: " + known + ")");
}

}  // namespace polyhex
