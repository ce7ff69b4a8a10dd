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
#include <new>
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

/// At most 40 characters of `s`, control characters replaced, for messages.
std::string printable(std::string_view s) {
  std::string out(s.substr(0, 40));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < ' ') c = '?';
  return out;
}

/// Before VTK allocates anything: every NumberOfPoints / NumberOfCells attribute of the XML header
/// must be a count that the file (even zlib-compressed 1000 to 1) can hold.
void check_xml_counts(const std::string& bytes, const std::string& path) {
  const size_t end = std::min(bytes.find("<AppendedData"), bytes.size());  // raw binary after it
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
  // Points and cells first: the components and tuples of arrays are bounded by them.
  double largest = 1;
  const std::pair<std::string_view, double> limits[] = {
      {"NumberOfPoints", 12.0}, {"NumberOfCells", 1.0}, {"NumberOfTuples", 1.0}, {"NumberOfComponents", 0.0}};
  for (const auto& [attribute, min_bytes] : limits) {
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
        throw InvalidInput(located(path, 0, std::string(attribute) + "=\"" + printable(value) +
                                                "\" is not a count"));
      // Each component of each point or cell takes at least a byte (compressed).
      const double bytes_needed = min_bytes > 0 ? static_cast<double>(n) * min_bytes : static_cast<double>(n) * largest;
      if (bytes_needed > budget || n > std::numeric_limits<int>::max())
        throw InvalidInput(located(path, 0,
                                   std::string(attribute) + "=\"" + std::to_string(n) + "\": more than the " +
                                       std::to_string(bytes.size()) + "-byte file can hold"));
      if (min_bytes > 0) largest = std::max(largest, static_cast<double>(n));
    }
  }
}

/// The value of attribute `name` in the tag text `tag` ("" when absent).
std::string attribute_of(std::string_view tag, std::string_view name) {
  for (size_t at = tag.find(name); at != std::string_view::npos; at = tag.find(name, at + 1)) {
    if (at > 0 && !std::isspace(static_cast<unsigned char>(tag[at - 1]))) continue;
    size_t p = at + name.size();
    while (p < tag.size() && std::isspace(static_cast<unsigned char>(tag[p]))) ++p;
    if (p >= tag.size() || tag[p] != '=') continue;
    ++p;
    while (p < tag.size() && std::isspace(static_cast<unsigned char>(tag[p]))) ++p;
    if (p >= tag.size() || (tag[p] != '"' && tag[p] != '\'')) continue;
    const size_t close = tag.find(tag[p], p + 1);
    if (close == std::string_view::npos) return "";
    return std::string(tag.substr(p + 1, close - p - 1));
  }
  return "";
}

/// Decodes base64 from `text` until `n` bytes are out or the text stops being base64.
std::string base64_prefix(std::string_view text, size_t n) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  uint32_t bits = 0;
  int count = 0;
  for (char c : text) {
    const int v = value(c);
    if (v < 0) break;
    bits = (bits << 6) | static_cast<uint32_t>(v);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out += static_cast<char>((bits >> count) & 0xff);
      if (out.size() == n) break;
    }
  }
  return out;
}

/// VTK allocates what the binary headers of the data arrays claim (the number of compressed blocks,
/// the block size) before checking them against the file; check them first.
void check_binary_headers(const std::string& bytes, std::string_view head, const std::string& path) {
  const size_t root = head.find("<VTKFile");
  const std::string_view root_tag = head.substr(root, head.find('>', root) - root);
  const bool compressed = !attribute_of(root_tag, "compressor").empty();
  const size_t word = attribute_of(root_tag, "header_type") == "UInt64" ? 8 : 4;
  const bool big_endian = attribute_of(root_tag, "byte_order") == "BigEndian";
  const double budget = 1000.0 * static_cast<double>(bytes.size()) + 1024.0 * 1024.0;

  // Appended data starts after the '_' that follows <AppendedData ...>.
  size_t appended = std::string::npos;
  bool appended_raw = true;
  if (const size_t a = bytes.find("<AppendedData", head.size()); a != std::string::npos) {
    const size_t close = bytes.find('>', a);
    if (close == std::string::npos) throw InvalidInput(located(path, 0, "the file is truncated in <AppendedData>"));
    appended_raw = attribute_of(std::string_view(bytes).substr(a, close - a), "encoding") != "base64";
    appended = bytes.find('_', close);
    if (appended != std::string::npos) ++appended;
  }
  auto words = [&](std::string_view raw, size_t n) {
    std::vector<uint64_t> out;
    for (size_t i = 0; i + word <= raw.size() && out.size() < n; i += word) {
      uint64_t v = 0;
      for (size_t b = 0; b < word; ++b) {
        const auto byte = static_cast<unsigned char>(raw[i + (big_endian ? b : word - 1 - b)]);
        v = (v << 8) | byte;
      }
      out.push_back(v);
    }
    return out;
  };
  for (size_t at = head.find("<DataArray"); at != std::string_view::npos; at = head.find("<DataArray", at + 1)) {
    const size_t close = head.find('>', at);
    if (close == std::string_view::npos) break;
    const std::string_view tag = head.substr(at, close - at);
    const std::string format = attribute_of(tag, "format");
    std::string header;
    const size_t need = (compressed ? 3 : 1) * word;
    if (format == "binary") {
      size_t p = close + 1;
      while (p < head.size() && std::isspace(static_cast<unsigned char>(head[p]))) ++p;
      header = base64_prefix(head.substr(std::min(p, head.size())), need);
    } else if (format == "appended") {
      const std::string offset_text = attribute_of(tag, "offset");
      uint64_t offset = 0;
      const auto [ptr, ec] = std::from_chars(offset_text.data(), offset_text.data() + offset_text.size(), offset);
      if (ec != std::errc() || ptr != offset_text.data() + offset_text.size() || appended == std::string::npos ||
          offset >= bytes.size() - appended)
        throw InvalidInput(located(path, 0, "a DataArray has an invalid appended-data offset \"" +
                                                printable(offset_text) + "\""));
      const std::string_view data = std::string_view(bytes).substr(appended + offset);
      header = appended_raw ? std::string(data.substr(0, need)) : base64_prefix(data, need);
    } else {
      continue;
    }
    const std::vector<uint64_t> w = words(header, need / word);
    const std::string name = attribute_of(tag, "Name");
    if (w.size() * word < need)
      throw InvalidInput(located(path, 0, "the file is truncated in the data of array '" + printable(name) + "'"));
    const double file = static_cast<double>(bytes.size());
    if (compressed ? (static_cast<double>(w[0]) * static_cast<double>(word) > file ||
                      static_cast<double>(w[1]) > budget || w[2] > w[1] ||
                      static_cast<double>(w[0]) * static_cast<double>(w[1]) > budget)
                   : static_cast<double>(w[0]) > file)
      throw InvalidInput(located(path, 0, "the data header of array '" + printable(name) +
                                              "' claims more data than the file can hold"));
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
  check_binary_headers(bytes, std::string_view(bytes).substr(0, std::min(bytes.find("<AppendedData"), bytes.size())),
                       path);

  vtkNew<vtkXMLUnstructuredGridReader> reader;
  vtkUnstructuredGrid* grid = nullptr;
  {
    VtkErrors errors(reader);
    // Read from the bytes already loaded, so what was checked is what is parsed.
    reader->ReadFromInputStringOn();
    reader->SetInputString(bytes);
    try {
      reader->Update();
    } catch (const std::bad_alloc&) {  // VTK sizes the connectivity by the last offset it reads
      throw InvalidInput(located(path, 0, "corrupt data: VTK ran out of memory reading it"));
    } catch (const std::exception& e) {
      throw InvalidInput(located(path, 0, std::string("not a readable VTK XML unstructured grid: ") + e.what()));
    }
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
