#pragma once
// Large per-tile tables (tens of MB of candidates) are written once into fresh memory, and every
// fresh 4 KiB page costs a page fault when first touched. Asking for transparent huge pages on
// such a buffer before it is touched makes that 512 times fewer faults. It is advice only: a
// kernel with THP disabled, memory the allocator reuses, or another OS simply keep small pages.

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace utx::nodes {

// The 2 MiB-aligned part of [data, data + bytes) is marked for huge pages.
inline void prefer_huge_pages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

// `values` resized to `size` value-initialised elements, in memory advised for huge pages when
// the vector has to allocate.
template <class T>
void resize_on_huge_pages(std::vector<T>& values, std::size_t size) {
  if (size > values.capacity()) {
    values.reserve(size);
    prefer_huge_pages(values.data(), values.capacity() * sizeof(T));
  }
  values.resize(size);
}

}  // namespace utx::nodes
