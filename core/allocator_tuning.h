#pragma once

namespace utx::core {

// Keeps freed large blocks (photo tiles, depth windows, per-view buffers) in the heap for reuse.
// With glibc's defaults each such block is a fresh mmap whose pages are faulted in and zeroed by
// the kernel again (what that cost: docs/changelog.md).
void tune_allocator_for_large_buffers();

}  // namespace utx::core
