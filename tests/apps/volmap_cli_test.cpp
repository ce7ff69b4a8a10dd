// polyhex volmap on the nested head of ../shared/meshes/nested (scalp -> sphere, skull -> polycube,
// brain -> cube): exit codes, the .vtu as VTK reads it, no inverted image tet, the morph series.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/mesh_io.h"
#include "io/surface_io.h"
#include "support/test_support.h"

namespace polyhex {
namespace {
namespace fs = std::filesystem;
using test::run_polyhex;

const Field* find_field(const std::vector<Field>& fields, const std::string& name) {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

std::string run_shell(const std::string& command) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) return out;
  char buf[4096];
  size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  pclose(p);
  return out;
}

int inverted_targets(const VolumeMesh& m, const Field& target) {
  int inverted = 0;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    auto p = [&](int k) -> Eigen::Vector3d { return target.values.row(m.T(t, k)).transpose(); };
    if (tet_signed_volume(p(0), p(1), p(2), p(3)) <= 0) ++inverted;
  }
  return inverted;
}

bool python_has_vtk() { return run_shell("/usr/bin/python3 -c 'import vtk; print(1)' 2>/dev/null").find('1') == 0; }

TEST(VolmapCli, NestedHead) {
  POLYHEX_REQUIRE_SHARED();
  const std::string nested = test::shared_dir() + "/meshes/nested/";
  const std::string dir = test::scratch_dir();
  const std::string out = dir + "/head.vtu";
  const auto r = run_polyhex("--quiet volmap --surface " + nested + "head-scalp.off --target sphere --surface " + nested +
                             "head-skull.off --target polycube --surface " + nested +
                             "head-brain.off --target cube --morph 2 -o " + out + " --report " + dir +
                             "/report.json --untangle-seconds 900");  // wall time must not decide a test
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const VolumeMesh m = read_volume_mesh(out);
  ASSERT_GT(m.T.rows(), 0);
  const Field* target = find_field(m.point_data, "target");
  const Field* region = find_field(m.cell_data, "region");
  const Field* distance = find_field(m.point_data, "target_distance");
  ASSERT_NE(target, nullptr);
  ASSERT_NE(region, nullptr);
  ASSERT_NE(distance, nullptr);
  ASSERT_EQ(target->values.cols(), 3);
  EXPECT_EQ(region->values.minCoeff(), 0);
  EXPECT_EQ(region->values.maxCoeff(), 2);
  EXPECT_GE(distance->values.minCoeff(), 0);
  EXPECT_EQ(inverted_targets(m, *target), 0);
  const auto report = nlohmann::json::parse(test::read_file(dir + "/report.json"));
  EXPECT_EQ(report["volume_map"]["inverted_tets"], 0);
  EXPECT_EQ(report["volume_map"]["tets"], m.T.rows());

  // The morph: 3 steps and the collection listing them; the last step is the image.
  ASSERT_TRUE(fs::exists(dir + "/head.pvd"));
  const std::string pvd = test::read_file(dir + "/head.pvd");
  for (const char* step : {"head_morph_000.vtu", "head_morph_001.vtu", "head_morph_002.vtu"}) {
    EXPECT_NE(pvd.find(step), std::string::npos) << step;
    EXPECT_TRUE(fs::exists(dir + "/" + step)) << step;
  }
  const VolumeMesh last = read_volume_mesh(dir + "/head_morph_002.vtu");
  EXPECT_LE((last.V - target->values).cwiseAbs().maxCoeff(), 1e-9);

  if (python_has_vtk()) {
    const std::string check = run_shell("/usr/bin/python3 " + test::shared_dir() + "/checks/tetcheck.py " + out);
    const auto j = nlohmann::json::parse(check);
    EXPECT_EQ(j["tets"], m.T.rows());
    EXPECT_EQ(j["inverted"], 0) << check;
    EXPECT_TRUE(j["valid"].get<bool>()) << check;
    const std::string reader = run_shell(
        "/usr/bin/python3 -c \"import vtk,sys; r=vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(sys.argv[1]); "
        "r.Update(); g=r.GetOutput(); print(g.GetNumberOfCells(), g.GetPointData().HasArray('target'), "
        "g.GetCellData().HasArray('region'))\" " + out);
    EXPECT_EQ(reader, std::to_string(m.T.rows()) + " 1 1\n");
  }
}

TEST(VolmapCli, BadUsageExits2) {
  const std::string dir = test::scratch_dir();
  write_surface(dir + "/ball.off", test::sphere_surface(2));
  for (const std::string& args :
       {"--surface " + dir + "/ball.off -o " + dir + "/o.vtu",
        "--surface " + dir + "/ball.off --target dodecahedron -o " + dir + "/o.vtu",
        "--surface " + dir + "/ball.off --target polycube:x -o " + dir + "/o.vtu",
        "--surface " + dir + "/missing.off --target cube -o " + dir + "/o.vtu",
        "--surface " + dir + "/ball.off --target cube -o " + dir + "/no/such/dir/o.vtu"}) {
    const auto r = run_polyhex("--quiet volmap " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir + "/o.vtu")) << args;
  }
}

// Goathead's untwisted 60-corner polycube (32 corners) leaves a region of its initial volume map
// folded; volmap then maps the polycube with its twisted corners kept (60 corners), which it does
// not fail on.
TEST(VolmapCli, FallsBackToTheTwistedPolycubeWhereTheUntwistedFails) {
  POLYHEX_REQUIRE_SHARED();
  const std::string dir = test::scratch_dir();
  const auto r = run_polyhex("--quiet volmap --surface " + test::shared_mesh("goathead.obj") +
                             " --target polycube:60 -o " + dir + "/goat.vtu --report " + dir +
                             "/report.json --untangle-seconds 900");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(test::read_file(dir + "/report.json"));
  EXPECT_FALSE(report["surfaces"][0]["target_untwisted"].get<bool>());
  EXPECT_EQ(report["surfaces"][0]["target_corners"], 60);
  const VolumeMesh m = read_volume_mesh(dir + "/goat.vtu");
  const Field* target = find_field(m.point_data, "target");
  ASSERT_NE(target, nullptr);
  EXPECT_EQ(inverted_targets(m, *target), 0);
  EXPECT_EQ(report["volume_map"]["inverted_tets"], 0);
}

TEST(VolmapCli, BallOntoSphere) {
  const std::string dir = test::scratch_dir();
  write_surface(dir + "/ball.off", test::sphere_surface(3));
  const auto r = run_polyhex("--quiet volmap --surface " + dir + "/ball.off --target sphere -o " + dir + "/ball.vtu");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const VolumeMesh m = read_volume_mesh(dir + "/ball.vtu");
  const Field* region = find_field(m.cell_data, "region");
  ASSERT_NE(region, nullptr);
  EXPECT_EQ(region->values.maxCoeff(), 0);
  EXPECT_FALSE(fs::exists(dir + "/ball.pvd"));
}

}  // namespace
}  // namespace polyhex
