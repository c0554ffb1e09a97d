// Test helper: replaces the global operator new/delete to count allocations. Include it in exactly one
// source file of a test program of its own; read carepath::test::allocations().
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

// GCC 12 sees the replaced operator new inlined next to std::free and warns of a mismatch that is not
// there (the replacements below pair malloc with free throughout).
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace carepath::test {
inline std::atomic<std::size_t> g_allocations{0};
inline std::size_t allocations() {
  return g_allocations.load(std::memory_order_relaxed);
}
}  // namespace carepath::test

void* operator new(std::size_t size) {
  carepath::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return ::operator new(size);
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
