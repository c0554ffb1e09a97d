// Replacement global operator new for carepath's executables (not the libraries): blocks of 4 MiB and
// more are marked for transparent huge pages (madvise MADV_HUGEPAGE) before their first touch.
//
// A large model's first solve touches some hundred megabytes of fresh workspace, and on a machine whose
// transparent huge pages are in `madvise` mode (Debian's default) that is one page fault per 4 KiB:
// 38,600 faults and a fifth of zeroconf_N1000_K6's first Pmax solve. glibc's malloc maps such blocks on
// their own, untouched, so advising them right after malloc is what the glibc.malloc.hugetlb=1 tunable
// does, without asking users to set it. Memory still comes from malloc and goes back to free.
// CAREPATH_HUGE_PAGES=0 in the environment turns it off.
//
// Building a large PRISM-language model allocates its arrays as it goes (vectors growing, a hash table
// rehashed), and most of those blocks are below the threshold: there the heap itself is advised. malloc is
// told to keep freed memory (no trimming, blocks up to 32 MiB from the heap rather than fresh mappings,
// the heap grown 64 MiB at a time), and each new stretch of the heap is marked for huge pages when it
// appears — what glibc.malloc.hugetlb=1 with large mmap and trim thresholds does (wlan4_TTM10_k2 from its
// source: 20,000 page faults and 0.45 s become 2,000 and 0.2 s on the reference machine).
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include "allocator_setup.hpp"

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kThreshold = std::size_t{4} << 20;

void advise_huge(void* p, std::size_t size) noexcept {
  const auto begin = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t last = (begin + size) & ~(kHugePage - 1);
  if (last > first) (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

// The end of the main heap advised so far. On the reference VM a 4 KiB page's first touch costs about 8 us
// (2.1 ms per MB) and a 2 MiB huge page's 0.08-0.1 ms, so from about 48 KiB touched a huge page is the
// cheaper, and the heap is advised from its start (its first 8 MiB were left on 4 KiB pages before). A thread's
// own arena is not followed.
std::atomic<std::uintptr_t> advised_end{0};

// The stretch of the heap below its first huge-page boundary cannot be a huge page; a small run's allocations
// all fell in it (leader_sync4_4: 310 page faults a run). One allocation takes that stretch for the process's
// life, untouched past its header (address space, not memory), so that what follows starts on the boundary:
// 200 faults, its whole call 6.9 -> 6.2 ms and its first check 0.4 -> 0.1 ms (docs/benchmarks.md).
std::atomic<void*> below_first_huge_page{nullptr};

void start_heap_on_a_huge_page() noexcept {
  // Where the heap's top starts: past a small chunk taken from it (64 bytes and glibc's 16-byte header). Were
  // it taken from a free list instead, the stretch is misjudged: at most 2 MiB of address space is lost.
  void* probe = std::malloc(64);
  if (probe == nullptr) return;
  const std::uintptr_t top = reinterpret_cast<std::uintptr_t>(probe) + 64;
  std::free(probe);
  const std::uintptr_t boundary = (top + kHugePage - 1) & ~(kHugePage - 1);
  constexpr std::uintptr_t kWorthSkipping = std::uintptr_t{64} << 10;
  if (boundary - top >= kWorthSkipping) {
    below_first_huge_page.store(std::malloc(boundary - top - 32), std::memory_order_relaxed);
  }
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  if (end > boundary) advise_huge(reinterpret_cast<void*>(boundary), end - boundary);
  advised_end.store(std::max(end, boundary), std::memory_order_relaxed);
}

bool enabled() noexcept {
  static const bool on = [] {
    const char* setting = std::getenv("CAREPATH_HUGE_PAGES");
    const bool yes = setting == nullptr || setting[0] != '0';
    if (yes) {
      (void)mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
      (void)mallopt(M_TRIM_THRESHOLD, 1 << 30);
      (void)mallopt(M_TOP_PAD, 64 << 20);
      start_heap_on_a_huge_page();
    }
    return yes;
  }();
  return on;
}

/// malloc with the huge-page advice; nullptr when malloc fails.
[[maybe_unused]] void* allocate_or_null(std::size_t size) noexcept {
  const bool huge = enabled();
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr || !huge) return p;
  if (size >= kThreshold) advise_huge(p, size);
  // Past the advised part of the heap (or outside it): advise the heap's new stretch before it is touched
  // (sbrk(0) reads a cached value).
  std::uintptr_t seen = advised_end.load(std::memory_order_relaxed);
  if (reinterpret_cast<std::uintptr_t>(p) + size <= seen) return p;
  const auto end = reinterpret_cast<std::uintptr_t>(sbrk(0));
  if (end > seen && advised_end.compare_exchange_strong(seen, end, std::memory_order_relaxed)) {
    advise_huge(reinterpret_cast<void*>(seen), end - seen);
  }
  return p;
}

[[maybe_unused]] void* allocate(std::size_t size) {
  void* p = allocate_or_null(size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

// ThreadSanitizer's runtime defines operator new and delete itself (statically, with clang): the tsan
// preset's executables keep its allocator, so that it sees every allocation.
#if defined(__SANITIZE_THREAD__)
#define CAREPATH_THREAD_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define CAREPATH_THREAD_SANITIZER 1
#endif
#endif

#ifndef CAREPATH_THREAD_SANITIZER
void* operator new(std::size_t size) {
  return allocate(size);
}
void* operator new[](std::size_t size) {
  return allocate(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
// The nothrow forms too (std::stable_sort's temporary buffer uses them): every new paired with its delete
// comes from malloc and goes back to free, or AddressSanitizer reports a mismatch.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return allocate_or_null(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return allocate_or_null(size);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
#endif

namespace carepath::cli {
namespace {
constexpr std::size_t kBlock = std::size_t{8} << 20;  // HeapWarmer's blocks
}  // namespace

HeapWarmer::HeapWarmer(std::size_t bytes) {
  // Blocks well below malloc's mmap threshold (set above), so that they come from the heap and freed stay
  // there; only where that setup is on (CAREPATH_HUGE_PAGES unset or not 0), for without it a freed block at
  // the top of the heap may go back to the kernel.
  if (bytes == 0 || !enabled()) return;
  std::vector<void*> blocks;
  try {
    blocks.reserve(bytes / kBlock + 1);
    for (std::size_t done = 0; done < bytes; done += kBlock) {  // whole blocks: at least one
      void* p = allocate_or_null(kBlock);
      if (p == nullptr) break;
      blocks.push_back(p);
    }
    bytes_ = blocks.size() * kBlock;
    worker_ = std::thread([this, blocks] {
      const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
      for (void* block : blocks) {
        // The stop is looked at every 64 pages, so that the destructor does not wait for a whole block.
        auto* byte = static_cast<volatile char*>(block);
        for (std::size_t i = 0; i < kBlock && !stop_.load(std::memory_order_relaxed); i += 64 * page) {
          for (std::size_t k = i; k < std::min(kBlock, i + 64 * page); k += page) byte[k] = 0;
        }
        std::free(block);
      }
    });
  } catch (...) {  // no memory for the list or no thread: nothing warmed, nothing lost
    bytes_ = 0;
    for (void* block : blocks) std::free(block);
  }
}

HeapWarmer::~HeapWarmer() {
  stop_.store(true, std::memory_order_relaxed);
  if (worker_.joinable()) worker_.join();
}

}  // namespace carepath::cli
