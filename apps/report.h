#pragma once
// Shared pieces of the pipeline commands: reading and validating the input surface, the report's
// common fields, and writing JSON atomically.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/progress.h"
#include "hexmesh/hex_quality.h"
#include "io/surface_validation.h"
#include "surface/polycube_map.h"
#include "volume/volume_map.h"

namespace polyhex::app {

struct ValidatedInput {
  TriMesh surface;  ///< outward
  SurfaceReport report;
};

/// Reads and validates SURFACE for a pipeline command: one closed, manifold component.
/// @throws InvalidInput naming the file and the first problem
ValidatedInput read_validated(const std::string& path, Progress& progress);
/// The report's `input` section of a surface read from `path`.
nlohmann::json input_json(const std::string& path, const ValidatedInput& in);

/// Peak resident memory of this process, in MB.
double peak_rss_mb();

/// Writes `j` (indented) to `path` atomically.
void write_json(const std::string& path, const nlohmann::json& j);

/// Fails early, before any work, when `dir` could not be created: its parent is missing or `dir` is a file.
/// @throws IoError
void check_output_directory(const std::string& dir);
/// Creates `dir` if it does not exist (its parent must). @throws IoError
void ensure_directory(const std::string& dir);

/// `text` as an integer if it is one and nothing else ("12", not "12x" or "").
std::optional<int> parse_integer(const std::string& text);

/// The seed grids of the surface stage (PolycubeMapOptions::seed_starts): --seed-grids on `sub`,
/// "none" or grid sizes separated by commas; given, they replace both default lists.
void add_seed_grids_option(CLI::App* sub, std::string& value);
/// @throws InvalidInput for anything but "none" or comma-separated integers of at least 2
std::vector<int> parse_seed_grids(const std::string& text);
/// --seed-dilation on `sub` (PolycubeMapOptions::seed_dilation), default shown.
void add_seed_dilation_option(CLI::App* sub, double& value);
/// --protrusion-power on `sub` (PolycubeMapOptions::staircase_distance_power), default shown.
void add_protrusion_power_option(CLI::App* sub, double& value);

/// A morph as a ParaView series: steps + 1 files PREFIX000EXT, PREFIX001EXT, ... written by
/// write(path, t) at t = 0, 1 / steps, ..., 1, and the collection `pvd` that lists them.
void write_morph_series(const std::string& pvd, const std::string& prefix, const std::string& ext, int steps,
                        const std::function<void(const std::string&, double)>& write);

/// The surface stage's options that `polycube` and `common` both take: --corners, --no-align,
/// --no-optimize, --alpha, --optimize-rounds.
PolycubeMapOptions surface_stage_options(int corners, bool no_align, bool no_optimize, double alpha, int optimize_rounds);

/// DIR/domain.vtp and DIR/surface_map.vtp of the surface stage (CONTRACT.md).
void write_surface_stage(const std::string& dir, const PolycubeMap& m);

/// The report's "polycube" and "surface_map" objects for a surface-stage result.
nlohmann::json polycube_json(const PolycubeMap& m, int corner_budget);
nlohmann::json surface_map_json(const PolycubeMap& m, int input_vertices);
/// The report's "volume_map" object (the fields `volmap` and `hex` share) for a volume-stage result.
nlohmann::json volume_map_json(const VolumeMap& vm);
/// The "worst_hex" object of the `hex` report and of `quality --json`: index, scaled_jacobian,
/// centre (null for a mesh without hexes).
nlohmann::json worst_hex_json(const WorstHex& w);

}  // namespace polyhex::app
