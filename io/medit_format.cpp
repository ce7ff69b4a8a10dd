// MEDIT .mesh (ASCII): keywords followed by a count and fixed-size entries, tokens free-form.
#include <algorithm>
#include <cctype>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "io/text_scanner.h"

namespace polyhex {
using namespace io_detail;

namespace {

/// Sections we skip, with the number of tokens per entry (dimension 3).
struct SkippedSection {
  const char* keyword;
  int tokens;
};
constexpr SkippedSection kSkipped[] = {
    {"Edges", 3},          {"Triangles", 4},         {"Quadrilaterals", 5},       {"Prisms", 7},
    {"Pyramids", 6},       {"Corners", 1},           {"Ridges", 1},               {"RequiredVertices", 1},
    {"RequiredEdges", 1},  {"RequiredTriangles", 1}, {"RequiredQuadrilaterals", 1}, {"Normals", 3},
    {"NormalAtVertices", 2}, {"Tangents", 3},        {"TangentAtVertices", 2},    {"Identifier", 0},
};

const Field* find_field(const std::vector<Field>& fields, const char* name, Eigen::Index rows) {
  for (const Field& f : fields)
    if (f.name == name && f.values.cols() == 1 && f.values.rows() == rows) return &f;
  return nullptr;
}

}  // namespace

VolumeMesh read_medit(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  TokenScanner in(bytes, path, '#');
  std::string_view token;
  if (!in.next(token) || !iequals(token, "MeshVersionFormatted"))
    in.fail("not a MEDIT .mesh file: expected 'MeshVersionFormatted'");
  const int64_t version = in.integer("the MeshVersionFormatted value");
  if (version < 1 || version > 4) in.fail("unsupported MeshVersionFormatted " + std::to_string(version));

  std::vector<double> coords;
  std::vector<int> vertex_refs, tets, tet_refs, hexes, hex_refs;
  int64_t vertices = -1;  // unknown until the Vertices section
  bool deferred_check = false;
  bool has_dimension = false;

  auto read_cells = [&](const char* name, int nodes, std::vector<int>& cells, std::vector<int>& refs) {
    const int64_t n = in.integer(std::string("the number of ") + name);
    check_count(n, 2 * (nodes + 1), bytes.size(), path, in.where().line_number(), name);
    const size_t first = refs.size();
    cells.reserve(cells.size() + static_cast<size_t>(n) * nodes);
    refs.reserve(refs.size() + static_cast<size_t>(n));
    for (int64_t c = 0; c < n; ++c) {
      const std::string which = std::string(name) + " " + std::to_string(first + c + 1);
      for (int k = 0; k < nodes; ++k) {
        const int64_t v = in.integer("vertex " + std::to_string(k + 1) + " of " + which);
        if (vertices >= 0 && (v < 1 || v > vertices))
          in.fail(which + " references vertex " + std::to_string(v) + " of " + std::to_string(vertices) +
                  " (MEDIT indices start at 1)");
        if (v < 1 || v > std::numeric_limits<int>::max())
          in.fail(which + " references vertex " + std::to_string(v) + " (MEDIT indices start at 1)");
        cells.push_back(static_cast<int>(v - 1));
      }
      const int64_t ref = in.integer("the reference of " + which);
      refs.push_back(static_cast<int>(std::clamp<int64_t>(ref, INT32_MIN, INT32_MAX)));
    }
    if (vertices < 0 && n > 0) deferred_check = true;
  };

  while (in.next(token)) {
    if (iequals(token, "End")) break;
    if (iequals(token, "Dimension")) {
      const int64_t d = in.integer("the Dimension value");
      if (d != 3) in.fail("only 3-dimensional MEDIT meshes are supported, this one has Dimension " + std::to_string(d));
      has_dimension = true;
    } else if (iequals(token, "Vertices")) {
      if (!has_dimension) in.fail("'Vertices' before 'Dimension'");
      if (vertices >= 0) in.fail("a second 'Vertices' section");
      const int64_t n = in.integer("the number of vertices");
      check_count(n, 8, bytes.size(), path, in.where().line_number(), "vertices");
      coords.reserve(static_cast<size_t>(n) * 3);
      vertex_refs.reserve(static_cast<size_t>(n));
      for (int64_t i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) coords.push_back(in.coordinate(i + 1));
        const int64_t ref = in.integer("the reference of vertex " + std::to_string(i + 1));
        vertex_refs.push_back(static_cast<int>(std::clamp<int64_t>(ref, INT32_MIN, INT32_MAX)));
      }
      vertices = n;
    } else if (iequals(token, "Tetrahedra")) {
      read_cells("tetrahedron", 4, tets, tet_refs);
    } else if (iequals(token, "Hexahedra")) {
      read_cells("hexahedron", 8, hexes, hex_refs);
    } else {
      const SkippedSection* s = std::find_if(std::begin(kSkipped), std::end(kSkipped),
                                             [&](const SkippedSection& k) { return iequals(token, k.keyword); });
      if (s == std::end(kSkipped))
        in.fail("unknown MEDIT keyword '" + std::string(token.substr(0, 40)) + "'");
      if (s->tokens == 0) {  // Identifier: a quoted string on the rest of the line; rare, not worth more
        in.expect("the identifier");
        continue;
      }
      const std::string what = std::string("entries of ") + s->keyword;
      const int64_t n = in.integer("the number of " + what);
      check_count(n, 2 * s->tokens, bytes.size(), path, in.where().line_number(), what.c_str());
      for (int64_t i = 0; i < n * s->tokens; ++i) in.expect(std::string("an entry of ") + s->keyword);
    }
  }
  if (vertices < 0) in.fail("no 'Vertices' section");

  VolumeMesh mesh;
  mesh.V.resize(vertices, 3);
  for (int64_t i = 0; i < vertices; ++i)
    for (int k = 0; k < 3; ++k) mesh.V(i, k) = coords[3 * i + k];
  const Eigen::Index nt = static_cast<Eigen::Index>(tet_refs.size()), nh = static_cast<Eigen::Index>(hex_refs.size());
  mesh.T.resize(nt, 4);
  for (Eigen::Index c = 0; c < nt; ++c)
    for (int k = 0; k < 4; ++k) mesh.T(c, k) = tets[4 * c + k];
  mesh.H.resize(nh, 8);
  for (Eigen::Index c = 0; c < nh; ++c)
    for (int k = 0; k < 8; ++k) mesh.H(c, k) = hexes[8 * c + k];
  // References (subdomain labels) are kept as integer fields when they carry information.
  if (std::any_of(vertex_refs.begin(), vertex_refs.end(), [](int r) { return r != 0; })) {
    Field f{"ref", Eigen::MatrixXd(vertices, 1), true};
    for (int64_t i = 0; i < vertices; ++i) f.values(i, 0) = vertex_refs[i];
    mesh.point_data.push_back(std::move(f));
  }
  if (std::any_of(tet_refs.begin(), tet_refs.end(), [](int r) { return r != 0; }) ||
      std::any_of(hex_refs.begin(), hex_refs.end(), [](int r) { return r != 0; })) {
    Field f{"ref", Eigen::MatrixXd(nt + nh, 1), true};
    for (Eigen::Index c = 0; c < nt; ++c) f.values(c, 0) = tet_refs[c];
    for (Eigen::Index c = 0; c < nh; ++c) f.values(nt + c, 0) = hex_refs[c];
    mesh.cell_data.push_back(std::move(f));
  }
  if (deferred_check) check_volume_mesh(mesh, path);
  return mesh;
}

void write_medit(const std::string& path, const VolumeMesh& mesh) {
  check_volume_mesh(mesh, path);
  const Eigen::Index nv = mesh.V.rows(), nt = mesh.T.rows(), nh = mesh.H.rows();
  const Field* vref = find_field(mesh.point_data, "ref", nv);
  const Field* cref = find_field(mesh.cell_data, "ref", nt + nh);
  auto ref = [](const Field* f, Eigen::Index row) { return f ? static_cast<long long>(f->values(row, 0)) : 0LL; };
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "MeshVersionFormatted 2\nDimension 3\n\nVertices\n" << nv << '\n';
  for (Eigen::Index i = 0; i < nv; ++i)
    out << mesh.V(i, 0) << ' ' << mesh.V(i, 1) << ' ' << mesh.V(i, 2) << ' ' << ref(vref, i) << '\n';
  if (nt > 0) {
    out << "\nTetrahedra\n" << nt << '\n';
    for (Eigen::Index c = 0; c < nt; ++c) {
      for (int k = 0; k < 4; ++k) out << mesh.T(c, k) + 1 << ' ';
      out << ref(cref, c) << '\n';
    }
  }
  if (nh > 0) {
    out << "\nHexahedra\n" << nh << '\n';
    for (Eigen::Index c = 0; c < nh; ++c) {
      for (int k = 0; k < 8; ++k) out << mesh.H(c, k) + 1 << ' ';
      out << ref(cref, nt + c) << '\n';
    }
  }
  out << "\nEnd\n";
  file.commit();
}

}  // namespace polyhex
