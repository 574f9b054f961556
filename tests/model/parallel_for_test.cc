#include "model/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace model {
namespace {

TEST(ParallelForTest, EveryIndexRunsOnceWhateverTheThreads) {
  for (int threads : {1, 2, 7, 100}) {
    std::vector<int> calls(50, 0);
    std::vector<long> squares(50, -1);
    ParallelFor(50, threads, [&](int i) {
      ++calls[i];
      squares[i] = static_cast<long>(i) * i;
    });
    for (int i = 0; i < 50; ++i) {
      EXPECT_EQ(calls[i], 1) << "threads " << threads << ", index " << i;
      EXPECT_EQ(squares[i], static_cast<long>(i) * i);
    }
  }
  int none = 0;
  ParallelFor(0, 4, [&](int) { ++none; });
  EXPECT_EQ(none, 0);
}

TEST(ParallelForTest, TheLowestThrowingIndexIsRethrownAfterEveryIndexRan) {
  for (int threads : {1, 3}) {
    std::atomic<int> ran{0};
    try {
      ParallelFor(20, threads, [&](int i) {
        ++ran;
        if (i == 17 || i == 5) throw std::runtime_error("index " + std::to_string(i));
      });
      ADD_FAILURE() << "expected an exception";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "index 5");
    }
    EXPECT_EQ(ran.load(), 20);
  }
}

}  // namespace
}  // namespace model
