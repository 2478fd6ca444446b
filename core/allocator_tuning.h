#pragma once

#include <cstddef>

namespace utx::core {

// Keeps freed large blocks (photo tiles, depth windows, per-view buffers) in the heap for reuse.
// With glibc's defaults each such block is a fresh mmap whose pages are faulted in and zeroed by
// the kernel again (what that cost: docs/changelog.md). All threads share one heap, so what one
// tile frees serves the next tile whichever thread runs it.
void tune_allocator_for_large_buffers();

// Hands the free pages inside the heap back to the system (glibc's malloc_trim). The heap keeps
// what a tile freed for reuse, but the next tile's blocks come in other sizes and seldom fit the
// holes, so without this the heap's resident size ratchets up tile after tile (docs/memory.md).
// Meant for once per tile, not per buffer: the pages it returns are faulted in again when reused.
void return_free_heap_to_system();

}  // namespace utx::core
