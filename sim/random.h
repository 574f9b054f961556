#pragma once
/// @file
/// A small random source whose output is the same on every platform: std::mt19937_64 (fully
/// specified by the standard) with our own uniform, integer and normal draws (the standard
/// library's distributions are implementation-defined, so their numbers differ between
/// libstdc++ and libc++). Normal draws use std::log, std::sqrt and std::cos, which IEEE libms
/// agree on to the last bit or nearly so.

#include <cstdint>
#include <random>

namespace sim {

class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}

  /// The next raw 64-bit word of the engine.
  uint64_t Next() { return engine_(); }
  /// Uniform in [0, 1): the top 53 bits of one engine word.
  double Uniform();
  /// Uniform in [lo, hi) (lo when lo == hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Uniform integer in [lo, hi] (inclusive; lo when hi <= lo), unbiased (rejection).
  int UniformInt(int lo, int hi);
  /// Standard normal (mean 0, standard deviation 1) by Box–Muller, one engine word pair per
  /// pair of draws (the second is cached).
  double Normal();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

}  // namespace sim
