// Gmsh .msh 4.1 ASCII: $MeshFormat, $Nodes and $Elements in entity blocks, other sections skipped.
#include <algorithm>
#include <limits>
#include <unordered_map>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "io/text_scanner.h"

namespace polyhex {
using namespace io_detail;

namespace {

/// Nodes per element for the types we read or skip; 0 for types we refuse.
int element_nodes(int64_t type) {
  switch (type) {
    case 15: return 1;  // point
    case 1: return 2;   // line
    case 2: return 3;   // triangle
    case 3: return 4;   // quadrangle
    case 4: return 4;   // tetrahedron
    case 5: return 8;   // hexahedron
    default: return 0;
  }
}

std::string element_name(int64_t type) {
  switch (type) {
    case 6: return "6-node prism";
    case 7: return "5-node pyramid";
    case 8: return "3-node line";
    case 9: return "6-node triangle";
    case 10: return "9-node quadrangle";
    case 11: return "10-node tetrahedron";
    case 12: return "27-node hexahedron";
    case 13: return "18-node prism";
    case 14: return "14-node pyramid";
    case 16: return "8-node quadrangle";
    case 17: return "20-node hexahedron";
    case 18: return "15-node prism";
    case 19: return "13-node pyramid";
    default: return "higher-order or unknown element";
  }
}

/// Node tag -> index: dense when tags are compact, hashed otherwise.
class TagMap {
 public:
  void build(const std::vector<int64_t>& tags, const TokenScanner& in) {
    const int64_t max_tag = tags.empty() ? 0 : *std::max_element(tags.begin(), tags.end());
    dense_ = max_tag <= 4 * static_cast<int64_t>(tags.size()) + 1024;
    if (dense_) index_.assign(static_cast<size_t>(max_tag) + 1, -1);
    else hashed_.reserve(tags.size());
    for (size_t i = 0; i < tags.size(); ++i) {
      const int64_t t = tags[i];
      int& slot = dense_ ? index_[static_cast<size_t>(t)] : hashed_.try_emplace(t, -1).first->second;
      if (slot >= 0) in.fail("node tag " + std::to_string(t) + " is defined twice in $Nodes");
      slot = static_cast<int>(i);
    }
  }
  int find(int64_t tag) const {
    if (dense_) return tag >= 0 && tag < static_cast<int64_t>(index_.size()) ? index_[static_cast<size_t>(tag)] : -1;
    const auto it = hashed_.find(tag);
    return it == hashed_.end() ? -1 : it->second;
  }

 private:
  bool dense_ = true;
  std::vector<int> index_;
  std::unordered_map<int64_t, int> hashed_;
};

}  // namespace

VolumeMesh read_gmsh(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  const size_t size = bytes.size();
  TokenScanner in(bytes, path);
  std::string_view token;
  if (!in.next(token) || token != "$MeshFormat") in.fail("not a Gmsh .msh file: expected $MeshFormat");
  const std::string_view version_token = in.expect("the format version");
  const double version = parse_double(version_token, in.where(), "the format version");
  if (!(version >= 4.1 - 1e-9 && version < 5))  // 4.0 has another block layout
    in.fail("Gmsh format version " + std::string(version_token.substr(0, 20)) +
            " is not supported; save the mesh as version 4.1 (Gmsh: -format msh41)");
  const int64_t file_type = in.integer("the file type");
  if (file_type == 1) in.fail("binary Gmsh files are not supported; save the mesh as ASCII (Gmsh: -bin 0)");
  if (file_type != 0) in.fail("file type " + std::to_string(file_type) + " is neither 0 (ASCII) nor 1 (binary)");
  in.integer("the data size");
  in.expect_marker("$EndMeshFormat");

  std::vector<double> coords;
  std::vector<int64_t> tags;
  std::vector<int> tets, hexes;
  TagMap node_index;
  bool have_nodes = false, have_elements = false;

  while (in.next(token)) {
    if (token == "$Nodes") {
      if (have_nodes) in.fail("a second $Nodes section");
      const int64_t blocks = in.integer("the number of node blocks");
      const int64_t total = in.integer("the number of nodes");
      in.integer("the minimum node tag");
      in.integer("the maximum node tag");
      check_count(blocks, 8, size, path, in.line(), "node blocks");
      check_count(total, 8, size, path, in.line(), "nodes");
      coords.reserve(static_cast<size_t>(total) * 3);
      tags.reserve(static_cast<size_t>(total));
      for (int64_t b = 0; b < blocks; ++b) {
        const std::string block = "node block " + std::to_string(b + 1);
        const int64_t dim = in.integer("the entity dimension of " + block);
        in.integer("the entity tag of " + block);
        const int64_t parametric = in.integer("the parametric flag of " + block);
        const int64_t n = in.integer("the number of nodes of " + block);
        if (dim < 0 || dim > 3) in.fail(block + " has entity dimension " + std::to_string(dim));
        if (parametric != 0 && parametric != 1) in.fail(block + " has parametric flag " + std::to_string(parametric));
        check_count(n, 8, size, path, in.line(), "nodes");
        if (static_cast<int64_t>(tags.size()) + n > total)
          in.fail(block + " brings the node count beyond the " + std::to_string(total) + " of the header");
        for (int64_t i = 0; i < n; ++i) {
          const int64_t t = in.integer("a node tag of " + block);
          if (t < 1) in.fail("node tag " + std::to_string(t) + " is not positive");
          tags.push_back(t);
        }
        const int extra = parametric ? static_cast<int>(dim) : 0;
        const size_t first = tags.size() - static_cast<size_t>(n);
        for (int64_t i = 0; i < n; ++i) {
          const int64_t tag = tags[first + static_cast<size_t>(i)];
          for (int k = 0; k < 3; ++k)
            coords.push_back(parse_coordinate(in.expect("a coordinate of node " + std::to_string(tag)), in.where(), tag));
          for (int k = 0; k < extra; ++k) in.number("a parametric coordinate of node " + std::to_string(tag));
        }
      }
      if (static_cast<int64_t>(tags.size()) != total)
        in.fail("$Nodes declares " + std::to_string(total) + " nodes but its blocks hold " + std::to_string(tags.size()));
      in.expect_marker("$EndNodes");
      node_index.build(tags, in);
      have_nodes = true;
    } else if (token == "$Elements") {
      if (!have_nodes) in.fail("$Elements before $Nodes");
      if (have_elements) in.fail("a second $Elements section");
      const int64_t blocks = in.integer("the number of element blocks");
      const int64_t total = in.integer("the number of elements");
      in.integer("the minimum element tag");
      in.integer("the maximum element tag");
      check_count(blocks, 8, size, path, in.line(), "element blocks");
      check_count(total, 4, size, path, in.line(), "elements");
      int64_t seen = 0;
      for (int64_t b = 0; b < blocks; ++b) {
        const std::string block = "element block " + std::to_string(b + 1);
        in.integer("the entity dimension of " + block);
        in.integer("the entity tag of " + block);
        const int64_t type = in.integer("the element type of " + block);
        const int64_t n = in.integer("the number of elements of " + block);
        const int nodes = element_nodes(type);
        if (nodes == 0)
          in.fail("element type " + std::to_string(type) + " (" + element_name(type) +
                  ") is not supported: only tetrahedra (4) and hexahedra (5) are read, points, lines, triangles and "
                  "quadrangles skipped");
        check_count(n, 2 * (nodes + 1), size, path, in.line(), "elements");
        seen += n;
        if (seen > total) in.fail(block + " brings the element count beyond the " + std::to_string(total) + " of the header");
        std::vector<int>* out = type == 4 ? &tets : type == 5 ? &hexes : nullptr;
        if (out) out->reserve(out->size() + static_cast<size_t>(n) * nodes);
        for (int64_t e = 0; e < n; ++e) {
          const int64_t tag = in.integer("an element tag of " + block);
          for (int k = 0; k < nodes; ++k) {
            const int64_t node = in.integer("node " + std::to_string(k + 1) + " of element " + std::to_string(tag));
            const int index = node_index.find(node);
            if (index < 0)
              in.fail("element " + std::to_string(tag) + " references node " + std::to_string(node) +
                      ", which is not among the " + std::to_string(tags.size()) + " nodes of $Nodes");
            if (out) out->push_back(index);
          }
        }
      }
      if (seen != total)
        in.fail("$Elements declares " + std::to_string(total) + " elements but its blocks hold " + std::to_string(seen));
      in.expect_marker("$EndElements");
      have_elements = true;
    } else if (token.size() > 1 && token[0] == '$') {
      const std::string name(token.substr(1));
      in.skip_lines_until("$End" + name, std::string(token.substr(0, 40)));
    } else {
      in.fail("expected a $Section, got '" + std::string(token.substr(0, 40)) + "'");
    }
  }
  if (!have_nodes) in.fail("no $Nodes section");

  VolumeMesh mesh;
  const Eigen::Index nv = static_cast<Eigen::Index>(tags.size());
  mesh.V.resize(nv, 3);
  for (Eigen::Index i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) mesh.V(i, k) = coords[3 * i + k];
  mesh.T.resize(static_cast<Eigen::Index>(tets.size() / 4), 4);
  for (Eigen::Index c = 0; c < mesh.T.rows(); ++c)
    for (int k = 0; k < 4; ++k) mesh.T(c, k) = tets[4 * c + k];
  mesh.H.resize(static_cast<Eigen::Index>(hexes.size() / 8), 8);
  for (Eigen::Index c = 0; c < mesh.H.rows(); ++c)
    for (int k = 0; k < 8; ++k) mesh.H(c, k) = hexes[8 * c + k];
  return mesh;
}

void write_gmsh(const std::string& path, const VolumeMesh& mesh) {
  check_volume_mesh(mesh, path);
  const Eigen::Index nv = mesh.V.rows(), nt = mesh.T.rows(), nh = mesh.H.rows();
  Eigen::RowVector3d lo = Eigen::RowVector3d::Zero(), hi = Eigen::RowVector3d::Zero();
  if (nv > 0) {
    lo = mesh.V.colwise().minCoeff();
    hi = mesh.V.colwise().maxCoeff();
  }
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  // One discrete volume (tag 1) holding every node and element; no physical groups.
  out << "$Entities\n0 0 0 1\n1 " << lo(0) << ' ' << lo(1) << ' ' << lo(2) << ' ' << hi(0) << ' ' << hi(1) << ' '
      << hi(2) << " 0 0\n$EndEntities\n";
  out << "$Nodes\n";
  if (nv == 0) {
    out << "0 0 0 0\n";
  } else {
    out << "1 " << nv << " 1 " << nv << "\n3 1 0 " << nv << '\n';
    for (Eigen::Index i = 0; i < nv; ++i) out << i + 1 << '\n';
    for (Eigen::Index i = 0; i < nv; ++i) out << mesh.V(i, 0) << ' ' << mesh.V(i, 1) << ' ' << mesh.V(i, 2) << '\n';
  }
  out << "$EndNodes\n$Elements\n";
  const Eigen::Index ne = nt + nh;
  out << (nt > 0) + (nh > 0) << ' ' << ne << ' ' << (ne > 0 ? 1 : 0) << ' ' << ne << '\n';
  if (nt > 0) {
    out << "3 1 4 " << nt << '\n';
    for (Eigen::Index c = 0; c < nt; ++c) {
      out << c + 1;
      for (int k = 0; k < 4; ++k) out << ' ' << mesh.T(c, k) + 1;
      out << '\n';
    }
  }
  if (nh > 0) {
    out << "3 1 5 " << nh << '\n';
    for (Eigen::Index c = 0; c < nh; ++c) {
      out << nt + c + 1;
      for (int k = 0; k < 8; ++k) out << ' ' << mesh.H(c, k) + 1;
      out << '\n';
    }
  }
  out << "$EndElements\n";
  file.commit();
}

}  // namespace polyhex
