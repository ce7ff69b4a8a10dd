// The real benchmark meshes of ../shared/meshes: every one is read and validated, and its genus
// and triangle count agree with the table in ../shared/meshes/README.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <regex>

#include "core/error.h"
#include "io/surface_io.h"
#include "io/surface_validation.h"
#include "support/test_support.h"

namespace polyhex {
namespace {

struct Listed {
  std::string file;
  int triangles, genus;
};

std::vector<Listed> readme_table() {
  std::ifstream in(test::shared_mesh("README.md"));
  std::vector<Listed> out;
  const std::regex row(R"(^\| ([A-Za-z0-9_.-]+\.(obj|off|stl|ply)) \| ([0-9,]+) \| ([0-9]+) \|)");
  std::string line;
  std::smatch m;
  while (std::getline(in, line))
    if (std::regex_search(line, m, row)) {
      std::string count = m[3];
      count.erase(std::remove(count.begin(), count.end(), ','), count.end());
      out.push_back({m[1], std::stoi(count), std::stoi(m[4])});
    }
  return out;
}

TEST(RealMeshes, EveryListedMeshIsValidWithItsGenus) {
  POLYHEX_REQUIRE_SHARED();
  const auto table = readme_table();
  ASSERT_GE(table.size(), 12u) << "the README table was not parsed";
  for (const auto& entry : table) {
    SCOPED_TRACE(entry.file);
    const TriMesh m = read_surface(test::shared_mesh(entry.file));
    const SurfaceReport r = inspect_surface(m, entry.file);
    EXPECT_TRUE(r.valid()) << (r.problems.empty() ? "" : r.problems[0]);
    EXPECT_EQ(r.triangles, entry.triangles);
    EXPECT_EQ(r.components, 1);
    EXPECT_EQ(r.genus, std::vector<int>{entry.genus});
    EXPECT_TRUE(r.outward);
  }
}

TEST(RealMeshes, SelfIntersectingBimbaIsRejected) {
  POLYHEX_REQUIRE_SHARED();
  const std::string path = test::shared_mesh("bad/bimba-1k-selfintersecting.off");
  const SurfaceReport r = inspect_surface(read_surface(path), path);
  EXPECT_EQ(r.triangles, 1390);
  EXPECT_EQ(r.self_intersections, 3);
  EXPECT_TRUE(r.closed);
  EXPECT_FALSE(r.valid());
  EXPECT_NE(r.problems[0].find("intersects"), std::string::npos) << r.problems[0];
}

TEST(RealMeshes, OpenBeethovenIsRejected) {
  POLYHEX_REQUIRE_SHARED();
  const std::string path = test::shared_mesh("bad/beethoven-open.obj");
  const SurfaceReport r = inspect_surface(read_surface(path), path);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.boundary_edges, 504);
  EXPECT_EQ(r.components, 8);
  EXPECT_FALSE(r.valid());
  EXPECT_THROW(validated_surface(read_surface(path), path), InvalidInput);
}

TEST(RealMeshes, NestedHeadLayersFaceInwardAndAreReoriented) {
  POLYHEX_REQUIRE_SHARED();
  for (const char* name : {"head-scalp.off", "head-skull.off", "head-brain.off"}) {
    const std::string path = test::shared_mesh(std::string("nested/") + name);
    const TriMesh m = read_surface(path);
    SurfaceReport r;
    const TriMesh fixed = validated_surface(m, path, &r);
    EXPECT_TRUE(r.valid()) << name;
    EXPECT_FALSE(r.outward) << name;
    EXPECT_EQ(r.genus, std::vector<int>{0});
    EXPECT_GT(signed_volume(fixed), 0) << name;
  }
}

}  // namespace
}  // namespace polyhex
