#include "io/surface_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

void expect_same(const TriMesh& a, const TriMesh& b, double tol = 0) {
  ASSERT_EQ(a.V.rows(), b.V.rows());
  ASSERT_EQ(a.F.rows(), b.F.rows());
  EXPECT_LE((a.V - b.V).cwiseAbs().maxCoeff(), tol);
  EXPECT_EQ(a.F, b.F);
}

TEST(SurfaceIo, RoundTripEveryFormat) {
  const std::string dir = test::scratch_dir();
  TriMesh m = test::sphere_surface(2);
  m.V.col(0) *= 1.0 / 3.0;  // values that are not exact in decimal or float
  for (const char* ext : {".obj", ".off", ".ply"}) {
    const std::string p = dir + "/m" + ext;
    write_surface(p, m);
    expect_same(read_surface(p), m);
  }
  const std::string ascii_ply = dir + "/ascii.ply";
  write_ply(ascii_ply, m, false);
  expect_same(read_surface(ascii_ply), m);
  // STL stores floats and no connectivity: welding restores it, positions to float precision.
  for (bool binary : {true, false}) {
    const std::string p = dir + (binary ? "/b.stl" : "/a.stl");
    write_stl(p, m, binary);
    const TriMesh r = read_surface(p);
    ASSERT_EQ(r.V.rows(), m.V.rows());
    ASSERT_EQ(r.F.rows(), m.F.rows());
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      for (int k = 0; k < 3; ++k)
        EXPECT_LE((r.V.row(r.F(f, k)) - m.V.row(m.F(f, k))).norm(), 1e-6);
  }
}

TEST(SurfaceIo, ObjIndexFormsAndPolygons) {
  const std::string p = test::scratch_dir() + "/forms.obj";
  test::write_file(p,
                   "# a unit square split two ways, then a quad\r\n"
                   "mtllib x.mtl\nv 0 0 0\nv 1 0 0\r\nv 1 1 0\rv 0 1 0\n"
                   "vt 0 0\nvn 0 0 1\ng part\nusemtl m\ns off\n"
                   "f 1/1/1 2/1/1 3/1/1\n"
                   "f -4//1 -2//1 -1//1\n"
                   "f 1/1 2/1 3/1 4/1\n");
  const TriMesh m = read_obj(p);
  ASSERT_EQ(m.V.rows(), 4);
  ASSERT_EQ(m.F.rows(), 4);
  EXPECT_EQ(m.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(m.F.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(m.F.row(2), Eigen::RowVector3i(0, 1, 2));  // quad fan
  EXPECT_EQ(m.F.row(3), Eigen::RowVector3i(0, 2, 3));
}

TEST(SurfaceIo, OffVariantsAndComments) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/c.off",
                   "COFF # colour per vertex\n# comment line\n\n4 2 0\n"
                   "0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255 255\n0 1 0 9 9 9 255\n"
                   "3 0 1 2 1 2 3\n4 0 1 2 3\n");
  const TriMesh m = read_off(dir + "/c.off");
  EXPECT_EQ(m.V.rows(), 4);
  EXPECT_EQ(m.F.rows(), 3);
  test::write_file(dir + "/inline.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(read_off(dir + "/inline.off").F.rows(), 1);
}

TEST(SurfaceIo, StlWeldsByExactPosition) {
  const std::string p = test::scratch_dir() + "/w.stl";
  test::write_file(p,
                   "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
                   "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\n"
                   "facet normal 0 0 1\nouter loop\nvertex -0 0 0\nvertex 0 1 0\nvertex 0 1.0000001 0\nendloop\nendfacet\n"
                   "endsolid t\n");
  const TriMesh m = read_stl(p);
  EXPECT_EQ(m.F.rows(), 3);
  EXPECT_EQ(m.V.rows(), 5);  // -0 welds onto 0; 1.0000001 stays apart
}

// PLY written by hand in every encoding the reader accepts.
std::string ply_header(const std::string& format, const std::string& vtype, const std::string& ctype,
                       const std::string& itype) {
  return "ply\nformat " + format + " 1.0\ncomment x\nelement vertex 3\nproperty " + vtype + " x\nproperty " + vtype +
         " y\nproperty " + vtype + " z\nproperty uchar red\nelement face 1\nproperty list " + ctype + " " + itype +
         " vertex_indices\nelement edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
}

template <class T>
void put(std::string& s, T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

TEST(SurfaceIo, PlyEncodingsAndTypes) {
  const std::string dir = test::scratch_dir();
  const double P[3][3] = {{0, 0, 0}, {1.5, 0, 0}, {0, 2.25, -1}};
  for (bool big : {false, true})
    for (bool dbl : {false, true}) {
      std::string s = ply_header(big ? "binary_big_endian" : "binary_little_endian", dbl ? "double" : "float",
                                 dbl ? "int" : "uchar", dbl ? "uint" : "int");
      for (const auto& p : P) {
        for (double c : p) dbl ? put<double>(s, c, big) : put<float>(s, static_cast<float>(c), big);
        put<uint8_t>(s, 7, big);
      }
      dbl ? put<int32_t>(s, 3, big) : put<uint8_t>(s, 3, big);
      for (int i : {0, 1, 2}) dbl ? put<uint32_t>(s, i, big) : put<int32_t>(s, i, big);
      put<int32_t>(s, 0, big);
      put<int32_t>(s, 1, big);
      const std::string p = dir + "/t" + std::to_string(big) + std::to_string(dbl) + ".ply";
      test::write_file(p, s);
      const TriMesh m = read_ply(p);
      ASSERT_EQ(m.V.rows(), 3) << p;
      EXPECT_EQ(m.V(2, 1), 2.25);
      EXPECT_EQ(m.V(2, 2), -1.0);
      EXPECT_EQ(m.F.row(0), Eigen::RowVector3i(0, 1, 2));
    }
  test::write_file(dir + "/a.ply", ply_header("ascii", "float", "uchar", "int") + "0 0 0 1\r\n1.5 0 0 1\n0 2.25 -1 1\r3 0 1 2\n0 1\n");
  EXPECT_EQ(read_ply(dir + "/a.ply").V(1, 0), 1.5);
}

TEST(SurfaceIo, UnknownExtensionIsInvalidInput) {
  const std::string p = test::scratch_dir() + "/m.xyz";
  test::write_file(p, "1 2 3\n");
  EXPECT_THROW(read_surface(p), InvalidInput);
  EXPECT_THROW(write_surface(p, test::box_surface()), InvalidInput);
}

}  // namespace
}  // namespace polyhex
