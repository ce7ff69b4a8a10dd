#include "report.h"

#include <sys/resource.h>

#include <filesystem>

#include "core/error.h"
#include "io/atomic_file.h"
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

}  // namespace polyhex::app
