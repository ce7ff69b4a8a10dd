// STL, ASCII and binary. Binary is recognized by its size (84 + 50 n bytes), since binary files
// may also begin with "solid". Vertices are welded by exact position.
#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "atomic_file.h"
#include "binary_reader.h"
#include "core/error.h"
#include "surface_builder.h"
#include "surface_io.h"

namespace polyhex {
using namespace io_detail;
namespace {

struct PointHash {
  size_t operator()(const std::array<double, 3>& p) const {
    size_t h = 0;
    for (double x : p) {
      uint64_t bits;
      std::memcpy(&bits, &x, 8);
      h ^= std::hash<uint64_t>()(bits) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    }
    return h;
  }
};

class Welder {
 public:
  explicit Welder(SurfaceBuilder& b) : builder_(b) {}
  int64_t vertex(double x, double y, double z) {
    std::array<double, 3> p = {x + 0.0, y + 0.0, z + 0.0};  // + 0.0 folds -0 onto 0
    auto [it, fresh] = index_.emplace(p, static_cast<int64_t>(builder_.vertex_count()));
    if (fresh) builder_.add_vertex(p[0], p[1], p[2]);
    return it->second;
  }

 private:
  SurfaceBuilder& builder_;
  std::unordered_map<std::array<double, 3>, int64_t, PointHash> index_;
};

TriMesh read_binary(const std::string& path, const std::string& bytes, uint32_t n) {
  BinaryReader in(bytes, 84, path, false);
  SurfaceBuilder builder(path);
  builder.reserve(n / 2 + 3, n);
  Welder weld(builder);
  std::vector<int64_t> ids(3);
  for (uint32_t t = 0; t < n; ++t) {
    in.skip(12, "a normal");
    for (int k = 0; k < 3; ++k) {
      double p[3];
      for (double& c : p) {
        c = in.read<float>("a vertex");
        if (!std::isfinite(c))
          throw InvalidInput(path + ": triangle " + std::to_string(t) + " has a non-finite coordinate");
      }
      ids[k] = weld.vertex(p[0], p[1], p[2]);
    }
    in.skip(2, "an attribute");
    builder.add_polygon(ids, 0);
  }
  return builder.finish();
}

TriMesh read_ascii(const std::string& path, const std::string& bytes) {
  LineScanner lines(bytes, path);
  SurfaceBuilder builder(path);
  Welder weld(builder);
  std::string_view line;
  std::vector<int64_t> ids;
  bool in_facet = false;
  int64_t facets = 0;
  while (lines.next_content(line, '\0')) {
    const auto tok = split_tokens(line);
    if (tok[0] == "facet") {
      if (in_facet) lines.fail("'facet' inside a facet");
      in_facet = true;
      ids.clear();
    } else if (tok[0] == "vertex") {
      if (!in_facet) lines.fail("'vertex' outside a facet");
      if (tok.size() < 4) lines.fail("vertex with fewer than 3 coordinates");
      const int64_t v = static_cast<int64_t>(builder.vertex_count());
      ids.push_back(weld.vertex(parse_coordinate(tok[1], lines, v), parse_coordinate(tok[2], lines, v),
                                parse_coordinate(tok[3], lines, v)));
    } else if (tok[0] == "endfacet") {
      if (!in_facet) lines.fail("'endfacet' without 'facet'");
      if (ids.size() != 3) lines.fail("facet " + std::to_string(facets) + " has " + std::to_string(ids.size()) + " vertices, not 3");
      builder.add_polygon(ids, lines.line_number());
      in_facet = false;
      ++facets;
    } else if (tok[0] != "solid" && tok[0] != "outer" && tok[0] != "endloop" && tok[0] != "endsolid") {
      lines.fail("unexpected '" + std::string(tok[0].substr(0, 20)) + "' in an ASCII STL");
    }
  }
  if (in_facet) lines.fail("file ends inside a facet (truncated?)");
  return builder.finish();
}

}  // namespace

TriMesh read_stl(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  const bool starts_solid = bytes.compare(0, 5, "solid") == 0;
  if (bytes.size() >= 84) {
    uint32_t n;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (84 + 50 * static_cast<uint64_t>(n) == bytes.size()) return read_binary(path, bytes, n);
    const bool looks_binary = !starts_solid || bytes.find('\0', 0) < std::min<size_t>(bytes.size(), 512);
    if (looks_binary)
      throw InvalidInput(path + ": binary STL header claims " + std::to_string(n) + " triangles (" +
                         std::to_string(84 + 50 * static_cast<uint64_t>(n)) + " bytes) but the file has " +
                         std::to_string(bytes.size()) + " bytes");
  } else if (!starts_solid) {
    throw InvalidInput(path + ": too short for a binary STL (" + std::to_string(bytes.size()) +
                       " bytes) and not an ASCII STL");
  }
  return read_ascii(path, bytes);
}

void write_stl(const std::string& path, const TriMesh& mesh, bool binary) {
  AtomicFile file(path, binary);
  auto& out = file.stream();
  auto normal = [&](Eigen::Index f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    return Eigen::Vector3d((b - a).cross(c - a).normalized());
  };
  if (binary) {
    char header[80] = "polyhex binary STL";
    out.write(header, 80);
    const uint32_t n = static_cast<uint32_t>(mesh.F.rows());
    out.write(reinterpret_cast<const char*>(&n), 4);
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      float rec[12];
      const Eigen::Vector3d nrm = normal(f);
      for (int c = 0; c < 3; ++c) rec[c] = static_cast<float>(nrm[c]);
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) rec[3 + 3 * k + c] = static_cast<float>(mesh.V(mesh.F(f, k), c));
      out.write(reinterpret_cast<const char*>(rec), sizeof rec);
      const uint16_t attr = 0;
      out.write(reinterpret_cast<const char*>(&attr), 2);
    }
  } else {
    out << "solid polyhex\n";
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      const Eigen::Vector3d nrm = normal(f);
      out << "facet normal " << nrm.x() << ' ' << nrm.y() << ' ' << nrm.z() << "\n outer loop\n";
      for (int k = 0; k < 3; ++k)
        out << "  vertex " << mesh.V(mesh.F(f, k), 0) << ' ' << mesh.V(mesh.F(f, k), 1) << ' ' << mesh.V(mesh.F(f, k), 2) << '\n';
      out << " endloop\nendfacet\n";
    }
    out << "endsolid polyhex\n";
  }
  file.commit();
}

}  // namespace polyhex
