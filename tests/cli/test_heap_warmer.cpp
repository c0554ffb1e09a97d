// The executables' allocator setup (planner/cli/allocator_setup.cpp): the heap advised for huge pages from
// its first boundary, and the heap warming, whose memory goes back to malloc's heap for later allocations.
#include "allocator_setup.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <malloc.h>

namespace {

constexpr std::size_t kMiB = std::size_t{1} << 20;

// CAREPATH_HUGE_PAGES=0 turns the allocator setup, and with it the warming, off.
bool allocator_setup_on() {
  const char* setup = std::getenv("CAREPATH_HUGE_PAGES");
  return setup == nullptr || setup[0] != '0';
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

// The VmFlags of the mapping that holds `address`, from /proc/self/smaps ("" when none holds it).
std::string vm_flags_of(const void* address) {
  const auto at = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t begin = 0, end = 0;
    char dash = 0;
    std::istringstream range(line);
    if (range >> std::hex >> begin >> dash >> end && dash == '-' && line.find(':') > line.find(' ')) {
      inside = begin <= at && at < end;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      return line;
    }
  }
  return "";
}

// A small run's allocations start on a huge page (the heap's stretch below its first 2 MiB boundary is taken
// once), in memory advised for huge pages ("hg"): before, the heap's first 8 MiB were not advised.
TEST(AllocatorSetup, ASmallAllocationIsInMemoryAdvisedForHugePages) {
  if (!allocator_setup_on()) GTEST_SKIP() << "CAREPATH_HUGE_PAGES=0";
  if (kAddressSanitizer) GTEST_SKIP() << "AddressSanitizer's allocator is not malloc's heap";
  if (!std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled"))
    GTEST_SKIP() << "no transparent huge pages in this kernel";
  const auto block = std::make_unique<char[]>(64 * 1024);
  const std::string flags = vm_flags_of(block.get());
  ASSERT_FALSE(flags.empty()) << "no mapping in /proc/self/smaps holds the block";
  EXPECT_NE((flags + " ").find(" hg "), std::string::npos) << flags;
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
