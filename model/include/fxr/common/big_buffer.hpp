// fxr/common/big_buffer.hpp — an allocator for the few large, growing, short-lived buffers of a
// recording (the work trace's quads and texel taps, the timing model's jobs): from 1 MiB on it
// allocates whole 2 MiB-aligned blocks and asks Linux for transparent huge pages
// (madvise(MADV_HUGEPAGE), which the default "madvise" mode of THP honours). On a virtual
// machine a first-touch page fault costs microseconds, and a vector of millions of records
// touches thousands of 4 KiB pages; with huge pages it touches a few. Elsewhere, or when the
// kernel declines, it is plain aligned memory. No output depends on it (docs/timing.md,
// "The cost of timing mode").
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace fxr {

template <class T>
struct BigBufferAllocator {
  using value_type = T;
  static constexpr std::size_t kHuge = std::size_t(2) << 20;  // 2 MiB
  static constexpr std::size_t kFrom = std::size_t(1) << 20;  // 1 MiB

  BigBufferAllocator() = default;
  template <class U>
  BigBufferAllocator(const BigBufferAllocator<U>&) {}

  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kFrom) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    void* p = std::aligned_alloc(kHuge, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure changes nothing
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kFrom) {
      ::operator delete(p);
    } else {
      std::free(p);
    }
  }
  template <class U>
  bool operator==(const BigBufferAllocator<U>&) const {
    return true;
  }
};

}  // namespace fxr
