#include "core/allocator_tuning.h"

#include <cstdlib>  // defines __GLIBC__ on glibc, which nothing included before this tests for

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace utx::core {

void tune_allocator_for_large_buffers() {
#if defined(__GLIBC__)
  // Fixed values also switch off glibc's sliding thresholds, so the behaviour does not depend on
  // the order in which threads happened to free their first big blocks. A tile's largest tables
  // (candidates, samples) are tens of MB: below the mmap threshold they come from the heap and are
  // reused, above it each would be a fresh mapping faulted in page by page.
  mallopt(M_MMAP_THRESHOLD, 512 << 20);
  mallopt(M_TRIM_THRESHOLD, 1024 << 20);
  // One heap for every thread. With one per thread (glibc's default up to 8 per core), each TBB
  // worker's heap keeps what its own tiles freed, so a block one worker frees is not reused for
  // the other's next tile and every heap grows to its own worst case; small blocks still come
  // from each thread's cache without the lock (docs/memory.md has the measurements).
  mallopt(M_ARENA_MAX, 1);
#endif
}

}  // namespace utx::core
