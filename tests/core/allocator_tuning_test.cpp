// The allocator settings take effect: a block of a tile's table size comes from the heap, where the
// next tile reuses its pages, not from a fresh mapping that is faulted in page by page.

#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <gtest/gtest.h>

#include "core/allocator_tuning.h"

namespace {

void* volatile escaped = nullptr;  // keeps the compiler from eliding the allocation

TEST(AllocatorTuning, ATableOfTensOfMegabytesComesFromTheHeap) {
#if !defined(__GLIBC__)
  GTEST_SKIP() << "the settings are glibc's";
#elif defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer replaces glibc's allocator";
#else
  utx::core::tune_allocator_for_large_buffers();
  // 64 MiB: far above glibc's default mmap threshold (128 KiB, sliding up to 32 MiB).
  const std::size_t mapped_before = mallinfo2().hblkhd;
  escaped = std::malloc(std::size_t{64} << 20);
  ASSERT_NE(escaped, nullptr);
  const std::size_t mapped_after = mallinfo2().hblkhd;
  std::free(escaped);
  EXPECT_EQ(mapped_after, mapped_before) << "the block was mapped on its own: the allocator settings are not in effect";
#endif
}

}  // namespace
