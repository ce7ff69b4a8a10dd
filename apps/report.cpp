#include "report.h"

#include <sys/resource.h>

#include <filesystem>
#include <iomanip>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "io/surface_io.h"

namespace polyhex::app {

ValidatedInput read_validated(const std::string& path, Progress& progress) {
  progress.stage("read");
  const TriMesh raw = read_surface(path);
  progress.stage("validate");
  ValidatedInput in;
  in.surface = validated_surface(raw, path, &in.report);
  if (in.report.components != 1)
    throw InvalidInput(path + ": has " + std::to_string(in.report.components) +
                       " components; the pipeline meshes one solid (use volmap for nested surfaces)");
  return in;
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

void write_json(const std::string& path, const nlohmann::json& j) {
  AtomicFile file(path);
  file.stream() << j.dump(2) << "\n";
  file.commit();
}

void check_output_directory(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return;
  if (fs::exists(dir, ec)) throw IoError("cannot write into " + dir + ": it is a file, not a directory");
  const fs::path parent = fs::path(dir).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw IoError("cannot create " + dir + ": directory " + parent.string() + " does not exist");
}

void ensure_directory(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  check_output_directory(dir);
  if (fs::is_directory(dir, ec)) return;
  if (!fs::create_directory(dir, ec) && !fs::is_directory(dir))
    throw IoError("cannot create " + dir + ": " + ec.message());
}

std::optional<int> parse_integer(const std::string& text) {
  size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != text.size()) return std::nullopt;
  return value;
}

std::vector<int> parse_seed_grids(const std::string& text) {
  std::vector<int> grids;
  if (text == "none") return grids;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::optional<int> n = parse_integer(item);
    if (!n || *n < 2) throw InvalidInput("'" + item + "' is not a grid size (an integer of at least 2, or none)");
    grids.push_back(*n);
  }
  if (grids.empty() || text.back() == ',') throw InvalidInput("give grid sizes separated by commas, or none");
  return grids;
}

void add_seed_grids_option(CLI::App* sub, std::string& value) {
  sub->add_option("--seed-grids", value,
                  "voxel grids (cells along the longest side) also seeded from and simplified to the budget, e.g. "
                  "12,16, or none; default 12,16, and 20,24 too where no uniform grid fits the budget")
      ->check([](const std::string& s) {
        try {
          parse_seed_grids(s);
          return std::string();
        } catch (const InvalidInput& e) {
          return std::string(e.what());
        }
      });
}

void add_protrusion_power_option(CLI::App* sub, double& value) {
  sub->add_option("--protrusion-power", value,
                  "the voxel seed's simplification counts each cell it changes by its distance, in cells, from the "
                  "polycube (or from the voxelized solid) to this power, so that legs, ears and horns cost more to cut "
                  "off than staircases do to flatten; 0: every cell alike")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 4.0));
}

void add_seed_dilation_option(CLI::App* sub, double& value) {
  sub->add_option("--seed-dilation", value,
                  "where the chosen seed's area distortion is 2 or more, each seed grid is also voxelized dilated by "
                  "this fraction of a cell (cells within it outside the surface count as inside, so thin parts keep a "
                  "block); 0: no dilated seeds")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.35));
}

PolycubeMapOptions surface_stage_options(int corners, bool no_align, bool no_optimize, double alpha, int optimize_rounds) {
  PolycubeMapOptions opt;
  opt.corner_budget = corners;
  opt.align = !no_align;
  opt.optimize = !no_optimize;
  opt.alpha = alpha;
  opt.max_iterations = optimize_rounds;
  return opt;
}

void write_morph_series(const std::string& pvd, const std::string& prefix, const std::string& ext, int steps,
                        const std::function<void(const std::string&, double)>& write) {
  std::ostringstream series;
  series << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         << "  <Collection>\n";
  for (int s = 0; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    std::ostringstream name;
    name << prefix << std::setw(3) << std::setfill('0') << s << ext;
    write(name.str(), t);
    series << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\""
           << std::filesystem::path(name.str()).filename().string() << "\"/>\n";
  }
  series << "  </Collection>\n</VTKFile>\n";
  AtomicFile file(pvd);
  file.stream() << series.str();
  file.commit();
}

void write_surface_stage(const std::string& dir, const PolycubeMap& m) {
  const auto& d = m.seed.domain;
  const Field facet{"facet", Eigen::VectorXd::LinSpaced(d.Q.rows(), 0, static_cast<double>(d.Q.rows() - 1)), true};
  const Field axis{"axis", d.axis.cast<double>(), true};
  write_vtp(dir + "/domain.vtp", m.domain_V, d.Q, {}, {facet, axis});
  write_vtp(dir + "/surface_map.vtp", m.surface.V, m.surface.F, {{"polycube", m.U, false}},
            {{"patch", m.layout.face_patch.cast<double>(), true},
             {"angle_distortion", m.distortion.per_triangle_angle, false},
             {"area_distortion", m.distortion.per_triangle_area, false}});
}

nlohmann::json input_json(const std::string& path, const ValidatedInput& in) {
  return {{"path", path}, {"vertices", in.report.vertices}, {"triangles", in.report.triangles},
          {"genus", in.report.genus[0]}};
}

nlohmann::json polycube_json(const PolycubeMap& m, int corner_budget) {
  const auto& d = m.seed.domain;
  nlohmann::json candidates = nlohmann::json::array();
  for (const SeedCandidate& c : m.seed_candidates)
    candidates.push_back({{"voxel_cells", c.cells}, {"dilation", c.dilation}, {"corners", c.corners}, {"volume_error", c.volume_error},
                          {"angle_distortion", c.angle_distortion}, {"area_distortion", c.area_distortion},
                          {"chosen", c.chosen}});
  return {{"corner_budget", corner_budget}, {"corners", d.V.rows()}, {"facets", d.Q.rows()}, {"edges", d.E.rows()},
          {"genus", d.genus}, {"voxel_cells", m.seed.cells}, {"dilation", m.seed.dilation}, {"corners_before_simplification", m.seed.corners_before},
          {"staircase_moves", m.seed.staircase_moves}, {"planes_removed", m.seed.planes_removed},
          {"volume_error", m.seed.volume_error}, {"protrusion_power", m.seed.staircase_distance_power},
          {"frame", m.seed.frame.R.isIdentity() ? "input axes" : "principal axes"},
          {"seeds_tried", m.seeds_tried}, {"untwisted", m.untwisted}, {"surface_subdivisions", m.surface_subdivisions}, {"seed_candidates", candidates}, {"rejected_seeds", m.rejected_seeds}};
}

nlohmann::json surface_map_json(const PolycubeMap& m, int input_vertices) {
  auto distortion = [](const Distortion& d) {
    return nlohmann::json{{"angle_distortion", d.angle}, {"area_distortion", d.area}};
  };
  const auto& c = m.corner_stats;
  return {{"initial", distortion(m.initial)},
          {"final", distortion(m.distortion)},
          {"flipped_triangles", m.flipped},
          {"degenerate_images", m.degenerate},
          {"optimized", m.optimized},
          {"iterations", m.iterations},
          {"energy", {{"initial", m.energy_initial}, {"final", m.energy_final}}},
          {"domain_steps", m.domain_steps},
          {"corner_steps", m.corner_steps},
          {"smoothed", m.smoothed},
          {"before_smoothing", {{"angle_distortion", m.angle_before_smoothing}, {"area_distortion", m.area_before_smoothing}}},
          {"corner_optimization",
           {{"variables", c.variables},
            {"evaluations", c.evaluations},
            {"failed_evaluations", c.failed_evaluations},
            {"patches_solved", c.patches_solved},
            {"patches_reused", c.patches_reused},
            {"seconds_per_evaluation", c.seconds_per_evaluation},
            {"seconds_from_scratch_map", c.seconds_from_scratch}}},
          {"vertices", m.surface.V.rows()},
          {"added_vertices", m.surface.V.rows() - input_vertices},
          {"split_edges", m.layout.split_edges},
          {"split_faces", m.layout.split_faces}};
}

nlohmann::json volume_map_json(const VolumeMap& vm) {
  return {{"tets", vm.tets.T.rows()},
          {"vertices", vm.tets.V.rows()},
          {"inverted_tets", vm.inverted_after},
          {"inverted_before_untangling", vm.inverted_before},
          {"untangle_iterations", vm.untangle_iterations},
          {"untangle_inner_iterations", vm.untangle_inner_iterations},
          {"inverted_before_refinement", vm.inverted_before_refinement},
          {"refine_rounds", vm.refine_rounds},
          {"refined_edges", vm.refined_edges},
          {"split_edges", vm.split_edges},
          {"split_faces", vm.split_faces},
          {"split_tets", vm.split_tets},
          {"dropped_slivers", vm.dropped_slivers},
          {"needle_edges", vm.needle_edges}};
}

nlohmann::json worst_hex_json(const WorstHex& w) {
  if (w.index < 0) return nullptr;
  return {{"index", w.index}, {"scaled_jacobian", w.scaled_jacobian}, {"centre", {w.centre.x(), w.centre.y(), w.centre.z()}}};
}

}  // namespace polyhex::app
