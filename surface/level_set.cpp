#include "level_set.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Composite.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <cmath>
#include <mutex>

#include "core/error.h"

namespace polyhex {
namespace {

void initialize_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

}  // namespace

struct LevelSet::Impl {
  openvdb::FloatGrid::Ptr grid;
};

LevelSet::LevelSet(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LevelSet::LevelSet(LevelSet&&) noexcept = default;
LevelSet& LevelSet::operator=(LevelSet&&) noexcept = default;
LevelSet::~LevelSet() = default;

LevelSet LevelSet::copy() const {
  auto impl = std::make_unique<Impl>();
  impl->grid = impl_->grid->deepCopy();
  return LevelSet(std::move(impl));
}

LevelSet LevelSet::from_function(const DistanceFunction& sdf, const Eigen::AlignedBox3d& box, double voxel_size,
                                 double half_width) {
  if (!(voxel_size > 0) || box.isEmpty()) throw InvalidInput("level set: voxel size must be positive and the box non-empty");
  initialize_openvdb();
  const double band = half_width * voxel_size;
  auto grid = openvdb::FloatGrid::create(static_cast<float>(band));
  grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel_size));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  const Eigen::Vector3i lo = (box.min() / voxel_size).array().floor().cast<int>() - 2;
  const Eigen::Vector3i hi = (box.max() / voxel_size).array().ceil().cast<int>() + 2;
  auto acc = grid->getAccessor();
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const double d = sdf(Eigen::Vector3d(i, j, k) * voxel_size);
        if (std::abs(d) < band) acc.setValue(openvdb::Coord(i, j, k), static_cast<float>(d));
      }
  openvdb::tools::signedFloodFill(grid->tree());  // inside values and tiles from the band's sign
  grid->pruneGrid();
  auto impl = std::make_unique<Impl>();
  impl->grid = grid;
  return LevelSet(std::move(impl));
}

LevelSet LevelSet::from_surface(const TriMesh& surface, double voxel_size, double half_width) {
  if (!(voxel_size > 0)) throw InvalidInput("level set: voxel size must be positive");
  initialize_openvdb();
  auto transform = openvdb::math::Transform::createLinearTransform(voxel_size);
  std::vector<openvdb::Vec3s> points(surface.V.rows());  // world space: meshToLevelSet applies the transform
  for (Eigen::Index v = 0; v < surface.V.rows(); ++v)
    points[v] = openvdb::Vec3s(static_cast<float>(surface.V(v, 0)), static_cast<float>(surface.V(v, 1)),
                               static_cast<float>(surface.V(v, 2)));
  std::vector<openvdb::Vec3I> triangles(surface.F.rows());
  for (Eigen::Index f = 0; f < surface.F.rows(); ++f)
    triangles[f] = openvdb::Vec3I(surface.F(f, 0), surface.F(f, 1), surface.F(f, 2));
  auto impl = std::make_unique<Impl>();
  impl->grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*transform, points, triangles,
                                                                   static_cast<float>(half_width));
  return LevelSet(std::move(impl));
}

void LevelSet::unite(LevelSet&& other) { openvdb::tools::csgUnion(*impl_->grid, *other.impl_->grid); }
void LevelSet::subtract(LevelSet&& other) { openvdb::tools::csgDifference(*impl_->grid, *other.impl_->grid); }
void LevelSet::intersect(LevelSet&& other) { openvdb::tools::csgIntersection(*impl_->grid, *other.impl_->grid); }

double LevelSet::voxel_size() const { return impl_->grid->voxelSize()[0]; }
double LevelSet::band_width() const { return std::abs(impl_->grid->background()); }

Eigen::VectorXd LevelSet::sample(const Eigen::MatrixX3d& points) const {
  Eigen::VectorXd out(points.rows());
  openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> sampler(
      impl_->grid->getConstAccessor(), impl_->grid->transform());
  for (Eigen::Index p = 0; p < points.rows(); ++p)
    out[p] = sampler.wsSample(openvdb::Vec3d(points(p, 0), points(p, 1), points(p, 2)));
  return out;
}

long long LevelSet::interior_voxel_count() const {
  long long n = 0;
  for (auto it = impl_->grid->cbeginValueAll(); it; ++it)
    if (*it < 0) n += static_cast<long long>(it.getVoxelCount());
  return n;
}

TriMesh LevelSet::mesh(double adaptivity) const {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  // A sample exactly on the level (common where a shape meets the lattice at round numbers) puts
  // the dual vertices of all cells around it at one point: near-duplicate vertices and zero-area
  // triangles. Contouring a hair off zero (a far smaller offset than the voxel) avoids it.
  const double isovalue = 1.23456789e-3 * voxel_size();
  openvdb::tools::volumeToMesh(*impl_->grid, points, triangles, quads, isovalue, adaptivity);
  TriMesh m;
  m.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t v = 0; v < points.size(); ++v) m.V.row(static_cast<Eigen::Index>(v)) << points[v][0], points[v][1], points[v][2];
  m.F.resize(static_cast<Eigen::Index>(triangles.size() + 2 * quads.size()), 3);
  Eigen::Index f = 0;
  for (const auto& t : triangles) m.F.row(f++) << static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2]);
  for (const auto& q : quads) {
    const int a = static_cast<int>(q[0]), b = static_cast<int>(q[1]), c = static_cast<int>(q[2]), d = static_cast<int>(q[3]);
    if ((m.V.row(a) - m.V.row(c)).squaredNorm() <= (m.V.row(b) - m.V.row(d)).squaredNorm()) {
      m.F.row(f++) << a, b, c;
      m.F.row(f++) << a, c, d;
    } else {
      m.F.row(f++) << a, b, d;
      m.F.row(f++) << b, c, d;
    }
  }
  if (signed_volume(m) < 0) m.F.col(1).swap(m.F.col(2));
  return m;
}

}  // namespace polyhex
