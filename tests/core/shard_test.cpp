// core/shard.h: the K-th of N parts of a run, for frames (generate --shard) and trees (train --shard).
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/shard.h"

namespace handforge {
namespace {

TEST(Shard, PartsAreContiguousNearlyEqualAndCoverTheRun) {
  for (uint64_t items : {1ull, 7ull, 16ull, 1000003ull})
    for (int n = 1; n <= 9 && static_cast<uint64_t>(n) <= items; ++n) {
      uint64_t next = 0;
      for (int k = 0; k < n; ++k) {
        const ShardSpec s{k, n};
        EXPECT_EQ(s.first(items), next);
        const uint64_t size = s.end(items) - s.first(items);
        EXPECT_GE(size, items / n);
        EXPECT_LE(size, items / n + 1);
        next = s.end(items);
      }
      EXPECT_EQ(next, items);
    }
  // No overflow where items * K exceeds 64 bits.
  const uint64_t huge = ~0ull;
  EXPECT_EQ((ShardSpec{2, 3}.end(huge)), huge);
}

TEST(Shard, ParsesKOverNAndRefusesTheRest) {
  EXPECT_EQ(parse_shard(" 2 / 4 "), (ShardSpec{2, 4}));
  EXPECT_EQ(parse_shard("0/1").text(), "0/1");
  for (const char* bad : {"4/4", "1/0", "-1/3", "a/b", "3", "1/2/3", ""}) EXPECT_THROW(parse_shard(bad), Error) << bad;
}

TEST(Shard, ValidateRefusesEmptyShards) {
  EXPECT_NO_THROW((ShardSpec{3, 4}.validate(4, "tree")));
  try {
    ShardSpec{0, 5}.validate(4, "tree");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--shard 0/5: 5 shards of 4 trees, expected at most one shard per tree");
  }
  EXPECT_THROW((ShardSpec{4, 4}.validate(8, "tree")), Error);
}

}  // namespace
}  // namespace handforge
