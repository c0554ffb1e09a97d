// carepath-first-touch: what faulting in fresh memory costs on this machine (docs/benchmarks.md, issue 24):
// mmap a block, touch a byte per page, three times with 4 KiB pages and three with huge pages advised.
#include <sys/mman.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

int main(int argc, char** argv) {
  const std::size_t megabytes = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 200;
  const std::size_t bytes = megabytes << 20;
  if (megabytes == 0) {
    std::fprintf(stderr, "usage: carepath-first-touch [MEGABYTES]\n");
    return 2;
  }
  for (int huge = 0; huge < 2; ++huge) {
    for (int round = 0; round < 3; ++round) {
      void* block = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (block == MAP_FAILED) {
        std::perror("carepath-first-touch: mmap");
        return 1;
      }
      auto* p = static_cast<volatile char*>(block);
      if (huge != 0) (void)madvise(block, bytes, MADV_HUGEPAGE);
      const auto t0 = std::chrono::steady_clock::now();
      for (std::size_t i = 0; i < bytes; i += 4096) p[i] = 1;
      const auto t1 = std::chrono::steady_clock::now();
      std::memset(block, 2, bytes);
      const auto t2 = std::chrono::steady_clock::now();
      std::printf("%s pages, round %d: first touch %.3f ms per MB, then writing it all %.3f ms per MB\n",
                  huge != 0 ? "huge" : "4 KiB", round + 1,
                  std::chrono::duration<double, std::milli>(t1 - t0).count() / static_cast<double>(megabytes),
                  std::chrono::duration<double, std::milli>(t2 - t1).count() / static_cast<double>(megabytes));
      munmap(block, bytes);
    }
  }
  return 0;
}
