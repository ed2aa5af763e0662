// HSO over rotation clusters (thesis §7.7.2, Fig. 7.11) on the tiny generated corpus: the same
// model bytes at any thread count, save -> load identical, damaged files refused with one line,
// the classifier learns the clusters, HSO searches where the classifier or the truth says, and a
// cluster with too few frames is refused naming it.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "estimator/hand_centroid.h"
#include "estimator/model_file/model_file.h"
#include "estimator/registry/load_estimator.h"
#include "estimator/rotation/hypothesis_allocation.h"
#include "estimator/rotation/rotation_clustered_hsf.h"
#include "estimator/training/label_segmentation.h"
#include "tests/estimator/corpus_fixture.h"
#include "tests/support/error_of.h"

namespace handforge::estimator {
namespace {

using handforge::testing::error_of;

HsfOptions tiny_rotation_hsf(int threads = 0) {
  HsfOptions o;
  o.forest.trees = 2;
  o.forest.tree.max_depth = 6;
  o.forest.tree.min_samples_leaf = 5;
  o.forest.tree.search.candidate_features = 30;
  o.forest.seed = 5;
  o.forest.threads = threads;
  o.wrist_forest = o.forest;
  o.wrist_forest.tree.max_depth = 10;  // the classifier's and the wrist nodes' trees
  o.jitters = 3;
  o.search.samples = 4;
  o.search.hypotheses = 3;
  return o;
}

const RotationClusteredHsf& two_cluster_model(RotationHsfSummary* summary = nullptr) {
  static RotationHsfSummary s;
  static const auto model = train_rotation_hsf(testing::corpus_frames(true), tiny_rotation_hsf(), 2, &s);
  if (summary) *summary = s;
  return *model;
}

// A held-out frame's segmented hand.
cv::Mat1f test_hand(size_t i, const TrainingFrames& test) { return segment_by_labels(test.load(i).depth_m, test.load(i).labels); }

TEST(RotationHsf, SameBytesAtOneAndTwoThreads) {
  TrainingFrameOptions fo;
  fo.max_frames = 80;
  const TrainingFrames frames(testing::tiny_corpus(), fo);
  EXPECT_EQ(train_rotation_hsf(frames, tiny_rotation_hsf(1), 2)->encode(),
            train_rotation_hsf(frames, tiny_rotation_hsf(2), 2)->encode());
}

TEST(RotationHsf, EveryFrameTrainsOneClusterAndTheClassifierLearnsThem) {
  RotationHsfSummary s;
  const RotationClusteredHsf& m = two_cluster_model(&s);
  ASSERT_EQ(s.cluster_frames.size(), 2u);
  EXPECT_EQ(s.cluster_frames[0] + s.cluster_frames[1], testing::kCorpusTrain);
  EXPECT_GE(std::min(s.cluster_frames[0], s.cluster_frames[1]), kMinClusterFrames);
  const TrainingFrames train = testing::corpus_frames(true);
  size_t right = 0;
  for (size_t i = 0; i < train.size(); ++i) {
    const LoadedFrame f = train.load(i);
    const cv::Mat1f hand = segment_by_labels(f.depth_m, f.labels);
    const std::vector<double> p = m.classifier().posterior(hand, *hand_centroid(hand, train.camera()), train.camera());
    EXPECT_NEAR(p[0] + p[1], 1.0, 1e-6);
    right += (p[1] > p[0] ? 1 : 0) == m.clusters().assign(f.record->pose->rotation);
  }
  EXPECT_GT(right, train.size() * 8 / 10) << right << " of " << train.size();  // training frames, deep trees
}

TEST(RotationHsf, SearchesTheClassifiersOrTheTrueCluster) {
  const RotationClusteredHsf& m = two_cluster_model();
  const TrainingFrames test = testing::corpus_frames(false);
  for (size_t i = 0; i < 6; ++i) {
    const cv::Mat1f hand = test_hand(i, test);
    const HandCentroid c = *hand_centroid(hand, test.camera());
    const int truth = m.clusters().assign(test.load(i).record->pose->rotation);
    const JointEstimate given = m.estimate_given_truth(hand, test.camera(), *test.load(i).record->pose);
    const HsoBest alone = m.cluster_forests(truth).search_best(hand, c, 3, false);
    for (int j = 0; j < render::kJointCount; ++j) EXPECT_EQ(given.xyz_m[j], alone.joints.xyz_m[j]) << i << " " << j;
    // The classifier's shares of the 3 hypotheses: the golden energy picks among the clusters' best.
    const std::vector<int> shares = allocate_hypotheses(m.classifier().posterior(hand, c, test.camera()), 3);
    const bool several = shares[0] > 0 && shares[1] > 0;
    const JointEstimate chosen = m.estimate(hand, test.camera());
    double best = std::numeric_limits<double>::infinity();
    JointEstimate expected;
    for (int k = 0; k < 2; ++k) {
      if (shares[k] == 0) continue;
      const HsoBest b = m.cluster_forests(k).search_best(hand, c, shares[k], several);
      if (b.golden_energy < best) best = b.golden_energy, expected = b.joints;
    }
    for (int j = 0; j < render::kJointCount; ++j) EXPECT_EQ(chosen.xyz_m[j], expected.xyz_m[j]) << i << " " << j;
  }
}

TEST(RotationHsf, SaveLoadGivesIdenticalBytesAndRefusesDamage) {
  handforge::testing::TempDir tmp;
  const std::string path = tmp / "r.model";
  two_cluster_model().save(path);
  const auto loaded = load_estimator(path);
  ASSERT_EQ(loaded->kind(), "hsf-rotation");
  EXPECT_EQ(dynamic_cast<const RotationClusteredHsf&>(*loaded).encode(), two_cluster_model().encode());
  const std::vector<uint8_t> payload = two_cluster_model().encode();
  for (size_t n : {size_t{0}, size_t{5}, size_t{200}, payload.size() / 2, payload.size() - 1}) {
    write_model_file(path, "hsf-rotation", std::vector<uint8_t>(payload.begin(), payload.begin() + n));
    const std::string e = error_of([&] { load_estimator(path); });
    EXPECT_EQ(e.rfind(path + ": ", 0), 0u) << n << ": " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  std::vector<uint8_t> one = payload;  // K = 1 is a plain hsf model, not this kind
  const size_t record = one[4] | one[5] << 8 | one[6] << 16 | size_t{one[7]} << 24;
  std::fill(one.begin() + 8 + record, one.begin() + 12 + record, 0);
  one[8 + record] = 1;
  write_model_file(path, "hsf-rotation", one);
  EXPECT_NE(error_of([&] { load_estimator(path); }).find("rotation clusters 1, expected 2..256"), std::string::npos);
  write_model_file(path, "hsf-rotation", payload);
  std::string bytes = handforge::testing::slurp(path);
  bytes[bytes.size() / 3] ^= 0x5a;
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_NE(error_of([&] { load_estimator(path); }).find("checksum"), std::string::npos);
}

TEST(RotationHsf, RefusesAClusterWithTooFewFrames) {
  TrainingFrameOptions fo;
  fo.max_frames = 60;
  const TrainingFrames frames(testing::tiny_corpus(), fo);
  const std::string e = error_of([&] { train_rotation_hsf(frames, tiny_rotation_hsf(), 12); });
  EXPECT_NE(e.find(": rotation cluster "), std::string::npos) << e;
  EXPECT_NE(e.find(" of 12 has "), std::string::npos) << e;
  EXPECT_NE(e.find(" training frames, expected >= 10"), std::string::npos) << e;
  EXPECT_EQ(error_of([&] { train_rotation_hsf(frames, tiny_rotation_hsf(), 1); }),
            "--rotation-clusters 1, expected 2..256 (1: a plain hsf model)");
}

}  // namespace
}  // namespace handforge::estimator
