// DatasetIndex: frames in file order found by id; an unknown id refused with the one message.
#include "generator/dataset/dataset_index.h"

#include <gtest/gtest.h>

#include "tests/generator/stats_fixture.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::generator {
namespace {

using handforge::testing::error_of;
using handforge::testing::TempDir;

TEST(DatasetIndex, FindsFramesByIdAndNamesTheOnesItLacks) {
  TempDir tmp;
  testing::write_known_dataset(tmp / "d", 4);
  DatasetReader reader(tmp / "d");
  const DatasetIndex index(reader);
  ASSERT_EQ(index.frames().size(), 4u);
  EXPECT_EQ(index.position("00000002", "x"), 2u);
  EXPECT_EQ(index.frame("00000003", "x").index, 3u);
  EXPECT_EQ(index.find("00000001"), std::optional<size_t>(1));
  EXPECT_FALSE(index.find("00000004"));
  EXPECT_EQ(error_of([&] { index.position("00000099", "clicks.jsonl:3"); }),
            "clicks.jsonl:3: frame 00000099: not in the dataset " + (tmp / "d") + " (frames 00000000..00000003)");
  EXPECT_EQ(error_of([&] { index.position("7", ""); }),
            "frame 7: not in the dataset " + (tmp / "d") + " (frames 00000000..00000003)");
  EXPECT_THROW(index.position("7", ""), FrameNotInDataset);
}

}  // namespace
}  // namespace handforge::generator
