// The one hasher: published FNV-1a vectors, the field framing, the manifest basis whose values are
// on disk already, and the hex form keys are stored in.
#include <gtest/gtest.h>

#include "core/hash.h"

namespace utx::core {
namespace {

TEST(Fnv1a64, PublishedReferenceValues) {
  EXPECT_EQ(Fnv1a64().add("").value(), 0xcbf29ce484222325ull);
  EXPECT_EQ(Fnv1a64().add("a").value(), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Fnv1a64().add("foobar").value(), 0x85944171f73967e8ull);
}

TEST(Fnv1a64, FieldsAreLengthPrefixedSoBoundariesCount) {
  EXPECT_EQ(Fnv1a64().field("ab").field("c").value(), Fnv1a64().add("2:ab1:c").value());
  EXPECT_EQ(Fnv1a64().field("ab").field("c").value(), 0x3258ba264f69a13eull);
  EXPECT_NE(Fnv1a64().field("ab").field("c").value(), Fnv1a64().field("a").field("bc").value());
}

TEST(Fnv1a64, ManifestBasisKeepsTheValuesAlreadyWritten) {
  // FNV-1a of "abc" started from 1469598103934665603 (computed outside this code).
  EXPECT_EQ(Fnv1a64(Fnv1a64::kManifestBasis).add("abc").value(), 0xe16801510db89efdull);
  const unsigned char bytes[] = {'a', 'b', 'c'};
  EXPECT_EQ(Fnv1a64(Fnv1a64::kManifestBasis).add_bytes(bytes, 3).value(), 0xe16801510db89efdull);
}

TEST(Hex, SixteenLowerCaseDigitsAndBack) {
  EXPECT_EQ(to_hex(0), "0000000000000000");
  EXPECT_EQ(to_hex(0xcbf29ce484222325ull), "cbf29ce484222325");
  EXPECT_EQ(from_hex("cbf29ce484222325"), 0xcbf29ce484222325ull);
  EXPECT_EQ(from_hex(to_hex(0x0123456789abcdefull)), 0x0123456789abcdefull);
  EXPECT_FALSE(from_hex("12345"));
  EXPECT_FALSE(from_hex("zz00000000000000"));
  EXPECT_FALSE(from_hex("CBF29CE484222325"));
  EXPECT_FALSE(from_hex("cbf29ce4842223250"));
}

}  // namespace
}  // namespace utx::core
