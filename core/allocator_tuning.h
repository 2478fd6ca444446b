#pragma once

namespace utx::core {

// Keeps freed blocks (photo strips, depth windows, per-view buffers, a tile's tables) in the heap
// for reuse instead of giving their pages back to the system. On the virtual machines this runs on
// a page fault costs about 12 µs, so every page given back and touched again by the next tile
// costs more than it saves: returning the free heap after each tile cost 330k extra faults and
// 10 % of a medium run for 3 % of its peak (docs/memory.md). All threads share one heap, so what
// one tile frees serves the next tile whichever thread runs it.
void tune_allocator_for_large_buffers();

}  // namespace utx::core
