#pragma once
// Helpers shared by the tests: where ../shared is, scratch files, tiny generated meshes, and
// running the polyhex binary.
#include <gtest/gtest.h>

#include <string>

#include "core/mesh.h"

namespace polyhex::test {

/// ../shared (meshes/, peers/, checks/); tests that need it skip when it is absent.
std::string shared_dir();
/// ../shared/meshes/NAME, or skips the calling test when missing (use via POLYHEX_MESH).
std::string shared_mesh(const std::string& name);
bool has_shared_meshes();
bool running_in_ci();

/// A fresh empty directory for this test: build/tests/tmp/<suite>.<test>.
std::string scratch_dir();
void write_file(const std::string& path, const std::string& bytes);
std::string read_file(const std::string& path);

/// Axis-aligned box [lo, hi] as 12 outward triangles, 8 vertices.
TriMesh box_surface(const Eigen::Vector3d& lo = Eigen::Vector3d::Zero(), const Eigen::Vector3d& hi = Eigen::Vector3d::Ones());
/// Unit cube [0,1]^3 as 8 vertices and one VTK-ordered hex.
HexMesh unit_hex();
/// n x n x n grid of unit hexes, VTK order.
HexMesh hex_grid(int n);
/// hex_grid(n) centred at the origin and pulled onto the ball of radius n / 2: each vertex x scaled
/// by |x|_inf / |x|_2, so that the boundary is a sphere (smooth where the cube has its edges).
HexMesh hex_ball(int n);
/// Regular octahedron-subdivided sphere of radius r, outward.
TriMesh sphere_surface(int subdivisions, double r = 1.0);
/// Torus of radii R > r with n x m quads split in two, outward.
TriMesh torus_surface(int n, int m, double R = 2.0, double r = 0.7);

struct RunResult {
  int exit_code;
  std::string out, err;
};
/// Runs the polyhex binary with `args` (shell-quoted by the caller), capturing stdout and stderr.
RunResult run_polyhex(const std::string& args);

}  // namespace polyhex::test

/// Skips a test that reads ../shared/meshes when it is absent, except under CI (CI=true), which
/// always has it: there a missing folder fails the test.
#define POLYHEX_REQUIRE_SHARED()                                                          \
  do {                                                                                    \
    if (!::polyhex::test::has_shared_meshes()) {                                          \
      if (::polyhex::test::running_in_ci()) FAIL() << "CI without " << ::polyhex::test::shared_dir(); \
      GTEST_SKIP() << "no " << ::polyhex::test::shared_dir() << "/meshes";                \
    }                                                                                     \
  } while (0)
