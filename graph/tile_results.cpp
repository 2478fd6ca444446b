#include "graph/tile_results.h"

#include "graph/cache_key.h"

namespace utx::graph {

TilePlan plan_tiles(const Pipeline& pipeline, const std::vector<std::string>& tile_ids,
                    const TileSourceFields& add_source_fields, const TileResultStore& store, bool force) {
  const std::string fingerprint = core::to_hex(pipeline_fingerprint(pipeline));
  TilePlan plan;
  for (const std::string& id : tile_ids) {
    core::Fnv1a64 h;
    h.field(fingerprint);
    add_source_fields(id, h);
    const std::uint64_t key = h.value();
    plan.keys[id] = key;
    const std::optional<std::uint64_t> stored = store.stored_key(id);
    if (!force && stored && *stored == key) plan.skipped.push_back(id);
    else plan.to_run.push_back(id);
  }
  return plan;
}

}  // namespace utx::graph
