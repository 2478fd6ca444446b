// Hostile pipeline files: the bounds on size, nesting and key length, the cap on kept problems,
// and numbers JSON cannot hold. Each ends in a diagnostic, never an exception or an abort.
#include <filesystem>
#include <fstream>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "graph/edit_distance.h"
#include "graph/json_limits.h"
#include "graph/pipeline.h"
#include "graph/testing/test_nodes.h"

namespace utx::graph::test {
namespace {

using ::testing::EndsWith;
using ::testing::HasSubstr;

class PipelineLimits : public ::testing::Test {
 protected:
  void SetUp() override { register_test_nodes(registry); }
  Registry registry;
};

std::string nested_arrays(std::size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

std::string read_node_with_label(const std::string& label_json) {
  return R"({"nodes": {"read": {"type": "Read", "inputs": {"tile": "tile"}, "params": {"label": )" + label_json +
         "}}}}";
}

TEST_F(PipelineLimits, DeepNestingIsRejectedAtTheFirstBracketTooDeep) {
  // 100 000 levels: a 200 KB file like the one that cost 10 GB.
  const std::string text = read_node_with_label(nested_arrays(100000));
  const Diagnostics d = validation_problems(registry, text);
  ASSERT_EQ(d.size(), 1u) << d.format("p");
  // Four objects are open before the label's first '[', so the 61st '[' is level 65.
  const std::size_t first_bracket = text.find('[');
  EXPECT_EQ(d.items()[0].location, "line 1, column " + std::to_string(first_bracket + 61));
  EXPECT_THAT(d.items()[0].message, HasSubstr("nested deeper than the limit of 64 levels"));
}

TEST_F(PipelineLimits, NestingAtTheLimitIsParsedAndValidated) {
  // 64 levels in all: the value reaches the parameter check, which explains the type.
  const Diagnostics d = validation_problems(registry, read_node_with_label(nested_arrays(60)));
  ASSERT_EQ(d.size(), 1u) << d.format("p");
  EXPECT_EQ(d.items()[0].location, "/nodes/read/params/label");
  EXPECT_THAT(d.items()[0].message, HasSubstr("expected a string"));
}

TEST_F(PipelineLimits, FileLargerThanTheLimitIsRejectedFromMemoryAndFromDisk) {
  const std::string text = R"({"doc": ")" + std::string(kPipelineLimits.max_bytes, 'x') + R"(", "nodes": {}})";
  const Diagnostics d = validation_problems(registry, text);
  ASSERT_EQ(d.size(), 1u) << d.format("p");
  EXPECT_EQ(d.items()[0].location, "");
  EXPECT_EQ(d.items()[0].message, "the file is larger than the limit of 16777216 bytes");

  const auto path = std::filesystem::temp_directory_path() /
                    ("utexgen_pipeline_limits_" + std::to_string(std::random_device{}()) + ".json");
  std::ofstream(path, std::ios::binary) << text;
  Diagnostics from_disk;
  const PipelineDocument doc = read_pipeline_file(path, from_disk);
  std::filesystem::remove(path);
  ASSERT_EQ(from_disk.size(), 1u) << from_disk.format("p");
  EXPECT_EQ(from_disk.items()[0].message, "the file is larger than the limit of 16777216 bytes");
  EXPECT_TRUE(doc.nodes.empty());
}

TEST_F(PipelineLimits, LongKeyIsRejectedWithItsPosition) {
  const std::string text = "{\"nodes\": {\n  \"" + std::string(300, 'n') + "\": {\"type\": \"Read\"}}}";
  const Diagnostics d = validation_problems(registry, text);
  ASSERT_EQ(d.size(), 1u) << d.format("p");
  EXPECT_EQ(d.items()[0].location, "line 2, column 3");
  EXPECT_EQ(d.items()[0].message, "a key of 300 bytes is longer than the limit of 256 bytes");
  // As long a string as a value is fine.
  EXPECT_TRUE(validation_problems(registry, read_node_with_label('"' + std::string(300, 'n') + '"')).empty());
}

TEST_F(PipelineLimits, NumberTooLargeForADoubleIsAnError) {
  const Diagnostics d = validation_problems(registry, read_node_with_label("1e999"));
  ASSERT_EQ(d.size(), 1u) << d.format("p");
  EXPECT_THAT(d.items()[0].message, HasSubstr("invalid JSON"));
  EXPECT_THAT(d.items()[0].message, HasSubstr("1e999"));
}

TEST_F(PipelineLimits, BeyondAThousandProblemsTheRestAreCountedNotKept) {
  std::string params;
  for (int i = 0; i < 5000; ++i) params += (i ? ", \"p" : "\"p") + std::to_string(i) + "\": 1";
  const std::string text = R"({"nodes": {"read": {"type": "Read", "inputs": {"tile": "tile"}, "params": {)" + params + "}}}}";
  const Diagnostics d = validation_problems(registry, text);
  EXPECT_EQ(d.size(), 5000u);
  ASSERT_EQ(d.items().size(), Diagnostics::kMaxKept);
  EXPECT_EQ(d.items()[0].location, "/nodes/read/params/p0");
  EXPECT_THAT(d.format("p.json"), EndsWith("p.json: error: 4000 more problem(s), not listed (only the first 1000 are)\n"));
}

TEST_F(PipelineLimits, DuplicateKeysDeepInsideAreLocated) {
  const Diagnostics d = validation_problems(
      registry, R"({"nodes": {"read": {"type": "Read", "inputs": {"tile": "tile"}, "params": {"weights": [0, {"a": 1, "a": 2}]}}}})");
  ASSERT_GE(d.size(), 1u);
  EXPECT_EQ(d.items()[0].location, "/nodes/read/params/weights/1/a");
  EXPECT_EQ(d.items()[0].message, "duplicate key 'a'");
}

TEST_F(PipelineLimits, DuplicatesBeyondTheCapAreCountedToo) {
  std::string repeats;
  for (int i = 0; i < 1500; ++i) repeats += ", \"offset\": 1";
  const Diagnostics d = validation_problems(registry, read_node_with_label("\"x\"" + repeats));
  EXPECT_EQ(d.size(), 1499u) << d.format("p");  // the first "offset" is no repeat
  ASSERT_EQ(d.items().size(), Diagnostics::kMaxKept);
  EXPECT_EQ(d.items().back().location, "/nodes/read/params/offset");
}

TEST(SuggestionBudget, SuggestsUntilASearchCostsMoreThanIsLeft) {
  SuggestionBudget budget(100);
  EXPECT_EQ(budget.did_you_mean("scael", {"scale"}), " (did you mean 'scale'?)");  // 36 steps
  EXPECT_EQ(budget.did_you_mean("scael", {"scale"}), " (did you mean 'scale'?)");  // 72
  EXPECT_EQ(budget.did_you_mean("scael", {"scale"}), "");                          // 108 > 100: spent
  EXPECT_EQ(budget.did_you_mean("a", {"a"}), "");                                  // nothing left
}

}  // namespace
}  // namespace utx::graph::test
