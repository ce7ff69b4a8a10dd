// VTK XML (.vtu, .vtp) through the VTK library; the only file of polyhex that includes VTK I/O headers.
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <charconv>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "io/text_scanner.h"

namespace polyhex {
using namespace io_detail;

namespace {

/// Collects VTK's error text instead of printing it; only the first error is kept.
class CapturingOutputWindow : public vtkOutputWindow {
 public:
  static CapturingOutputWindow* New();
  vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow)
  void DisplayText(const char*) override {}
  void DisplayErrorText(const char* text) override { record(text); }
  void DisplayWarningText(const char*) override {}
  void DisplayGenericWarningText(const char*) override {}
  void DisplayDebugText(const char*) override {}
  void record(const char* text) {
    if (error.empty() && text) error = one_line(text);
  }
  std::string error;

 private:
  // "ERROR: In file, line n\nvtkClass (0x...): message\n\n" -> "message" on one line.
  static std::string one_line(std::string s) {
    const size_t nl = s.find('\n');
    if (s.rfind("ERROR: In ", 0) == 0 && nl != std::string::npos) s = s.substr(nl + 1);
    const size_t colon = s.find("): ");
    if (colon != std::string::npos && colon < 80) s = s.substr(colon + 3);
    for (char& c : s)
      if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s.substr(0, 300);
  }
};
vtkStandardNewMacro(CapturingOutputWindow);

/// Routes VTK's messages into a CapturingOutputWindow while alive, and listens to `algorithm`'s
/// ErrorEvent (which VTK sends instead of printing when someone observes it).
class VtkErrors {
 public:
  explicit VtkErrors(vtkObject* algorithm) {
    previous_ = vtkOutputWindow::GetInstance();
    vtkOutputWindow::SetInstance(window_);
    // VTK 9 also sends errors to its logger, which prints them on stderr.
    verbosity_ = vtkLogger::GetCurrentVerbosityCutoff();
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
    observer_->SetClientData(window_.GetPointer());
    observer_->SetCallback([](vtkObject*, unsigned long, void* client, void* call) {
      static_cast<CapturingOutputWindow*>(client)->record(static_cast<const char*>(call));
    });
    algorithm->AddObserver(vtkCommand::ErrorEvent, observer_);
  }
  ~VtkErrors() {
    vtkOutputWindow::SetInstance(previous_);
    vtkLogger::SetStderrVerbosity(verbosity_);
  }
  VtkErrors(const VtkErrors&) = delete;
  VtkErrors& operator=(const VtkErrors&) = delete;
  const std::string& error() const { return window_->error; }

 private:
  vtkSmartPointer<vtkOutputWindow> previous_;
  vtkLogger::Verbosity verbosity_;
  vtkNew<CapturingOutputWindow> window_;
  vtkNew<vtkCallbackCommand> observer_;
};

bool integral(int vtk_type) {
  switch (vtk_type) {
    case VTK_CHAR: case VTK_SIGNED_CHAR: case VTK_UNSIGNED_CHAR: case VTK_SHORT: case VTK_UNSIGNED_SHORT:
    case VTK_INT: case VTK_UNSIGNED_INT: case VTK_LONG: case VTK_UNSIGNED_LONG: case VTK_LONG_LONG:
    case VTK_UNSIGNED_LONG_LONG: case VTK_ID_TYPE:
      return true;
    default:
      return false;
  }
}

/// Before VTK allocates anything: every NumberOfPoints / NumberOfCells attribute of the XML header
/// must be a count that the file (even zlib-compressed 1000 to 1) can hold.
void check_xml_counts(const std::string& bytes, const std::string& path) {
  const size_t end = std::min(bytes.find("<AppendedData"), bytes.size());
  const std::string_view head(bytes.data(), end);
  if (head.find("<VTKFile") == std::string_view::npos)
    throw InvalidInput(located(path, 0, "not a VTK XML file (no <VTKFile> element)"));
  // Appended data is read by offset, so a file cut in its closing tags would pass unnoticed.
  const size_t last = bytes.find_last_not_of(" \t\r\n");
  const std::string_view closing = "</VTKFile>";
  if (last == std::string::npos || last + 1 < closing.size() ||
      std::string_view(bytes).substr(last + 1 - closing.size(), closing.size()) != closing)
    throw InvalidInput(located(path, 0, "the file is truncated: it does not end with </VTKFile>"));
  const double budget = 1000.0 * static_cast<double>(bytes.size()) + 1024.0 * 1024.0;
  for (const auto& [attribute, min_bytes] : {std::pair<std::string_view, double>{"NumberOfPoints", 12.0},
                                             std::pair<std::string_view, double>{"NumberOfCells", 1.0}}) {
    for (size_t at = head.find(attribute); at != std::string_view::npos; at = head.find(attribute, at + 1)) {
      size_t p = at + attribute.size();
      while (p < head.size() && std::isspace(static_cast<unsigned char>(head[p]))) ++p;
      if (p >= head.size() || head[p] != '=') continue;
      ++p;
      while (p < head.size() && std::isspace(static_cast<unsigned char>(head[p]))) ++p;
      if (p >= head.size() || (head[p] != '"' && head[p] != '\'')) continue;
      const char quote = head[p++];
      const size_t close = head.find(quote, p);
      if (close == std::string_view::npos) throw InvalidInput(located(path, 0, "unterminated " + std::string(attribute)));
      const std::string_view value = head.substr(p, close - p);
      int64_t n = 0;
      const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
      if (ec != std::errc() || ptr != value.data() + value.size() || n < 0)
        throw InvalidInput(located(path, 0, std::string(attribute) + "=\"" + std::string(value.substr(0, 40)) +
                                                "\" is not a count"));
      if (static_cast<double>(n) * min_bytes > budget || n > std::numeric_limits<int>::max())
        throw InvalidInput(located(path, 0,
                                   "the header claims " + std::to_string(n) + " " +
                                       (attribute == "NumberOfPoints" ? "points" : "cells") + ", more than the " +
                                       std::to_string(bytes.size()) + "-byte file can hold"));
    }
  }
}

Field to_field(vtkDataArray* a, const std::vector<vtkIdType>* rows) {
  Field f;
  f.name = a->GetName() ? a->GetName() : "";
  f.integer = integral(a->GetDataType());
  const int comps = a->GetNumberOfComponents();
  const vtkIdType n = rows ? static_cast<vtkIdType>(rows->size()) : a->GetNumberOfTuples();
  f.values.resize(n, comps);
  for (vtkIdType r = 0; r < n; ++r) {
    const vtkIdType t = rows ? (*rows)[static_cast<size_t>(r)] : r;
    for (int k = 0; k < comps; ++k) f.values(r, k) = a->GetComponent(t, k);
  }
  return f;
}

vtkSmartPointer<vtkDataArray> to_array(const Field& f) {
  vtkSmartPointer<vtkDataArray> a;
  if (f.integer) a = vtkSmartPointer<vtkIntArray>::New();
  else a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(f.name.c_str());
  a->SetNumberOfComponents(static_cast<int>(f.values.cols()));
  a->SetNumberOfTuples(f.values.rows());
  for (Eigen::Index r = 0; r < f.values.rows(); ++r)
    for (Eigen::Index k = 0; k < f.values.cols(); ++k)
      a->SetComponent(r, static_cast<int>(k), f.integer ? std::round(f.values(r, k)) : f.values(r, k));
  return a;
}

vtkNew<vtkPoints> to_points(const Eigen::MatrixX3d& V) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(V.rows());
  for (Eigen::Index i = 0; i < V.rows(); ++i) points->SetPoint(i, V(i, 0), V(i, 1), V(i, 2));
  return points;
}

void check_fields(const std::vector<Field>& fields, Eigen::Index rows, const char* kind, const std::string& path) {
  for (const Field& f : fields)
    if (f.values.rows() != rows || f.values.cols() < 1)
      throw InvalidInput(located(path, 0,
                                 std::string(kind) + " field '" + f.name + "' is " + std::to_string(f.values.rows()) +
                                     " x " + std::to_string(f.values.cols()) + ", expected " + std::to_string(rows) +
                                     " rows"));
}

/// Writes `data` with `writer` into an AtomicFile at `path`.
template <typename Writer>
void write_atomically(const std::string& path, vtkDataObject* data) {
  AtomicFile file(path, true);
  file.stream().close();  // VTK opens the temporary itself
  vtkNew<Writer> writer;
  VtkErrors errors(writer);
  writer->SetFileName(file.temporary_path().c_str());
  writer->SetInputData(data);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetCompressorTypeToZLib();
  const int ok = writer->Write();
  if (!ok || writer->GetErrorCode() != 0 || !errors.error().empty())
    throw IoError("cannot write " + path + ": " + (errors.error().empty() ? "VTK writer failed" : errors.error()));
  file.commit();
}

}  // namespace

VolumeMesh read_vtu(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  check_xml_counts(bytes, path);

  vtkNew<vtkXMLUnstructuredGridReader> reader;
  vtkUnstructuredGrid* grid = nullptr;
  {
    VtkErrors errors(reader);
    // Read from the bytes already loaded, so what was checked is what is parsed.
    reader->ReadFromInputStringOn();
    reader->SetInputString(bytes);
    reader->Update();
    grid = reader->GetOutput();
    if (!errors.error().empty())
      throw InvalidInput(located(path, 0, "not a readable VTK XML unstructured grid: " + errors.error()));
  }
  if (!grid || !grid->GetPoints()) {
    if (grid && grid->GetNumberOfPoints() == 0 && grid->GetNumberOfCells() == 0) return volume_mesh(TetMesh{});
    throw InvalidInput(located(path, 0, "not a readable VTK XML unstructured grid"));
  }

  VolumeMesh mesh;
  const vtkIdType np = grid->GetNumberOfPoints();
  mesh.V.resize(np, 3);
  for (vtkIdType i = 0; i < np; ++i) {
    double p[3];
    grid->GetPoint(i, p);
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[k]))
        throw InvalidInput(located(path, 0, "point " + std::to_string(i) + " has a non-finite coordinate"));
      mesh.V(i, k) = p[k];
    }
  }
  const vtkIdType nc = grid->GetNumberOfCells();
  std::vector<vtkIdType> tets, hexes;
  for (vtkIdType c = 0; c < nc; ++c) {
    const int type = grid->GetCellType(c);
    if (type == VTK_TETRA) tets.push_back(c);
    else if (type == VTK_HEXAHEDRON) hexes.push_back(c);
    else if (type < 1 || type > 9)
      throw InvalidInput(located(path, 0,
                                 "cell " + std::to_string(c) + " has VTK cell type " + std::to_string(type) +
                                     ", not supported: only tetrahedra (10) and hexahedra (12) are read"));
  }
  mesh.T.resize(static_cast<Eigen::Index>(tets.size()), 4);
  mesh.H.resize(static_cast<Eigen::Index>(hexes.size()), 8);
  vtkNew<vtkIdList> ids;
  auto fill = [&](const std::vector<vtkIdType>& cells, auto& out, int k) {
    for (size_t r = 0; r < cells.size(); ++r) {
      grid->GetCellPoints(cells[r], ids);
      if (ids->GetNumberOfIds() != k)
        throw InvalidInput(located(path, 0,
                                   "cell " + std::to_string(cells[r]) + " has " + std::to_string(ids->GetNumberOfIds()) +
                                       " points, expected " + std::to_string(k)));
      for (int j = 0; j < k; ++j) {
        const vtkIdType v = ids->GetId(j);
        if (v < 0 || v >= np)
          throw InvalidInput(located(path, 0,
                                     "cell " + std::to_string(cells[r]) + " references point " + std::to_string(v) +
                                         " of " + std::to_string(np)));
        out(static_cast<Eigen::Index>(r), j) = static_cast<int>(v);
      }
    }
  };
  fill(tets, mesh.T, 4);
  fill(hexes, mesh.H, 8);

  vtkPointData* pd = grid->GetPointData();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
    if (vtkDataArray* array = pd->GetArray(a); array && array->GetNumberOfTuples() == np)
      mesh.point_data.push_back(to_field(array, nullptr));
  std::vector<vtkIdType> kept = tets;
  kept.insert(kept.end(), hexes.begin(), hexes.end());
  vtkCellData* cd = grid->GetCellData();
  for (int a = 0; a < cd->GetNumberOfArrays(); ++a)
    if (vtkDataArray* array = cd->GetArray(a); array && array->GetNumberOfTuples() == nc)
      mesh.cell_data.push_back(to_field(array, &kept));
  return mesh;
}

void write_vtu(const std::string& path, const VolumeMesh& mesh) {
  check_volume_mesh(mesh, path);
  const Eigen::Index nt = mesh.T.rows(), nh = mesh.H.rows();
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(to_points(mesh.V));
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  vtkNew<vtkUnsignedCharArray> types;
  offsets->SetNumberOfValues(nt + nh + 1);
  connectivity->SetNumberOfValues(4 * nt + 8 * nh);
  types->SetNumberOfValues(nt + nh);
  vtkIdType o = 0;
  offsets->SetValue(0, 0);
  for (Eigen::Index c = 0; c < nt; ++c) {
    for (int k = 0; k < 4; ++k) connectivity->SetValue(o++, mesh.T(c, k));
    offsets->SetValue(c + 1, o);
    types->SetValue(c, VTK_TETRA);
  }
  for (Eigen::Index c = 0; c < nh; ++c) {
    for (int k = 0; k < 8; ++k) connectivity->SetValue(o++, mesh.H(c, k));
    offsets->SetValue(nt + c + 1, o);
    types->SetValue(nt + c, VTK_HEXAHEDRON);
  }
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  grid->SetCells(types, cells);
  for (const Field& f : mesh.point_data) grid->GetPointData()->AddArray(to_array(f));
  for (const Field& f : mesh.cell_data) grid->GetCellData()->AddArray(to_array(f));
  write_atomically<vtkXMLUnstructuredGridWriter>(path, grid);
}

void write_vtp(const std::string& path, const Eigen::MatrixX3d& V, const Eigen::MatrixXi& polygons,
               const std::vector<Field>& point_data, const std::vector<Field>& cell_data) {
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    if (!V.row(i).allFinite())
      throw InvalidInput(located(path, 0, "vertex " + std::to_string(i) + " has a non-finite coordinate"));
  for (Eigen::Index c = 0; c < polygons.rows(); ++c)
    for (Eigen::Index k = 0; k < polygons.cols(); ++k)
      if (polygons(c, k) < 0 || polygons(c, k) >= V.rows())
        throw InvalidInput(located(path, 0,
                                   "polygon " + std::to_string(c) + " references vertex " +
                                       std::to_string(polygons(c, k)) + " of " + std::to_string(V.rows())));
  check_fields(point_data, V.rows(), "point", path);
  check_fields(cell_data, polygons.rows(), "cell", path);

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(to_points(V));
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  const Eigen::Index n = polygons.rows(), k = polygons.cols();
  offsets->SetNumberOfValues(n + 1);
  connectivity->SetNumberOfValues(n * k);
  for (Eigen::Index c = 0; c <= n; ++c) offsets->SetValue(c, c * k);
  for (Eigen::Index c = 0; c < n; ++c)
    for (Eigen::Index j = 0; j < k; ++j) connectivity->SetValue(c * k + j, polygons(c, j));
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  poly->SetPolys(polys);
  for (const Field& f : point_data) poly->GetPointData()->AddArray(to_array(f));
  for (const Field& f : cell_data) poly->GetCellData()->AddArray(to_array(f));
  write_atomically<vtkXMLPolyDataWriter>(path, poly);
}

}  // namespace polyhex
