// Legacy VTK (.vtk) unstructured grids, ASCII and big-endian BINARY, versions up to 5.1; our own parser.
#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "io/text_scanner.h"

namespace polyhex {
using namespace io_detail;

namespace {

constexpr int kVtkTetra = 10, kVtkHexahedron = 12;

std::string shown(std::string_view token) {
  std::string s(1, '\'');
  s.append(token.substr(0, 40));
  s += '\'';
  return s;
}

/// Legacy names escape spaces and other special characters as %XX.
std::string decode_name(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(std::string(s.substr(i + 1, 2)), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::string encode_name(const std::string& s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s) {
    if (c <= ' ' || c > '~' || c == '%') {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out.empty() ? "unnamed" : out;
}

/// A data type of the legacy format: its binary size, and whether it is read as an integer.
struct DataType {
  int bytes = 0;  // 0: not supported
  bool integer = false, is_signed = true;
};

DataType data_type(std::string_view name) {
  struct Entry {
    const char* name;
    DataType type;
  };
  static const Entry table[] = {
      {"unsigned_char", {1, true, false}}, {"char", {1, true, true}},           {"signed_char", {1, true, true}},
      {"unsigned_short", {2, true, false}}, {"short", {2, true, true}},         {"unsigned_int", {4, true, false}},
      {"int", {4, true, true}},             {"unsigned_long", {8, true, false}}, {"long", {8, true, true}},
      {"vtktypeint8", {1, true, true}},     {"vtktypeuint8", {1, true, false}},  {"vtktypeint16", {2, true, true}},
      {"vtktypeuint16", {2, true, false}},  {"vtktypeint32", {4, true, true}},   {"vtktypeuint32", {4, true, false}},
      {"vtktypeint64", {8, true, true}},    {"vtktypeuint64", {8, true, false}}, {"vtkidtype", {8, true, true}},
      {"float", {4, false, true}},          {"double", {8, false, true}},        {"vtktypefloat32", {4, false, true}},
      {"vtktypefloat64", {8, false, true}},
  };
  for (const Entry& e : table)
    if (iequals(name, e.name)) return e.type;
  return {};
}

/// Thrown inside the attribute parser for data we do not read (string arrays, bits); the mesh is
/// complete by then, so the reader stops there and returns what it has.
struct Unsupported {};

class Reader {
 public:
  Reader(const std::string& bytes, const std::string& path) : text_(bytes), scanner_(text_, path), path_(path) {}

  bool next(std::string_view& token) {
    while (i_ >= tokens_.size()) {
      std::string_view line;
      if (!scanner_.next(line)) return false;
      tokens_ = split_tokens(line);
      i_ = 0;
    }
    token = tokens_[i_++];
    return true;
  }
  bool peek(std::string_view& token) {
    if (!next(token)) return false;
    --i_;
    return true;
  }
  std::string_view expect(const std::string& what) {
    std::string_view token;
    if (!next(token)) fail("unexpected end of file, expected " + what);
    return token;
  }
  int64_t integer(const std::string& what) { return parse_integer(expect(what), scanner_, what.c_str()); }
  std::string_view line() {  // the rest of the current line, or the next line
    std::string_view l;
    if (i_ < tokens_.size()) {
      const char* begin = tokens_[i_].data();
      const char* end = tokens_.back().data() + tokens_.back().size();
      tokens_.clear();
      i_ = 0;
      return std::string_view(begin, static_cast<size_t>(end - begin));
    }
    tokens_.clear();
    i_ = 0;
    if (!scanner_.next(l)) fail("unexpected end of file");
    return l;
  }
  [[noreturn]] void fail(const std::string& message) const { scanner_.fail(message); }
  const LineScanner& where() const { return scanner_; }
  size_t line_number() const { return scanner_.line_number(); }
  size_t size() const { return text_.size(); }
  void set_binary(bool b) { binary_ = b; }
  bool binary() const { return binary_; }

  /// `n` values of `type` as doubles (ASCII or big-endian binary).
  std::vector<double> reals(int64_t n, const DataType& type, const std::string& what) {
    std::vector<double> out;
    check_count(n, binary_ ? type.bytes : 2, size(), path_, line_number(), what.c_str());
    out.reserve(static_cast<size_t>(n));
    if (!binary_) {
      for (int64_t i = 0; i < n; ++i) out.push_back(parse_double(expect(what), scanner_, what.c_str()));
      return out;
    }
    const char* p = binary_block(n, type, what);
    for (int64_t i = 0; i < n; ++i) out.push_back(decode_real(p + i * type.bytes, type));
    end_binary_block(n, type);
    return out;
  }
  /// `n` integer values of `type`.
  std::vector<int64_t> integers(int64_t n, const DataType& type, const std::string& what) {
    if (!type.integer) fail(what + " must be of an integer type");
    std::vector<int64_t> out;
    check_count(n, binary_ ? type.bytes : 2, size(), path_, line_number(), what.c_str());
    out.reserve(static_cast<size_t>(n));
    if (!binary_) {
      for (int64_t i = 0; i < n; ++i) out.push_back(parse_integer(expect(what), scanner_, what.c_str()));
      return out;
    }
    const char* p = binary_block(n, type, what);
    for (int64_t i = 0; i < n; ++i) out.push_back(decode_integer(p + i * type.bytes, type));
    end_binary_block(n, type);
    return out;
  }
  /// Skips `n` values whose binary form is `binary_bytes` each and whose ASCII form is a number.
  void skip_values(int64_t n, int binary_bytes, const std::string& what) {
    check_count(n, binary_ ? binary_bytes : 2, size(), path_, line_number(), what.c_str());
    if (!binary_) {
      for (int64_t i = 0; i < n; ++i) parse_double(expect(what), scanner_, what.c_str());
      return;
    }
    DataType raw{binary_bytes, true, false};
    binary_block(n, raw, what);
    end_binary_block(n, raw);
  }
  /// METADATA blocks end at an empty line.
  void skip_metadata() {
    tokens_.clear();
    i_ = 0;
    std::string_view l;
    while (scanner_.next(l))
      if (l.find_first_not_of(" \t") == std::string_view::npos) return;
  }

 private:
  // Binary data starts right after the line ending of its header line.
  const char* binary_block(int64_t n, const DataType& type, const std::string& what) {
    if (i_ < tokens_.size()) fail("unexpected " + shown(tokens_[i_]) + " before the binary data of " + what);
    block_start_ = scanner_.offset();
    const uint64_t bytes = static_cast<uint64_t>(n) * static_cast<uint64_t>(type.bytes);
    if (block_start_ + bytes > text_.size())
      fail("the file is truncated: expected " + std::to_string(bytes) + " bytes of binary " + what + ", " +
           std::to_string(text_.size() - block_start_) + " left");
    return text_.data() + block_start_;
  }
  void end_binary_block(int64_t n, const DataType& type) {
    const size_t end = block_start_ + static_cast<size_t>(n) * static_cast<size_t>(type.bytes);
    std::string_view l;
    tokens_.clear();
    i_ = 0;
    while (scanner_.offset() < end) {
      if (!scanner_.next(l)) break;
      const size_t start = static_cast<size_t>(l.data() - text_.data());
      if (start + l.size() > end) tokens_ = split_tokens(text_.substr(end, start + l.size() - end));
    }
  }
  static uint64_t big_endian(const char* p, int bytes) {
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v = (v << 8) | static_cast<unsigned char>(p[i]);
    return v;
  }
  static int64_t decode_integer(const char* p, const DataType& type) {
    const uint64_t v = big_endian(p, type.bytes);
    if (!type.is_signed || type.bytes == 8) return static_cast<int64_t>(v);  // huge uint64 becomes negative: rejected
    const int shift = 64 - 8 * type.bytes;
    return static_cast<int64_t>(v << shift) >> shift;
  }
  static double decode_real(const char* p, const DataType& type) {
    if (type.integer) return static_cast<double>(decode_integer(p, type));
    const uint64_t v = big_endian(p, type.bytes);
    if (type.bytes == 4) return static_cast<double>(std::bit_cast<float>(static_cast<uint32_t>(v)));
    return std::bit_cast<double>(v);
  }

  std::string_view text_;
  LineScanner scanner_;
  std::string path_;
  std::vector<std::string_view> tokens_;
  size_t i_ = 0, block_start_ = 0;
  bool binary_ = false;
};

/// Reads the attributes after POINT_DATA n or CELL_DATA n into `fields` (rows of the file).
/// Returns the keyword that ended the block ("" at the end of the file).
std::string read_attributes(Reader& in, int64_t rows, std::vector<Field>& fields) {
  auto make_field = [&](std::string name, const std::vector<double>& values, int64_t comps, bool integer) {
    Field f{std::move(name), Eigen::MatrixXd(rows, comps), integer};
    for (int64_t r = 0; r < rows; ++r)
      for (int64_t k = 0; k < comps; ++k) f.values(r, k) = values[static_cast<size_t>(r * comps + k)];
    fields.push_back(std::move(f));
  };
  auto typed = [&](std::string_view type_name, const std::string& what) {
    const DataType type = data_type(type_name);
    if (type.bytes == 0) {
      if (iequals(type_name, "bit") && !in.binary()) return DataType{1, true, false};
      throw Unsupported{};
    }
    (void)what;
    return type;
  };
  std::string_view key;
  while (in.next(key)) {
    if (iequals(key, "POINT_DATA") || iequals(key, "CELL_DATA")) return std::string(key);
    if (iequals(key, "SCALARS")) {
      const std::string name = decode_name(in.expect("the name of SCALARS"));
      const DataType type = typed(in.expect("the type of SCALARS " + name), name);
      int64_t comps = 1;
      std::string_view t;
      if (in.peek(t) && !iequals(t, "LOOKUP_TABLE")) comps = in.integer("the number of components of " + name);
      if (comps < 1 || comps > 4) in.fail("SCALARS " + name + " has " + std::to_string(comps) + " components (1 to 4)");
      if (in.peek(t) && iequals(t, "LOOKUP_TABLE")) {
        in.expect("LOOKUP_TABLE");
        in.expect("the lookup table name");
      }
      const auto values = in.reals(rows * comps, type, "values of " + name);
      make_field(name, values, comps, type.integer);
    } else if (iequals(key, "VECTORS") || iequals(key, "NORMALS") || iequals(key, "TENSORS") ||
               iequals(key, "TENSORS6")) {
      const int64_t comps = iequals(key, "TENSORS") ? 9 : iequals(key, "TENSORS6") ? 6 : 3;
      const std::string name = decode_name(in.expect("the name of " + std::string(key)));
      const DataType type = typed(in.expect("the type of " + name), name);
      const auto values = in.reals(rows * comps, type, "values of " + name);
      make_field(name, values, comps, type.integer);
    } else if (iequals(key, "TEXTURE_COORDINATES")) {
      const std::string name = decode_name(in.expect("the name of TEXTURE_COORDINATES"));
      const int64_t comps = in.integer("the dimension of " + name);
      if (comps < 1 || comps > 3) in.fail("TEXTURE_COORDINATES " + name + " has dimension " + std::to_string(comps));
      const DataType type = typed(in.expect("the type of " + name), name);
      make_field(name, in.reals(rows * comps, type, "values of " + name), comps, type.integer);
    } else if (iequals(key, "GLOBAL_IDS") || iequals(key, "PEDIGREE_IDS") || iequals(key, "EDGE_FLAGS")) {
      const std::string name = decode_name(in.expect("the name of " + std::string(key)));
      const DataType type = typed(in.expect("the type of " + name), name);
      make_field(name, in.reals(rows, type, "values of " + name), 1, type.integer);
    } else if (iequals(key, "COLOR_SCALARS")) {
      const std::string name = decode_name(in.expect("the name of COLOR_SCALARS"));
      const int64_t comps = in.integer("the number of values of " + name);
      if (comps < 1 || comps > 4) in.fail("COLOR_SCALARS " + name + " has " + std::to_string(comps) + " values");
      in.skip_values(rows * comps, 1, "values of " + name);
    } else if (iequals(key, "LOOKUP_TABLE")) {
      in.expect("the lookup table name");
      const int64_t n = in.integer("the lookup table size");
      check_count(n, 1, in.size(), in.where().path(), in.line_number(), "lookup table entries");
      in.skip_values(4 * n, 1, "lookup table entries");
    } else if (iequals(key, "FIELD")) {
      in.expect("the field data name");
      const int64_t arrays = in.integer("the number of field arrays");
      check_count(arrays, 8, in.size(), in.where().path(), in.line_number(), "field arrays");
      for (int64_t a = 0; a < arrays; ++a) {
        const std::string_view first = in.expect("a field array");
        if (iequals(first, "NULL_ARRAY")) continue;
        if (iequals(first, "METADATA")) {
          in.skip_metadata();
          --a;
          continue;
        }
        const std::string name = decode_name(first);
        const int64_t comps = in.integer("the number of components of " + name);
        const int64_t tuples = in.integer("the number of tuples of " + name);
        const DataType type = typed(in.expect("the type of " + name), name);
        if (comps < 1 || comps > 1024) in.fail("field array " + name + " has " + std::to_string(comps) + " components");
        if (tuples != rows)
          in.fail("field array " + name + " has " + std::to_string(tuples) + " tuples, expected " + std::to_string(rows));
        check_count(tuples * comps, 2, in.size(), in.where().path(), in.line_number(), "field values");
        make_field(name, in.reals(tuples * comps, type, "values of " + name), comps, type.integer);
      }
    } else if (iequals(key, "METADATA")) {
      in.skip_metadata();
    } else {
      in.fail("unknown data attribute " + shown(key));
    }
  }
  return "";
}

}  // namespace

VolumeMesh read_vtk_legacy(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  Reader in(bytes, path);
  std::string_view l = in.line();
  const std::string_view magic = "# vtk DataFile Version";
  if (l.size() < magic.size() || !iequals(l.substr(0, magic.size()), "# vtk DataFile Version"))
    in.fail("not a legacy VTK file: the first line must be '# vtk DataFile Version x.y'");
  const auto version_tokens = split_tokens(l.substr(magic.size()));
  if (version_tokens.size() != 1) in.fail("expected a version number after '# vtk DataFile Version'");
  const double version = parse_double(version_tokens[0], in.where(), "the file version");
  if (!(version >= 1.0 && version <= 5.1 + 1e-9))
    in.fail("legacy VTK version " + std::string(version_tokens[0].substr(0, 20)) + " is not supported (1.0 to 5.1)");
  in.line();  // the title, free text
  const std::string_view format = in.expect("ASCII or BINARY");
  if (iequals(format, "BINARY")) in.set_binary(true);
  else if (!iequals(format, "ASCII")) in.fail("expected ASCII or BINARY, got " + shown(format));
  std::string_view token = in.expect("DATASET");
  if (!iequals(token, "DATASET")) in.fail("expected DATASET, got " + shown(token));
  const std::string_view dataset = in.expect("the dataset type");
  if (!iequals(dataset, "UNSTRUCTURED_GRID"))
    in.fail("DATASET " + std::string(dataset.substr(0, 40)) + " is not supported, only UNSTRUCTURED_GRID");

  std::vector<double> points;
  int64_t num_points = -1, num_cells = -1;
  std::vector<int64_t> offsets, connectivity, types;
  size_t cells_line = 0;
  std::vector<Field> point_fields, cell_fields;
  int64_t point_rows = -1, cell_rows = -1;

  auto read_cells = [&]() {
    cells_line = in.line_number();
    const int64_t a = in.integer("the number of cells");
    const int64_t b = in.integer("the size of the cell list");
    if (version >= 5.0 - 1e-9) {  // CELLS n+1 m, then OFFSETS and CONNECTIVITY arrays
      if (a < 1) in.fail("CELLS in a version 5 file needs at least one offset");
      check_count(a, 2, in.size(), path, in.line_number(), "cell offsets");
      num_cells = a - 1;
      for (const char* block : {"OFFSETS", "CONNECTIVITY"}) {
        token = in.expect(block);
        if (!iequals(token, block)) in.fail(std::string("expected ") + block + ", got " + shown(token));
        const DataType type = data_type(in.expect(std::string("the type of ") + block));
        if (type.bytes == 0 || !type.integer) in.fail(std::string(block) + " must be of an integer type");
        if (std::string(block) == "OFFSETS") offsets = in.integers(a, type, "cell offsets");
        else connectivity = in.integers(b, type, "cell connectivity");
      }
      if (offsets.front() != 0 || offsets.back() != b)
        in.fail("cell offsets must start at 0 and end at the connectivity size " + std::to_string(b));
      for (size_t c = 0; c + 1 < offsets.size(); ++c)
        if (offsets[c + 1] < offsets[c]) in.fail("cell offsets decrease at cell " + std::to_string(c));
    } else {  // CELLS n size, then "k i1 ... ik" per cell
      check_count(a, 2, in.size(), path, in.line_number(), "cells");
      const std::vector<int64_t> list = in.integers(b, DataType{4, true, true}, "the cell list");
      num_cells = a;
      offsets.reserve(static_cast<size_t>(a) + 1);
      connectivity.reserve(list.size());
      offsets.push_back(0);
      size_t p = 0;
      for (int64_t c = 0; c < a; ++c) {
        if (p >= list.size())
          in.fail("the cell list ends at cell " + std::to_string(c) + " of " + std::to_string(a));
        const int64_t k = list[p++];
        if (k < 0 || static_cast<uint64_t>(k) > list.size() - p)
          in.fail("cell " + std::to_string(c) + " claims " + std::to_string(k) + " points, beyond the cell list");
        connectivity.insert(connectivity.end(), list.begin() + static_cast<std::ptrdiff_t>(p),
                            list.begin() + static_cast<std::ptrdiff_t>(p + k));
        p += static_cast<size_t>(k);
        offsets.push_back(static_cast<int64_t>(connectivity.size()));
      }
      if (p != list.size())
        in.fail("the cell list has " + std::to_string(list.size()) + " values, its " + std::to_string(a) +
                " cells use " + std::to_string(p));
    }
  };

  std::string pending;
  while (true) {
    std::string key;
    if (!pending.empty()) {
      key = pending;
      pending.clear();
    } else {
      if (!in.next(token)) break;
      key = std::string(token);
    }
    if (iequals(key, "POINTS")) {
      if (num_points >= 0) in.fail("a second POINTS section");
      num_points = in.integer("the number of points");
      check_count(num_points, 6, in.size(), path, in.line_number(), "points");
      const DataType type = data_type(in.expect("the type of POINTS"));
      if (type.bytes == 0) in.fail("unsupported POINTS type");
      points = in.reals(3 * num_points, type, "point coordinates");
      for (size_t i = 0; i < points.size(); ++i)
        if (!std::isfinite(points[i]))
          in.fail("point " + std::to_string(i / 3) + " has a non-finite coordinate");
    } else if (iequals(key, "CELLS")) {
      if (num_cells >= 0) in.fail("a second CELLS section");
      read_cells();
    } else if (iequals(key, "CELL_TYPES")) {
      if (!types.empty()) in.fail("a second CELL_TYPES section");
      const int64_t n = in.integer("the number of cell types");
      if (num_cells < 0) in.fail("CELL_TYPES before CELLS");
      if (n != num_cells)
        in.fail("CELL_TYPES has " + std::to_string(n) + " entries for " + std::to_string(num_cells) + " cells");
      types = in.integers(n, DataType{4, true, true}, "cell types");
    } else if (iequals(key, "POINT_DATA") || iequals(key, "CELL_DATA")) {
      const bool point = iequals(key, "POINT_DATA");
      const int64_t n = in.integer("the number of data rows");
      const int64_t expected = point ? num_points : num_cells;
      if (n != expected)
        in.fail(key + " " + std::to_string(n) + " does not match the " + std::to_string(std::max<int64_t>(expected, 0)) +
                (point ? " points" : " cells"));
      (point ? point_rows : cell_rows) = n;
      try {
        pending = read_attributes(in, n, point ? point_fields : cell_fields);
      } catch (const Unsupported&) {
        break;  // data we do not read: keep the mesh and the fields so far
      }
    } else if (iequals(key, "FIELD")) {  // dataset-level field data (e.g. TIME): read and dropped
      std::vector<Field> dropped;
      in.expect("the field data name");
      const int64_t arrays = in.integer("the number of field arrays");
      check_count(arrays, 8, in.size(), path, in.line_number(), "field arrays");
      try {
        for (int64_t a = 0; a < arrays; ++a) {
          const std::string_view first = in.expect("a field array");
          if (iequals(first, "NULL_ARRAY")) continue;
          if (iequals(first, "METADATA")) {
            in.skip_metadata();
            --a;
            continue;
          }
          const int64_t comps = in.integer("the number of components");
          const int64_t tuples = in.integer("the number of tuples");
          const DataType type = data_type(in.expect("the array type"));
          if (type.bytes == 0) throw Unsupported{};
          check_count(comps, 1, in.size(), path, in.line_number(), "field components");
          check_count(tuples, 1, in.size(), path, in.line_number(), "field tuples");
          check_count(comps * tuples, 1, in.size(), path, in.line_number(), "field values");
          in.skip_values(comps * tuples, type.bytes, "field values");
        }
      } catch (const Unsupported&) {
        in.fail("unsupported field data array type before the cells");
      }
    } else if (iequals(key, "METADATA")) {
      in.skip_metadata();
    } else {
      in.fail("unexpected keyword '" + key.substr(0, 40) + "' in an UNSTRUCTURED_GRID");
    }
  }
  if (num_points < 0) in.fail("no POINTS section");
  if (num_cells > 0 && types.empty()) in.fail("CELLS without CELL_TYPES");

  // Keep the tets and the hexes; map file cells to rows (tets first) for the cell data.
  VolumeMesh mesh;
  mesh.V.resize(num_points, 3);
  for (int64_t i = 0; i < num_points; ++i)
    for (int k = 0; k < 3; ++k) mesh.V(i, k) = points[static_cast<size_t>(3 * i + k)];
  const int64_t nc = std::max<int64_t>(num_cells, 0);
  int64_t nt = 0, nh = 0;
  for (int64_t c = 0; c < nc; ++c) {
    const int64_t t = types[static_cast<size_t>(c)];
    const int64_t k = offsets[static_cast<size_t>(c + 1)] - offsets[static_cast<size_t>(c)];
    if (t == kVtkTetra || t == kVtkHexahedron) {
      if (k != (t == kVtkTetra ? 4 : 8))
        throw InvalidInput(located(path, cells_line,
                                   "cell " + std::to_string(c) + " of type " + std::to_string(t) + " has " +
                                       std::to_string(k) + " points"));
      (t == kVtkTetra ? nt : nh) += 1;
    } else if (t < 1 || t > 9) {  // 1..9: vertices, lines, triangles, quads and the like, skipped
      const char* name = t == 13 ? " (wedge)" : t == 14 ? " (pyramid)" : t == 24 ? " (quadratic tetra)"
                         : t == 25 ? " (quadratic hexahedron)" : t == 42 ? " (polyhedron)" : "";
      throw InvalidInput(located(path, cells_line,
                                 "cell " + std::to_string(c) + " has VTK cell type " + std::to_string(t) + name +
                                     ", not supported: only tetrahedra (10) and hexahedra (12) are read"));
    }
  }
  mesh.T.resize(nt, 4);
  mesh.H.resize(nh, 8);
  std::vector<int64_t> row_of_cell(static_cast<size_t>(nc), -1);
  int64_t it = 0, ih = 0;
  for (int64_t c = 0; c < nc; ++c) {
    const int64_t t = types[static_cast<size_t>(c)];
    if (t != kVtkTetra && t != kVtkHexahedron) continue;
    const int64_t o = offsets[static_cast<size_t>(c)];
    const int k = t == kVtkTetra ? 4 : 8;
    for (int j = 0; j < k; ++j) {
      const int64_t v = connectivity[static_cast<size_t>(o + j)];
      if (v < 0 || v >= num_points)
        throw InvalidInput(located(path, cells_line,
                                   "cell " + std::to_string(c) + " references point " + std::to_string(v) + " of " +
                                       std::to_string(num_points)));
      if (t == kVtkTetra) mesh.T(it, j) = static_cast<int>(v);
      else mesh.H(ih, j) = static_cast<int>(v);
    }
    row_of_cell[static_cast<size_t>(c)] = t == kVtkTetra ? it++ : nt + ih++;
  }
  if (point_rows >= 0) mesh.point_data = std::move(point_fields);
  if (cell_rows >= 0)
    for (const Field& f : cell_fields) {
      Field kept{f.name, Eigen::MatrixXd(nt + nh, f.values.cols()), f.integer};
      for (int64_t c = 0; c < nc; ++c)
        if (row_of_cell[static_cast<size_t>(c)] >= 0) kept.values.row(row_of_cell[static_cast<size_t>(c)]) = f.values.row(c);
      mesh.cell_data.push_back(std::move(kept));
    }
  return mesh;
}

namespace {

void write_fields(std::ostream& out, const char* section, Eigen::Index rows, const std::vector<Field>& fields) {
  if (fields.empty()) return;
  // FIELD arrays rather than SCALARS: VTK's reader keeps every FIELD array, but only the first SCALARS.
  out << section << ' ' << rows << "\nFIELD FieldData " << fields.size() << '\n';
  for (const Field& f : fields) {
    out << encode_name(f.name) << ' ' << f.values.cols() << ' ' << rows << ' ' << (f.integer ? "int" : "double") << '\n';
    for (Eigen::Index r = 0; r < rows; ++r) {
      for (Eigen::Index k = 0; k < f.values.cols(); ++k) {
        if (k) out << ' ';
        if (f.integer) out << static_cast<long long>(f.values(r, k));
        else out << f.values(r, k);
      }
      out << '\n';
    }
  }
}

}  // namespace

void write_vtk_legacy(const std::string& path, const VolumeMesh& mesh) {
  check_volume_mesh(mesh, path);
  const Eigen::Index nv = mesh.V.rows(), nt = mesh.T.rows(), nh = mesh.H.rows();
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "# vtk DataFile Version 2.0\npolyhex volume mesh\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  out << "POINTS " << nv << " double\n";
  for (Eigen::Index i = 0; i < nv; ++i) out << mesh.V(i, 0) << ' ' << mesh.V(i, 1) << ' ' << mesh.V(i, 2) << '\n';
  out << "CELLS " << nt + nh << ' ' << 5 * nt + 9 * nh << '\n';
  for (Eigen::Index c = 0; c < nt; ++c)
    out << "4 " << mesh.T(c, 0) << ' ' << mesh.T(c, 1) << ' ' << mesh.T(c, 2) << ' ' << mesh.T(c, 3) << '\n';
  for (Eigen::Index c = 0; c < nh; ++c) {
    out << '8';
    for (int k = 0; k < 8; ++k) out << ' ' << mesh.H(c, k);
    out << '\n';
  }
  out << "CELL_TYPES " << nt + nh << '\n';
  for (Eigen::Index c = 0; c < nt; ++c) out << kVtkTetra << '\n';
  for (Eigen::Index c = 0; c < nh; ++c) out << kVtkHexahedron << '\n';
  write_fields(out, "CELL_DATA", nt + nh, mesh.cell_data);
  write_fields(out, "POINT_DATA", nv, mesh.point_data);
  file.commit();
}

}  // namespace polyhex
