// The project and Debian's PCL libraries free each other's clouds, so both must allocate Eigen
// memory the same way: PCL's binaries call malloc and free directly (EIGEN_MALLOC_ALREADY_ALIGNED
// is 1 for them), and CMakeLists.txt keeps it 1 in sanitized builds, where Eigen would otherwise
// switch to its handmade scheme.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <cstdlib>
#include <vector>

static_assert(EIGEN_MALLOC_ALREADY_ALIGNED == 1,
              "Eigen must free with plain free(), as Debian's PCL binaries do");

namespace perception {
namespace {

// The scheme is only sound when malloc itself returns blocks aligned for Eigen, which glibc's and
// the sanitizers' malloc do on x86-64; Eigen's own check of this is compiled out with NDEBUG.
TEST(EigenAllocation, MallocReturnsBlocksAlignedForEigen) {
  std::vector<void*> blocks;
  for (std::size_t size = 16; size <= (1u << 20); size = size * 3 / 2 + 1) {
    void* p = std::malloc(size);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % EIGEN_DEFAULT_ALIGN_BYTES, 0u)
        << size << " bytes";
    blocks.push_back(p);
  }
  for (void* p : blocks) std::free(p);
}

}  // namespace
}  // namespace perception
