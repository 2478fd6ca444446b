#pragma once

namespace utx::core {

// Keeps freed blocks (photo strips, depth windows, per-view buffers, a tile's tables) in the heap
// for reuse instead of giving their pages back to the system: a page given back is faulted in and
// zeroed again when the next tile touches it, which costs more than the memory it frees for a
// while (docs/memory.md has the measurements). All threads share one heap, so what one tile frees
// serves the next tile whichever thread runs it.
void tune_allocator_for_large_buffers();

}  // namespace utx::core
