#include <gtest/gtest.h>

#include "generator/segment/hand_segmentation.h"
#include "tests/annotator/rendered_hand_fixture.h"
#include "tests/support/error_of.h"

namespace handforge::annotator {
namespace {

using generator::segment_hand;
using generator::SegmentationHints;
using generator::SegmentationOptions;
using generator::SegmentationResult;
using generator::WristCut;
using testing::render_hand;

struct Overlap {
  int hand = 0, hand_kept = 0, forearm = 0, forearm_kept = 0, scene_kept = 0;
};

Overlap overlap(const render::HandRenderResult& r, const cv::Mat1b& mask) {
  Overlap o;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      const int l = r.image.labels(y, x);
      const bool kept = mask(y, x) != 0;
      if (l >= 1 && l <= 16) o.hand++, o.hand_kept += kept;
      if (l == render::kPartForearm) o.forearm++, o.forearm_kept += kept;
      if (l > render::kPartForearm || l == 0) o.scene_kept += kept;
    }
  return o;
}

// An upright open hand, slightly turned, with a 20 cm forearm and a wall 12 cm behind it.
testing::RenderedHand hand_with_forearm_and_wall() {
  return render_hand("open", {0, 15, -20}, 0.45, render::ForearmParams{0.20, 10, 0}, 0.57);
}

TEST(SegmentHand, NearestBlobWithWristHintKeepsTheHandNotTheForearmOrWall) {
  const auto h = hand_with_forearm_and_wall();
  SegmentationHints hints;
  hints.joints[render::kWrist] = h.result.joints[render::kWrist];
  for (int j : {render::kIndexMcp, render::kMiddleMcp, render::kRingMcp, render::kLittleMcp})
    hints.joints[j] = h.result.joints[j];
  const SegmentationResult s = segment_hand(h.result.image.depth, testing::icvl_camera(), {}, hints);
  const Overlap o = overlap(h.result, s.mask);
  EXPECT_EQ(s.cut, "wrist+mcp");
  ASSERT_GT(o.hand, 2000);
  ASSERT_GT(o.forearm, 1000);
  EXPECT_GT(o.hand_kept, 0.99 * o.hand);          // the hand, whole
  EXPECT_EQ(o.scene_kept, 0);                     // none of the wall
  EXPECT_LT(o.forearm_kept, 0.35 * o.forearm);   // the stub the model has, not the forearm
  EXPECT_EQ(s.pixels, cv::countNonZero(s.mask));
  // Depth is the input inside the mask, 0 outside.
  for (int y = 0; y < s.mask.rows; ++y)
    for (int x = 0; x < s.mask.cols; ++x)
      ASSERT_EQ(s.depth(y, x), s.mask(y, x) ? h.result.image.depth(y, x) : 0.0f);
}

TEST(SegmentHand, WithoutHintsThePrincipalAxisCutStillRemovesMostForearm) {
  const auto h = hand_with_forearm_and_wall();
  const SegmentationResult s = segment_hand(h.result.image.depth, testing::icvl_camera());
  const Overlap o = overlap(h.result, s.mask);
  EXPECT_EQ(s.cut, "axis");
  EXPECT_GT(o.hand_kept, 0.97 * o.hand);
  EXPECT_EQ(o.scene_kept, 0);
  EXPECT_LT(o.forearm_kept, 0.5 * o.forearm);
  // With the cut off, the whole blob: hand and forearm, still without the wall.
  SegmentationOptions off;
  off.wrist_cut = WristCut::kOff;
  const SegmentationResult all = segment_hand(h.result.image.depth, testing::icvl_camera(), off);
  const Overlap oa = overlap(h.result, all.mask);
  EXPECT_GT(oa.forearm_kept, 0.9 * oa.forearm);
  EXPECT_EQ(oa.scene_kept, 0);
}

// Without hints, the cut's hand end is the blob's wider end, not its nearest: a forearm pointing at
// the camera (its end 8 cm nearer than the palm) is kept by a cut that takes the nearest end.
TEST(SegmentHand, WithoutHintsTheCutFindsTheHandBehindAForearmPointingAtTheCamera) {
  const auto h = render_hand("open", {0, -35, 0}, 0.50, render::ForearmParams{0.15, 0, 0});
  float hand_near = 1e9f, forearm_near = 1e9f;
  for (int y = 0; y < h.result.image.labels.rows; ++y)
    for (int x = 0; x < h.result.image.labels.cols; ++x) {
      const int l = h.result.image.labels(y, x);
      const float z = h.result.image.depth(y, x);
      if (l >= 1 && l <= 16) hand_near = std::min(hand_near, z);
      if (l == render::kPartForearm) forearm_near = std::min(forearm_near, z);
    }
  ASSERT_LT(forearm_near, hand_near - 0.05f);  // the forearm is the blob's near end
  const SegmentationResult s = segment_hand(h.result.image.depth, testing::icvl_camera());
  const Overlap o = overlap(h.result, s.mask);
  EXPECT_EQ(s.cut, "axis");
  ASSERT_GT(o.forearm, 1000);
  EXPECT_GT(o.hand_kept, 0.97 * o.hand);
  EXPECT_LT(o.forearm_kept, 0.5 * o.forearm);
  // The hand direction points from the forearm to the fingers: away from the camera here.
  EXPECT_GT(s.direction.z(), 0.3);
}

// The seeds (the pixels at the near edge) in a fragment too small to be a hand, e.g. a fingertip
// the sensor's dropout cut off: the hand behind it is kept, not "no hand".
TEST(SegmentHand, AFragmentHoldingTheNearestPixelsDoesNotHideTheHand) {
  const auto h = render_hand("open", {0, 0, 0}, 0.50);
  SegmentationOptions o;
  o.wrist_cut = WristCut::kOff;
  cv::Mat1f depth = h.result.image.depth.clone();
  depth(cv::Rect(2, 2, 6, 6)) = 0.40f;  // 36 pixels: every seed, fewer than min_blob_pixels
  const SegmentationResult s = segment_hand(depth, testing::icvl_camera(), o);
  const Overlap kept = overlap(h.result, s.mask);
  EXPECT_FLOAT_EQ(s.near_depth_m, 0.40);  // the near edge is the fragment's
  EXPECT_GT(kept.hand_kept, 0.99 * kept.hand);
  EXPECT_EQ(cv::countNonZero(s.mask(cv::Rect(2, 2, 6, 6))), 0);
}

TEST(SegmentHand, TheDepthStepSeparatesTheHandFromAWallInsideTheBand) {
  const auto h = render_hand("open", {0, 0, 0}, 0.40, std::nullopt, 0.47);  // wall 7 cm behind the palm
  SegmentationOptions o;
  o.wrist_cut = WristCut::kOff;
  const Overlap with_step = overlap(h.result, segment_hand(h.result.image.depth, testing::icvl_camera(), o).mask);
  EXPECT_EQ(with_step.scene_kept, 0);
  EXPECT_GT(with_step.hand_kept, 0.99 * with_step.hand);
  o.max_step_m = std::numeric_limits<double>::infinity();  // the band alone merges hand and wall
  const Overlap band_only = overlap(h.result, segment_hand(h.result.image.depth, testing::icvl_camera(), o).mask);
  EXPECT_GT(band_only.scene_kept, 1000);
}

TEST(SegmentHand, HintsChooseTheHandOverANearerObject) {
  auto h = render_hand("open", {0, 0, 0}, 0.50);
  cv::Mat1f depth = h.result.image.depth.clone();
  depth(cv::Rect(2, 2, 30, 30)) = 0.3f;  // a nearer box in the corner
  SegmentationOptions o;
  o.wrist_cut = WristCut::kOff;
  const Overlap unhinted = overlap(h.result, segment_hand(depth, testing::icvl_camera(), o).mask);
  EXPECT_EQ(unhinted.hand_kept, 0);  // the nearest blob is the box
  SegmentationHints hints;
  hints.joints[render::kMiddleTip] = h.result.joints[render::kMiddleTip];
  const SegmentationResult s = segment_hand(depth, testing::icvl_camera(), o, hints);
  const Overlap hinted = overlap(h.result, s.mask);
  EXPECT_GT(hinted.hand_kept, 0.99 * hinted.hand);
  EXPECT_EQ(cv::countNonZero(s.mask(cv::Rect(2, 2, 30, 30))), 0);
}

TEST(SegmentHand, EmptyFramesAndBadOptions) {
  render::CameraIntrinsics cam;
  const SegmentationResult s = segment_hand(cv::Mat1f(cam.height, cam.width, 0.0f), cam);
  EXPECT_EQ(s.pixels, 0);
  EXPECT_EQ(s.cut, "none");
  SegmentationOptions bad;
  bad.band_m = 0;
  EXPECT_EQ(handforge::testing::error_of([&] { segment_hand(cv::Mat1f(cam.height, cam.width, 0.0f), cam, bad); }),
            "segmentation band_m = 0.000000: expected > 0 m");
  EXPECT_NE(handforge::testing::error_of([&] { segment_hand(cv::Mat1f(10, 10, 0.0f), cam); }).find("expected the camera's 320x240"),
            std::string::npos);
}

}  // namespace
}  // namespace handforge::annotator
