// A pipeline file as `utexgen validate` reads it: parse, then validate against the framework's
// test node types (every parameter kind, global and per-tile nodes, optional inputs). Plugins the
// file names are never loaded. A valid pipeline also gets its cache keys and dot export.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "graph/cache_key.h"
#include "graph/dot_export.h"
#include "graph/pipeline.h"
#include "graph/testing/test_nodes.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace utx::graph;
  static const Registry registry = [] {
    Registry r;
    test::register_test_nodes(r);
    return r;
  }();
  static const RunSources sources = test::test_sources();

  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Diagnostics diagnostics;
  const PipelineDocument document = parse_pipeline_text(text, "fuzz", diagnostics);
  if (!diagnostics.empty() && document.nodes.empty()) return 0;  // as load_pipeline: nothing to validate
  const auto pipeline = validate_pipeline(document, registry, sources, {}, diagnostics);
  if (pipeline) {
    (void)node_cache_keys(*pipeline);
    (void)to_dot(*pipeline);
  }
  (void)diagnostics.format("fuzz.json");
  return 0;
}
