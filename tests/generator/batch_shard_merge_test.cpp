// Shards K/N and `dataset merge` (generator/batch/generate.h, generator/dataset/dataset_merge.h):
// four shards merged equal one run byte for byte; shards of different runs, duplicates and gaps are
// refused before anything is written.
#include <gtest/gtest.h>

#include "core/error.h"
#include "generator/dataset/dataset_merge.h"
#include "generator/dataset/dataset_verify.h"
#include "tests/generator/batch_support.h"

namespace handforge::generator {
namespace {

using handforge::testing::TempDir;
using testing::same_folders;
using testing::small_run;

TEST(BatchShards, ShardRangesTileTheFrameRange) {
  for (uint64_t count : {0u, 1u, 7u, 30u, 1000003u})
    for (int n : {1, 3, 4, 7}) {
      uint64_t next = 0;
      for (int k = 0; k < n; ++k) {
        const ShardSpec s{k, n};
        EXPECT_EQ(s.first(count), next);
        EXPECT_GE(s.end(count), s.first(count));
        EXPECT_LE(s.end(count) - s.first(count), count / n + 1);
        next = s.end(count);
      }
      EXPECT_EQ(next, count);
    }
  EXPECT_EQ(parse_shard("2/4"), (ShardSpec{2, 4}));
  for (const char* bad : {"4/4", "-1/4", "1/0", "a/b", "1", "1/2/3"})
    EXPECT_THROW(parse_shard(bad), Error) << bad;
}

TEST(BatchShards, FourShardsMergedEqualOneRun) {
  TempDir tmp;
  constexpr int kCount = 30;
  generate(small_run(tmp / "one", kCount));
  std::vector<std::string> shards(4);
  for (int k : {2, 0, 3, 1}) {
    GenerateOptions o = small_run(tmp / ("s" + std::to_string(k)), kCount);
    o.shard = {k, 4};
    const GenerateSummary s = generate(o);
    EXPECT_EQ(s.first, (ShardSpec{k, 4}.first(kCount)));
    EXPECT_EQ(s.rendered, s.end - s.first);
    EXPECT_EQ(verify_dataset(tmp / ("s" + std::to_string(k))).frames, s.end - s.first);
    shards[k] = tmp / ("s" + std::to_string(k));
  }
  // Any order on the command line.
  const MergeSummary m = merge_datasets(tmp / "merged", {shards[2], shards[0], shards[3], shards[1]});
  EXPECT_EQ(m.frames, static_cast<uint64_t>(kCount));
  EXPECT_TRUE(same_folders(tmp.path / "one", tmp.path / "merged"));
  EXPECT_EQ(verify_dataset(tmp / "merged").frames, static_cast<uint64_t>(kCount));

  // Refusals, each before OUT is touched.
  auto refused = [&](const std::vector<std::string>& dirs, const std::string& needle) {
    const std::string out = tmp / "refused";
    try {
      merge_datasets(out, dirs);
      ADD_FAILURE() << "merge accepted " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
    EXPECT_FALSE(std::filesystem::exists(out));
  };
  refused({shards[0], shards[1], shards[2]}, "missing");                 // the last shard absent
  refused({shards[0], shards[2], shards[3]}, "missing");                 // gap in the middle
  refused({shards[0], shards[1], shards[2], shards[3], shards[2]}, "twice");        // duplicate
  refused({shards[0], shards[1], shards[2], tmp / "one"}, "not a shard");  // a whole run
  GenerateOptions other = small_run(tmp / "other", kCount);
  other.shard = {1, 4};
  other.seed = 99;
  generate(other);
  refused({shards[0], shards[1], shards[2], tmp / "other"}, "different runs");
}

}  // namespace
}  // namespace handforge::generator
