// Segmentation forest (thesis §7.6.2) on noisy frames with forearm and background plane: far
// better than the trivial "nothing is hand" answer, save -> load identical, the wrong model kind
// is refused.
#include <gtest/gtest.h>

#include "estimator/registry/load_estimator.h"
#include "estimator/segmentation/segmentation_forest.h"
#include "tests/estimator/corpus_fixture.h"
#include "tests/support/error_of.h"

namespace handforge::estimator {
namespace {

SegmentationTrainingOptions small_segmentation() {
  SegmentationTrainingOptions o;
  o.forest.trees = 2;
  o.forest.tree.max_depth = 10;
  o.forest.tree.search.candidate_features = 60;
  o.pixels_per_frame = 60;
  o.forest.seed = 2;
  return o;
}

TEST(SegmentationForest, SeparatesHandFromForearmAndBackground) {
  const auto seg = train_segmentation(testing::corpus_frames(true, DepthSource::kNoisy), small_segmentation());
  const SegmentationAccuracy a = segmentation_accuracy(*seg, testing::corpus_frames(false, DepthSource::kNoisy));
  ASSERT_GT(a.hand_pixels, 10000u);
  const double trivial = static_cast<double>(a.other_pixels) / (a.hand_pixels + a.other_pixels);  // "no hand"
  EXPECT_GT(a.hand_accuracy, 0.85) << brief(a);
  EXPECT_GT(a.other_accuracy, 0.9) << brief(a);
  EXPECT_GT(a.pixel_accuracy, trivial + 0.5 * (1 - trivial)) << brief(a) << ", trivial " << trivial;

  handforge::testing::TempDir tmp;
  seg->save(tmp / "s.model");
  const auto loaded = load_segmenter(tmp / "s.model");
  const TrainingFrames test = testing::corpus_frames(false, DepthSource::kNoisy);
  test.for_each([&](size_t, const LoadedFrame& f) {
    const cv::Mat1f a1 = seg->probability(f.depth_m, test.camera()), b1 = loaded->probability(f.depth_m, test.camera());
    ASSERT_EQ(cv::norm(a1, b1, cv::NORM_INF), 0.0);
  });
  // A segmentation model is not a pose estimator, and vice versa.
  EXPECT_NE(handforge::testing::error_of([&] { load_estimator(tmp / "s.model"); }).find("segmentation"), std::string::npos);
}

TEST(SegmentationForest, StrideFillsFromTheGrid) {
  // A model-free property of the stride path: every pixel with depth gets its grid pixel's value.
  const auto seg = train_segmentation(testing::corpus_frames(true, DepthSource::kNoisy), [] {
    auto o = small_segmentation();
    o.forest.trees = 1;
    o.forest.tree.max_depth = 4;
    return o;
  }());
  const TrainingFrames test = testing::corpus_frames(false, DepthSource::kNoisy);
  test.for_each([&](size_t i, const LoadedFrame& f) {
    if (i) return;
    const cv::Mat1f full = seg->probability(f.depth_m, test.camera(), 1), s = seg->probability(f.depth_m, test.camera(), 2);
    for (int v = 0; v < full.rows; v += 2)
      for (int u = 0; u < full.cols; u += 2) ASSERT_EQ(full(v, u), s(v, u));
    for (int v = 0; v + 1 < full.rows; v += 2)
      for (int u = 0; u + 1 < full.cols; u += 2)
        if (f.depth_m(v + 1, u + 1) > 0) { ASSERT_EQ(s(v + 1, u + 1), full(v, u)); }
  });
}

}  // namespace
}  // namespace handforge::estimator
