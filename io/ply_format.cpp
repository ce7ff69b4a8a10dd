// PLY: ascii, binary_little_endian and binary_big_endian; any element and property layout, with
// vertex x/y/z (float or double) and a face list "vertex_indices" or "vertex_index" (any count
// and index types). Other elements and properties are skipped.
#include <cmath>

#include "atomic_file.h"
#include "binary_reader.h"
#include "core/error.h"
#include "surface_builder.h"
#include "surface_io.h"

namespace polyhex {
using namespace io_detail;
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

size_t type_size(Type t) {
  switch (t) {
    case Type::Int8: case Type::UInt8: return 1;
    case Type::Int16: case Type::UInt16: return 2;
    case Type::Int32: case Type::UInt32: case Type::Float32: return 4;
    case Type::Float64: return 8;
  }
  return 0;
}

bool parse_type(std::string_view s, Type& t) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::Int8},     {"int8", Type::Int8},       {"uchar", Type::UInt8},     {"uint8", Type::UInt8},
      {"short", Type::Int16},   {"int16", Type::Int16},     {"ushort", Type::UInt16},   {"uint16", Type::UInt16},
      {"int", Type::Int32},     {"int32", Type::Int32},     {"uint", Type::UInt32},     {"uint32", Type::UInt32},
      {"float", Type::Float32}, {"float32", Type::Float32}, {"double", Type::Float64},  {"float64", Type::Float64}};
  for (const auto& [name, type] : names)
    if (s == name) {
      t = type;
      return true;
    }
  return false;
}

struct Property {
  std::string name;
  bool list = false;
  Type count_type = Type::UInt8, type = Type::Float32;
};

struct Element {
  std::string name;
  int64_t count = 0;
  std::vector<Property> properties;
  size_t min_bytes() const {
    size_t n = 0;
    for (const auto& p : properties) n += p.list ? type_size(p.count_type) : type_size(p.type);
    return n;
  }
};

double read_value(BinaryReader& in, Type t) {
  switch (t) {
    case Type::Int8: return in.read<int8_t>("a value");
    case Type::UInt8: return in.read<uint8_t>("a value");
    case Type::Int16: return in.read<int16_t>("a value");
    case Type::UInt16: return in.read<uint16_t>("a value");
    case Type::Int32: return in.read<int32_t>("a value");
    case Type::UInt32: return in.read<uint32_t>("a value");
    case Type::Float32: return in.read<float>("a value");
    case Type::Float64: return in.read<double>("a value");
  }
  return 0;
}

bool is_integer_type(Type t) { return t != Type::Float32 && t != Type::Float64; }

// Reads element values one property at a time, from ASCII tokens or binary.
class ValueSource {
 public:
  ValueSource(const std::string& path, const std::string& bytes, size_t offset, int format)
      : lines_(std::string_view(bytes).substr(offset), path), binary_(bytes, offset, path, format == 2),
        format_(format), path_(path) {}
  double next(Type t, const char* what) {
    if (format_ != 0) return read_value(binary_, t);
    while (cursor_ >= tokens_.size()) {
      std::string_view line;
      if (!lines_.next(line)) throw InvalidInput(path_ + ": file ends while reading " + what + " (truncated?)");
      tokens_ = split_tokens(line);
      cursor_ = 0;
    }
    const std::string_view tok = tokens_[cursor_++];
    return is_integer_type(t) ? static_cast<double>(parse_integer(tok, lines_, what)) : parse_double(tok, lines_, what);
  }
  size_t line() const { return format_ == 0 ? header_lines + lines_.line_number() : 0; }
  size_t header_lines = 0;

 private:
  LineScanner lines_;
  BinaryReader binary_;
  int format_;
  std::string path_;
  std::vector<std::string_view> tokens_;
  size_t cursor_ = 0;
};

}  // namespace

TriMesh read_ply(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  LineScanner lines(bytes, path);
  std::string_view line;
  if (!lines.next(line) || split_tokens(line).empty() || split_tokens(line)[0] != "ply")
    lines.fail("not a PLY file (no 'ply' magic)");
  int format = -1;  // 0 ascii, 1 little endian, 2 big endian
  std::vector<Element> elements;
  bool ended = false;
  while (lines.next(line)) {
    const auto tok = split_tokens(line);
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") {
      ended = true;
      break;
    }
    if (tok[0] == "format") {
      if (tok.size() < 2) lines.fail("incomplete format line");
      if (tok[1] == "ascii") format = 0;
      else if (tok[1] == "binary_little_endian") format = 1;
      else if (tok[1] == "binary_big_endian") format = 2;
      else lines.fail("unknown PLY format '" + std::string(tok[1].substr(0, 30)) + "'");
    } else if (tok[0] == "element") {
      if (tok.size() < 3) lines.fail("incomplete element line");
      Element e;
      e.name = std::string(tok[1]);
      e.count = parse_integer(tok[2], lines, "an element count");
      elements.push_back(e);
    } else if (tok[0] == "property") {
      if (elements.empty()) lines.fail("property before any element");
      Property p;
      if (tok.size() >= 5 && tok[1] == "list") {
        p.list = true;
        if (!parse_type(tok[2], p.count_type) || !parse_type(tok[3], p.type) || !is_integer_type(p.count_type))
          lines.fail("bad list property types");
        p.name = std::string(tok[4]);
      } else if (tok.size() >= 3) {
        if (!parse_type(tok[1], p.type)) lines.fail("unknown property type '" + std::string(tok[1].substr(0, 20)) + "'");
        p.name = std::string(tok[2]);
      } else {
        lines.fail("incomplete property line");
      }
      elements.back().properties.push_back(p);
    } else {
      lines.fail("unexpected '" + std::string(tok[0].substr(0, 20)) + "' in the PLY header");
    }
  }
  if (!ended) throw InvalidInput(path + ": PLY header has no end_header (truncated?)");
  if (format < 0) throw InvalidInput(path + ": PLY header has no format line");
  const size_t data_offset = lines.offset();
  const size_t data_bytes = bytes.size() - data_offset;
  for (const auto& e : elements)
    check_count(e.count, format == 0 ? 2 * std::max<size_t>(1, e.properties.size()) : std::max<size_t>(1, e.min_bytes()),
                data_bytes, path, 0, (e.name + " elements").c_str());

  ValueSource src(path, bytes, data_offset, format);
  src.header_lines = lines.line_number();
  SurfaceBuilder builder(path);
  std::vector<int64_t> ids;
  bool have_vertices = false, have_faces = false;
  int64_t nv = 0;
  for (const auto& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int px = -1, py = -1, pz = -1, pf = -1;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const auto& p = e.properties[k];
      if (is_vertex && !p.list && p.name == "x") px = static_cast<int>(k);
      if (is_vertex && !p.list && p.name == "y") py = static_cast<int>(k);
      if (is_vertex && !p.list && p.name == "z") pz = static_cast<int>(k);
      if (is_face && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) pf = static_cast<int>(k);
    }
    if (is_vertex) {
      if (px < 0 || py < 0 || pz < 0) throw InvalidInput(path + ": PLY vertex element lacks x, y or z");
      have_vertices = true;
      nv = e.count;
      builder.reserve(static_cast<size_t>(e.count), 2 * static_cast<size_t>(e.count));
    }
    if (is_face) {
      if (pf < 0) throw InvalidInput(path + ": PLY face element has no vertex_indices list");
      have_faces = true;
    }
    for (int64_t i = 0; i < e.count; ++i) {
      double xyz[3] = {0, 0, 0};
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const auto& p = e.properties[k];
        if (!p.list) {
          const double v = src.next(p.type, "a property value");
          if (static_cast<int>(k) == px) xyz[0] = v;
          if (static_cast<int>(k) == py) xyz[1] = v;
          if (static_cast<int>(k) == pz) xyz[2] = v;
          continue;
        }
        const double n = src.next(p.count_type, "a list size");
        if (n < 0 || n > 1e6) throw InvalidInput(located(path, src.line(), e.name + " " + std::to_string(i) + " has a list of " + std::to_string(static_cast<int64_t>(n)) + " values"));
        if (static_cast<int>(k) == pf) ids.clear();
        for (int64_t j = 0; j < static_cast<int64_t>(n); ++j) {
          const double v = src.next(p.type, "a list value");
          if (static_cast<int>(k) != pf) continue;
          if (v != std::floor(v)) throw InvalidInput(located(path, src.line(), "face " + std::to_string(i) + " has a non-integer vertex index"));
          if (v < 0 || v >= static_cast<double>(nv) || !have_vertices)
            throw InvalidInput(located(path, src.line(), "face " + std::to_string(i) + " references vertex " +
                                                             std::to_string(static_cast<int64_t>(v)) + " of " + std::to_string(nv)));
          ids.push_back(static_cast<int64_t>(v));
        }
        if (static_cast<int>(k) == pf) builder.add_polygon(ids, src.line());
      }
      if (is_vertex) {
        for (double c : xyz)
          if (!std::isfinite(c))
            throw InvalidInput(located(path, src.line(), "vertex " + std::to_string(i) + " has a non-finite coordinate"));
        builder.add_vertex(xyz[0], xyz[1], xyz[2]);
      }
    }
  }
  if (!have_vertices) throw InvalidInput(path + ": PLY file has no vertex element");
  if (!have_faces) throw InvalidInput(path + ": PLY file has no face element");
  return builder.finish();
}

void write_ply(const std::string& path, const TriMesh& mesh, bool binary) {
  AtomicFile file(path, binary);
  auto& out = file.stream();
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\ncomment polyhex\n"
      << "element vertex " << mesh.V.rows() << "\nproperty double x\nproperty double y\nproperty double z\n"
      << "element face " << mesh.F.rows() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    if (binary) {
      const double p[3] = {mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2)};
      out.write(reinterpret_cast<const char*>(p), sizeof p);
    } else {
      out << mesh.V(v, 0) << ' ' << mesh.V(v, 1) << ' ' << mesh.V(v, 2) << '\n';
    }
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    if (binary) {
      const uint8_t n = 3;
      const int32_t ids[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
      out.write(reinterpret_cast<const char*>(&n), 1);
      out.write(reinterpret_cast<const char*>(ids), sizeof ids);
    } else {
      out << "3 " << mesh.F(f, 0) << ' ' << mesh.F(f, 1) << ' ' << mesh.F(f, 2) << '\n';
    }
  }
  file.commit();
}

}  // namespace polyhex
