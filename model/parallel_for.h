#pragma once
/// @file
/// Running independent work items on threads so that results do not depend on the thread count.

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace model {

/// Calls f(i) once for every i in [0, n), on min(threads, n) threads (at least 1; the calling
/// thread is one of them), in no particular order. When f writes only what belongs to its index
/// (e.g. results[i]), the results are the same for any number of threads. If calls throw, every
/// index still runs, and the exception of the lowest index that threw is rethrown at the end.
inline void ParallelFor(int n, int threads, const std::function<void(int)>& f) {
  std::vector<std::exception_ptr> errors(std::max(n, 0));
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        f(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, n); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace model
