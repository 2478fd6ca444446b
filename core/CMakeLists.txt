# The bottom of the tree, included by every layer: the one hasher, the one atomic file writer,
# the checks every input file passes before it is read, the process's allocator settings. Only
# the standard library and POSIX. Shared, like utexgen_graph, so the executable and every plugin
# use one copy (one counter of temporary names).
add_library(utexgen_core SHARED
  allocator_tuning.cpp
  atomic_file.cpp
  hash.cpp
  input_file.cpp
)
utexgen_include_view(utexgen_core PUBLIC core)
