#include "atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>

#include "core/error.h"

namespace polyhex {
namespace fs = std::filesystem;

void check_output_path(const std::string& path) {
  const fs::path p(path);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError("cannot write " + path + ": directory " + dir.string() + " does not exist");
  if (fs::is_directory(p, ec)) throw IoError("cannot write " + path + ": it is a directory");
  if (p.filename().empty()) throw IoError("cannot write '" + path + "': no file name");
}

AtomicFile::AtomicFile(const std::string& path, bool binary) : path_(path) {
  check_output_path(path);
  static std::atomic<int> counter{0};
  const fs::path p(path);
  temp_ = (p.parent_path() / ("." + p.filename().string() + ".tmp" + std::to_string(::getpid()) + "-" +
                              std::to_string(counter++)))
              .string();
  out_.open(temp_, binary ? std::ios::out | std::ios::binary | std::ios::trunc : std::ios::out | std::ios::trunc);
  if (!out_) throw IoError("cannot write " + path + ": permission denied or read-only directory");
  out_.precision(17);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(temp_.c_str());
  }
}

void AtomicFile::commit() {
  if (out_.is_open()) {
    out_.flush();
    if (!out_) throw IoError("cannot write " + path_ + ": write failed (disk full?)");
    out_.close();
  }
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) throw IoError("cannot write " + path_ + ": " + ec.message());
  committed_ = true;
}

}  // namespace polyhex
