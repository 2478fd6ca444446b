#pragma once
// Which tiles a run computes. A tile's results are kept between runs together with the key they
// were made for; a tile whose kept key equals its key now is skipped (unless forced). The key
// joins the pipeline's fingerprint (graph/cache_key.h) with the fields of the tile's source data,
// which only the caller knows how to read (its mesh file, its cameras, the scene); where the keys
// are kept is the caller's too (TileResultStore).
//
//   const TilePlan plan = plan_tiles(pipeline, ids, add_source_fields, store, force);
//   options.kept_results = {&store, &plan.keys};   // the executor records each finished tile
//   executor.run(sources, TileSource{plan.to_run, load}, options);

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/hash.h"
#include "graph/pipeline.h"

namespace utx::graph {

class TileResultStore {
 public:
  virtual ~TileResultStore() = default;
  // The key the tile's kept results were made for; nullopt when there are none.
  virtual std::optional<std::uint64_t> stored_key(const std::string& tile) const = 0;
  // The tile is done: its results are those for `key`.
  virtual void store_key(const std::string& tile, std::uint64_t key) = 0;
  // The tile did not finish (failed or cancelled): results kept for any key but `key` are outdated
  // and go; nullopt: whatever is kept goes.
  virtual void drop_outdated(const std::string& tile, std::optional<std::uint64_t> key) = 0;
};

// Adds the fields of a tile's source data to its key.
using TileSourceFields = std::function<void(const std::string& tile, core::Fnv1a64& key)>;

struct TilePlan {
  std::vector<std::string> to_run, skipped;   // each in the order of the tiles given
  std::map<std::string, std::uint64_t> keys;  // every tile's key now
};

// Throws what add_source_fields or the store throws (e.g. a mesh file that cannot be read).
TilePlan plan_tiles(const Pipeline& pipeline, const std::vector<std::string>& tile_ids,
                    const TileSourceFields& add_source_fields, const TileResultStore& store, bool force);

// Where the executor records finished tiles: both set, or neither.
struct KeptResults {
  TileResultStore* store = nullptr;
  const std::map<std::string, std::uint64_t>* keys = nullptr;  // TilePlan::keys
};

}  // namespace utx::graph
