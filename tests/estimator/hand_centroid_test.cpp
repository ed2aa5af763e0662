#include "estimator/hand_centroid.h"

#include <gtest/gtest.h>

namespace handforge::estimator {
namespace {

TEST(HandCentroid, FrontoParallelSquareGivesItsCentre) {
  render::CameraIntrinsics cam;  // 320 x 240, cx 160, cy 120
  cv::Mat1f depth(cam.height, cam.width, 0.0f);
  depth(cv::Rect(150, 110, 21, 21)) = 0.5f;  // pixels 150..170 x 110..130: centred on (160, 120)
  const auto c = hand_centroid(depth, cam);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->pixels, 21 * 21);
  EXPECT_NEAR(c->xyz_m.x(), 0.0, 1e-12);
  EXPECT_NEAR(c->xyz_m.y(), 0.0, 1e-12);
  EXPECT_NEAR(c->xyz_m.z(), 0.5, 1e-12);
  EXPECT_NEAR(c->u, 160.0, 1e-9);
  EXPECT_NEAR(c->v, 120.0, 1e-9);
}

TEST(HandCentroid, EmptyFrameHasNone) {
  render::CameraIntrinsics cam;
  EXPECT_FALSE(hand_centroid(cv::Mat1f(cam.height, cam.width, 0.0f), cam));
}

}  // namespace
}  // namespace handforge::estimator
