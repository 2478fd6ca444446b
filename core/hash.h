#pragma once
// The one hash of the tree: FNV-1a, 64 bit, for cache keys, scene fingerprints and file
// checksums. Stable across runs, machines and compilers (std::hash is not). Written here (a dozen
// lines) rather than pulled in: no Debian library offers a small stable 64-bit hash with a
// documented algorithm.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace utx::core {

class Fnv1a64 {
 public:
  // The published offset basis: cache keys of nodes and tiles, the tileset's content keys.
  static constexpr std::uint64_t kOffsetBasis = 0xcbf29ce484222325ull;
  // The published basis with its last decimal digit missing, as the scene fingerprints and file
  // checksums in the depth-map and SceneIndex manifests were first written. Any start state hashes
  // as well; this one is kept so that manifests already on disk stay valid.
  static constexpr std::uint64_t kManifestBasis = 1469598103934665603ull;

  Fnv1a64() = default;
  explicit Fnv1a64(std::uint64_t start) : state_(start) {}

  Fnv1a64& add_bytes(const void* data, std::size_t size);
  Fnv1a64& add(std::string_view bytes) { return add_bytes(bytes.data(), bytes.size()); }
  // Length-prefixed ("3:abc"), so ("ab", "c") and ("a", "bc") differ.
  Fnv1a64& field(std::string_view bytes);
  std::uint64_t value() const { return state_; }

 private:
  std::uint64_t state_ = kOffsetBasis;
};

// 16 lower-case hex digits, and back (nullopt for anything else).
std::string to_hex(std::uint64_t value);
std::optional<std::uint64_t> from_hex(std::string_view hex);

}  // namespace utx::core
