#pragma once
// Deterministic random numbers: every item (photo, tile, building, car) gets its own generator
// seeded from (scene seed, stream, index), so results never depend on thread scheduling and stay
// identical across standard libraries (no std:: distributions, whose output is unspecified).

#include <cmath>
#include <cstdint>

namespace utx::synth {

inline std::uint64_t mix64(std::uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

inline std::uint64_t hash_combine(std::uint64_t a, std::uint64_t b) { return mix64(a ^ mix64(b)); }

// Named streams keep unrelated uses of the same index apart.
enum class Stream : std::uint64_t {
  Terrain = 1, Buildings, Photos, PoseNoise, PixelNoise, Cars, TileJitter, Exposure, Albedo, EvalCameras
};

class Rng {
 public:
  Rng(std::uint64_t seed, Stream stream, std::uint64_t index = 0)
      : state_(hash_combine(hash_combine(seed, static_cast<std::uint64_t>(stream)), index)) {}

  std::uint64_t next() {
    state_ += 0x9e3779b97f4a7c15ull;
    return mix64(state_);
  }
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int uniform_int(int lo, int hi_inclusive) {
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi_inclusive - lo + 1));
  }
  double normal() {  // Box-Muller; one value per call keeps the sequence simple to reason about
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint64_t state_;
};

}  // namespace utx::synth
