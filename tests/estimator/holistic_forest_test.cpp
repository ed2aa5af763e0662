// Holistic forest (thesis §6.3.1) on a tiny generated corpus: beats the mean pose on held-out
// frames, predicts identically after save -> load, and the CLI writes the same bytes at 1 and 2
// threads.
#include <gtest/gtest.h>

#include "estimator/baselines/holistic_forest.h"
#include "estimator/baselines/mean_pose.h"
#include "estimator/registry/load_estimator.h"
#include "estimator/training/heldout_error.h"
#include "estimator/training/label_segmentation.h"
#include "tests/estimator/corpus_fixture.h"

namespace handforge::estimator {
namespace {

HolisticOptions small_holistic() {
  HolisticOptions o;
  o.forest.trees = 6;
  o.forest.tree.max_depth = 10;
  o.forest.tree.min_samples_leaf = 3;
  o.forest.tree.search.candidate_features = 150;
  o.forest.samples_per_tree = 120;
  o.forest.seed = 3;
  return o;
}

TEST(HolisticForest, BeatsTheMeanPoseOnHeldOutFrames) {
  const TrainingFrames train = testing::corpus_frames(true), test = testing::corpus_frames(false);
  const auto forest = train_holistic(train, small_holistic());
  const auto mean = train_mean_pose(train);
  const HeldoutError f = heldout_error(*forest, test), m = heldout_error(*mean, test);
  ASSERT_EQ(f.frames, testing::kCorpusTest);
  EXPECT_LT(f.mean_mm, 0.85 * m.mean_mm) << "forest " << brief(f) << " vs mean pose " << brief(m);
}

TEST(HolisticForest, SaveLoadGivesIdenticalPredictions) {
  const TrainingFrames train = testing::corpus_frames(true), test = testing::corpus_frames(false);
  const auto forest = train_holistic(train, small_holistic());
  handforge::testing::TempDir tmp;
  forest->save(tmp / "h.model");
  const auto loaded = load_estimator(tmp / "h.model");
  ASSERT_EQ(loaded->kind(), "holistic");
  int compared = 0;
  test.for_each([&](size_t, const LoadedFrame& f) {
    const cv::Mat1f hand = segment_by_labels(f.depth_m, f.labels);
    const JointEstimate a = forest->estimate(hand, test.camera()), b = loaded->estimate(hand, test.camera());
    ASSERT_EQ(a.found, b.found);
    for (int k = 0; k < render::kJointCount; ++k) {
      ASSERT_EQ(a.xyz_m[k], b.xyz_m[k]);  // bit-identical
      ASSERT_EQ(a.confidence[k], b.confidence[k]);
    }
    ++compared;
  });
  EXPECT_EQ(compared, static_cast<int>(testing::kCorpusTest));
}

TEST(HolisticForest, CliModelBytesDoNotDependOnThreads) {
  const std::string data = testing::tiny_corpus();
  handforge::testing::TempDir tmp;
  const std::string common = "train --kind holistic --data " + data + " --frames 100 --trees 3 --depth-max 8 --features 60 --seed 5 --quiet";
  const auto a = handforge::testing::run_cli(common + " --threads 1 --out " + (tmp / "a.model"));
  const auto b = handforge::testing::run_cli(common + " --threads 2 --out " + (tmp / "b.model"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const std::string x = handforge::testing::slurp(tmp / "a.model"), y = handforge::testing::slurp(tmp / "b.model");
  EXPECT_GT(x.size(), 1000u);
  EXPECT_TRUE(x == y) << "model bytes differ between --threads 1 and 2";
}

}  // namespace
}  // namespace handforge::estimator
