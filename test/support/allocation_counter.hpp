// Counts the heap allocations of the test binary that includes this, in g_allocations, per thread
// (a test reads the count of the thread it runs on, not of ROS's spinner threads): replaces the
// global operator new/delete. Include it in one translation unit per binary. Not inlined:
// GCC 12 takes an inlined malloc/free pair behind operator new/delete for a mismatched
// deallocation (-Wmismatched-new-delete).
#pragma once

#include <cstdlib>
#include <new>

static thread_local std::size_t g_allocations = 0;
__attribute__((noinline)) void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
__attribute__((noinline)) void operator delete(void* p) noexcept { std::free(p); }
__attribute__((noinline)) void operator delete(void* p, std::size_t) noexcept { std::free(p); }
