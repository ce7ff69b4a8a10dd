#pragma once
// Reading and writing closed triangle surfaces.
#include <string>

#include "core/mesh.h"

namespace polyhex {

/// Reads .obj, .off, .stl (ASCII or binary), .ply (ASCII, binary little or big endian), by extension.
/// Polygons are triangulated as fans; STL vertices are welded by exact position.
/// Indices are checked; coordinates must be finite.
/// @throws IoError (missing, unreadable) or InvalidInput (malformed, with path:line and the element)
TriMesh read_surface(const std::string& path);

TriMesh read_obj(const std::string& path);
TriMesh read_off(const std::string& path);
TriMesh read_stl(const std::string& path);
TriMesh read_ply(const std::string& path);

struct SurfaceWriteOptions {
  bool binary = true;  ///< STL and PLY: binary (little endian) or ASCII
};

/// Writes by extension: .obj, .off, .stl, .ply, .vtp. Atomic.
void write_surface(const std::string& path, const TriMesh& mesh, const SurfaceWriteOptions& opt = {});

void write_obj(const std::string& path, const TriMesh& mesh);
void write_off(const std::string& path, const TriMesh& mesh);
void write_stl(const std::string& path, const TriMesh& mesh, bool binary = true);
void write_ply(const std::string& path, const TriMesh& mesh, bool binary = true);

}  // namespace polyhex
