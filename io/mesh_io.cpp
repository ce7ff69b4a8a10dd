#include "io/mesh_io.h"

#include <cmath>

#include "core/error.h"
#include "io/text_scanner.h"

namespace polyhex {

VolumeMesh volume_mesh(const TetMesh& mesh) {
  VolumeMesh out;
  out.V = mesh.V;
  out.T = mesh.T;
  out.H.resize(0, 8);
  return out;
}

VolumeMesh volume_mesh(const HexMesh& mesh) {
  VolumeMesh out;
  out.V = mesh.V;
  out.T.resize(0, 4);
  out.H = mesh.H;
  return out;
}

VolumeMesh read_volume_mesh(const std::string& path) {
  const std::string ext = io_detail::extension(path);
  if (ext == ".vtu") return read_vtu(path);
  if (ext == ".vtk") return read_vtk_legacy(path);
  if (ext == ".mesh") return read_medit(path);
  if (ext == ".msh") return read_gmsh(path);
  throw InvalidInput(path + ": unknown volume mesh extension '" + ext + "' (expected .vtu, .vtk, .mesh or .msh)");
}

void write_volume_mesh(const std::string& path, const VolumeMesh& mesh) {
  const std::string ext = io_detail::extension(path);
  if (ext == ".vtu") return write_vtu(path, mesh);
  if (ext == ".vtk") return write_vtk_legacy(path, mesh);
  if (ext == ".mesh") return write_medit(path, mesh);
  if (ext == ".msh") return write_gmsh(path, mesh);
  if (ext == ".inp") return write_abaqus(path, mesh);
  throw InvalidInput("cannot write " + path + ": unknown volume mesh extension '" + ext +
                     "' (expected .vtu, .vtk, .mesh, .msh or .inp)");
}

namespace {

template <typename Cells>
void check_cells(const Cells& cells, const char* kind, int64_t vertices, const std::string& path) {
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
    for (Eigen::Index k = 0; k < cells.cols(); ++k) {
      const int v = cells(c, k);
      if (v < 0 || v >= vertices)
        throw InvalidInput(io_detail::located(path, 0,
                                              std::string(kind) + " " + std::to_string(c) +
                                                  " references vertex " + std::to_string(v) + " of " +
                                                  std::to_string(vertices)));
    }
}


}  // namespace

void check_fields(const std::vector<Field>& fields, Eigen::Index rows, const char* kind, const std::string& path) {
  for (const Field& f : fields) {
    if (f.values.rows() != rows)
      throw InvalidInput(io_detail::located(path, 0,
                                            std::string(kind) + " field '" + f.name + "' has " +
                                                std::to_string(f.values.rows()) + " rows, expected " +
                                                std::to_string(rows)));
    if (f.values.cols() < 1)
      throw InvalidInput(io_detail::located(path, 0, std::string(kind) + " field '" + f.name + "' has no component"));
  }
}

void check_volume_mesh(const VolumeMesh& mesh, const std::string& path) {
  const Eigen::Index n = mesh.V.rows();
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(mesh.V(i, k)))
        throw InvalidInput(io_detail::located(path, 0, "vertex " + std::to_string(i) + " has a non-finite coordinate"));
  check_cells(mesh.T, "tetrahedron", n, path);
  check_cells(mesh.H, "hexahedron", n, path);
  check_fields(mesh.point_data, n, "point", path);
  check_fields(mesh.cell_data, mesh.T.rows() + mesh.H.rows(), "cell", path);
}

}  // namespace polyhex
