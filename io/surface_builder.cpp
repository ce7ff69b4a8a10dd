#include "surface_builder.h"

#include "core/error.h"

namespace polyhex::io_detail {

void SurfaceBuilder::reserve(size_t vertices, size_t triangles) {
  xyz_.reserve(3 * vertices);
  tri_.reserve(3 * triangles);
  tri_line_.reserve(triangles);
  tri_polygon_.reserve(triangles);
}

void SurfaceBuilder::add_polygon(const std::vector<int64_t>& ids, size_t line) {
  if (ids.size() < 3)
    throw InvalidInput(located(path_, line, "face " + std::to_string(polygons_) + " has " + std::to_string(ids.size()) +
                                                " vertices; a face needs at least 3"));
  for (size_t k = 1; k + 1 < ids.size(); ++k) {
    tri_.insert(tri_.end(), {ids[0], ids[k], ids[k + 1]});
    tri_line_.push_back(line);
    tri_polygon_.push_back(polygons_);
  }
  ++polygons_;
}

TriMesh SurfaceBuilder::finish() {
  const int64_t nv = static_cast<int64_t>(vertex_count());
  if (tri_.empty()) throw InvalidInput(path_ + ": contains no triangles");
  for (size_t i = 0; i < tri_.size(); ++i)
    if (tri_[i] < 0 || tri_[i] >= nv)
      throw InvalidInput(located(path_, tri_line_[i / 3],
                                 "face " + std::to_string(tri_polygon_[i / 3]) + " references vertex " +
                                     std::to_string(tri_[i]) + " (0-based) of " + std::to_string(nv)));
  TriMesh m;
  m.V.resize(nv, 3);
  for (int64_t v = 0; v < nv; ++v) m.V.row(v) << xyz_[3 * v], xyz_[3 * v + 1], xyz_[3 * v + 2];
  const Eigen::Index nf = static_cast<Eigen::Index>(tri_.size() / 3);
  m.F.resize(nf, 3);
  for (Eigen::Index f = 0; f < nf; ++f)
    m.F.row(f) << static_cast<int>(tri_[3 * f]), static_cast<int>(tri_[3 * f + 1]), static_cast<int>(tri_[3 * f + 2]);
  return m;
}

}  // namespace polyhex::io_detail
