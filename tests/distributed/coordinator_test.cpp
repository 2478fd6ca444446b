// Rank 0's book of a distributed run, without MPI: ranks are plain callers here.
#include <set>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "distributed/coordinator.h"

namespace utx::distributed {
namespace {

using ::testing::HasSubstr;

struct Finished {
  int calls = 0;
  std::string failure;
  bool cancelled = false;
  Coordinator::StageDone callback() {
    return [this](const std::string& f, bool c) {
      ++calls;
      failure = f;
      cancelled = c;
    };
  }
};

TEST(Coordinator, HandsEveryItemOutOnceWhoeverAsks) {
  Coordinator c(3);
  std::vector<std::size_t> got[3];
  std::vector<std::thread> ranks;
  for (int r = 0; r < 3; ++r)
    ranks.emplace_back([&, r] {
      while (const auto item = c.claim(r, "views", 100)) got[r].push_back(*item);
    });
  for (auto& t : ranks) t.join();
  std::multiset<std::size_t> all;
  for (const auto& g : got) all.insert(g.begin(), g.end());
  ASSERT_EQ(all.size(), 100u);
  for (std::size_t i = 0; i < 100; ++i) EXPECT_EQ(all.count(i), 1u) << "item " << i;
  EXPECT_EQ(c.claim(0, "views", 100), std::nullopt);
}

TEST(Coordinator, StageEndsWhenTheLastRankIsThrough) {
  Coordinator c(3);
  Finished a, b, d;
  c.finish(2, "index", "", a.callback());
  c.finish(0, "index", "", b.callback());
  EXPECT_EQ(a.calls + b.calls, 0) << "rank 1 has not finished yet";
  c.finish(1, "index", "", d.callback());
  EXPECT_EQ(a.calls, 1);
  EXPECT_EQ(b.calls, 1);
  EXPECT_EQ(d.calls, 1);
  EXPECT_EQ(a.failure, "");
  EXPECT_FALSE(a.cancelled);
}

TEST(Coordinator, FailureOfOneRankHaltsTheHandOutAndReachesEveryRank) {
  Coordinator c(2);
  ASSERT_EQ(c.claim(0, "views", 10), 0u);
  ASSERT_EQ(c.claim(1, "views", 10), 1u);
  Finished zero, one;
  c.finish(1, "views", "disk full writing view_00001.exr", one.callback());
  EXPECT_EQ(c.claim(0, "views", 10), std::nullopt) << "no more items after a failure";
  c.finish(0, "views", "", zero.callback());
  EXPECT_EQ(zero.failure, "rank 1: disk full writing view_00001.exr");
  EXPECT_EQ(one.failure, zero.failure);
}

TEST(Coordinator, RanksThatCountDifferentlyFailTheStage) {
  Coordinator c(2);
  ASSERT_EQ(c.claim(0, "tiles", 4), 0u);
  EXPECT_EQ(c.claim(1, "tiles", 5), std::nullopt);
  Finished zero, one;
  c.finish(0, "tiles", "", zero.callback());
  c.finish(1, "tiles", "", one.callback());
  EXPECT_THAT(zero.failure, HasSubstr("rank 1 counts 5 items of tiles where another rank counts 4"));
}

TEST(Coordinator, StopReleasesEveryWaitAtOnceButTheLastStageStillWaitsForAll) {
  Coordinator c(3);
  Finished waiting, last_stage_zero;
  c.finish(0, "depth", "", waiting.callback());
  c.finish(0, "end", "", last_stage_zero.callback(), Coordinator::Wait::ForEveryRank);
  c.stop(2, {}, true);
  EXPECT_EQ(waiting.calls, 1);
  EXPECT_TRUE(waiting.cancelled);
  EXPECT_EQ(waiting.failure, "interrupted on rank 2");
  EXPECT_EQ(c.claim(1, "tiles", 3), std::nullopt);
  Finished later;
  c.finish(1, "index", "", later.callback());
  EXPECT_EQ(later.calls, 1) << "a stop ends later waits at once";
  EXPECT_EQ(last_stage_zero.calls, 0) << "the run's last stage waits for every rank's report";
  Finished one, two;
  c.finish(1, "end", "", one.callback(), Coordinator::Wait::ForEveryRank);
  c.finish(2, "end", "", two.callback(), Coordinator::Wait::ForEveryRank);
  EXPECT_EQ(last_stage_zero.calls, 1);
  EXPECT_TRUE(last_stage_zero.cancelled);
}

TEST(Coordinator, AFailedRunOutsideAnyStageStopsTheOthersWithItsReason) {
  Coordinator c(2);
  Finished zero;
  c.finish(0, "SceneIndex", "", zero.callback());
  c.stop(1, "global node 'depth_render' failed: no space left", false);
  EXPECT_EQ(zero.calls, 1);
  EXPECT_FALSE(zero.cancelled);
  EXPECT_EQ(zero.failure, "rank 1: global node 'depth_render' failed: no space left");
}

TEST(Coordinator, WhatRankZeroProducesIsThereOnceRankZeroIsThroughWhoeverElseIsNot) {
  Coordinator c(3);
  Finished early, zero, late;
  c.finish(1, "scene_index", "", early.callback(), Coordinator::Wait::ForFirstRank);
  EXPECT_EQ(early.calls, 0) << "rank 0 has not produced it yet";
  c.finish(0, "scene_index", "", zero.callback(), Coordinator::Wait::ForFirstRank);
  EXPECT_EQ(early.calls, 1);
  EXPECT_EQ(zero.calls, 1) << "rank 0 waits for nobody: rank 2 is still busy elsewhere";
  c.finish(2, "scene_index", "", late.callback(), Coordinator::Wait::ForFirstRank);
  EXPECT_EQ(late.calls, 1);
  Coordinator failing(2);
  Finished follower;
  failing.finish(1, "scene_index", "", follower.callback(), Coordinator::Wait::ForFirstRank);
  failing.finish(0, "scene_index", "cannot write scene_index.vdb", Finished().callback(), Coordinator::Wait::ForFirstRank);
  EXPECT_EQ(follower.failure, "rank 0: cannot write scene_index.vdb");
}

}  // namespace
}  // namespace utx::distributed
