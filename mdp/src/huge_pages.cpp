// Replacement global operator new for carepath's executables (not the libraries): blocks of 4 MiB and
// more are marked for transparent huge pages (madvise MADV_HUGEPAGE) before their first touch.
//
// A large model's first solve touches some hundred megabytes of fresh workspace, and on a machine whose
// transparent huge pages are in `madvise` mode (Debian's default) that is one page fault per 4 KiB:
// 38,600 faults and a fifth of zeroconf_N1000_K6's first Pmax solve. glibc's malloc maps such blocks on
// their own, untouched, so advising them right after malloc is what the glibc.malloc.hugetlb=1 tunable
// does, without asking users to set it. Memory still comes from malloc and goes back to free.
// CAREPATH_HUGE_PAGES=0 in the environment turns it off.
#include <cstdint>
#include <cstdlib>
#include <new>

#include <sys/mman.h>

namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kThreshold = std::size_t{4} << 20;

void advise_huge(void* p, std::size_t size) noexcept {
  const auto begin = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t first = (begin + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t last = (begin + size) & ~(kHugePage - 1);
  if (last > first) (void)madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
}

void* allocate(std::size_t size) {
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  if (size >= kThreshold) {
    static const bool enabled = [] {
      const char* setting = std::getenv("CAREPATH_HUGE_PAGES");
      return setting == nullptr || setting[0] != '0';
    }();
    if (enabled) advise_huge(p, size);
  }
  return p;
}

}  // namespace

void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
