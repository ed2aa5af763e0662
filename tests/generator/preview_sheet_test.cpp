// handforge dataset preview (generator/report/contact_sheet.h): sheet geometry, one distinct tile
// per frame built from the single-frame preview, frame selection, depth-only datasets, bad input.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "generator/report/contact_sheet.h"
#include "render/image/image_io.h"
#include "render/image/preview.h"
#include "tests/generator/stats_fixture.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::generator {
namespace {

using handforge::testing::error_of;
using handforge::testing::run_cli;
using handforge::testing::slurp;
using handforge::testing::TempDir;

cv::Mat3b tile_image(const cv::Mat3b& sheet, const ContactSheetSummary& s, int i, int image_h) {
  const int col = i % s.columns, row = i / s.columns;
  return sheet(cv::Rect(kSheetGap + col * (s.tile_width + kSheetGap), kSheetGap + row * (s.tile_height + kSheetGap),
                        s.tile_width, image_h));
}

TEST(PreviewSheet, DimensionsAreRowsTimesColumnsTimesTileAndTilesDiffer) {
  TempDir tmp;
  testing::write_known_dataset(tmp / "d");
  ContactSheetOptions o;
  o.frames = 4;
  o.columns = 3;
  o.tile_image_height = 120;  // half the camera's 240 rows
  ContactSheetSummary s;
  const cv::Mat3b sheet = make_contact_sheet(tmp / "d", o, &s);
  EXPECT_EQ(s.rows, 2);
  EXPECT_EQ(s.columns, 3);
  EXPECT_TRUE(s.panels);
  EXPECT_EQ(s.tile_width, 3 * 160);  // depth | labels | skeleton, each 320 x 240 scaled by 1/2
  EXPECT_EQ(s.tile_height, 120 + 14);
  EXPECT_EQ(sheet.cols, 3 * s.tile_width + 4 * kSheetGap);
  EXPECT_EQ(sheet.rows, 2 * s.tile_height + 3 * kSheetGap);
  EXPECT_EQ(s.width, sheet.cols);
  EXPECT_EQ(s.height, sheet.rows);
  EXPECT_EQ(s.frames, (std::vector<uint64_t>{0, 1, 2, 3}));
  // Every tile differs from every other (the palm block moves 20 px per frame).
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      cv::Mat diff;
      cv::absdiff(tile_image(sheet, s, a, 120), tile_image(sheet, s, b, 120), diff);
      EXPECT_GT(cv::countNonZero(diff.reshape(1)), 100) << a << " vs " << b;
    }
  // A tile is the single-frame preview (render/image/preview.h) of that frame, scaled: compare
  // frame 2 at full size.
  ContactSheetOptions only2;
  only2.frames = 1;
  only2.tile_image_height = 240;
  only2.selection = FrameSelection::kRandom;
  for (uint64_t seed = 0; seed < 64; ++seed) {  // a seed that picks frame 2
    only2.seed = seed;
    if (select_frames(4, only2) == std::vector<uint64_t>{2}) break;
  }
  ASSERT_EQ(select_frames(4, only2), std::vector<uint64_t>{2});
  ContactSheetSummary s2;
  const cv::Mat3b one = make_contact_sheet(tmp / "d", only2, &s2);
  const cv::Mat1f depth = render::read_depth_png(tmp / "d/depth/00000002.png");
  const cv::Mat1b labels = render::read_label_png(tmp / "d/label/00000002.png");
  std::array<Eigen::Vector2d, render::kJointCount> uv;
  std::array<bool, render::kJointCount> visible{};
  for (int j = 0; j < render::kJointCount; ++j) uv[j] = Eigen::Vector2d(20 + 10 * j, 40 + 5 * 2), visible[j] = j < 12;
  const cv::Mat3b expected = render::make_preview(depth, labels, uv, visible);
  cv::Mat diff;
  cv::absdiff(tile_image(one, s2, 0, 240), expected, diff);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0);
}

TEST(PreviewSheet, SelectionsPickTheFramesTheySay) {
  ContactSheetOptions o;
  o.frames = 4;
  EXPECT_EQ(select_frames(100, o), (std::vector<uint64_t>{0, 25, 50, 75}));
  EXPECT_EQ(select_frames(3, o), (std::vector<uint64_t>{0, 1, 2}));
  o.selection = FrameSelection::kEvery;
  o.every = 7;
  EXPECT_EQ(select_frames(100, o), (std::vector<uint64_t>{0, 7, 14, 21}));
  EXPECT_EQ(select_frames(10, o), (std::vector<uint64_t>{0, 7}));
  o.selection = FrameSelection::kRandom;
  o.seed = 5;
  const auto r = select_frames(1000000, o);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_TRUE(std::is_sorted(r.begin(), r.end()));
  EXPECT_EQ(std::adjacent_find(r.begin(), r.end()), r.end());
  EXPECT_EQ(select_frames(1000000, o), r);  // same seed, same frames
  o.seed = 6;
  EXPECT_NE(select_frames(1000000, o), r);
  o.frames = 5;
  EXPECT_EQ(select_frames(5, o), (std::vector<uint64_t>{0, 1, 2, 3, 4}));
}

TEST(PreviewSheet, DepthOnlyFramesShowDepthAlone) {
  TempDir tmp;
  testing::write_depth_only_dataset(tmp / "d");
  const auto r = run_cli("dataset preview " + (tmp / "d") + " --out " + (tmp / "sheet.png") + " --columns 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3 frames in 2 x 2 tiles of 320x260 px (depth only)"), std::string::npos) << r.out;
  // The sheet is an RGB PNG of the announced size, byte-identical when written again.
  const std::string first = slurp(tmp.path / "sheet.png");
  ContactSheetOptions o;
  o.columns = 2;
  write_contact_sheet(tmp / "d", tmp / "again.png", o);
  EXPECT_EQ(slurp(tmp.path / "again.png"), first);
  ContactSheetSummary s;
  const cv::Mat3b sheet = make_contact_sheet(tmp / "d", o, &s);
  EXPECT_FALSE(s.panels);
  EXPECT_EQ(sheet.cols, 2 * 320 + 3 * kSheetGap);
  EXPECT_EQ(sheet.rows, 2 * 260 + 3 * kSheetGap);
  // --noisy on a dataset without noise names the reason.
  const auto noisy = run_cli("dataset preview " + (tmp / "d") + " --out " + (tmp / "n.png") + " --noisy");
  EXPECT_EQ(noisy.exit_code, 1);
  EXPECT_TRUE(noisy.error_is_one_line()) << noisy.err;
  EXPECT_NE(noisy.err.find("has no noisy depth"), std::string::npos) << noisy.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.path / "n.png"));
}

TEST(PreviewSheet, BadInputIsOneClearLineAndNoFile) {
  TempDir tmp;
  std::filesystem::create_directories(tmp.path / "not_a_dataset");
  const auto r = run_cli("dataset preview " + (tmp / "not_a_dataset") + " --out " + (tmp / "s.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.error_is_one_line()) << r.err;
  EXPECT_NE(r.err.find("dataset.json"), std::string::npos) << r.err;
  testing::write_known_dataset(tmp / "d");
  const auto zero = run_cli("dataset preview " + (tmp / "d") + " --out " + (tmp / "s.png") + " --frames 0");
  EXPECT_EQ(zero.exit_code, 1);
  EXPECT_TRUE(zero.error_is_one_line()) << zero.err;
  EXPECT_NE(zero.err.find("--frames 0: expected at least 1 frame"), std::string::npos) << zero.err;
  EXPECT_NE(error_of([&] {
              ContactSheetOptions o;
              o.columns = 0;
              make_contact_sheet(tmp / "d", o);
            }).find("--columns 0"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(tmp.path / "s.png"));
}

}  // namespace
}  // namespace handforge::generator
