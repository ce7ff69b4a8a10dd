#include "progress.h"

#include <cstdio>

namespace polyhex {

Progress::Progress(bool quiet) : quiet_(quiet), start_(Clock::now()), stage_start_(start_) {}

void Progress::stage(const std::string& name) {
  done();
  stage_ = name;
  stage_start_ = Clock::now();
}

double Progress::done() {
  const double s = std::chrono::duration<double>(Clock::now() - stage_start_).count();
  if (!stage_.empty() && !quiet_) std::fprintf(stderr, "polyhex: %-24s %8.3f s\n", stage_.c_str(), s);
  stage_.clear();
  return s;
}

void Progress::warn(const std::string& message) { std::fprintf(stderr, "polyhex: warning: %s\n", message.c_str()); }

double Progress::total_seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

}  // namespace polyhex
