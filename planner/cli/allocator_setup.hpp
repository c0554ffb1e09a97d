// The executables' heap warming (allocator_setup.cpp): memory a later phase will work in, faulted in on a
// thread of its own while the calling thread goes on (reading the model), then freed for that phase to reuse.
#pragma once

#include <atomic>
#include <cstddef>
#include <thread>

namespace carepath::cli {

/// Takes `bytes`, rounded up to whole blocks of 8 MiB, from the heap, faults their pages in on a worker thread
/// and frees each block once faulted in: later allocations reuse memory the kernel has backed already (on a
/// virtual machine whose host backs a page at its first touch, 2–3 ms per MB: docs/benchmarks.md). Nothing
/// for 0 bytes or with CAREPATH_HUGE_PAGES=0 (malloc then trims what is freed). The destructor stops the
/// touching within 64 pages (what is left is freed untouched) and joins.
class HeapWarmer {
 public:
  explicit HeapWarmer(std::size_t bytes);
  HeapWarmer(const HeapWarmer&) = delete;
  HeapWarmer& operator=(const HeapWarmer&) = delete;
  ~HeapWarmer();
  /// How many bytes it took (whole blocks; 0 when it took none).
  [[nodiscard]] std::size_t bytes() const { return bytes_; }

 private:
  std::size_t bytes_ = 0;
  std::atomic<bool> stop_{false};
  std::thread worker_;
};

}  // namespace carepath::cli
