#pragma once
// Progress on stderr: one line per stage with its elapsed time; silent when quiet.
#include <chrono>
#include <string>

namespace polyhex {

class Progress {
 public:
  explicit Progress(bool quiet = false);
  /// Ends the current stage (printing its time) and starts `name`.
  void stage(const std::string& name);
  /// Ends the current stage; returns its seconds.
  double done();
  /// A warning line, printed even when quiet.
  static void warn(const std::string& message);
  /// Seconds since construction.
  double total_seconds() const;

 private:
  using Clock = std::chrono::steady_clock;
  bool quiet_;
  Clock::time_point start_, stage_start_;
  std::string stage_;
};

/// Seconds elapsed since `start` (for the timings of reports).
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace polyhex
