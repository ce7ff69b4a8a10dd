#pragma once
// Writing an output file so that a failed run never leaves a partial file at its path.
#include <fstream>
#include <string>

namespace polyhex {

/// Opens a temporary file beside `path`; commit() renames it onto `path`. Destroyed without
/// commit(), the temporary is removed. @throws IoError if the directory of `path` does not exist
/// or is not writable.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path, bool binary = false);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The stream to write into (the temporary file).
  std::ofstream& stream() { return out_; }
  /// The temporary's path, for writers that open files themselves (VTK); stream() is closed then.
  const std::string& temporary_path() const { return temp_; }
  /// Flushes, checks for write errors, and renames onto the final path. @throws IoError
  void commit();

 private:
  std::string path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// @throws IoError naming `path` when its directory is missing or it names a directory.
void check_output_path(const std::string& path);

}  // namespace polyhex
