#include "generator/frame_seed.h"

#include <gtest/gtest.h>

#include <set>

namespace handforge::generator {
namespace {

TEST(FrameSeed, DistinctAcrossFramesRunsAndStreams) {
  std::set<uint64_t> seen;
  for (uint64_t run = 0; run < 4; ++run)
    for (uint64_t i = 0; i < 1000; ++i)
      for (uint64_t s = 0; s < 4; ++s) seen.insert(frame_seed(run, i, s));
  EXPECT_EQ(seen.size(), 4u * 1000u * 4u);
  EXPECT_EQ(frame_seed(42, 7, 1), frame_seed(42, 7, 1));
}

}  // namespace
}  // namespace handforge::generator
