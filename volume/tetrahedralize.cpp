#include "tetrahedralize.h"

#include <tetgen.h>

#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"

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

RegionTetMesh run_tetgen(const TriMesh& surface, const Eigen::MatrixX3d* region_points,
                         const Eigen::VectorXi* region_labels, const TetrahedralizeOptions& opt) {
  if (surface.F.rows() == 0 || surface.V.rows() < 4) throw InvalidInput("tetrahedralize: empty surface");
  tetgenio in, out;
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
  std::ostringstream sw;
  sw << "pzQ";  // PLC, 0-based, quiet
  if (regions) sw << "A";
  if (opt.radius_edge > 0) sw << "q" << opt.radius_edge;
  if (opt.max_volume > 0) sw << "a" << opt.max_volume;
  if (opt.keep_surface) sw << "Y";
  std::string switches = sw.str();
  try {
    ::tetrahedralize(switches.data(), &in, &out);
  } catch (int code) {
    throw MeshingError("tetrahedralize: TetGen failed: " + tetgen_reason(code));
  }
  if (out.numberoftetrahedra == 0) throw MeshingError("tetrahedralize: TetGen produced no tetrahedra");
  RegionTetMesh result;
  TetMesh& m = result.mesh;
  m.V.resize(out.numberofpoints, 3);
  for (int v = 0; v < out.numberofpoints; ++v)
    for (int c = 0; c < 3; ++c) m.V(v, c) = out.pointlist[3 * v + c];
  m.T.resize(out.numberoftetrahedra, 4);
  for (int t = 0; t < out.numberoftetrahedra; ++t) {
    const int* q = out.tetrahedronlist + 4 * t;  // TetGen's order is VTK's: positive volume
    m.T.row(t) << q[0], q[1], q[2], q[3];
  }
  result.region = Eigen::VectorXi::Zero(out.numberoftetrahedra);
  if (regions && out.numberoftetrahedronattributes > 0)
    for (int t = 0; t < out.numberoftetrahedra; ++t)
      result.region(t) = static_cast<int>(
          std::lround(out.tetrahedronattributelist[static_cast<size_t>(t) * static_cast<size_t>(out.numberoftetrahedronattributes)]));
  return result;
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
