#include "tetrahedralize.h"

#include <tetgen.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "needle_split.h"

namespace polyhex {
namespace {

std::string tetgen_reason(int code) {
  switch (code) {
    case 1: return "out of memory";
    case 2: return "internal error";
    case 3: return "a self-intersection was detected in the input";
    case 4: return "a very small input feature size was detected";
    case 5: return "two very close input facets were detected";
    case 10: return "an input error was detected";
    default: return "error code " + std::to_string(code);
  }
}

// Bytes through a pipe, all of them (the pipe holds less than a tet mesh).
void write_all(int fd, const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(3);
    p += n;
    size -= static_cast<size_t>(n);
  }
}

// TetGen 1.5.0 as Debian builds it keeps its assert()s, and some inputs trip one in the middle of
// a refinement with Y (fertility's surface map at 234 corners: "tetgen.cxx:11026: locate():
// Assertion `searchtet->ver != 4' failed", also from the tetgen program with -pq1.4a1.6Y), which
// aborts the whole process. So TetGen runs in a forked child that sends the mesh back through a
// pipe; an abort becomes a MeshingError with TetGen's own message.
RegionTetMesh isolated_tetgen(std::string switches, tetgenio& in, bool regions) {
  int fd[2];
  if (::pipe(fd) != 0) throw MeshingError("tetrahedralize: no pipe for TetGen: " + std::string(std::strerror(errno)));
  std::FILE* messages = std::tmpfile();  // the child's stderr: TetGen's assertion text
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw MeshingError("tetrahedralize: cannot fork for TetGen: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    ::close(fd[0]);
    if (messages) ::dup2(::fileno(messages), 2);
    tetgenio out;
    int status = 0;
    try {
      ::tetrahedralize(switches.data(), &in, &out);
    } catch (int code) {
      status = code;
    }
    write_all(fd[1], &status, sizeof status);
    if (status == 0) {
      const int counts[3] = {out.numberofpoints, out.numberoftetrahedra, regions ? out.numberoftetrahedronattributes : 0};
      write_all(fd[1], counts, sizeof counts);
      write_all(fd[1], out.pointlist, sizeof(REAL) * 3 * static_cast<size_t>(counts[0]));
      write_all(fd[1], out.tetrahedronlist, sizeof(int) * 4 * static_cast<size_t>(counts[1]));
      write_all(fd[1], out.tetrahedronattributelist, sizeof(REAL) * static_cast<size_t>(counts[1]) * static_cast<size_t>(counts[2]));
    }
    ::close(fd[1]);
    _exit(0);  // no destructors or atexit handlers of the parent's state
  }
  ::close(fd[1]);
  std::vector<char> bytes;
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd[0], chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.insert(bytes.end(), chunk, chunk + n);
  }
  ::close(fd[0]);
  int wait_status = 0;
  while (::waitpid(pid, &wait_status, 0) < 0 && errno == EINTR) {
  }
  std::string said;
  if (messages) {
    std::rewind(messages);
    char line[512];
    while (std::fgets(line, sizeof line, messages)) said = line;
    std::fclose(messages);
    while (!said.empty() && (said.back() == '\n' || said.back() == '\r')) said.pop_back();
  }
  if (WIFSIGNALED(wait_status) || !WIFEXITED(wait_status) || WEXITSTATUS(wait_status) != 0)
    throw MeshingError("tetrahedralize: TetGen aborted" +
                       (WIFSIGNALED(wait_status) ? " (signal " + std::to_string(WTERMSIG(wait_status)) + ")" : std::string()) +
                       (said.empty() ? std::string() : ": " + said));
  size_t at = 0;
  auto take = [&](void* to, size_t size) {
    if (at + size > bytes.size()) throw MeshingError("tetrahedralize: TetGen's child process sent a truncated mesh");
    std::memcpy(to, bytes.data() + at, size);
    at += size;
  };
  int status = 0;
  take(&status, sizeof status);
  if (status != 0) throw MeshingError("tetrahedralize: TetGen failed: " + tetgen_reason(status));
  int counts[3];
  take(counts, sizeof counts);
  if (counts[1] == 0) throw MeshingError("tetrahedralize: TetGen produced no tetrahedra");
  RegionTetMesh result;
  TetMesh& m = result.mesh;
  // Row-major in the pipe, column-major in Eigen.
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> V(counts[0], 3);
  take(V.data(), sizeof(double) * 3 * static_cast<size_t>(counts[0]));
  Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor> T(counts[1], 4);  // TetGen's order is VTK's: positive volume
  take(T.data(), sizeof(int) * 4 * static_cast<size_t>(counts[1]));
  std::vector<double> attributes(static_cast<size_t>(counts[1]) * static_cast<size_t>(counts[2]));
  take(attributes.data(), sizeof(double) * attributes.size());
  // A tet can come back flat in double precision. Made of four input vertices it is a sliver
  // over three of them that are (to rounding) collinear, as the layout's edge splits leave them
  // (the livesu2015 dragon at 60 corners: a face of area 3e-17 next to 4e-4, volume 2e-19):
  // dropping it changes neither the solid nor which vertices are on the boundary, so the map is
  // the same. Then the tets with a needle face (a run of collinear surface vertices that TetGen
  // joins, as straight layout paths across flat parts leave them: 242 of 190,093 tets on
  // fertility's surface map at 234 corners, 56 of them with a Steiner vertex; after the drop, 45
  // remain) go by splitting the needle's long edge at its middle vertex (split_needle_edges()). Any other flat tet is TetGen's
  // failure (every later stage would refuse it as the caller's invalid input).
  const Eigen::Index input_points = in.numberofpoints;
  // Also the slivers positive by a rounding (1e-19 there): split by presplit(), they give flat tets.
  const NeedleSplitOptions needle_options;
  auto sliver = [&](const Eigen::RowVector4i& q) {
    return !(tet_relative_volume(V.row(q(0)), V.row(q(1)), V.row(q(2)), V.row(q(3))) > needle_options.flat);
  };
  std::vector<Eigen::Index> kept;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
    if (!sliver(T.row(t)) || (T.row(t).array() >= input_points).any()) kept.push_back(t);
  result.dropped_slivers = static_cast<int>(T.rows() - static_cast<Eigen::Index>(kept.size()));
  m.V = V;
  m.T = T(kept, Eigen::all);
  NeedleSplit needles = split_needle_edges(m, needle_options);
  result.needle_edges = needles.edges;
  int flat = 0;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    flat += !(tet_signed_volume(V.row(m.T(t, 0)), V.row(m.T(t, 1)), V.row(m.T(t, 2)), V.row(m.T(t, 3))) > 0);
  if (flat > 0)
    throw MeshingError("tetrahedralize: TetGen returned " + std::to_string(flat) + " of " + std::to_string(T.rows()) +
                       " tets with no positive volume (switches " + switches + ")");
  for (int& p : needles.parent) p = static_cast<int>(kept[static_cast<size_t>(p)]);
  result.region = Eigen::VectorXi::Zero(m.T.rows());
  if (counts[2] > 0)
    for (size_t i = 0; i < needles.parent.size(); ++i)
      result.region(static_cast<Eigen::Index>(i)) = static_cast<int>(
          std::lround(attributes[static_cast<size_t>(needles.parent[i]) * static_cast<size_t>(counts[2])]));
  return result;
}

RegionTetMesh run_tetgen(const TriMesh& surface, const Eigen::MatrixX3d* region_points,
                         const Eigen::VectorXi* region_labels, const TetrahedralizeOptions& opt) {
  if (surface.F.rows() == 0 || surface.V.rows() < 4) throw InvalidInput("tetrahedralize: empty surface");
  tetgenio in;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(surface.V.rows());
  in.pointlist = new REAL[3 * in.numberofpoints];
  for (int v = 0; v < in.numberofpoints; ++v)
    for (int c = 0; c < 3; ++c) in.pointlist[3 * v + c] = surface.V(v, c);
  in.numberoffacets = static_cast<int>(surface.F.rows());
  in.facetlist = new tetgenio::facet[in.numberoffacets];
  for (int f = 0; f < in.numberoffacets; ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3]{surface.F(f, 0), surface.F(f, 1), surface.F(f, 2)};
  }
  const bool regions = region_points != nullptr && region_points->rows() > 0;
  if (regions) {
    // TetGen's region record: x, y, z, attribute, volume bound (negative: the global one).
    in.numberofregions = static_cast<int>(region_points->rows());
    in.regionlist = new REAL[5 * in.numberofregions];
    for (int r = 0; r < in.numberofregions; ++r) {
      for (int c = 0; c < 3; ++c) in.regionlist[5 * r + c] = (*region_points)(r, c);
      in.regionlist[5 * r + 3] = static_cast<REAL>((*region_labels)(r));
      in.regionlist[5 * r + 4] = -1;
    }
  }
  // The switches asked for, then (when TetGen aborts or returns a flat tet) a slightly looser
  // quality bound, then no refinement at all: every refinement with Y (q 1.4 to 2, a from 1/10 to
  // 3 times the default bound, a alone) trips the same assertion on fertility's surface map, none
  // without; the livesu2015 dragon at 60 corners got one flat tet of 130,034 with q1.4.
  auto switches = [&](double radius_edge, double max_volume) {
    std::ostringstream sw;
    sw << "pzQ";  // PLC, 0-based, quiet
    if (regions) sw << "A";
    if (radius_edge > 0) sw << "q" << radius_edge;
    if (max_volume > 0) sw << "a" << max_volume;
    if (opt.keep_surface) sw << "Y";
    return sw.str();
  };
  std::vector<std::string> tries{switches(opt.radius_edge, opt.max_volume)};
  if (opt.radius_edge > 0) tries.push_back(switches(opt.radius_edge * 1.1, opt.max_volume));
  if (opt.radius_edge > 0 || opt.max_volume > 0) tries.push_back(switches(-1, -1));
  std::string first_error;
  for (const std::string& sw : tries) {
    try {
      return isolated_tetgen(sw, in, regions);
    } catch (const MeshingError& e) {
      const std::string what = e.what();
      // TetGen's own errors (self-intersection, ...) do not depend on the refinement.
      if (what.find("TetGen aborted") == std::string::npos && what.find("no positive volume") == std::string::npos) throw;
      if (first_error.empty()) first_error = what;
    }
  }
  throw MeshingError(first_error + " (also with " + std::to_string(tries.size() - 1) + " other switch sets)");
}

}  // namespace

TetMesh tetrahedralize(const TriMesh& surface, const TetrahedralizeOptions& opt) {
  return run_tetgen(surface, nullptr, nullptr, opt).mesh;
}

RegionTetMesh tetrahedralize_regions(const TriMesh& surfaces, const Eigen::MatrixX3d& region_points,
                                     const Eigen::VectorXi& region_labels, const TetrahedralizeOptions& opt) {
  if (region_points.rows() != region_labels.size())
    throw InvalidInput("tetrahedralize: " + std::to_string(region_points.rows()) + " region points but " +
                       std::to_string(region_labels.size()) + " labels");
  return run_tetgen(surfaces, &region_points, &region_labels, opt);
}

}  // namespace polyhex
