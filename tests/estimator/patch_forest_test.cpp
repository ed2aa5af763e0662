// Patch forest (thesis §6.3.2) on a tiny generated corpus: beats the mean pose on held-out frames,
// classifies parts far better than chance, predicts identically after save -> load.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>


#include "estimator/baselines/mean_pose.h"
#include "estimator/baselines/patch_forest.h"
#include "estimator/registry/load_estimator.h"
#include "estimator/training/heldout_error.h"
#include "estimator/training/label_segmentation.h"
#include "tests/estimator/corpus_fixture.h"

namespace handforge::estimator {
namespace {

PatchOptions small_patch() {
  PatchOptions o;
  o.forest.trees = 2;
  o.forest.tree.max_depth = 12;
  o.forest.tree.min_samples_leaf = 10;
  o.forest.tree.search.candidate_features = 60;
  o.pixels_per_frame = 60;
  o.forest.seed = 4;
  return o;
}

const PatchForest& trained() {
  static const auto forest = train_patch(testing::corpus_frames(true), small_patch());
  return *forest;
}

TEST(PatchForest, BeatsTheMeanPoseOnHeldOutFrames) {
  const TrainingFrames test = testing::corpus_frames(false);
  const auto mean = train_mean_pose(testing::corpus_frames(true));
  const HeldoutError f = heldout_error(trained(), test), m = heldout_error(*mean, test);
  ASSERT_EQ(f.frames, testing::kCorpusTest);
  EXPECT_LT(f.mean_mm, 0.85 * m.mean_mm) << "forest " << brief(f) << " vs mean pose " << brief(m);
}

TEST(PatchForest, ClassifiesPartsFarBetterThanChance) {
  const TrainingFrames test = testing::corpus_frames(false);
  uint64_t right = 0, all = 0, palm = 0;
  std::mutex m;
  test.for_each([&](size_t, const LoadedFrame& f) {
    const cv::Mat1f hand = segment_by_labels(f.depth_m, f.labels);
    const cv::Mat1b parts = trained().classify(hand, test.camera());
    uint64_t r = 0, a = 0, p = 0;
    for (int v = 0; v < hand.rows; ++v)
      for (int u = 0; u < hand.cols; ++u)
        if (hand(v, u) > 0) {
          ++a;
          r += parts(v, u) == f.labels(v, u);
          p += f.labels(v, u) == render::kPartPalm;
        }
    std::lock_guard lock(m);
    right += r;
    all += a;
    palm += p;
  });
  ASSERT_GT(all, 1000u);
  // 16 parts; the palm is the largest, so beat "always palm" clearly.
  const double always_palm = static_cast<double>(palm) / all;
  EXPECT_GT(static_cast<double>(right) / all, always_palm + 0.15) << "always-palm accuracy " << always_palm;
}

TEST(PatchForest, SaveLoadGivesIdenticalPredictions) {
  handforge::testing::TempDir tmp;
  trained().save(tmp / "p.model");
  const auto loaded = load_estimator(tmp / "p.model");
  ASSERT_EQ(loaded->kind(), "patch");
  const TrainingFrames test = testing::corpus_frames(false);
  std::atomic<int> compared{0};
  test.for_each([&](size_t, const LoadedFrame& f) {
    const cv::Mat1f hand = segment_by_labels(f.depth_m, f.labels);
    const JointEstimate a = trained().estimate(hand, test.camera()), b = loaded->estimate(hand, test.camera());
    ASSERT_EQ(a.found, b.found);
    for (int k = 0; k < render::kJointCount; ++k) {
      ASSERT_EQ(a.xyz_m[k], b.xyz_m[k]);
      ASSERT_EQ(a.confidence[k], b.confidence[k]);
    }
    ++compared;
  });
  EXPECT_EQ(compared.load(), static_cast<int>(testing::kCorpusTest));
}

}  // namespace
}  // namespace handforge::estimator
