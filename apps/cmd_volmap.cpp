// polyhex volmap: the volumetric map of a solid bounded by nested surfaces, each onto its target
// (thesis chapter 3.5.1: heterogeneous nested surfaces, morphs, transfer of a scalar field).
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/error.h"
#include "core/exact_geometry.h"
#include "core/progress.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "polyhex/version.h"
#include "report.h"
#include "surface/polycube_map.h"
#include "volume/harmonic_map.h"
#include "volume/volume_map.h"

namespace polyhex::app {

namespace {

enum class TargetKind { Cube, Sphere, Polycube };

struct Target {
  TargetKind kind = TargetKind::Polycube;
  int corners = 60;
};

Target parse_target(const std::string& text, int default_corners) {
  Target t;
  t.corners = default_corners;
  if (text == "cube") {
    t.kind = TargetKind::Cube;
    t.corners = 8;
  } else if (text == "sphere") {
    t.kind = TargetKind::Sphere;
    t.corners = 8;
  } else if (text == "polycube") {
    t.kind = TargetKind::Polycube;
  } else if (text.rfind("polycube:", 0) == 0) {
    t.kind = TargetKind::Polycube;
    const std::optional<int> n = parse_integer(text.substr(9));
    if (!n || *n < 8) throw InvalidInput("--target " + text + ": the corner budget must be an integer >= 8");
    t.corners = *n;
  } else {
    throw InvalidInput("--target " + text + ": expected cube, sphere or polycube[:N]");
  }
  return t;
}

struct Box {
  Eigen::RowVector3d lo, hi;
  Eigen::RowVector3d center() const { return (lo + hi) / 2; }
  Eigen::RowVector3d extent() const { return hi - lo; }
};
Box bounding_box(const Eigen::MatrixX3d& V) { return {V.colwise().minCoeff(), V.colwise().maxCoeff()}; }

/// The images of one surface on its target, before placement: polycube targets in the surface
/// map's input coordinates, cube and sphere in [-1, 1]^3 about the origin, both turned as the surface is.
struct TargetMap {
  TriMesh surface;         ///< the surface with the layout's added vertices
  Eigen::MatrixX3d image;  ///< #surface.V
  int corners = 0, flipped = 0;
  double seconds = 0;
  VoxelSet voxels;        ///< the polycube's voxel set (PolycubeSeed::voxels)
  bool untwisted = true;  ///< PolycubeMap::untwisted
};

TargetMap map_onto_target(const TriMesh& surface, int genus, const Target& target, const std::string& path,
                          int optimize_rounds, bool untwist) {
  if (target.kind != TargetKind::Polycube && genus != 0)
    throw InvalidInput(path + ": has genus " + std::to_string(genus) + "; targets cube and sphere need genus 0");
  PolycubeMapOptions opt;
  opt.corner_budget = target.corners;
  opt.optimize = optimize_rounds > 0;
  opt.max_iterations = optimize_rounds;
  opt.untwist = untwist;
  const PolycubeMap m = polycube_map(surface, genus, opt);
  TargetMap t;
  t.voxels = m.seed.voxels;
  t.untwisted = m.untwisted;
  t.surface = m.surface;
  t.corners = static_cast<int>(m.seed.domain.V.rows());
  t.flipped = m.flipped;
  t.seconds = m.seconds_domain + m.seconds_layout + m.seconds_map;
  // The surface map aligns the surface's principal axes with the coordinate axes; its images are
  // turned back here, so that nested targets keep the relative orientation of their surfaces (a
  // skull polycube turned against its scalp's sphere would twist the layer between them).
  const Frame& frame = m.seed.frame;
  const Eigen::RowVector3d c = frame.center.transpose();
  if (target.kind == TargetKind::Polycube) {
    t.image = (((m.U.rowwise() - c) * frame.R.transpose()).rowwise() + c).eval();
    return t;
  }
  // The 8-corner polycube is a box: scale it per axis onto the cube [-1, 1]^3.
  const Box box = bounding_box(m.domain_V);
  t.image.resize(m.U.rows(), 3);
  for (Eigen::Index v = 0; v < m.U.rows(); ++v) {
    Eigen::RowVector3d q = 2 * (m.U.row(v) - box.center()).cwiseQuotient(box.extent());
    if (target.kind == TargetKind::Sphere) q.normalize();  // normalized radial projection: bijective
    t.image.row(v) = q * frame.R.transpose();
  }
  return t;
}

bool all_inside(const Eigen::MatrixX3d& points, const TriMesh& surface) {
  for (Eigen::Index v = 0; v < points.rows(); ++v)
    if (winding_number(surface, points.row(v).transpose()) <= 0.5) return false;
  return true;
}
bool any_inside(const Eigen::MatrixX3d& points, const TriMesh& surface) {
  for (Eigen::Index v = 0; v < points.rows(); ++v)
    if (winding_number(surface, points.row(v).transpose()) > 0.5) return true;
  return false;
}

TriMesh union_of(const std::vector<const TriMesh*>& parts) {
  TriMesh u;
  Eigen::Index nv = 0, nf = 0;
  for (const TriMesh* p : parts) {
    nv += p->V.rows();
    nf += p->F.rows();
  }
  u.V.resize(nv, 3);
  u.F.resize(nf, 3);
  nv = nf = 0;
  for (const TriMesh* p : parts) {
    u.V.middleRows(nv, p->V.rows()) = p->V;
    u.F.middleRows(nf, p->F.rows()) = p->F.array() + static_cast<int>(nv);
    nv += p->V.rows();
    nf += p->F.rows();
  }
  return u;
}

bool intersect(const std::vector<const TriMesh*>& parts) {
  SelfIntersectionOptions opt;
  opt.max_pairs = 1;
  return !self_intersecting_pairs(union_of(parts), opt).empty();
}

/// Places and scales the targets so that they nest as the surfaces do: each target at its surface
/// (a cube circumscribing the surface's bounding box, a sphere through its corners, a polycube where
/// the surface map put it), then, parents first, every target that, enlarged by 15% about the centre of its
/// surface's box, leaves its parent's target or meets a sibling's is shrunk by 10% about that centre until it fits.
/// @throws MeshingError when a target cannot be fitted or the placed targets intersect
std::vector<TriMesh> place_targets(const std::vector<TargetMap>& maps, const std::vector<Target>& targets,
                                   const std::vector<int>& parent) {
  const size_t k = maps.size();
  std::vector<TriMesh> placed(k);
  std::vector<Eigen::RowVector3d> center(k);
  for (size_t i = 0; i < k; ++i) {
    const Box box = bounding_box(maps[i].surface.V);
    center[i] = box.center();
    placed[i].F = maps[i].surface.F;
    switch (targets[i].kind) {
      case TargetKind::Cube:
        placed[i].V = (0.5 * box.extent().maxCoeff() * maps[i].image).rowwise() + center[i];
        break;
      case TargetKind::Sphere:
        placed[i].V = (0.5 * box.extent().norm() * maps[i].image).rowwise() + center[i];
        break;
      case TargetKind::Polycube:
        placed[i].V = maps[i].image;
        break;
    }
  }
  std::vector<int> depth(k, 0);
  for (size_t i = 0; i < k; ++i)
    for (int p = parent[i]; p >= 0; p = parent[static_cast<size_t>(p)]) ++depth[i];
  std::vector<size_t> order(k);
  for (size_t i = 0; i < k; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return depth[a] < depth[b]; });
  std::vector<char> done(k, 0);
  const double margin = 1.15;
  for (size_t i : order) {
    if (parent[i] >= 0) {
      const TriMesh& up = placed[static_cast<size_t>(parent[i])];
      bool fits = false;
      for (int attempt = 0; attempt < 60 && !fits; ++attempt) {
        // A target must fit with a margin, enlarged by `margin` about its centre: a gap much thinner
        // than the layer between the surfaces leaves the untangling tets squeezed flat.
        TriMesh enlarged{(margin * (placed[i].V.rowwise() - center[i])).rowwise() + center[i], placed[i].F};
        std::vector<const TriMesh*> group = {&up, &enlarged};
        fits = all_inside(enlarged.V, up);
        for (size_t j = 0; j < k && fits; ++j)
          if (j != i && done[j] && parent[j] == parent[i]) {
            fits = !any_inside(enlarged.V, placed[j]) && !any_inside(placed[j].V, enlarged);
            group.push_back(&placed[j]);
          }
        if (fits) fits = !intersect(group);
        if (!fits) placed[i].V = (0.9 * (placed[i].V.rowwise() - center[i])).rowwise() + center[i];
      }
      if (!fits)
        throw MeshingError("volmap: the target of surface " + std::to_string(i + 1) +
                           " cannot be placed inside the target of surface " + std::to_string(parent[i] + 1));
    }
    done[i] = 1;
  }
  std::vector<const TriMesh*> all;
  for (const auto& p : placed) all.push_back(&p);
  const TriMesh u = union_of(all);
  SelfIntersectionOptions opt;
  opt.max_pairs = 1;
  if (!self_intersecting_pairs(u, opt).empty())
    throw MeshingError("volmap: the placed targets intersect (a target with flipped triangles?)");
  if (nesting_parents(placed) != parent) throw MeshingError("volmap: the placed targets do not nest as the surfaces do");
  return placed;
}

std::string without_extension(const std::string& path) {
  const std::filesystem::path p(path);
  return (p.parent_path() / p.stem()).string();
}

void write_morph(const std::string& out, const VolumeMesh& base, const Eigen::MatrixX3d& image, int steps) {
  const std::string stem = without_extension(out);
  write_morph_series(stem + ".pvd", stem + "_morph_", ".vtu", steps, [&](const std::string& path, double t) {
    VolumeMesh step = base;
    step.V = (1 - t) * base.V + t * image;
    write_volume_mesh(path, step);
  });
}

}  // namespace

Command add_volmap(CLI::App& app, const GlobalOptions& g) {
  auto* sub = app.add_subcommand(
      "volmap", "volumetric map of a solid bounded by S1 with nested interior surfaces S2..., each onto its target");
  struct Args {
    std::vector<std::string> surfaces, targets;
    std::string out, report;
    int morph = 0, corners = 60, optimize_rounds = 0;
    double max_volume = -1;
    double untangle_seconds = UntangleOptions{}.max_seconds;
  };
  auto args = std::make_shared<Args>();
  sub->add_option("--surface", args->surfaces, "closed surface; the first is the outer boundary, the others inside it")
      ->required()
      ->take_all();
  sub->add_option("--target", args->targets, "target of the matching --surface: polycube[:N], cube or sphere")
      ->required()
      ->take_all();
  sub->add_option("-o,--output", args->out, "output tet mesh (.vtu .vtk .mesh .msh .inp)")->required();
  sub->add_option("--morph", args->morph, "also write K+1 steps of the morph solid -> image as a .pvd series beside OUT")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000));
  sub->add_option("--corners", args->corners, "corner budget of polycube targets given without :N")
      ->capture_default_str()
      ->check(CLI::Range(8, 100000));
  sub->add_option("--optimize-rounds", args->optimize_rounds,
                  "rounds of Algorithm 1 on the maps onto polycube targets (0: the initial map; on the nested head one\n"
                  "round left 7 image tets inverted that the initial map does not)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--report", args->report, "JSON report of the run");
  sub->add_option("--max-volume", args->max_volume,
                  "TetGen volume bound; default: the regular tet of three mean surface edge lengths");
  sub->add_option("--untangle-seconds", args->untangle_seconds, "safety cap on the untangling; past it, exit 3 if any tet stays inverted")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->footer(
      "Writes OUT with point data `target` (the image of every vertex) and `target_distance` (distance of the\n"
      "image to the nearest target surface, a scalar field of the target transferred onto the solid), cell\n"
      "data `region` (0 for the outermost layer, i for the solid inside surface i+1 minus the surfaces in it).\n"
      "Targets nest as the surfaces do: a cube around its surface's box, a sphere through the box corners,\n"
      "a polycube where the surface map puts it, each shrunk into its parent's target where needed.");
  return {sub, [args, &g] {
            if (args->surfaces.size() != args->targets.size())
              throw InvalidInput("volmap: " + std::to_string(args->surfaces.size()) + " --surface but " +
                                 std::to_string(args->targets.size()) + " --target; give one target per surface");
            std::vector<Target> targets;
            for (const auto& t : args->targets) targets.push_back(parse_target(t, args->corners));
            check_output_path(args->out);
            Progress progress(g.quiet);
            const size_t k = args->surfaces.size();
            std::vector<ValidatedInput> inputs;
            for (const auto& path : args->surfaces) inputs.push_back(read_validated(path, progress));
            auto map_targets = [&](bool untwist) {
              std::vector<TargetMap> maps;
              for (size_t i = 0; i < k; ++i) {
                progress.stage("target " + std::to_string(i + 1) + " (" + args->targets[i] + ")");
                maps.push_back(map_onto_target(inputs[i].surface, inputs[i].report.genus[0], targets[i],
                                               args->surfaces[i], args->optimize_rounds, untwist));
              }
              return maps;
            };
            std::vector<TargetMap> maps = map_targets(true);
            progress.stage("nesting");
            std::vector<TriMesh> inputs_only;
            for (size_t i = 0; i < k; ++i) inputs_only.push_back(inputs[i].surface);
            const std::vector<int> parent = nesting_parents(inputs_only);
            for (size_t i = 0; i < k; ++i) {
              int root = static_cast<int>(i);
              while (parent[static_cast<size_t>(root)] >= 0) root = parent[static_cast<size_t>(root)];
              if (root != 0)
                throw InvalidInput(args->surfaces[i] + ": is not inside the first surface " + args->surfaces[0]);
            }
            if (k > 1) {
              std::vector<const TriMesh*> parts;
              for (const auto& s : inputs_only) parts.push_back(&s);
              if (intersect(parts)) throw InvalidInput("volmap: the surfaces intersect each other");
            }
            VolumeMapOptions vopt;
            vopt.max_volume = args->max_volume;
            vopt.untangle.max_seconds = args->untangle_seconds;
            // The whole map at once, as before f92a852: on volmap's initial polycube maps (no round
            // of Algorithm 1) the local untangling fails on kitten, goathead, rockerarm and
            // armadillo, whose runs its attempt made slower (30.7 -> 36.9 s, 9.8 -> 18.4 s, 70 ->
            // 108 s, 107 -> 216 s), though it sped up bunny (60 -> 41 s), fandisk (untangling 13.0
            // -> 7.4 s), horse (9.9 -> 6.5 s), spot and two-torus by less.
            vopt.local_rings = 0;
            std::vector<TriMesh> placed;
            auto map_solid = [&] {
              placed = place_targets(maps, targets, parent);
              progress.stage("volume map");
              std::vector<TriMesh> surfaces;
              std::vector<Eigen::MatrixX3d> images;
              for (size_t i = 0; i < k; ++i) {
                surfaces.push_back(maps[i].surface);
                images.push_back(placed[i].V);
              }
              return k == 1 ? map_volume(surfaces[0], images[0], vopt) : map_nested_volume(surfaces, images, vopt);
            };
            VolumeMap vm;
            try {
              vm = map_solid();
            } catch (const MeshingError& untwisted) {
              // As in the hex stage (hex_pipeline()): the polycubes with their twisted corners kept
              // are tried before giving up, where they differ.
              std::vector<TargetMap> twisted;
              try {
                twisted = map_targets(false);
              } catch (const MeshingError&) {
                throw untwisted;
              }
              bool same = true;
              for (size_t i = 0; i < k; ++i) same &= twisted[i].voxels == maps[i].voxels;
              if (same) throw;
              maps = std::move(twisted);
              try {
                vm = map_solid();
              } catch (const MeshingError& e) {
                throw MeshingError(std::string(untwisted.what()) + "; with the polycubes' twisted corners kept: " + e.what());
              }
            }
            progress.stage("transfer");
            std::vector<const TriMesh*> parts;
            for (const auto& p : placed) parts.push_back(&p);
            const Eigen::VectorXd distance = distances_to_surface(vm.image, union_of(parts));
            progress.stage("write");
            VolumeMesh mesh = volume_mesh(vm.tets);
            mesh.point_data.push_back({"target", vm.image, false});
            mesh.point_data.push_back({"target_distance", distance, false});
            mesh.cell_data.push_back({"region", vm.region.cast<double>(), true});
            write_volume_mesh(args->out, mesh);
            if (args->morph > 0) write_morph(args->out, mesh, vm.image, args->morph);
            if (!args->report.empty()) {
              const double map_seconds = vm.seconds_presplit + vm.seconds_factorize_and_solve + vm.seconds_untangle + vm.seconds_refine;
              nlohmann::json surfaces_json = nlohmann::json::array();
              for (size_t i = 0; i < k; ++i)
                surfaces_json.push_back({{"path", args->surfaces[i]}, {"target", args->targets[i]},
                                         {"vertices", inputs[i].report.vertices}, {"genus", inputs[i].report.genus[0]},
                                         {"target_corners", maps[i].corners}, {"target_untwisted", maps[i].untwisted},
                                         {"flipped_triangles", maps[i].flipped},
                                         {"parent", parent[i]}, {"surface_map_s", maps[i].seconds}});
              nlohmann::json report = {
                  {"polyhex_version", kVersion},
                  {"surfaces", surfaces_json},
                  {"volume_map", volume_map_json(vm)},
                  {"timings_s",
                   {{"tetrahedralize", vm.seconds_tetrahedralize}, {"presplit", vm.seconds_presplit},
                    {"factorize", vm.seconds_factorize}, {"factorize_and_solve", vm.seconds_factorize_and_solve},
                    {"untangle", vm.seconds_untangle}, {"refine", vm.seconds_refine}, {"total", progress.total_seconds()}}},
                  {"peak_rss_mb", peak_rss_mb()}};
              report["volume_map"]["regions"] = vm.region.maxCoeff() + 1;
              report["volume_map"]["map_over_factorization"] = vm.seconds_factorize > 0 ? map_seconds / vm.seconds_factorize : 0.0;
              write_json(args->report, report);
            }
            progress.done();
            return 0;
          }};
}

}  // namespace polyhex::app
