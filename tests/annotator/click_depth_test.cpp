#include "annotator/click/click_depth.h"

#include <gtest/gtest.h>

namespace handforge::annotator {
namespace {

TEST(ClickDepth, BesideAFingerReadsTheFingerNotTheWall) {
  cv::Mat1f depth(40, 40, 0.9f);                 // wall at 0.9 m
  depth(cv::Rect(20, 0, 3, 40)) = 0.40f;          // a 3-pixel finger at 0.4 m, columns 20..22
  depth(10, 21) = 0.41f;                          // surface noise on it
  const auto z = click_depth(depth, 19.0, 10.0);  // one pixel left of the finger
  ASSERT_TRUE(z);
  EXPECT_FLOAT_EQ(*z, 0.40f);
}

TEST(ClickDepth, HolesAreSkippedAndEmptyOrOutsideGivesNothing) {
  cv::Mat1f depth(20, 20, 0.0f);
  EXPECT_FALSE(click_depth(depth, 10, 10));
  depth(11, 11) = 0.5f;
  EXPECT_FLOAT_EQ(*click_depth(depth, 10, 10), 0.5f);
  EXPECT_FALSE(click_depth(depth, -1, 5));
  EXPECT_FALSE(click_depth(depth, 5, 20));
  EXPECT_FALSE(click_depth(depth, NAN, 5));
}

TEST(ClickDepth, OnAFingerBesideANearerFingerReadsTheClickedFinger) {
  cv::Mat1f depth(40, 40, 0.9f);
  depth(cv::Rect(10, 0, 5, 40)) = 0.43f;  // the clicked finger, columns 10..14
  depth(cv::Rect(15, 0, 5, 40)) = 0.40f;  // a finger 3 cm in front of it, columns 15..19
  EXPECT_FLOAT_EQ(*click_depth(depth, 14.0, 10.0), 0.43f);
  EXPECT_FLOAT_EQ(*click_depth(depth, 15.0, 10.0), 0.40f);
  // The clicked pixel is a hole: the nearest surface of the window.
  depth(10, 14) = 0.0f;
  EXPECT_FLOAT_EQ(*click_depth(depth, 14.0, 10.0), 0.40f);
}

}  // namespace
}  // namespace handforge::annotator
