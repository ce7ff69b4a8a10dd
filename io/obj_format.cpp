// Wavefront OBJ: v lines, f lines with v, v/vt, v//vn, v/vt/vn forms and negative (relative)
// indices; other statements (vt, vn, o, g, s, usemtl, mtllib, l) are ignored.
#include "core/error.h"
#include "atomic_file.h"
#include "surface_builder.h"
#include "surface_io.h"

namespace polyhex {
using namespace io_detail;

TriMesh read_obj(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  LineScanner lines(bytes, path);
  SurfaceBuilder builder(path);
  std::string_view line;
  std::vector<int64_t> ids;
  while (lines.next_content(line)) {
    const auto tok = split_tokens(line);
    if (tok[0] == "v") {
      if (tok.size() < 4) lines.fail("vertex " + std::to_string(builder.vertex_count()) + " has fewer than 3 coordinates");
      const int64_t v = static_cast<int64_t>(builder.vertex_count());
      builder.add_vertex(parse_coordinate(tok[1], lines, v), parse_coordinate(tok[2], lines, v),
                         parse_coordinate(tok[3], lines, v));
    } else if (tok[0] == "f") {
      ids.clear();
      for (size_t k = 1; k < tok.size(); ++k) {
        const std::string_view ref = tok[k].substr(0, tok[k].find('/'));
        const int64_t i = parse_integer(ref, lines, "a vertex index");
        if (i == 0) lines.fail("vertex index 0 in a face (OBJ indices start at 1)");
        ids.push_back(i > 0 ? i - 1 : static_cast<int64_t>(builder.vertex_count()) + i);
        if (ids.back() < 0)
          lines.fail("relative vertex index " + std::to_string(i) + " reaches before the first vertex");
      }
      builder.add_polygon(ids, lines.line_number());
    }
  }
  return builder.finish();
}

void write_obj(const std::string& path, const TriMesh& mesh) {
  AtomicFile file(path);
  auto& out = file.stream();
  out << "# polyhex\n";
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) out << "v " << mesh.V(v, 0) << ' ' << mesh.V(v, 1) << ' ' << mesh.V(v, 2) << '\n';
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    out << "f " << mesh.F(f, 0) + 1 << ' ' << mesh.F(f, 1) + 1 << ' ' << mesh.F(f, 2) + 1 << '\n';
  file.commit();
}

}  // namespace polyhex
