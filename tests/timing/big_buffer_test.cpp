// The recording's huge-page buffers (fxr/common/big_buffer.hpp): aligned, usable, and, in a
// process that renders again and again with the steady allocator of `--repeat` and `sweep`
// (glibc's mmap threshold at 32 MiB, no trimming), reusing the memory the previous render freed
// instead of growing the heap by some huge pages each render.
#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "fxr/common/big_buffer.hpp"

namespace fxr {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitizedHeap = true;  // ASan's allocator: mallinfo2() does not describe it
#else
constexpr bool kSanitizedHeap = false;
#endif

template <class T>
using Big = std::vector<T, BigBufferAllocator<T>>;

struct Record {  // the size of a trace's quad record
  std::uint32_t a, b, c;
};

TEST(BigBuffer, LargeBlocksAreHugePageAlignedAndUsable) {
  BigBufferAllocator<Record> alloc;
  for (const std::size_t n : {std::size_t(1), std::size_t(90'000), std::size_t(87'382),
                              std::size_t(87'381), std::size_t(400'000), std::size_t(1'000'000)}) {
    Record* p = alloc.allocate(n);
    const bool large = n * sizeof(Record) >= BigBufferAllocator<Record>::kFrom;
    if (large) {
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % BigBufferAllocator<Record>::kHuge, 0u) << n;
    }
    for (std::size_t i = 0; i < n; ++i)  // every element writable (ASan checks the bounds)
      p[i] = Record{std::uint32_t(i), 1, 2};
    EXPECT_EQ(p[n - 1].a, std::uint32_t(n - 1));
    alloc.deallocate(p, n);
  }
}

// One "render": buffers grown record by record from empty (each growth a new, larger block, the
// old one freed), as the recorder and the memory ports grow theirs, with small allocations of
// the render in between, all freed at its end; one small allocation kept for good, as a process
// keeps some. The heap's size after the third render is its size after the twentieth.
TEST(BigBuffer, RepeatedRendersReuseTheHeap) {
  if (kSanitizedHeap) GTEST_SKIP() << "ASan's allocator: glibc's heap counters do not apply";
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // as steady_allocator() (model/cli)
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  std::vector<std::unique_ptr<int[]>> kept;
  auto render = [&] {
    Big<Record> quads;
    Big<std::uint64_t> requests;
    Big<Record> jobs;
    std::vector<std::unique_ptr<char[]>> small;
    for (std::uint32_t i = 0; i < 300'000; ++i) {
      quads.push_back(Record{i, i, i});
      if (i % 3 == 0) jobs.push_back(Record{i, 0, 0});
      if (i % 2 == 0) requests.push_back(i);
      if (i % 20'000 == 0) small.push_back(std::make_unique<char[]>(4096 + i % 7));
    }
    kept.push_back(std::make_unique<int[]>(16));
    return quads.size() + jobs.size() + requests.size();
  };
  std::size_t after_third = 0;
  for (int r = 1; r <= 20; ++r) {
    EXPECT_EQ(render(), 300'000u + 100'000u + 150'000u);
    const struct mallinfo2 m = mallinfo2();
    if (r == 3) after_third = m.arena + m.hblkhd;
    if (r > 3) {
      EXPECT_EQ(m.arena + m.hblkhd, after_third) << "render " << r;
    }
  }
}

}  // namespace
}  // namespace fxr
