// Object File Format: OFF, COFF, NOFF, CNOFF headers (extra per-vertex and per-face values are
// ignored), '#' comments anywhere, counts on the header line or the next.
#include "core/error.h"
#include "atomic_file.h"
#include "surface_builder.h"
#include "surface_io.h"

namespace polyhex {
using namespace io_detail;

TriMesh read_off(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  LineScanner lines(bytes, path);
  std::string_view line;
  if (!lines.next_content(line)) lines.fail("no OFF header");
  auto tok = split_tokens(line);
  const std::string_view key = tok[0];
  if (key.size() < 3 || key.substr(key.size() - 3) != "OFF" || key.find_first_not_of("STCNOF4") != std::string_view::npos)
    lines.fail("not an OFF file: header is '" + std::string(key.substr(0, 20)) + "'");
  if (key.find('4') != std::string_view::npos) lines.fail("4-dimensional OFF is not supported");
  tok.erase(tok.begin());
  if (tok.empty()) {
    if (!lines.next_content(line)) lines.fail("missing vertex and face counts");
    tok = split_tokens(line);
  }
  if (tok.size() < 2) lines.fail("expected 'vertices faces edges' counts");
  const int64_t nv = parse_integer(tok[0], lines, "the vertex count");
  const int64_t nf = parse_integer(tok[1], lines, "the face count");
  check_count(nv, 6, bytes.size(), path, lines.line_number(), "vertices");
  check_count(nf, 6, bytes.size(), path, lines.line_number(), "faces");
  SurfaceBuilder builder(path);
  builder.reserve(static_cast<size_t>(nv), static_cast<size_t>(nf));
  for (int64_t v = 0; v < nv; ++v) {
    if (!lines.next_content(line))
      lines.fail("file ends after " + std::to_string(v) + " of " + std::to_string(nv) + " vertices");
    tok = split_tokens(line);
    if (tok.size() < 3) lines.fail("vertex " + std::to_string(v) + " has fewer than 3 coordinates");
    builder.add_vertex(parse_coordinate(tok[0], lines, v), parse_coordinate(tok[1], lines, v),
                       parse_coordinate(tok[2], lines, v));
  }
  std::vector<int64_t> ids;
  for (int64_t f = 0; f < nf; ++f) {
    if (!lines.next_content(line)) lines.fail("file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    tok = split_tokens(line);
    const int64_t k = parse_integer(tok[0], lines, "a face size");
    if (k < 3) lines.fail("face " + std::to_string(f) + " has " + std::to_string(k) + " vertices; a face needs at least 3");
    if (static_cast<int64_t>(tok.size()) < k + 1)
      lines.fail("face " + std::to_string(f) + " lists " + std::to_string(tok.size() - 1) + " of its " + std::to_string(k) +
                 " vertices");
    ids.clear();
    for (int64_t j = 1; j <= k; ++j) {
      const int64_t i = parse_integer(tok[j], lines, "a vertex index");
      if (i < 0 || i >= nv)
        lines.fail("face " + std::to_string(f) + " references vertex " + std::to_string(i) + " of " + std::to_string(nv));
      ids.push_back(i);
    }
    builder.add_polygon(ids, lines.line_number());
  }
  return builder.finish();
}

void write_off(const std::string& path, const TriMesh& mesh) {
  AtomicFile file(path);
  auto& out = file.stream();
  out << "OFF\n" << mesh.V.rows() << ' ' << mesh.F.rows() << " 0\n";
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) out << mesh.V(v, 0) << ' ' << mesh.V(v, 1) << ' ' << mesh.V(v, 2) << '\n';
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) out << "3 " << mesh.F(f, 0) << ' ' << mesh.F(f, 1) << ' ' << mesh.F(f, 2) << '\n';
  file.commit();
}

}  // namespace polyhex
