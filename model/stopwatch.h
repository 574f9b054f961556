#pragma once
/// @file
/// Wall-clock time of a pipeline's steps.

#include <chrono>

namespace model {

/// Started on construction. Lap() returns the seconds since the previous lap (or the start)
/// and starts the next one.
class Stopwatch {
 public:
  double Lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - lap_).count();
    lap_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point lap_ = std::chrono::steady_clock::now();
};

}  // namespace model
