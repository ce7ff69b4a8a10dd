#pragma once
// Internal to io/: accumulates vertices and polygons while a surface reader parses, triangulating
// polygons as fans and checking indices, then yields a TriMesh.
#include <string>
#include <vector>

#include "core/mesh.h"
#include "text_scanner.h"

namespace polyhex::io_detail {

class SurfaceBuilder {
 public:
  explicit SurfaceBuilder(std::string path) : path_(std::move(path)) {}
  void reserve(size_t vertices, size_t triangles);
  void add_vertex(double x, double y, double z) { xyz_.insert(xyz_.end(), {x, y, z}); }
  size_t vertex_count() const { return xyz_.size() / 3; }
  /// A polygon of 0-based indices (checked later in finish(), which names its line).
  void add_polygon(const std::vector<int64_t>& ids, size_t line);
  /// @throws InvalidInput for an index out of range or a surface without triangles.
  TriMesh finish();

 private:
  std::string path_;
  std::vector<double> xyz_;
  std::vector<int64_t> tri_;
  std::vector<size_t> tri_line_;
  std::vector<int64_t> tri_polygon_;
  int64_t polygons_ = 0;
};

}  // namespace polyhex::io_detail
