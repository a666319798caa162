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
#include <cstdint>
#include <cstdlib>
#include <cstring>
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
  static constexpr std::size_t kHeader = sizeof(char*);       // the chunk's address

  BigBufferAllocator() = default;
  template <class U>
  BigBufferAllocator(const BigBufferAllocator<U>&) {}

  // A large block is one malloc'd chunk of the rounded size plus a huge page, aligned inside
  // (the chunk's address kept in the word before the aligned block). Each block is then one
  // chunk that glibc hands back whole when it is freed, so the next render's block of the same
  // size fits the hole exactly and finds its pages already there. (std::aligned_alloc split a
  // chunk of size + alignment and kept the pieces apart: the holes did not fit the next request,
  // the heap grew by a few huge pages per render, and each was faulted in and zeroed again.)
  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kFrom) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    if (rounded > std::size_t(-1) - 2 * kHuge) throw std::bad_array_new_length();
    char* raw = static_cast<char*>(std::malloc(rounded + kHuge + kHeader));
    if (!raw) throw std::bad_alloc();
    const std::uintptr_t at =
        (reinterpret_cast<std::uintptr_t>(raw) + kHeader + kHuge - 1) / kHuge * kHuge;
    char* p = raw + (at - reinterpret_cast<std::uintptr_t>(raw));
    std::memcpy(p - sizeof(char*), &raw, sizeof(char*));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure changes nothing
#endif
    return reinterpret_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kFrom) {
      ::operator delete(p);
      return;
    }
    char* raw;
    std::memcpy(&raw, reinterpret_cast<char*>(p) - sizeof(char*), sizeof(char*));
    std::free(raw);
  }
  template <class U>
  bool operator==(const BigBufferAllocator<U>&) const {
    return true;
  }
};

}  // namespace fxr
