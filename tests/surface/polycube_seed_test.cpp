#include "surface/polycube_seed.h"

#include <gtest/gtest.h>

#include <chrono>
#include <iostream>

#include "core/error.h"
#include "examples/example_solids.h"
#include "io/surface_io.h"
#include "support/test_support.h"
#include "surface/level_set.h"
#include "surface/voxel_set.h"

namespace polyhex {
namespace {

Eigen::Matrix3d rotation() {
  return (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(PolycubeSeed, FrameNormalizesAndAlignsWithPrincipalAxes) {
  TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(3, 2, 1));
  box.V = (box.V * rotation().transpose()).rowwise() + Eigen::RowVector3d(5, -2, 7);
  const Frame f = normalizing_frame(box, true);
  const Eigen::MatrixX3d L = f.to_local(box.V);
  EXPECT_LT((f.to_world(L) - box.V).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Vector3d extent = L.colwise().maxCoeff() - L.colwise().minCoeff();
  EXPECT_NEAR(extent.x(), 1.0, 1e-9);
  EXPECT_NEAR(extent.y(), 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(extent.z(), 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(f.R.determinant(), 1.0, 1e-12);
}

TEST(PolycubeSeed, AnAxisAlignedPartKeepsItsOwnAxes) {
  // A rounded L: all but its rounded edges face an axis; its principal axes are tilted by the asymmetry.
  const TriMesh lblock = make_example("lblock", {48});
  Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  EXPECT_GT(axis_alignment(lblock, identity), kPartAlignment);
  const Frame f = normalizing_frame(lblock, true);
  EXPECT_TRUE(f.R.isIdentity()) << f.R;
  // Rotated, the L's own axes are no longer the input's: the principal frame is better aligned.
  TriMesh turned = lblock;
  turned.V = lblock.V * rotation().transpose();
  const Frame g = normalizing_frame(turned, true);
  EXPECT_FALSE(g.R.isIdentity());
  EXPECT_GT(axis_alignment(turned, g.R), axis_alignment(turned, identity));
  // A sphere faces every direction alike.
  EXPECT_NEAR(axis_alignment(test::sphere_surface(5), identity), axis_alignment(test::sphere_surface(5), rotation()), 0.01);
}

PolycubeSeedOptions within(int budget) {
  PolycubeSeedOptions opt;
  opt.corner_budget = budget;
  return opt;
}

TEST(PolycubeSeed, RotatedBoxAndSphereBecomeCubes) {
  TriMesh box = test::box_surface(Eigen::Vector3d::Zero(), Eigen::Vector3d(3, 2, 1));
  box.V = box.V * rotation().transpose();
  for (const TriMesh& s : {box, make_example("sphere", {48})}) {
    const PolycubeSeed seed = seed_polycube(s, 0, within(8));
    EXPECT_EQ(seed.domain.V.rows(), 8);
    EXPECT_EQ(seed.domain.Q.rows(), 6);
    EXPECT_EQ(seed.domain.genus, 0);
  }
}

// The grid a seed started from can be excluded (polycube_map() seeds again when a layout fails):
// the next seed starts from another grid and still fits the budget with the genus.
TEST(PolycubeSeed, AnExcludedGridIsNotSeededFrom) {
  const TriMesh torus = make_example("torus", {48});
  PolycubeSeedOptions opt;
  opt.corner_budget = 60;
  const PolycubeSeed first = seed_polycube(torus, 1, opt);
  opt.excluded_cells = {first.cells};
  const PolycubeSeed second = seed_polycube(torus, 1, opt);
  EXPECT_NE(second.cells, first.cells);
  EXPECT_EQ(second.domain.genus, 1);
  EXPECT_LE(second.domain.V.rows(), 60);
}

// A slab thinner than a cell, between two rows of cell centres, has no cell whose centre is inside;
// dilated by 0.3 cells it keeps the row of cells whose centres lie within that distance, and no
// other. A dilation beyond the level set's narrow band is refused.
TEST(PolycubeSeed, ADilatedVoxelizationKeepsAPartThinnerThanACell) {
  const double cell = 0.25;  // centres at z = 0.125 + 0.25 k
  const Eigen::AlignedBox3d slab(Eigen::Vector3d(-1, -1, 0.1375), Eigen::Vector3d(1, 1, 0.2375));
  auto distance = [&](const Eigen::Vector3d& p) {  // the box's signed distance
    const Eigen::Vector3d q = (p - slab.center()).cwiseAbs() - 0.5 * slab.sizes();
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  };
  const LevelSet field = LevelSet::from_function(distance, slab, 0.05);  // band 0.15
  EXPECT_EQ(voxelize(field, slab, cell).count(), 0);
  const VoxelSet dilated = voxelize(field, slab, cell, 0.3);
  EXPECT_EQ(dilated.count(), 8 * 8);  // the 8 x 8 centres at z = 0.125 (0.0125 below the slab)
  for (long long c = 0; c < static_cast<long long>(dilated.inside.size()); ++c) {
    if (!dilated.inside[c]) continue;
    const Eigen::Vector3i ijk = dilated.cell(c);
    EXPECT_NEAR(0.5 * (dilated.planes[2][ijk.z()] + dilated.planes[2][ijk.z() + 1]), 0.125, 1e-12);
  }
  EXPECT_THROW(voxelize(field, slab, cell, 1.0), InvalidInput);
  EXPECT_THROW(voxelize(field, slab, cell, -0.1), InvalidInput);
}

// Either a polycube of the genus within the budget, or MeshingError naming a larger corner count.
void expect_seed_or_refusal(const std::string& name, const TriMesh& s, int genus, int budget, bool must_fit) {
  SCOPED_TRACE(name + " budget " + std::to_string(budget));
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const PolycubeSeed seed = seed_polycube(s, genus, within(budget));
    EXPECT_LE(seed.domain.V.rows(), budget);
    EXPECT_EQ(seed.domain.genus, genus);
    EXPECT_EQ(seed.domain.V.rows() - seed.domain.E.rows() + seed.domain.Q.rows(), 2 - 2 * genus);
    EXPECT_EQ(quad_genus(voxel_boundary(seed.voxels).Q), genus);
    EXPECT_EQ(twisted_blocks(seed.voxels), 0);
    std::cout << name << " budget " << budget << ": " << seed.cells << " cells, corners " << seed.corners_before
              << " -> " << seed.domain.V.rows() << ", " << seed.domain.Q.rows() << " facets, "
              << seed.planes_removed << " planes removed, volume error " << seed.volume_error << ", "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
  } catch (const MeshingError& e) {
    EXPECT_FALSE(must_fit) << e.what();
    const std::string msg = e.what();
    const auto at = msg.find("the smallest has ");
    ASSERT_NE(at, std::string::npos) << msg;
    EXPECT_GT(std::stoi(msg.substr(at + 17)), budget) << msg;
    std::cout << name << " budget " << budget << ": " << msg << "\n";
  }
}

TEST(PolycubeSeed, ExamplesFitOrSayWhatWouldFit) {
  expect_seed_or_refusal("lblock", make_example("lblock", {48}), 0, 20, true);
  expect_seed_or_refusal("sphere", make_example("sphere", {48}), 0, 60, true);
  expect_seed_or_refusal("torus", make_example("torus", {48}), 1, 60, true);
  expect_seed_or_refusal("torus", make_example("torus", {48}), 1, 20, false);  // a genus-1 polycube has 32 or more
  expect_seed_or_refusal("bracket", make_example("bracket", {48}), 2, 60, false);
}

TEST(PolycubeSeed, ExceedingTheBudgetTakesTheFewestCornersFound) {
  const TriMesh torus = make_example("torus", {48});
  PolycubeSeedOptions opt;
  opt.corner_budget = 20;  // a genus-1 polycube has 32 or more
  EXPECT_THROW(seed_polycube(torus, 1, opt), MeshingError);
  opt.exceed_budget = true;
  const PolycubeSeed seed = seed_polycube(torus, 1, opt);
  EXPECT_GE(seed.domain.V.rows(), 32);
  EXPECT_EQ(quad_genus(seed.domain.Q), 1);
  // The fewest: no more corners than the seed refused with the strict budget names.
  opt.exceed_budget = false;
  try {
    seed_polycube(torus, 1, opt);
  } catch (const MeshingError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(std::stoi(msg.substr(msg.find("the smallest has ") + 17)), seed.domain.V.rows());
  }
}

// Horse in its own frame (legs along -y), 24 cells, dilated by 0.35 cells so that its legs keep
// cells, simplified to 150 corners: counting each changed cell by its distance squared, the local
// moves keep the legs down to the hooves' cells; counting cells alike, they cut the legs off at
// half their length (measured: the domain reaches y = -0.417 and -0.208, the voxels -0.417).
TEST(PolycubeSeed, DistanceWeightedSimplificationKeepsTheHorsesLegs) {
  POLYHEX_REQUIRE_SHARED();
  const TriMesh s = read_surface(test::shared_mesh("horse.off"));
  PolycubeSeedOptions o = within(150);
  o.align = false;
  o.start_cells = 24;
  o.dilation = 0.35;
  double lowest[2] = {0, 0};
  for (int weighted = 0; weighted < 2; ++weighted) {
    o.staircase_distance_power = weighted ? 2 : 0;
    const PolycubeSeed seed = seed_polycube(s, 0, o);
    SCOPED_TRACE(o.staircase_distance_power);
    EXPECT_LE(seed.domain.V.rows(), 150);
    EXPECT_EQ(seed.domain.genus, 0);
    EXPECT_EQ(seed.planes_removed, 0);
    EXPECT_EQ(seed.staircase_distance_power, o.staircase_distance_power);
    lowest[weighted] = seed.domain.V.col(1).minCoeff();
  }
  // The voxelized horse, unsimplified, for its lowest cells.
  o.corner_budget = 100000;
  const PolycubeSeed full = seed_polycube(s, 0, o);
  const double feet = full.domain.V.col(1).minCoeff(), cell = 1.0 / 24;
  EXPECT_NEAR(lowest[1], feet, 0.5 * cell);
  EXPECT_GT(lowest[0], feet + 4 * cell);
}

TEST(PolycubeSeed, RealMeshesFitOrSayWhatWouldFit) {
  POLYHEX_REQUIRE_SHARED();
  const std::tuple<const char*, int, bool> meshes[] = {
      {"spot.obj", 0, true},         {"goathead.obj", 0, true}, {"horse.off", 0, true},    {"max-planck.obj", 0, true},
      {"fandisk.obj", 0, true},     {"bunny.obj", 0, true},     {"armadillo.obj", 0, true}, {"kitten.obj", 1, true},
      {"rockerarm.obj", 1, true},    {"two-torus.off", 2, true}, {"3holes.off", 3, false}};
  for (const auto& [m, genus, fits] : meshes) {
    const TriMesh s = read_surface(test::shared_mesh(m));
    expect_seed_or_refusal(m, s, genus, 60, fits);
    if (genus == 0) expect_seed_or_refusal(m, s, genus, 20, true);
  }
}

}  // namespace
}  // namespace polyhex
