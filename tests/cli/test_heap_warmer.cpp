// The executables' heap warming (planner/cli/allocator_setup.cpp): the memory it faults in goes back to
// malloc's heap, and later allocations are served from it rather than from fresh memory.
#include "allocator_setup.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>
#include <vector>

#include <malloc.h>

namespace {

constexpr std::size_t kMiB = std::size_t{1} << 20;

// CAREPATH_HUGE_PAGES=0 turns the allocator setup, and with it the warming, off.
bool allocator_setup_on() {
  const char* setup = std::getenv("CAREPATH_HUGE_PAGES");
  return setup == nullptr || setup[0] != '0';
}

TEST(HeapWarmer, WarmedMemoryIsKeptInTheHeapAndReused) {
  if (!allocator_setup_on()) GTEST_SKIP() << "CAREPATH_HUGE_PAGES=0";
  {
    const carepath::cli::HeapWarmer warmer(64 * kMiB);
    EXPECT_EQ(warmer.bytes(), 64 * kMiB);
  }  // joins: every block faulted in and freed
  const struct mallinfo2 after = mallinfo2();
  // Counted free in the heap: taken from it (below the mmap threshold) and not trimmed back to the kernel.
  EXPECT_GE(after.fordblks, 64 * kMiB);
  // A phase's arrays after the warming: served from the warmed memory, the heap does not grow.
  std::vector<std::vector<double>> arrays;
  for (int i = 0; i < 6; ++i) arrays.emplace_back(kMiB, 1.0);  // 6 x 8 MiB
  EXPECT_EQ(mallinfo2().arena, after.arena);
}

TEST(HeapWarmer, TakesWholeBlocks) {
  if (!allocator_setup_on()) GTEST_SKIP() << "CAREPATH_HUGE_PAGES=0";
  EXPECT_EQ(carepath::cli::HeapWarmer(0).bytes(), 0u);
  EXPECT_EQ(carepath::cli::HeapWarmer(kMiB).bytes(), 8 * kMiB);
  EXPECT_EQ(carepath::cli::HeapWarmer(8 * kMiB + 1).bytes(), 16 * kMiB);
}

}  // namespace
