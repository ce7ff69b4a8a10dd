// Every surface reader fed broken files: each must throw the documented exception with a message
// that names the file, quickly and without allocating what a header merely claims.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <random>

#include "core/error.h"
#include "io/surface_io.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

struct BadCase {
  const char* name;
  const char* ext;
  std::string bytes;
  const char* message;  // a part of the expected message
};

std::string binary_stl(uint32_t claimed, uint32_t actual) {
  std::string s(80, ' ');
  s.append(reinterpret_cast<const char*>(&claimed), 4);
  s.append(50 * actual, '\0');
  return s;
}

std::vector<BadCase> cases() {
  std::mt19937 rng(3);
  std::string noise(4096, '\0');
  for (char& c : noise) c = static_cast<char>(rng());
  return {
      {"obj_no_faces", ".obj", "v 0 0 0\nv 1 0 0\n", "no triangles"},
      {"obj_out_of_range", ".obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "references vertex 3"},
      {"obj_zero_index", ".obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "index 0"},
      {"obj_negative_before_first", ".obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "before the first vertex"},
      {"obj_non_integer", ".obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2.5\n", "expected an integer"},
      {"obj_nan", ".obj", "v 0 nan 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite"},
      {"obj_inf", ".obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite"},
      {"obj_huge_exponent", ".obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite"},
      {"obj_two_vertex_face", ".obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "at least 3"},
      {"obj_garbage_coordinate", ".obj", "v 0 0 zero\n", "expected a number"},
      {"obj_random_bytes", ".obj", noise, ""},
      {"off_bad_header", ".off", "PLY\n3 1 0\n", "not an OFF file"},
      {"off_huge_count", ".off", "OFF\n1000000000000 1 0\n0 0 0\n", "claims 1000000000000 vertices"},
      {"off_huge_faces", ".off", "OFF\n3 999999999999 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "claims 999999999999 faces"},
      {"off_negative_count", ".off", "OFF\n-3 1 0\n", "negative"},
      {"off_truncated_vertices", ".off", "OFF\n4 1 0\n0 0 0\n1 0 0\n", "ends after 2 of 4 vertices"},
      {"off_truncated_faces", ".off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "ends after 1 of 2 faces"},
      {"off_negative_index", ".off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "references vertex -1"},
      {"off_out_of_range", ".off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "references vertex 3 of 3"},
      {"off_short_face", ".off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "lists 2 of its 3"},
      {"off_nan", ".off", "OFF\n3 1 0\n0 0 0\nNaN 0 0\n0 1 0\n3 0 1 2\n", "non-finite"},
      {"off_random_bytes", ".off", noise, ""},
      {"stl_count_too_large", ".stl", binary_stl(10, 3), "claims 10 triangles"},
      {"stl_count_too_small", ".stl", binary_stl(1, 3), "claims 1 triangles"},
      {"stl_huge_count", ".stl", binary_stl(4000000000u, 1), "claims 4000000000"},
      {"stl_tiny", ".stl", "abc", "too short"},
      {"stl_ascii_truncated", ".stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n", "truncated"},
      {"stl_ascii_nan", ".stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 nan\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n", "non-finite"},
      {"stl_random_bytes", ".stl", noise, ""},
      {"ply_no_magic", ".ply", "plx\nformat ascii 1.0\nend_header\n", "not a PLY"},
      {"ply_no_end_header", ".ply", "ply\nformat ascii 1.0\nelement vertex 3\n", "end_header"},
      {"ply_huge_count", ".ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0000", "claims 1000000000000"},
      {"ply_truncated_binary", ".ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" + std::string(30, '\0'), "truncated"},
      {"ply_out_of_range", ".ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "references vertex 7 of 3"},
      {"ply_non_integer_index", ".ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1.5\n", "expected an integer"},
      {"ply_inf", ".ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "non-finite"},
      {"ply_random_bytes", ".ply", "ply\n" + noise, ""},
  };
}

class SurfaceBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(SurfaceBadInput, ThrowsInvalidInputNamingTheFile) {
  const BadCase& c = GetParam();
  const std::string path = test::scratch_dir() + "/" + c.name + c.ext;
  test::write_file(path, c.bytes);
  const auto start = std::chrono::steady_clock::now();
  try {
    read_surface(path);
    FAIL() << "no exception for " << c.name;
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.message), std::string::npos) << "message: " << msg << "\nexpected: " << c.message;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line";
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0) << "no hang";
}

INSTANTIATE_TEST_SUITE_P(Readers, SurfaceBadInput, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(SurfaceBadFiles, MissingEmptyDirectoryUnreadable) {
  const std::string dir = test::scratch_dir();
  for (const char* ext : {".obj", ".off", ".stl", ".ply"}) {
    EXPECT_THROW(read_surface(dir + "/missing" + ext), IoError);
    test::write_file(dir + "/empty" + ext, "");
    EXPECT_THROW(read_surface(dir + "/empty" + ext), InvalidInput);
    std::filesystem::create_directory(dir + "/folder" + ext);
    EXPECT_THROW(read_surface(dir + "/folder" + ext), IoError);
  }
  if (::geteuid() != 0) {  // root reads anything
    const std::string p = dir + "/locked.obj";
    test::write_file(p, "v 0 0 0\n");
    std::filesystem::permissions(p, std::filesystem::perms::none);
    EXPECT_THROW(read_surface(p), IoError);
  }
}

TEST(SurfaceBadFiles, MixedLineEndingsParse) {
  const std::string p = test::scratch_dir() + "/mixed.off";
  test::write_file(p, "OFF\r\n3 1 0\r0 0 0\n1 0 0\r\n0 1 0\r3 0 1 2");
  const TriMesh m = read_surface(p);
  EXPECT_EQ(m.V.rows(), 3);
  EXPECT_EQ(m.F.rows(), 1);
}

TEST(SurfaceBadFiles, WritingIntoAMissingDirectoryLeavesNothing) {
  const std::string dir = test::scratch_dir();
  for (const char* ext : {".obj", ".off", ".stl", ".ply", ".vtp"}) {
    const std::string p = dir + "/no/such/dir/out" + ext;
    EXPECT_THROW(write_surface(p, test::box_surface()), IoError);
    EXPECT_FALSE(std::filesystem::exists(p));
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "no temporary left behind";
}

}  // namespace
}  // namespace polyhex
