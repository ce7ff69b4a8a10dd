// Volume mesh formats: round trips, cross-checks with VTK, meshio and gmsh, and bad inputs.
#include <vtkCellData.h>
#include <vtkCellTypes.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridReader.h>
#include <vtkUnstructuredGridWriter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "io/mesh_io.h"
#include "support/test_support.h"

namespace polyhex {
namespace {
namespace fs = std::filesystem;
using test::hex_grid;
using test::read_file;
using test::scratch_dir;
using test::write_file;

// EXPECT_THROW, then the message must be one line and contain `needle` (usually the path).
#define EXPECT_THROW_NAMING(statement, Type, needle)                                              \
  do {                                                                                            \
    EXPECT_THROW(statement, Type);                                                                \
    try {                                                                                         \
      statement;                                                                                  \
    } catch (const Type& e_) {                                                                    \
      const std::string m_ = e_.what();                                                           \
      EXPECT_NE(m_.find(needle), std::string::npos) << "message: " << m_ << "\nexpected: " << (needle); \
      EXPECT_EQ(m_.find('\n'), std::string::npos) << "message on several lines: " << m_;          \
    } catch (...) {                                                                               \
    }                                                                                             \
  } while (0)

/// A cube split into 6 positive tets around the diagonal 0-6, with fields of every kind.
VolumeMesh tet_mesh_with_fields() {
  const HexMesh cube = test::unit_hex();
  VolumeMesh m;
  m.V = cube.V;
  m.V.col(0) *= 0.1;  // coordinates that do not print exactly in few digits
  m.V.col(1) *= 1.0 / 3.0;
  m.T.resize(6, 4);
  m.T << 0, 1, 2, 6,  //
      0, 2, 3, 6,     //
      0, 3, 7, 6,     //
      0, 7, 4, 6,     //
      0, 4, 5, 6,     //
      0, 5, 1, 6;
  for (Eigen::Index t = 0; t < 6; ++t) {
    const Eigen::Vector3d a = m.V.row(m.T(t, 0)), b = m.V.row(m.T(t, 1)), c = m.V.row(m.T(t, 2)),
                          d = m.V.row(m.T(t, 3));
    if (tet_signed_volume(a, b, c, d) < 0) std::swap(m.T(t, 1), m.T(t, 2));
  }
  m.H.resize(0, 8);
  Field temperature{"temperature", Eigen::MatrixXd(8, 1), false};
  Field target{"target", Eigen::MatrixXd(8, 3), false};
  for (int i = 0; i < 8; ++i) {
    temperature.values(i, 0) = std::sqrt(2.0) * i - 1e-300;
    target.values.row(i) = m.V.row(i) * M_PI;
  }
  Field region{"region", Eigen::MatrixXd(6, 1), true};
  Field quality{"scaled_jacobian", Eigen::MatrixXd(6, 1), false};
  for (int t = 0; t < 6; ++t) {
    region.values(t, 0) = t % 2 ? -7 : 3;
    quality.values(t, 0) = 1.0 / (t + 3);
  }
  m.point_data = {temperature, target};
  m.cell_data = {region, quality};
  return m;
}

VolumeMesh hex_mesh_with_fields() {
  VolumeMesh m = volume_mesh(hex_grid(3));
  Field id{"id", Eigen::MatrixXd(m.H.rows(), 1), true};
  for (Eigen::Index c = 0; c < m.H.rows(); ++c) id.values(c, 0) = static_cast<double>(c);
  Field p{"p", m.V.array() + 0.125, false};
  m.cell_data = {id};
  m.point_data = {p};
  return m;
}

/// Both kinds in one mesh: the hex grid with two tets glued to it.
VolumeMesh mixed_mesh() {
  VolumeMesh m = volume_mesh(hex_grid(2));
  m.T.resize(2, 4);
  m.T << 0, 1, 3, 9, 1, 4, 3, 10;
  return m;
}

void expect_same_geometry(const VolumeMesh& a, const VolumeMesh& b, double tol = 0) {
  ASSERT_EQ(a.V.rows(), b.V.rows());
  if (tol == 0) EXPECT_TRUE(a.V == b.V) << "vertex positions differ";
  else EXPECT_LE((a.V - b.V).cwiseAbs().maxCoeff(), tol);
  EXPECT_TRUE(a.T == b.T) << "tets differ";
  EXPECT_TRUE(a.H == b.H) << "hexes differ";
  EXPECT_EQ(a.T.rows(), b.T.rows());
  EXPECT_EQ(a.H.rows(), b.H.rows());
}

const Field* find(const std::vector<Field>& fields, const std::string& name) {
  for (const Field& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

void expect_same_fields(const std::vector<Field>& expected, const std::vector<Field>& actual) {
  EXPECT_EQ(expected.size(), actual.size());
  for (const Field& e : expected) {
    const Field* a = find(actual, e.name);
    ASSERT_NE(a, nullptr) << "field " << e.name << " lost";
    EXPECT_EQ(a->integer, e.integer) << e.name;
    ASSERT_EQ(a->values.rows(), e.values.rows()) << e.name;
    ASSERT_EQ(a->values.cols(), e.values.cols()) << e.name;
    EXPECT_TRUE(a->values == e.values) << e.name;
  }
}

bool exists(const std::string& path) { return fs::exists(path); }

/// Directory holds only `expected` entries (no temporary left behind).
size_t entries(const std::string& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

// ---------------------------------------------------------------------------------------------
// Round trips

class VolumeIoFormat : public ::testing::TestWithParam<std::string> {};

TEST_P(VolumeIoFormat, HexGridAndTetsWithFields) {
  const std::string ext = GetParam();
  const std::string dir = scratch_dir();
  const bool keeps_fields = ext == ".vtu" || ext == ".vtk";
  for (const VolumeMesh& m : {hex_mesh_with_fields(), tet_mesh_with_fields(), mixed_mesh()}) {
    const std::string path = dir + "/mesh" + std::to_string(m.T.rows()) + "_" + std::to_string(m.H.rows()) + ext;
    write_volume_mesh(path, m);
    const VolumeMesh back = read_volume_mesh(path);
    expect_same_geometry(m, back);
    if (keeps_fields) {
      expect_same_fields(m.point_data, back.point_data);
      expect_same_fields(m.cell_data, back.cell_data);
    }
    EXPECT_NO_THROW(check_volume_mesh(back, path));
  }
  EXPECT_EQ(entries(dir), 3u) << "a temporary file was left behind";
}

INSTANTIATE_TEST_SUITE_P(VolumeIo, VolumeIoFormat, ::testing::Values(".vtu", ".vtk", ".mesh", ".msh"),
                         [](const auto& info) { return info.param.substr(1); });

TEST(VolumeIoRoundTrip, EmptyMeshes) {
  const std::string dir = scratch_dir();
  for (const std::string ext : {".vtu", ".vtk", ".mesh", ".msh"}) {
    VolumeMesh m = volume_mesh(HexMesh{});
    m.V.resize(0, 3);
    write_volume_mesh(dir + "/empty" + ext, m);
    const VolumeMesh back = read_volume_mesh(dir + "/empty" + ext);
    EXPECT_EQ(back.V.rows(), 0) << ext;
    EXPECT_EQ(back.T.rows() + back.H.rows(), 0) << ext;
  }
}

TEST(VolumeIoMedit, KeepsReferencesAsRefFields) {
  const std::string path = scratch_dir() + "/ref.mesh";
  VolumeMesh m = mixed_mesh();
  Field cref{"ref", Eigen::MatrixXd(m.T.rows() + m.H.rows(), 1), true};
  for (Eigen::Index c = 0; c < cref.values.rows(); ++c) cref.values(c, 0) = static_cast<double>(c % 3 + 1);
  Field vref{"ref", Eigen::MatrixXd::Constant(m.V.rows(), 1, 4.0), true};
  m.cell_data = {cref};
  m.point_data = {vref};
  write_medit(path, m);
  const VolumeMesh back = read_medit(path);
  expect_same_geometry(m, back);
  expect_same_fields(m.cell_data, back.cell_data);
  expect_same_fields(m.point_data, back.point_data);
}

TEST(VolumeIoAbaqus, WritesNodesAndBothElementSets) {
  const std::string path = scratch_dir() + "/mixed.inp";
  write_volume_mesh(path, mixed_mesh());
  const std::string text = read_file(path);
  EXPECT_NE(text.find("*NODE\n1, 0, 0, 0\n"), std::string::npos) << text.substr(0, 200);
  EXPECT_NE(text.find("*ELEMENT, TYPE=C3D4, ELSET=TETS\n1, 1, 2, 4, 10\n"), std::string::npos);
  EXPECT_NE(text.find("*ELEMENT, TYPE=C3D8, ELSET=HEXES\n3, 1, 2, 5, 4, 10, 11, 14, 13\n"), std::string::npos);
}

TEST(VolumeIoVtp, PolygonsAndFieldsReadBackByVtk) {
  const std::string path = scratch_dir() + "/quads.vtp";
  Eigen::MatrixX3d V(6, 3);
  V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0;
  Eigen::MatrixXi Q(2, 4);
  Q << 0, 1, 4, 3, 1, 2, 5, 4;
  Field facet{"facet", Eigen::MatrixXd(2, 1), true};
  facet.values << 4, 5;
  Field image{"polycube", V * 2.0, false};
  write_vtp(path, V, Q, {image}, {facet});
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  ASSERT_EQ(poly->GetNumberOfPoints(), 6);
  ASSERT_EQ(poly->GetNumberOfPolys(), 2);
  vtkNew<vtkIdList> ids;
  poly->GetCellPoints(1, ids);
  ASSERT_EQ(ids->GetNumberOfIds(), 4);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(ids->GetId(k), Q(1, k));
  vtkDataArray* f = poly->GetCellData()->GetArray("facet");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->GetDataType(), VTK_INT);
  EXPECT_EQ(f->GetComponent(1, 0), 5);
  vtkDataArray* p = poly->GetPointData()->GetArray("polycube");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->GetNumberOfComponents(), 3);
  EXPECT_EQ(p->GetComponent(5, 0), 4.0);

  Q(1, 2) = 6;
  EXPECT_THROW_NAMING(write_vtp(scratch_dir() + "/bad.vtp", V, Q), InvalidInput, "polygon 1 references vertex 6 of 6");
}

// ---------------------------------------------------------------------------------------------
// Cross-checks with independent readers

/// Runs a shell command, returns its exit code and stdout.
std::pair<int, std::string> shell(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return {-1, out};
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

bool have_meshio() { return shell("/usr/bin/python3 -c 'import meshio' >/dev/null 2>&1").first == 0; }

/// "points tets hexes" as meshio sees the file.
std::string meshio_counts(const std::string& path) {
  const std::string script =
      "import sys, meshio\n"
      "m = meshio.read(sys.argv[1])\n"
      "n = lambda t: sum(len(c.data) for c in m.cells if c.type == t)\n"
      "print(len(m.points), n('tetra'), n('hexahedron'))\n";
  const std::string dir = fs::path(path).parent_path().string();
  write_file(dir + "/count.py", script);
  const auto [code, out] = shell("/usr/bin/python3 " + dir + "/count.py '" + path + "' 2>&1");
  EXPECT_EQ(code, 0) << out;
  // The last line: meshio may warn before it.
  std::string line;
  std::istringstream lines(out);
  for (std::string l; std::getline(lines, l);)
    if (!l.empty()) line = l;
  return line;
}

TEST(VolumeIoCrossCheck, MeshioReadsEveryFormat) {
  if (!have_meshio()) GTEST_SKIP() << "/usr/bin/python3 has no meshio";
  const std::string dir = scratch_dir();
  const VolumeMesh m = mixed_mesh();
  const std::string expected = std::to_string(m.V.rows()) + " " + std::to_string(m.T.rows()) + " " +
                               std::to_string(m.H.rows());
  for (const std::string ext : {".inp", ".msh", ".mesh", ".vtk", ".vtu"}) {
    write_volume_mesh(dir + "/mixed" + ext, m);
    EXPECT_EQ(meshio_counts(dir + "/mixed" + ext), expected) << ext;
  }
  const VolumeMesh g = volume_mesh(hex_grid(3));
  write_volume_mesh(dir + "/grid.inp", g);
  EXPECT_EQ(meshio_counts(dir + "/grid.inp"), "64 0 27");
}

TEST(VolumeIoCrossCheck, MeshioWrittenFilesReadBack) {
  if (!have_meshio()) GTEST_SKIP() << "/usr/bin/python3 has no meshio";
  const std::string dir = scratch_dir();
  const VolumeMesh m = mixed_mesh();
  write_volume_mesh(dir + "/in.vtu", m);
  // meshio rewrites the mesh in its own way (binary legacy VTK 5.1, MEDIT, Gmsh 4.1 with its own entities).
  const std::string script =
      "import sys, meshio\n"
      "m = meshio.read(sys.argv[1])\n"
      "meshio.write(sys.argv[2] + '/out.vtk', m, binary=True)\n"
      "meshio.write(sys.argv[2] + '/out_ascii.vtk', m, binary=False)\n"
      "meshio.write(sys.argv[2] + '/out.mesh', m)\n"
      "meshio.write(sys.argv[2] + '/out.vtu', m)\n"
      "meshio.write(sys.argv[2] + '/out_ascii.vtu', m, binary=False)\n"
      "hexes = meshio.Mesh(m.points, [c for c in m.cells if c.type == 'hexahedron'])\n"
      "meshio.gmsh.write(sys.argv[2] + '/out.msh', hexes, fmt_version='4.1', binary=False)\n";
  write_file(dir + "/convert.py", script);
  const auto [code, out] = shell("/usr/bin/python3 " + dir + "/convert.py " + dir + "/in.vtu " + dir + " 2>&1");
  ASSERT_EQ(code, 0) << out;
  for (const std::string name : {"out.vtk", "out_ascii.vtk", "out.mesh", "out.vtu", "out_ascii.vtu"}) {
    SCOPED_TRACE(name);
    const VolumeMesh back = read_volume_mesh(dir + "/" + name);
    expect_same_geometry(m, back, 1e-12);
  }
  // meshio writes Gmsh 4.1 with one node block per cell type only when given one type.
  const VolumeMesh back = read_gmsh(dir + "/out.msh");
  EXPECT_EQ(back.H, m.H);
  EXPECT_EQ(back.T.rows(), 0);
  EXPECT_LE((back.V - m.V).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(VolumeIoCrossCheck, GmshBinaryReadsAndRewritesOurMsh) {
  if (shell("command -v gmsh >/dev/null 2>&1").first != 0) GTEST_SKIP() << "no gmsh binary";
  const std::string dir = scratch_dir();
  const VolumeMesh m = mixed_mesh();
  write_volume_mesh(dir + "/ours.msh", m);
  const auto [code, out] = shell("gmsh " + dir + "/ours.msh -0 -format msh41 -o " + dir + "/gmsh.msh 2>&1");
  ASSERT_EQ(code, 0) << out;
  EXPECT_EQ(out.find("Error"), std::string::npos) << out;
  const VolumeMesh back = read_gmsh(dir + "/gmsh.msh");
  expect_same_geometry(m, back, 1e-12);
}

TEST(VolumeIoCrossCheck, VtkLegacyReaderReadsOurVtk) {
  const std::string path = scratch_dir() + "/mixed.vtk";
  VolumeMesh m = mixed_mesh();
  Field region{"region id", Eigen::MatrixXd::Constant(m.T.rows() + m.H.rows(), 1, 2.0), true};
  Field target{"target", m.V * 3.0, false};
  m.cell_data = {region};
  m.point_data = {target};
  write_vtk_legacy(path, m);
  EXPECT_EQ(read_file(path).rfind("# vtk DataFile Version 2.0\n", 0), 0u);
  vtkNew<vtkUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  ASSERT_EQ(grid->GetNumberOfPoints(), m.V.rows());
  ASSERT_EQ(grid->GetNumberOfCells(), m.T.rows() + m.H.rows());
  vtkNew<vtkIdList> ids;
  for (Eigen::Index c = 0; c < m.T.rows() + m.H.rows(); ++c) {
    const bool tet = c < m.T.rows();
    EXPECT_EQ(grid->GetCellType(c), tet ? VTK_TETRA : VTK_HEXAHEDRON);
    grid->GetCellPoints(c, ids);
    ASSERT_EQ(ids->GetNumberOfIds(), tet ? 4 : 8);
    for (int k = 0; k < ids->GetNumberOfIds(); ++k)
      EXPECT_EQ(ids->GetId(k), tet ? m.T(c, k) : m.H(c - m.T.rows(), k));
  }
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(grid->GetPoint(i)[k], m.V(i, k));
  vtkDataArray* r = grid->GetCellData()->GetArray("region id");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->GetDataType(), VTK_INT);
  vtkDataArray* t = grid->GetPointData()->GetArray("target");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->GetNumberOfComponents(), 3);
  EXPECT_EQ(t->GetComponent(7, 2), m.V(7, 2) * 3.0);
}

TEST(VolumeIoVtkLegacy, ReadsFilesWrittenByVtkInEveryVersionAndEncoding) {
  const std::string dir = scratch_dir();
  const VolumeMesh m = mixed_mesh();
  // The VTK grid holds, in file order: a triangle, the hexes, a line, the tets, a vertex.
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) points->InsertNextPoint(m.V(i, 0), m.V(i, 1), m.V(i, 2));
  grid->SetPoints(points);
  vtkNew<vtkIntArray> file_cell;
  file_cell->SetName("file_cell");
  vtkNew<vtkDoubleArray> weight;
  weight->SetName("weight");
  weight->SetNumberOfComponents(2);
  std::vector<int> expected_rows;  // file cell of each VolumeMesh row: tets first
  auto add = [&](int type, const std::vector<vtkIdType>& ids) {
    const double c = static_cast<double>(grid->GetNumberOfCells());
    file_cell->InsertNextValue(static_cast<int>(c));
    weight->InsertNextTuple2(c / 7.0, -c);
    grid->InsertNextCell(type, static_cast<vtkIdType>(ids.size()), ids.data());
  };
  add(VTK_TRIANGLE, {0, 1, 2});
  std::vector<int> hex_cells, tet_cells;
  for (Eigen::Index c = 0; c < m.H.rows(); ++c) {
    hex_cells.push_back(static_cast<int>(grid->GetNumberOfCells()));
    std::vector<vtkIdType> ids;
    for (int k = 0; k < 8; ++k) ids.push_back(m.H(c, k));
    add(VTK_HEXAHEDRON, ids);
  }
  add(VTK_LINE, {0, 5});
  for (Eigen::Index c = 0; c < m.T.rows(); ++c) {
    tet_cells.push_back(static_cast<int>(grid->GetNumberOfCells()));
    add(VTK_TETRA, {m.T(c, 0), m.T(c, 1), m.T(c, 2), m.T(c, 3)});
  }
  add(VTK_VERTEX, {3});
  grid->GetCellData()->AddArray(file_cell);
  grid->GetCellData()->AddArray(weight);
  vtkNew<vtkDoubleArray> height;
  height->SetName("height");
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) height->InsertNextValue(m.V(i, 2) * 0.1);
  grid->GetPointData()->SetScalars(height);
  vtkNew<vtkDoubleArray> normals;
  normals->SetName("normals");
  normals->SetNumberOfComponents(3);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) normals->InsertNextTuple3(0, 0, 1);
  grid->GetPointData()->SetNormals(normals);

  for (const int version : {42, 51})
    for (const bool binary : {false, true}) {
      const std::string path = dir + "/vtk" + std::to_string(version) + (binary ? "b" : "a") + ".vtk";
      SCOPED_TRACE(path);
      vtkNew<vtkUnstructuredGridWriter> writer;
      writer->SetFileName(path.c_str());
      writer->SetInputData(grid);
      writer->SetFileVersion(version);
      if (binary) writer->SetFileTypeToBinary();
      ASSERT_EQ(writer->Write(), 1);
      const VolumeMesh back = read_vtk_legacy(path);
      expect_same_geometry(m, back);
      const Field* fc = find(back.cell_data, "file_cell");
      const Field* w = find(back.cell_data, "weight");
      const Field* h = find(back.point_data, "height");
      const Field* n = find(back.point_data, "normals");
      ASSERT_TRUE(fc && w && h && n);
      EXPECT_TRUE(fc->integer);
      ASSERT_EQ(fc->values.rows(), m.T.rows() + m.H.rows());
      for (Eigen::Index r = 0; r < m.T.rows(); ++r) {
        EXPECT_EQ(fc->values(r, 0), tet_cells[static_cast<size_t>(r)]);
        // VTK writes ASCII doubles with 11 significant digits.
        EXPECT_NEAR(w->values(r, 0), tet_cells[static_cast<size_t>(r)] / 7.0, binary ? 0 : 1e-9);
      }
      for (Eigen::Index r = 0; r < m.H.rows(); ++r)
        EXPECT_EQ(fc->values(m.T.rows() + r, 0), hex_cells[static_cast<size_t>(r)]);
      EXPECT_EQ(h->values(8, 0), m.V(8, 2) * 0.1);
      EXPECT_EQ(n->values.cols(), 3);
    }
}

// ---------------------------------------------------------------------------------------------
// Bad inputs, common to every reader

using Reader = VolumeMesh (*)(const std::string&);
struct ReaderCase {
  std::string ext;
  Reader read;
};

class VolumeIoReader : public ::testing::TestWithParam<ReaderCase> {};

TEST_P(VolumeIoReader, EmptyDirectoryMissingRandomTruncated) {
  const auto& [ext, read] = GetParam();
  const std::string dir = scratch_dir();
  const std::string empty = dir + "/empty" + ext;
  write_file(empty, "");
  EXPECT_THROW_NAMING(read(empty), InvalidInput, empty);
  const std::string folder = dir + "/folder" + ext;
  fs::create_directory(folder);
  EXPECT_THROW_NAMING(read(folder), IoError, folder);
  EXPECT_THROW_NAMING(read(dir + "/missing" + ext), IoError, dir + "/missing" + ext);

  const std::string random = dir + "/random" + ext;
  std::string bytes(4096, '\0');
  uint32_t state = 12345;
  for (char& c : bytes) {
    state = state * 1664525u + 1013904223u;
    c = static_cast<char>(state >> 24);
  }
  write_file(random, bytes);
  EXPECT_THROW_NAMING(read(random), InvalidInput, random);

  const std::string good = dir + "/good" + ext;
  write_volume_mesh(good, hex_mesh_with_fields());
  const std::string text = read_file(good);
  for (const double fraction : {0.1, 0.5, 0.9, 0.99}) {
    const std::string cut = dir + "/cut" + std::to_string(static_cast<int>(fraction * 100)) + ext;
    write_file(cut, text.substr(0, static_cast<size_t>(static_cast<double>(text.size()) * fraction)));
    EXPECT_THROW_NAMING(read(cut), InvalidInput, cut);
  }
}

INSTANTIATE_TEST_SUITE_P(VolumeIo, VolumeIoReader,
                         ::testing::Values(ReaderCase{".mesh", read_medit}, ReaderCase{".msh", read_gmsh},
                                           ReaderCase{".vtk", read_vtk_legacy}, ReaderCase{".vtu", read_vtu}),
                         [](const auto& info) { return info.param.ext.substr(1); });

/// Reads `text` as a file named `name`, expecting InvalidInput whose message contains the path and `needle`.
void expect_invalid(const std::string& name, const std::string& text, const std::string& needle) {
  const std::string path = scratch_dir() + "/" + name;
  write_file(path, text);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW_NAMING(read_volume_mesh(path), InvalidInput, path);
  EXPECT_THROW_NAMING(read_volume_mesh(path), InvalidInput, needle);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
}

VolumeMesh read_text(const std::string& name, const std::string& text) {
  const std::string path = scratch_dir() + "/" + name;
  write_file(path, text);
  return read_volume_mesh(path);
}

// ---------------------------------------------------------------------------------------------
// MEDIT

const char* kMeditTet =
    "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nTetrahedra\n1\n1 2 3 4 0\nEnd\n";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(VolumeIoMedit, FreeFormTokensCommentsSkippedSectionsAndLineEndings) {
  const std::string text =
      "# a comment\r\nMeshVersionFormatted\n1\rDimension\r\n3\n\nVertices 4 0 0 0 0\n1 0 0\n0\r\n0 1 0 0 # c\n"
      "0 0 1 0\nCorners 1 1\nRidges\n0\nEdges 1 1 2 5\nTriangles 2\n1 2 3 1 1 2 4 1\nQuadrilaterals 0\n"
      "NormalAtVertices 1 1 1\nNormals 1 0 0 1\nRequiredVertices 1 2\nPrisms 0\nPyramids 0\n"
      "Tetrahedra\n1\n1 2\n3 4 7\nHexahedra 0\n";  // no End
  const VolumeMesh m = read_text("free.mesh", text);
  ASSERT_EQ(m.V.rows(), 4);
  EXPECT_EQ(m.V(3, 2), 1.0);
  ASSERT_EQ(m.T.rows(), 1);
  EXPECT_EQ(m.T.row(0), Eigen::RowVector4i(0, 1, 2, 3));
  EXPECT_EQ(m.H.rows(), 0);
  ASSERT_EQ(m.cell_data.size(), 1u);
  EXPECT_EQ(m.cell_data[0].values(0, 0), 7);
}

TEST(VolumeIoMedit, RejectsBadContent) {
  expect_invalid("huge.mesh", replace(kMeditTet, "Vertices\n4\n", "Vertices\n1000000000000\n"), "1000000000000");
  expect_invalid("hugetets.mesh", replace(kMeditTet, "Tetrahedra\n1\n", "Tetrahedra\n2000000000\n"), "2000000000");
  expect_invalid("range.mesh", replace(kMeditTet, "1 2 3 4 0", "1 2 3 9001 0"),
                 "tetrahedron 1 references vertex 9001 of 4");
  expect_invalid("zero.mesh", replace(kMeditTet, "1 2 3 4 0", "0 2 3 4 0"), "references vertex 0 of 4");
  expect_invalid("negative.mesh", replace(kMeditTet, "1 2 3 4 0", "1 -2 3 4 0"), "references vertex -2");
  expect_invalid("float.mesh", replace(kMeditTet, "1 2 3 4 0", "1 2.5 3 4 0"), "'2.5'");
  expect_invalid("nan.mesh", replace(kMeditTet, "1 0 0 0\n", "1 nan 0 0\n"), "vertex 2 has a non-finite coordinate");
  expect_invalid("inf.mesh", replace(kMeditTet, "1 0 0 0\n", "1 0 -inf 0\n"), "non-finite");
  expect_invalid("keyword.mesh", replace(kMeditTet, "Tetrahedra", "Tetrahedrons"), "unknown MEDIT keyword 'Tetrahedrons'");
  expect_invalid("dim2.mesh", replace(kMeditTet, "Dimension 3", "Dimension 2"), "Dimension 2");
  expect_invalid("trunc.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0",
                 "unexpected end of file, expected a coordinate of vertex 2");
  expect_invalid("header.mesh", "MeshVersion 2\n", "MeshVersionFormatted");
  expect_invalid("line.mesh", replace(kMeditTet, "1 2 3 4 0", "1 2 3 x 0"), ":11:");
  // Cells before the vertices are checked once the vertices are known.
  expect_invalid("order.mesh",
                 "MeshVersionFormatted 2\nDimension 3\nTetrahedra 1 1 2 3 5 0\nVertices 4 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 0\n",
                 "tetrahedron 0 references vertex 4 of 4");
}

// ---------------------------------------------------------------------------------------------
// Gmsh

const char* kGmshTet =
    "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
    "$Nodes\n2 5 10 50\n0 1 0 1\n50\n9 9 9\n3 1 0 4\n10\n20\n30\n40\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n"
    "$Elements\n2 2 1 2\n0 1 15 1\n1 50\n3 1 4 1\n2 10 20 30 40\n$EndElements\n";

TEST(VolumeIoGmsh, TagsBlocksSkippedSectionsAndLineEndings) {
  std::string text = replace(kGmshTet, "$Nodes",
                             "$PhysicalNames\n1\n3 1 \"$Nodes inside a name\"\n$EndPhysicalNames\n"
                             "$Entities\n1 0 0 1\n1 0 0 0 0\n1 0 0 0 1 1 1 0 0\n$EndEntities\n$Nodes");
  text = replace(text, "0 1 0\n0 0 1\n", "0 1 0\r\n0 0 1\r");
  text += "$NodeData\n1\n\"t\"\n1\n0.0\n3\n0\n1\n5\n10 1\n20 2\n30 3\n40 4\n50 5\n$EndNodeData\n";
  const VolumeMesh m = read_text("tags.msh", text);
  ASSERT_EQ(m.V.rows(), 5);
  EXPECT_EQ(m.V.row(0), Eigen::RowVector3d(9, 9, 9));
  EXPECT_EQ(m.V.row(4), Eigen::RowVector3d(0, 0, 1));
  ASSERT_EQ(m.T.rows(), 1);
  EXPECT_EQ(m.T.row(0), Eigen::RowVector4i(1, 2, 3, 4));

  // Parametric nodes, hashed tags far apart, a hex block next to triangles and quads.
  const std::string hex =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 8 1 800000000\n2 1 1 8\n"
      "1 100 200 300 400 500 600 800000000\n"
      "0 0 0 .1 .2\n1 0 0 .1 .2\n1 1 0 .1 .2\n0 1 0 .1 .2\n0 0 1 .1 .2\n1 0 1 .1 .2\n1 1 1 .1 .2\n0 1 1 .1 .2\n"
      "$EndNodes\n$Elements\n3 3 1 3\n2 1 2 1\n1 1 100 200\n2 1 3 1\n2 1 100 200 300\n3 1 5 1\n"
      "3 1 100 200 300 400 500 600 800000000\n$EndElements\n";
  const VolumeMesh h = read_text("hex.msh", hex);
  ASSERT_EQ(h.H.rows(), 1);
  EXPECT_EQ(h.H.row(0), (Eigen::Matrix<int, 1, 8>() << 0, 1, 2, 3, 4, 5, 6, 7).finished());
  EXPECT_EQ(h.T.rows(), 0);
}

TEST(VolumeIoGmsh, RejectsBadContent) {
  expect_invalid("v2.msh", replace(kGmshTet, "4.1 0 8", "2.2 0 8"), "version 2.2 is not supported");
  expect_invalid("bin.msh", replace(kGmshTet, "4.1 0 8", "4.1 1 8"), "binary");
  expect_invalid("prism.msh", replace(kGmshTet, "3 1 4 1\n2 10 20 30 40", "3 1 6 1\n2 10 20 30 40 10 20"),
                 "element type 6");
  expect_invalid("tet10.msh", replace(kGmshTet, "3 1 4 1\n", "3 1 11 1\n"), "element type 11 (10-node tetrahedron)");
  expect_invalid("huge.msh", replace(kGmshTet, "2 5 10 50", "2 1000000000000 10 50"), "1000000000000");
  expect_invalid("hugeblock.msh", replace(kGmshTet, "3 1 0 4\n", "3 1 0 4000000000\n"), "4000000000");
  expect_invalid("range.msh", replace(kGmshTet, "2 10 20 30 40", "2 10 20 30 9001"),
                 "element 2 references node 9001");
  expect_invalid("negative.msh", replace(kGmshTet, "2 10 20 30 40", "2 10 20 30 -40"), "references node -40");
  expect_invalid("float.msh", replace(kGmshTet, "2 10 20 30 40", "2 10 20 30 40.0"), "'40.0'");
  expect_invalid("nan.msh", replace(kGmshTet, "1 0 0\n", "1 NaN 0\n"), "vertex 20 has a non-finite coordinate");
  expect_invalid("inf.msh", replace(kGmshTet, "1 0 0\n", "1 0 inf\n"), "non-finite");
  expect_invalid("dup.msh", replace(kGmshTet, "\n40\n", "\n10\n"), "node tag 10 is defined twice");
  expect_invalid("count.msh", replace(kGmshTet, "2 5 10 50", "2 6 10 50"), "declares 6 nodes");
  expect_invalid("noend.msh", replace(kGmshTet, "$EndElements\n", ""), "$EndElements");
  expect_invalid("unterminated.msh", std::string(kGmshTet) + "$Comments\nblah\n", "$EndComments");
  expect_invalid("trunc.msh", std::string(kGmshTet).substr(0, 120), "expected $EndNodes");
  expect_invalid("trunc2.msh", std::string(kGmshTet).substr(0, 100), "unexpected end of file, expected a coordinate");
}

// ---------------------------------------------------------------------------------------------
// Legacy VTK

const char* kVtkTet =
    "# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n"
    "0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 8\n4 0 1 2 3\n2 0 1\nCELL_TYPES 2\n10\n3\n"
    "CELL_DATA 2\nSCALARS id int 1\nLOOKUP_TABLE default\n5 6\n";

TEST(VolumeIoVtkLegacy, AsciiVersions2And5AndLineEndings) {
  std::string text = kVtkTet;
  for (size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at + 2)) {
    text.replace(at, 1, at % 3 ? "\r\n" : "\r");
  }
  VolumeMesh m = read_text("crlf.vtk", text);
  ASSERT_EQ(m.T.rows(), 1);
  EXPECT_EQ(m.T.row(0), Eigen::RowVector4i(0, 1, 2, 3));
  ASSERT_EQ(m.cell_data.size(), 1u);
  EXPECT_EQ(m.cell_data[0].values.rows(), 1);
  EXPECT_EQ(m.cell_data[0].values(0, 0), 5);

  const std::string v5 =
      "# vtk DataFile Version 5.1\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nFIELD FieldData 1\nTIME 1 1 double\n0.5\n"
      "POINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 3 6\nOFFSETS vtktypeint64\n0 2 6\n"
      "CONNECTIVITY vtktypeint64\n3 2\n0 1 2 3\nCELL_TYPES 2\n3 10\nPOINT_DATA 4\nVECTORS v%20x double\n"
      "0 0 0 1 1 1 2 2 2 3 3 3\nMETADATA\nINFORMATION 0\n\n";
  m = read_text("v5.vtk", v5);
  ASSERT_EQ(m.T.rows(), 1);
  EXPECT_EQ(m.T.row(0), Eigen::RowVector4i(0, 1, 2, 3));
  ASSERT_EQ(m.point_data.size(), 1u);
  EXPECT_EQ(m.point_data[0].name, "v x");
  EXPECT_EQ(m.point_data[0].values(3, 1), 3.0);
}

TEST(VolumeIoVtkLegacy, RejectsBadContent) {
  expect_invalid("poly.vtk", replace(kVtkTet, "UNSTRUCTURED_GRID", "POLYDATA"), "DATASET POLYDATA is not supported");
  expect_invalid("wedge.vtk", replace(kVtkTet, "10\n3\n", "13\n3\n"), "VTK cell type 13");
  expect_invalid("huge.vtk", replace(kVtkTet, "POINTS 4", "POINTS 1000000000000"), "1000000000000");
  expect_invalid("hugecells.vtk", replace(kVtkTet, "CELLS 2 8", "CELLS 2 4000000000"), "4000000000");
  expect_invalid("range.vtk", replace(kVtkTet, "4 0 1 2 3", "4 0 1 2 9001"), "cell 0 references point 9001 of 4");
  expect_invalid("negative.vtk", replace(kVtkTet, "4 0 1 2 3", "4 0 -1 2 3"), "references point -1");
  expect_invalid("float.vtk", replace(kVtkTet, "4 0 1 2 3", "4 0 1.5 2 3"), "'1.5'");
  expect_invalid("count.vtk", replace(kVtkTet, "4 0 1 2 3", "9 0 1 2 3"), "claims 9 points");
  expect_invalid("nan.vtk", replace(kVtkTet, "0 1 0 0", "0 nan 0 0"), "non-finite");
  expect_invalid("inf.vtk", replace(kVtkTet, "0 1 0 0", "0 inf 0 0"), "non-finite");
  expect_invalid("types.vtk", replace(kVtkTet, "CELL_TYPES 2", "CELL_TYPES 3"), "CELL_TYPES has 3 entries");
  expect_invalid("header.vtk", replace(kVtkTet, "# vtk DataFile", "# VTK data"), "not a legacy VTK file");
  expect_invalid("v9.vtk", replace(kVtkTet, "Version 3.0", "Version 9.0"), "version 9.0");
  expect_invalid("trunc.vtk", std::string(kVtkTet).substr(0, 100), "unexpected end of file");
  expect_invalid("data.vtk", replace(kVtkTet, "CELL_DATA 2", "CELL_DATA 7"), "CELL_DATA 7");

  // Binary data cut short and binary NaN.
  const std::string dir = scratch_dir();
  std::string bin = "# vtk DataFile Version 4.2\nt\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 2 double\n";
  bin += std::string(16, '\0');
  expect_invalid("binshort.vtk", bin, "expected 48 bytes of binary point coordinates");
  bin += std::string("\x7f\xf8\0\0\0\0\0\0", 8) + std::string(24, '\0');
  expect_invalid("binnan.vtk", bin, "point 0 has a non-finite coordinate");
}

// ---------------------------------------------------------------------------------------------
// VTU

TEST(VolumeIoVtu, ReadsEveryEncodingVtkWrites) {
  const std::string dir = scratch_dir();
  const VolumeMesh m = tet_mesh_with_fields();
  write_vtu(dir + "/ours.vtu", m);
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName((dir + "/ours.vtu").c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  ASSERT_EQ(grid->GetNumberOfCells(), 6);
  int variant = 0;
  for (const int mode : {0, 1, 2})  // ascii, inline binary, appended
    for (const bool compress : {false, true})
      for (const bool encode : {false, true})
        for (const int header : {32, 64}) {
          if (mode != 2 && !encode) continue;
          const std::string path = dir + "/variant" + std::to_string(variant++) + ".vtu";
          SCOPED_TRACE(path);
          vtkNew<vtkXMLUnstructuredGridWriter> writer;
          writer->SetFileName(path.c_str());
          writer->SetInputData(grid);
          writer->SetDataMode(mode);
          writer->SetEncodeAppendedData(encode);
          if (compress) writer->SetCompressorTypeToZLib();
          else writer->SetCompressorTypeToNone();
          if (header == 64) writer->SetHeaderTypeToUInt64();
          ASSERT_EQ(writer->Write(), 1);
          const VolumeMesh back = read_vtu(path);
          expect_same_geometry(m, back, mode == 0 ? 1e-9 : 0);
          EXPECT_EQ(back.point_data.size(), 2u);
          EXPECT_EQ(back.cell_data.size(), 2u);
        }
}

TEST(VolumeIoVtu, RejectsBadContent) {
  const std::string dir = scratch_dir();
  const std::string good = dir + "/good.vtu";
  write_vtu(good, mixed_mesh());
  const std::string text = read_file(good);
  const size_t at = text.find("NumberOfPoints=\"");
  ASSERT_NE(at, std::string::npos);
  std::string huge = text;
  huge.replace(at, std::string("NumberOfPoints=\"27\"").size(), "NumberOfPoints=\"1000000000000\"");
  expect_invalid("huge.vtu", huge, "1000000000000");
  std::string cells = text;
  const size_t c = cells.find("NumberOfCells=\"");
  cells.replace(c, std::string("NumberOfCells=\"10\"").size(), "NumberOfCells=\"-5\"");
  expect_invalid("negative.vtu", cells, "NumberOfCells");
  expect_invalid("notxml.vtu", "hello world\n", "not a VTK XML file");
  expect_invalid("badxml.vtu", "<VTKFile type=\"UnstructuredGrid\"><Piece </VTKFile>", "Error parsing XML");
  expect_invalid("cut.vtu", "<VTKFile type=\"UnstructuredGrid\"><Piece", "truncated");
  expect_invalid("poly.vtu",
                 "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\"><PolyData></PolyData></VTKFile>\n",
                 "Cannot find UnstructuredGrid element");

  // An ASCII file with an index out of range, NaN and an unsupported cell: built by hand.
  auto ascii = [](const std::string& coords, const std::string& connectivity, const std::string& type) {
    return "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
           "<UnstructuredGrid><Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">\n"
           "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">" +
           coords +
           "</DataArray></Points>\n<Cells>\n"
           "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">" +
           connectivity +
           "</DataArray>\n"
           "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4</DataArray>\n"
           "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">" +
           type + "</DataArray>\n</Cells></Piece></UnstructuredGrid></VTKFile>\n";
  };
  const std::string coords = "0 0 0 1 0 0 0 1 0 0 0 1";
  const VolumeMesh ok = read_text("ok.vtu", ascii(coords, "0 1 2 3", "10"));
  EXPECT_EQ(ok.T.rows(), 1);
  expect_invalid("range.vtu", ascii(coords, "0 1 2 9001", "10"), "cell 0 references point 9001 of 4");
  expect_invalid("negative.vtu", ascii(coords, "0 -1 2 3", "10"), "references point -1");
  expect_invalid("nan.vtu", ascii("0 0 0 1 nan 0 0 1 0 0 0 1", "0 1 2 3", "10"), "non-finite");
  expect_invalid("inf.vtu", ascii("0 0 0 1 inf 0 0 1 0 0 0 1", "0 1 2 3", "10"), "non-finite");
  expect_invalid("pyramid.vtu", ascii(coords, "0 1 2 3", "14"), "VTK cell type 14");
}

// ---------------------------------------------------------------------------------------------
// Writers and checks

TEST(VolumeIoWrite, MissingDirectoryThrowsIoErrorAndCreatesNothing) {
  const std::string dir = scratch_dir();
  const VolumeMesh m = mixed_mesh();
  for (const std::string ext : {".vtu", ".vtk", ".mesh", ".msh", ".inp"}) {
    const std::string path = dir + "/missing/out" + ext;
    EXPECT_THROW_NAMING(write_volume_mesh(path, m), IoError, path);
    EXPECT_FALSE(exists(dir + "/missing"));
  }
  EXPECT_THROW_NAMING(write_vtp(dir + "/missing/out.vtp", m.V, Eigen::MatrixXi(0, 3)), IoError, "missing");
  EXPECT_THROW_NAMING(write_volume_mesh(dir + "/out.stl", m), InvalidInput, "out.stl");
  EXPECT_THROW_NAMING(read_volume_mesh(dir + "/out.obj"), InvalidInput, "out.obj");
  EXPECT_EQ(entries(dir), 0u);
}

TEST(VolumeIoWrite, InvalidMeshIsRejectedAndNothingWritten) {
  const std::string dir = scratch_dir();
  VolumeMesh m = mixed_mesh();
  m.H(1, 5) = 27;
  for (const std::string ext : {".vtu", ".vtk", ".mesh", ".msh", ".inp"})
    EXPECT_THROW_NAMING(write_volume_mesh(dir + "/bad" + ext, m), InvalidInput, "hexahedron 1 references vertex 27 of 27");
  EXPECT_EQ(entries(dir), 0u);
}

TEST(VolumeIoCheck, NamesTheFirstBadElement) {
  VolumeMesh m = mixed_mesh();
  EXPECT_NO_THROW(check_volume_mesh(m, "x.vtu"));
  m.T(1, 2) = -1;
  EXPECT_THROW_NAMING(check_volume_mesh(m, "x.vtu"), InvalidInput, "x.vtu: tetrahedron 1 references vertex -1 of 27");
  m = mixed_mesh();
  m.V(5, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW_NAMING(check_volume_mesh(m, "x.vtu"), InvalidInput, "vertex 5 has a non-finite coordinate");
  m = mixed_mesh();
  m.cell_data.push_back(Field{"f", Eigen::MatrixXd(3, 1), false});
  EXPECT_THROW_NAMING(check_volume_mesh(m, "x.vtu"), InvalidInput, "cell field 'f' has 3 rows, expected 10");
  m = mixed_mesh();
  m.point_data.push_back(Field{"g", Eigen::MatrixXd(26, 2), false});
  EXPECT_THROW_NAMING(check_volume_mesh(m, "x.vtu"), InvalidInput, "point field 'g' has 26 rows, expected 27");
}

}  // namespace
}  // namespace polyhex
