// The polyhex binary as users and scripts see it: exit codes, one-line errors, JSON on stdout,
// and no partial output file after a failure (../shared/CONTRACT.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/mesh_io.h"
#include "io/surface_io.h"
#include "support/test_support.h"
#include "surface/polycube_map.h"

namespace polyhex {
namespace {
namespace fs = std::filesystem;
using test::run_polyhex;

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(Cli, VersionHelpAndUsage) {
  auto r = run_polyhex("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("polyhex 0."), std::string::npos);
  r = run_polyhex("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* cmd : {"check", "quality", "convert", "example", "common"}) {
    EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd;
    EXPECT_EQ(run_polyhex(std::string(cmd) + " --help").exit_code, 0) << cmd;
  }
  for (const char* bad : {"", "frobnicate", "check", "check a.obj --bogus", "example torus",
                          "hex a.obj -o b.vtu --uniform-grid --adaptive-grid"}) {
    r = run_polyhex(std::string("--quiet ") + bad);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_EQ(lines(r.err), 1) << bad << ": " << r.err;
  }
}

TEST(Cli, CheckValidSurfaceGivesJson) {
  const std::string dir = test::scratch_dir();
  write_surface(dir + "/torus.obj", test::torus_surface(24, 12));
  const auto r = run_polyhex("check --json " + dir + "/torus.obj");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["genus"], 1);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["triangles"], 24 * 12 * 2);
  EXPECT_EQ(j["vertices"], 24 * 12);
  for (const char* key : {"closed", "manifold", "oriented", "outward", "valid"}) EXPECT_TRUE(j[key].get<bool>()) << key;
  EXPECT_EQ(j["degenerate_triangles"], 0);
  EXPECT_EQ(j["self_intersections"], 0);
}

TEST(Cli, CheckInvalidSurfaceStillPrintsJsonAndExits2) {
  const std::string dir = test::scratch_dir();
  TriMesh open = test::box_surface();
  open.F.conservativeResize(10, 3);
  write_surface(dir + "/open.off", open);
  const auto r = run_polyhex("check --json " + dir + "/open.off");
  EXPECT_EQ(r.exit_code, 2);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["valid"].get<bool>());
  EXPECT_FALSE(j["closed"].get<bool>());
  EXPECT_NE(r.err.find("open.off"), std::string::npos);
}

TEST(Cli, BadFilesGiveOneLineAndExit2) {
  const std::string dir = test::scratch_dir();
  test::write_file(dir + "/empty.obj", "");
  test::write_file(dir + "/noise.stl", std::string(1000, '\x7f'));
  test::write_file(dir + "/huge.off", "OFF\n1000000000000 1000000000000 0\n");
  test::write_file(dir + "/trunc.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n");
  fs::create_directory(dir + "/folder.obj");
  for (const char* f : {"empty.obj", "noise.stl", "huge.off", "trunc.ply", "folder.obj", "missing.obj"}) {
    for (const char* cmd : {"check ", "check --json "}) {
      const auto r = run_polyhex(std::string("--quiet ") + cmd + dir + "/" + f);
      EXPECT_EQ(r.exit_code, 2) << f;
      EXPECT_EQ(lines(r.err), 1) << f << ": " << r.err;
      EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
    }
  }
}

TEST(Cli, RealFlawedFilesAreRejected) {
  POLYHEX_REQUIRE_SHARED();
  for (const char* f : {"bad/bimba-1k-selfintersecting.off", "bad/beethoven-open.obj"}) {
    const auto r = run_polyhex("check --json " + test::shared_mesh(f));
    EXPECT_EQ(r.exit_code, 2) << f;
    EXPECT_FALSE(nlohmann::json::parse(r.out)["valid"].get<bool>());
  }
  const auto r = run_polyhex("check --json " + test::shared_mesh("nested/head-skull.off"));
  EXPECT_EQ(r.exit_code, 0) << "inside-out is reoriented, not rejected";
  EXPECT_FALSE(nlohmann::json::parse(r.out)["outward"].get<bool>());
  EXPECT_NE(r.err.find("inside out"), std::string::npos);
}

TEST(Cli, ExampleWritesAValidSurfaceAndNothingOnFailure) {
  const std::string dir = test::scratch_dir();
  auto r = run_polyhex("example bracket --resolution 48 -o " + dir + "/bracket.stl");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_polyhex("check --json " + dir + "/bracket.stl");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["genus"], 2);
  r = run_polyhex("--quiet example bracket -o " + dir + "/missing/bracket.obj");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  r = run_polyhex("example nonesuch -o " + dir + "/x.obj");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir + "/x.obj"));
  EXPECT_FALSE(fs::exists(dir + "/missing"));
}

TEST(Cli, QualityAndConvert) {
  const std::string dir = test::scratch_dir();
  HexMesh grid = test::hex_grid(3);
  grid.V(0, 0) = 1.5;  // push the corner vertex past its hex's far face: one inverted hex
  write_volume_mesh(dir + "/grid.vtu", volume_mesh(grid));
  auto r = run_polyhex("quality --json " + dir + "/grid.vtu");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cells"], 27);
  EXPECT_EQ(j["inverted"], 1);
  EXPECT_EQ(j["max_scaled_jacobian"], 1.0);
  EXPECT_EQ(j["worst_hex"]["index"], 0) << "the hex of vertex 0";
  EXPECT_EQ(j["worst_hex"]["scaled_jacobian"], j["min_scaled_jacobian"]);
  EXPECT_LE(j["worst_hex"]["scaled_jacobian"].get<double>(), 0);
  EXPECT_EQ(j["histogram"].size(), 10u);
  int total = 0;
  for (int c : j["histogram"]) total += c;
  EXPECT_EQ(total, 27);
  for (const char* ext : {".vtk", ".mesh", ".msh", ".inp", ".vtu"}) {
    const std::string out = dir + "/converted" + ext;
    r = run_polyhex("convert " + dir + "/grid.vtu " + out);
    ASSERT_EQ(r.exit_code, 0) << ext << ": " << r.err;
    EXPECT_TRUE(fs::exists(out));
    if (std::string(ext) == ".inp") continue;  // no reader of ours; checked with meshio in io_tests
    r = run_polyhex("quality --json " + out);
    ASSERT_EQ(r.exit_code, 0) << ext << ": " << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["min_scaled_jacobian"], j["min_scaled_jacobian"]) << ext;
  }
  r = run_polyhex("convert " + dir + "/grid.vtu " + dir + "/nodir/out.vtk");
  EXPECT_EQ(r.exit_code, 2);
  r = run_polyhex("convert " + dir + "/grid.vtu " + dir + "/out.xyz");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir + "/out.xyz"));
  write_surface(dir + "/box.obj", test::box_surface());
  r = run_polyhex("quality " + dir + "/box.obj");
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace polyhex

namespace polyhex {
namespace {

TEST(CliPolycube, WritesTheContractFilesForASphere) {
  const std::string dir = test::scratch_dir();
  write_surface(dir + "/sphere.off", test::sphere_surface(4));
  auto r = run_polyhex("--quiet polycube " + dir + "/sphere.off -o " + dir + "/out --corners 8");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"domain.vtp", "surface_map.vtp", "report.json"}) EXPECT_TRUE(fs::exists(dir + "/out/" + f)) << f;
  const auto j = nlohmann::json::parse(test::read_file(dir + "/out/report.json"));
  EXPECT_EQ(j["polycube"]["corners"], 8);
  EXPECT_EQ(j["polycube"]["facets"], 6);
  EXPECT_EQ(j["polycube"]["genus"], 0);
  EXPECT_EQ(j["input"]["genus"], 0);
  EXPECT_EQ(j["surface_map"]["flipped_triangles"], 0);
  // Algorithm 1 ran and lowered the angle distortion without raising the area distortion.
  EXPECT_TRUE(j["surface_map"]["optimized"].get<bool>());
  EXPECT_LT(j["surface_map"]["final"]["angle_distortion"].get<double>(),
            j["surface_map"]["initial"]["angle_distortion"].get<double>());
  EXPECT_LE(j["surface_map"]["final"]["area_distortion"].get<double>(),
            j["surface_map"]["initial"]["area_distortion"].get<double>());
  EXPECT_GE(j["surface_map"]["final"]["angle_distortion"].get<double>(), 1.0);
  // The independent check reads the files with VTK, if Debian's python3-vtk9 is there.
  const std::string check = test::shared_dir() + "/checks/mapcheck.py";
  if (fs::exists(check) && std::system("/usr/bin/python3 -c 'import vtk' 2>/dev/null") == 0) {
    const std::string out = dir + "/mapcheck.json";
    ASSERT_EQ(std::system(("/usr/bin/python3 " + check + " " + dir + "/out --budget 8 > " + out).c_str()), 0);
    const auto m = nlohmann::json::parse(test::read_file(out));
    EXPECT_TRUE(m["valid"].get<bool>()) << m.dump();
    EXPECT_NEAR(m["angle_distortion"].get<double>(), j["surface_map"]["final"]["angle_distortion"].get<double>(), 1e-6);
  }
}

// --seed-grids decides which finer grids compete with the first seed (report: seed_candidates);
// --seed-dilation and --protrusion-power how they are made.
TEST(CliPolycube, SeedGridsChooseTheCandidates) {
  const std::string dir = test::scratch_dir();
  write_surface(dir + "/torus.obj", test::torus_surface(48, 24));
  auto candidates = [&](const std::string& option, const std::string& out) {
    const auto r = run_polyhex("--quiet polycube " + dir + "/torus.obj -o " + dir + "/" + out + " --no-optimize " + option);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(test::read_file(dir + "/" + out + "/report.json"))["polycube"]["seed_candidates"];
  };
  const auto none = candidates("--seed-grids none", "none");
  ASSERT_EQ(none.size(), 1u);
  EXPECT_TRUE(none[0]["chosen"].get<bool>());
  const auto first = none[0]["voxel_cells"].get<int>();
  EXPECT_EQ(none[0]["dilation"].get<double>(), 0.0);
  // One grid; --seed-dilation 0 seeds it as it is only, the default dilated too where the
  // choice's area distortion is at least 1 / dilated_area_ratio (not the torus's: 2 candidates).
  const auto plain = candidates("--seed-grids " + std::to_string(first + 6) + " --seed-dilation 0", "plain");
  ASSERT_EQ(plain.size(), 2u);
  EXPECT_GE(plain[1]["voxel_cells"].get<int>(), first + 6);
  EXPECT_EQ(plain[1]["dilation"].get<double>(), 0.0);
  EXPECT_EQ(plain[0]["chosen"].get<bool>() + plain[1]["chosen"].get<bool>(), 1);
  const auto one = candidates("--seed-grids " + std::to_string(first + 6), "one");
  ASSERT_EQ(one.size(), 2u);
  for (int c : {0, 1}) EXPECT_LT(one[c]["area_distortion"].get<double>(), 1 / PolycubeMapOptions{}.dilated_area_ratio);
  EXPECT_EQ(one[1]["voxel_cells"], plain[1]["voxel_cells"]);
  for (const char* bad : {"1", "12,x", "12,", "abc"}) {
    const auto r = run_polyhex("--quiet polycube " + dir + "/torus.obj -o " + dir + "/bad --seed-grids " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
  }
  for (const char* bad : {"-0.1", "2", "x"}) {
    const auto r = run_polyhex("--quiet polycube " + dir + "/torus.obj -o " + dir + "/bad --seed-dilation " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
  }
  // --protrusion-power weights the simplification of every seed; the report says with what.
  const auto weighted = run_polyhex("--quiet polycube " + dir + "/torus.obj -o " + dir + "/weighted --no-optimize "
                                    "--seed-grids none --protrusion-power 2");
  ASSERT_EQ(weighted.exit_code, 0) << weighted.err;
  EXPECT_EQ(nlohmann::json::parse(test::read_file(dir + "/weighted/report.json"))["polycube"]["protrusion_power"], 2.0);
  EXPECT_EQ(nlohmann::json::parse(test::read_file(dir + "/none/report.json"))["polycube"]["protrusion_power"], 0.0);
  for (const char* bad : {"-1", "5", "x"}) {
    const auto r = run_polyhex("--quiet polycube " + dir + "/torus.obj -o " + dir + "/bad --protrusion-power " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/bad"));
}

TEST(CliPolycube, BudgetTooSmallForTheGenusExits3WithTheSmallestThatWorks) {
  const std::string dir = test::scratch_dir();
  write_surface(dir + "/torus.obj", test::torus_surface(48, 24));
  const auto r = run_polyhex("--quiet polycube " + dir + "/torus.obj -o " + dir + "/out --corners 20");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("--corners"), std::string::npos) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out")) << "nothing is written when meshing fails";
  const auto bad = run_polyhex("--quiet polycube " + dir + "/missing.obj -o " + dir + "/out2");
  EXPECT_EQ(bad.exit_code, 2);
}

}  // namespace
}  // namespace polyhex

namespace polyhex {
namespace {

// Fertility's layout at the corners it needs winds its patch boundaries around each other (angle
// distortion over 100): hex says so and exits 3 before the optimization and the volume stage,
// and with --keep leaves the tangled surface map to see (the twisted polycube's, tried last)
TEST(CliHex, ATangledSurfaceMapExits3BeforeTheVolumeStage) {
  POLYHEX_REQUIRE_SHARED();
  const std::string dir = test::scratch_dir();
  const auto r = run_polyhex("--quiet hex " + test::shared_mesh("fertility.off") + " -o " + dir + "/f.vtu --report " +
                             dir + "/f.json --keep " + dir + "/keep");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("angle distortion"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("wind around each other"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("has the last surface map tried"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("TetGen"), std::string::npos) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/f.vtu"));
  EXPECT_FALSE(fs::exists(dir + "/f.json"));
  EXPECT_TRUE(fs::exists(dir + "/keep/domain.vtp"));
  EXPECT_TRUE(fs::exists(dir + "/keep/surface_map.vtp"));
  EXPECT_FALSE(fs::exists(dir + "/keep/tets.vtu"));
  // and its report: the polycube and the map that failed, and why.
  ASSERT_TRUE(fs::exists(dir + "/keep/report.json"));
  const auto j = nlohmann::json::parse(test::read_file(dir + "/keep/report.json"));
  EXPECT_NE(r.err.find(j["error"].get<std::string>()), std::string::npos) << j["error"] << "\n" << r.err;
  EXPECT_FALSE(j["polycube"]["untwisted"].get<bool>());
  EXPECT_EQ(j["input"]["genus"], 4);
  EXPECT_GT(j["surface_map"]["initial"]["angle_distortion"].get<double>(), 10.0);
  EXPECT_FALSE(j.contains("hex"));
}

TEST(CliHex, SphereGivesAHexMeshWithTheContractReport) {
  const std::string dir = test::scratch_dir();
  write_surface(dir + "/sphere.off", test::sphere_surface(3));
  const auto r = run_polyhex("--quiet hex " + dir + "/sphere.off -o " + dir + "/sphere.vtk --corners 8 --cells 2000 --report " +
                             dir + "/report.json --keep " + dir + "/keep");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const VolumeMesh m = read_volume_mesh(dir + "/sphere.vtk");
  EXPECT_EQ(m.T.rows(), 0);
  EXPECT_GT(m.H.rows(), 1000);
  const auto j = nlohmann::json::parse(test::read_file(dir + "/report.json"));
  EXPECT_EQ(j["hex"]["cells"], m.H.rows());
  EXPECT_EQ(j["volume_map"]["inverted_tets"], 0);
  for (const char* key : {"min_scaled_jacobian", "mean_scaled_jacobian", "inverted", "hausdorff_relative"})
    EXPECT_TRUE(j["hex"].contains(key)) << key;
  // One run of the hex stage, at the cells asked for: it left no hex inverted.
  ASSERT_EQ(j["hex"]["regrid"]["runs"].size(), 1u);
  EXPECT_EQ(j["hex"]["regrid"]["cells_factor"], 1.0);
  EXPECT_EQ(j["hex"]["regrid"]["runs"][0]["hexes"], m.H.rows());
  EXPECT_EQ(j["hex"]["regrid"]["runs"][0]["inverted"], 0);
  // The adaptive grid unless --uniform-grid.
  EXPECT_EQ(j["hex"]["adaptive_grid"]["enabled"], true);
  EXPECT_EQ(j["hex"]["adaptive_grid"]["largest_density"], nlohmann::json::array({1.0, 1.0, 1.0}));
  EXPECT_EQ(j["hex"]["adaptive_grid"]["fell_back_to_uniform"], false);
  for (const char* f : {"domain.vtp", "surface_map.vtp", "tets.vtu", "grid.vtu", "surface_distance.vtp", "report.json"})
    EXPECT_TRUE(fs::exists(dir + "/keep/" + f)) << f;
  EXPECT_NE(test::read_file(dir + "/keep/surface_distance.vtp").find("distance_to_hex_relative"), std::string::npos);
  // Where the boundary leaves the surface: a vertex of the unit sphere, and a share of its area.
  const double far = j["hex"]["far_surface_fraction"];
  EXPECT_GE(far, 0);
  EXPECT_LE(far, 1);
  const auto p = j["hex"]["farthest_surface_point"];
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(Eigen::Vector3d(p[0], p[1], p[2]).norm(), 1, 1e-6);
  const VolumeMesh tets = read_volume_mesh(dir + "/keep/tets.vtu");
  ASSERT_FALSE(tets.point_data.empty());
  EXPECT_EQ(tets.point_data[0].name, "polycube");
  // The integer grid on the polycube, each vertex with where it ended: the mesh's first vertices
  // (the padding layer's come after them).
  const VolumeMesh grid = read_volume_mesh(dir + "/keep/grid.vtu");
  ASSERT_FALSE(grid.point_data.empty());
  EXPECT_EQ(grid.point_data[0].name, "solid");
  EXPECT_GT(grid.H.rows(), 0);
  EXPECT_LT(grid.H.rows(), m.H.rows());
  EXPECT_TRUE((grid.V.array() == grid.V.array().round()).all());
  ASSERT_LE(grid.V.rows(), m.V.rows());
  EXPECT_LT((grid.point_data[0].values - m.V.topRows(grid.V.rows())).cwiseAbs().maxCoeff(), 1e-5);
  // The quality command agrees with the report.
  const auto q = run_polyhex("--quiet quality --json " + dir + "/sphere.vtk");
  ASSERT_EQ(q.exit_code, 0) << q.err;
  const auto jq = nlohmann::json::parse(q.out);
  EXPECT_NEAR(jq["mean_scaled_jacobian"].get<double>(), j["hex"]["mean_scaled_jacobian"].get<double>(), 1e-9);
  // Both name the worst hex: the same one, with the minimum.
  EXPECT_EQ(jq["worst_hex"]["index"], j["hex"]["worst_hex"]["index"]);
  EXPECT_NEAR(j["hex"]["worst_hex"]["scaled_jacobian"].get<double>(), j["hex"]["min_scaled_jacobian"].get<double>(), 1e-15);
  EXPECT_EQ(j["hex"]["worst_hex"]["centre"].size(), 3u);
  // Box targets by default; cube ones only in the fallback, which the report names and counts.
  const int cube_hexes = j["hex"]["cube_target_hexes"];
  EXPECT_EQ(j["hex"]["targets"], cube_hexes == 0 ? "box" : cube_hexes == j["hex"]["cells"] ? "cube" : "mixed");
  EXPECT_EQ(j["hex"]["cube_targets_tried"].get<bool>(), j["hex"]["cube_fallback_runs"].get<int>() > 0);
  EXPECT_GE(j["hex"]["polish"]["put_back_vertices"].get<int>(), 0);
  // The last max-min pass on the worst hexes' free vertices lowers neither their count nor the minimum.
  const auto& worst_pass = j["hex"]["worst_hexes"];
  EXPECT_LE(worst_pass["hexes_below_after"].get<int>(), worst_pass["hexes_below_before"].get<int>());
  EXPECT_LE(worst_pass["min_scaled_jacobian_before"].get<double>(), j["hex"]["min_scaled_jacobian"].get<double>());
  if (cube_hexes > 0) {
    EXPECT_TRUE(j["hex"]["cube_targets_tried"].get<bool>());
  }
  // The sphere's densities are floored to 1 on each axis: the uniform grid gives the same hexes.
  const auto c = run_polyhex("--quiet hex " + dir + "/sphere.off -o " + dir +
                             "/cubes.vtu --corners 8 --cells 2000 --cube-targets --strict-inverted --uniform-grid --report " +
                             dir + "/cubes.json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto jc = nlohmann::json::parse(test::read_file(dir + "/cubes.json"));
  EXPECT_EQ(jc["hex"]["targets"], "cube");
  EXPECT_EQ(jc["hex"]["cube_target_hexes"], jc["hex"]["cells"]);
  EXPECT_FALSE(jc["hex"]["cube_targets_tried"].get<bool>());
  EXPECT_EQ(jc["hex"]["cells"], j["hex"]["cells"]) << "the targets change where the vertices go, not the hexes";
  EXPECT_EQ(jc["hex"]["inverted"], 0);
  EXPECT_EQ(jc["hex"]["adaptive_grid"]["enabled"], false);
}

}  // namespace
}  // namespace polyhex

namespace polyhex {
namespace {

// Two tori on one polycube, with the contract's files, the inter-surface maps, a morph and hex
// meshes of one connectivity; a
// sphere with a torus, or one surface alone, is refused (exit 2).
TEST(CliCommon, TwoToriShareAPolycubeWithMapsAMorphAndHexMeshesOfOneConnectivity) {
  const std::string dir = test::scratch_dir();
  write_surface(dir + "/a.off", test::torus_surface(48, 24));
  TriMesh b = test::torus_surface(40, 20, 2.2, 0.6);
  b.V.col(2) *= 0.8;
  b.V.col(0) = b.V.col(0).array() + 5.0;
  write_surface(dir + "/b.obj", b);
  write_surface(dir + "/sphere.off", test::sphere_surface(3));
  auto r = run_polyhex("--quiet common " + dir + "/a.off " + dir + "/b.obj -o " + dir + "/out --morph 2 --hex 800");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"domain.vtp", "surface_map_1.vtp", "surface_map_2.vtp", "map_1_2.vtp", "map_2_1.vtp",
                        "morph_1_2.pvd", "morph_1_2_000.vtp", "morph_1_2_002.vtp", "report.json"})
    EXPECT_TRUE(fs::exists(dir + "/out/" + f)) << f;
  const auto j = nlohmann::json::parse(test::read_file(dir + "/out/report.json"));
  EXPECT_EQ(j["polycube"]["genus"], 1);
  ASSERT_EQ(j["surfaces"].size(), 2u);
  for (const auto& s : j["surfaces"]) {
    EXPECT_EQ(s["flipped_triangles"], 0);
    EXPECT_EQ(s["genus"], 1);
  }
  EXPECT_LE(j["optimization"]["energy"]["final"].get<double>(), j["optimization"]["energy"]["initial"].get<double>());
  // The map from a to b keeps where each vertex was on a.
  const std::string vtp = test::read_file(dir + "/out/map_1_2.vtp");
  EXPECT_NE(vtp.find("Name=\"source\""), std::string::npos);
  EXPECT_NE(test::read_file(dir + "/out/morph_1_2.pvd").find("morph_1_2_001.vtp"), std::string::npos);
  // --hex: both solids meshed with one connectivity.
  EXPECT_EQ(j["hex"]["same_connectivity"], true);
  const VolumeMesh ha = read_volume_mesh(dir + "/out/hex_1.vtu"), hb = read_volume_mesh(dir + "/out/hex_2.vtu");
  EXPECT_GT(ha.H.rows(), 500);
  EXPECT_EQ(ha.H, hb.H);
  for (const auto& m : j["hex"]["meshes"]) EXPECT_EQ(m["inverted"], 0);

  r = run_polyhex("--quiet common " + dir + "/a.off " + dir + "/sphere.off -o " + dir + "/bad");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("genus"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/bad"));
  r = run_polyhex("--quiet common " + dir + "/a.off -o " + dir + "/bad");
  EXPECT_EQ(r.exit_code, 2) << r.err;
}

}  // namespace
}  // namespace polyhex
