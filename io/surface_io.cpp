#include "surface_io.h"

#include "core/error.h"
#include "mesh_io.h"
#include "text_scanner.h"

namespace polyhex {

TriMesh read_surface(const std::string& path) {
  const std::string ext = io_detail::extension(path);
  if (ext == ".obj") return read_obj(path);
  if (ext == ".off") return read_off(path);
  if (ext == ".stl") return read_stl(path);
  if (ext == ".ply") return read_ply(path);
  throw InvalidInput(path + ": unsupported surface format '" + ext + "' (expected .obj, .off, .stl or .ply)");
}

void write_surface(const std::string& path, const TriMesh& mesh, const SurfaceWriteOptions& opt) {
  const std::string ext = io_detail::extension(path);
  if (ext == ".obj") return write_obj(path, mesh);
  if (ext == ".off") return write_off(path, mesh);
  if (ext == ".stl") return write_stl(path, mesh, opt.binary);
  if (ext == ".ply") return write_ply(path, mesh, opt.binary);
  if (ext == ".vtp") return write_vtp(path, mesh.V, mesh.F);
  throw InvalidInput(path + ": unsupported surface format '" + ext + "' (expected .obj, .off, .stl, .ply or .vtp)");
}

}  // namespace polyhex
