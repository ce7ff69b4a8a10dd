#pragma once
// Reading and writing volume meshes (tets and hexes) in the formats of the contract.
#include <string>
#include <vector>

#include "core/mesh.h"

namespace polyhex {

/// A named array attached to points or cells: rows = points (or cells), columns = components.
struct Field {
  std::string name;
  Eigen::MatrixXd values;
  bool integer = false;  ///< written as Int32 where the format distinguishes
};

/// What a volume mesh file holds. Cells of other kinds are not kept; lower-dimensional cells
/// (vertices, lines, triangles, quads) are skipped when a file has them.
struct VolumeMesh {
  Eigen::MatrixX3d V;           ///< #V x 3
  Eigen::MatrixX4i T;           ///< #T x 4 tets, VTK_TETRA order
  HexArray H;                   ///< #H x 8 hexes, VTK_HEXAHEDRON order
  std::vector<Field> point_data;  ///< rows = #V
  std::vector<Field> cell_data;   ///< rows = #T + #H: the tets first, then the hexes
};

VolumeMesh volume_mesh(const TetMesh& mesh);
VolumeMesh volume_mesh(const HexMesh& mesh);

/// Reads .vtu, .vtk (legacy, ASCII or binary, versions 2 to 5.1), .mesh (MEDIT ASCII), .msh (Gmsh 4.1
/// ASCII), by extension. Checks indices and coordinates.
/// @throws IoError (missing, unreadable) or InvalidInput (malformed, with path:line and the element)
VolumeMesh read_volume_mesh(const std::string& path);

/// Writes by extension: .vtu (VTK XML), .vtk (legacy ASCII 2.0), .mesh (MEDIT), .msh (Gmsh 4.1
/// ASCII), .inp (Abaqus C3D4/C3D8). Atomic: nothing appears at `path` unless complete.
/// @throws IoError (missing directory, write failure) or InvalidInput (unknown extension)
void write_volume_mesh(const std::string& path, const VolumeMesh& mesh);

// Per format; same contracts as above.
VolumeMesh read_medit(const std::string& path);
VolumeMesh read_gmsh(const std::string& path);
VolumeMesh read_vtk_legacy(const std::string& path);
VolumeMesh read_vtu(const std::string& path);
void write_medit(const std::string& path, const VolumeMesh& mesh);
void write_gmsh(const std::string& path, const VolumeMesh& mesh);
void write_vtk_legacy(const std::string& path, const VolumeMesh& mesh);
void write_vtu(const std::string& path, const VolumeMesh& mesh);
void write_abaqus(const std::string& path, const VolumeMesh& mesh);

/// Polygons (all with the same number of vertices, e.g. triangles or quads) as VTK XML PolyData.
void write_vtp(const std::string& path, const Eigen::MatrixX3d& V, const Eigen::MatrixXi& polygons,
               const std::vector<Field>& point_data = {}, const std::vector<Field>& cell_data = {});

/// Checks that every field has `rows` rows and at least one column; `kind` is "point" or "cell".
/// @throws InvalidInput naming `path` and the field.
void check_fields(const std::vector<Field>& fields, Eigen::Index rows, const char* kind, const std::string& path);

/// Checks that every index is in range and every coordinate finite.
/// @throws InvalidInput naming `path` and the first offending element.
void check_volume_mesh(const VolumeMesh& mesh, const std::string& path);

}  // namespace polyhex
