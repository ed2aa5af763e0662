// Thesis §4.3 metrics against hand computations: eq. 4.1 per-class pixel accuracy, 4.2 / 4.3
// per-frame mean and max joint error, 4.4 cumulative moving average, 4.5 fraction within.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator/eval/cumulative_average.h"
#include "estimator/eval/fraction_within.h"
#include "estimator/eval/joint_error.h"
#include "estimator/eval/pixel_accuracy.h"
#include "estimator/eval/pose_error_accumulator.h"
#include "tests/support/error_of.h"

namespace handforge::estimator {
namespace {

using handforge::testing::error_of;

TEST(EvalMetrics, FrameErrorIsMeanAndMaxOfJointDistances) {
  // Joint errors 3-4-5 triangle (5 mm), 0 and 12 mm along z: D_avg = 17/3, D_max = 12.
  const std::vector<Eigen::Vector3d> truth = {{0, 0, 0.5}, {0.01, 0, 0.5}, {0, 0.02, 0.6}};
  const std::vector<Eigen::Vector3d> pred = {{0.003, 0.004, 0.5}, {0.01, 0, 0.5}, {0, 0.02, 0.612}};
  const FrameError e = frame_error(pred, truth, 1000.0);
  ASSERT_EQ(e.joint_mm.size(), 3u);
  EXPECT_NEAR(e.joint_mm[0], 5.0, 1e-9);
  EXPECT_NEAR(e.joint_mm[1], 0.0, 1e-12);
  EXPECT_NEAR(e.joint_mm[2], 12.0, 1e-9);
  EXPECT_NEAR(e.mean_mm, 17.0 / 3.0, 1e-9);
  EXPECT_NEAR(e.max_mm, 12.0, 1e-9);
  EXPECT_NE(error_of([&] { frame_error({pred[0]}, truth, 1000.0); }), "");
  EXPECT_NE(error_of([&] { frame_error({{NAN, 0, 0}}, {{0, 0, 0}}, 1.0); }).find("non-finite"), std::string::npos);
}

TEST(EvalMetrics, CumulativeAverageFollowsEquation44) {
  CumulativeAverage cma(4);
  const double errors[] = {10, 20, 30, 0, 40, 20, 10, 50};
  double sum = 0;
  for (int t = 1; t <= 8; ++t) {
    sum += errors[t - 1];
    EXPECT_NEAR(cma.add(errors[t - 1]), sum / t, 1e-12) << "t = " << t;
  }
  // Capacity 4 over 8 frames: stride doubled to 2, points at 2, 4, 6, 8 with the exact averages.
  const auto curve = cma.curve();
  ASSERT_EQ(curve.size(), 4u);
  EXPECT_EQ(cma.stride(), 2u);
  const double expected[] = {15.0, 15.0, 20.0, 22.5};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(curve[i].frame, 2 * (i + 1));
    EXPECT_NEAR(curve[i].value, expected[i], 1e-12);
  }
}

TEST(EvalMetrics, CumulativeAverageMemoryStaysBoundedAndEndsAtTheLastFrame) {
  CumulativeAverage cma(16);
  for (int t = 0; t < 1001; ++t) cma.add(t % 7);
  const auto curve = cma.curve();
  EXPECT_LE(curve.size(), 17u);
  EXPECT_EQ(curve.back().frame, 1001u);
  EXPECT_NEAR(curve.back().value, cma.value(), 0);
  for (size_t i = 1; i < curve.size(); ++i) EXPECT_LT(curve[i - 1].frame, curve[i].frame);
}

TEST(EvalMetrics, FractionWithinCountsErrorsAtOrBelowEachThreshold) {
  FractionWithin f = FractionWithin::integer_mm(10);
  for (double e : {0.0, 2.5, 3.0, 9.99, 10.0, 50.0}) f.add(e);
  f.add_failure();  // within no threshold
  const auto r = f.fractions();
  ASSERT_EQ(r.size(), 11u);
  EXPECT_DOUBLE_EQ(r[0], 1.0 / 7);   // only the 0
  EXPECT_DOUBLE_EQ(r[2], 1.0 / 7);   // 2.5 > 2
  EXPECT_DOUBLE_EQ(r[3], 3.0 / 7);   // 2.5 and 3.0 (<= 3, as the public scripts count)
  EXPECT_DOUBLE_EQ(r[9], 3.0 / 7);
  EXPECT_DOUBLE_EQ(r[10], 5.0 / 7);
  EXPECT_NE(error_of([&] { f.add(NAN); }), "");
  EXPECT_NE(error_of([] { FractionWithin({1.0, 1.0}); }).find("increasing"), std::string::npos);
}

TEST(EvalMetrics, PixelAccuracyAveragesPerClassNotPerPixel) {
  // 10 pixels of class 1 (9 right), 2 of class 2 (1 right), background 0 ignored by the mask.
  cv::Mat1b truth(1, 14, uint8_t{0}), pred(1, 14, uint8_t{0}), mask(1, 14, uint8_t{1});
  for (int i = 0; i < 10; ++i) truth(0, i) = pred(0, i) = 1;
  pred(0, 9) = 2;
  truth(0, 10) = truth(0, 11) = 2;
  pred(0, 10) = 2;
  pred(0, 11) = 1;
  mask(0, 12) = mask(0, 13) = 0;
  PixelAccuracy a(3);
  a.add(truth, pred, mask);
  EXPECT_EQ(a.truth_pixels(1), 10u);
  EXPECT_EQ(a.truth_pixels(0), 0u);
  EXPECT_DOUBLE_EQ(a.class_accuracy(1), 0.9);
  EXPECT_DOUBLE_EQ(a.class_accuracy(2), 0.5);
  EXPECT_TRUE(std::isnan(a.class_accuracy(0)));
  EXPECT_DOUBLE_EQ(a.mean_class_accuracy(), 0.7);        // eq. 4.1 over the present classes
  EXPECT_DOUBLE_EQ(a.overall_accuracy(), 10.0 / 12.0);   // per pixel: dominated by class 1
  EXPECT_EQ(a.confusion(2, 1), 1u);
  cv::Mat1b bad(1, 14, uint8_t{3});
  EXPECT_NE(error_of([&] { a.add(bad, pred); }).find("expected < 3"), std::string::npos);
  EXPECT_NE(error_of([&] { a.add(truth, cv::Mat1b(2, 2)); }).find("equal sizes"), std::string::npos);
}

TEST(EvalMetrics, AccumulatorAveragesScoredFramesAndCountsFailuresInFractions) {
  PoseErrorAccumulator acc({"a", "b"}, 20);
  acc.add({{2.0, 4.0}, 3.0, 4.0});
  acc.add({{10.0, 30.0}, 20.0, 30.0});
  acc.add_failure();
  acc.add({{1.0, 1.0}, 1.0, 1.0});
  EXPECT_EQ(acc.frames(), 4u);
  EXPECT_EQ(acc.failures(), 1u);
  EXPECT_DOUBLE_EQ(acc.mean_error_mm(), 8.0);
  EXPECT_DOUBLE_EQ(acc.mean_max_error_mm(), 35.0 / 3.0);
  EXPECT_DOUBLE_EQ(acc.worst_max_error_mm(), 30.0);
  EXPECT_EQ(acc.worst_frame(), 1u);
  EXPECT_EQ(acc.joint_mean_mm(), (std::vector<double>{13.0 / 3.0, 35.0 / 3.0}));
  EXPECT_EQ(acc.joint_max_mm(), (std::vector<double>{10.0, 30.0}));
  const auto within = acc.within_max().fractions();
  EXPECT_DOUBLE_EQ(within[4], 0.5);   // frames with D_max 4 and 1, of 4 frames
  EXPECT_DOUBLE_EQ(within[20], 0.5);  // the 30 mm frame and the failure never count
  EXPECT_DOUBLE_EQ(acc.cma_max().value(), 35.0 / 3.0);
  EXPECT_NE(error_of([&] { acc.add({{1.0}, 1.0, 1.0}); }).find("expected 2"), std::string::npos);
}

}  // namespace
}  // namespace handforge::estimator
