#include "core/allocator_tuning.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace utx::core {

void tune_allocator_for_large_buffers() {
#if defined(__GLIBC__)
  // Fixed values also switch off glibc's sliding thresholds, so the behaviour does not depend on
  // the order in which threads happened to free their first big blocks.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
}

}  // namespace utx::core
