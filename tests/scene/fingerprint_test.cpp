// The scene fingerprint's encoding: the depth-map and SceneIndex manifests on disk hold values of
// it, so a change of encoding would make every cached global product be rebuilt.
#include <gtest/gtest.h>

#include <cstdint>

#include "scene/index/scene_fingerprint.h"

namespace utx::scene {
namespace {

TEST(Fingerprint, EncodingKeepsTheValuesInExistingManifests) {
  Fingerprint fp;
  fp.add("DepthRender").add(std::int64_t{3}).add(0.5);
  // Each field's bytes then 0xff, FNV-1a 64 from 1469598103934665603 (computed outside this code).
  EXPECT_EQ(fp.hex(), "1917b9f2ded1e063");
}

TEST(Fingerprint, FieldBoundariesCount) {
  Fingerprint a, b;
  a.add("ab").add("c");
  b.add("a").add("bc");
  EXPECT_NE(a.hex(), b.hex());
}

}  // namespace
}  // namespace utx::scene
