// Hierarchical sampling forests + HSO (thesis Ch. 7) on the tiny generated corpus: beat the mean
// pose on held-out frames, estimate identically after save -> load, write the same bytes at any
// thread count, refuse damaged model files with one line naming the file, and refuse frames of a
// camera the model was not trained for and out-of-range search options.
#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "estimator/baselines/mean_pose.h"
#include "estimator/hsf/hierarchical_sampling_forest.h"
#include "estimator/model_file/forest_codec.h"
#include "estimator/model_file/model_file.h"
#include "estimator/registry/load_estimator.h"
#include "estimator/training/heldout_error.h"
#include "estimator/training/label_segmentation.h"
#include "tests/estimator/corpus_fixture.h"
#include "tests/support/error_of.h"

namespace handforge::estimator {
namespace {

using handforge::testing::error_of;

HsfOptions small_hsf(int threads = 0) {
  HsfOptions o;
  o.forest.trees = 6;
  o.forest.tree.max_depth = 10;
  o.forest.tree.min_samples_leaf = 5;
  o.forest.tree.search.candidate_features = 60;
  o.forest.seed = 4;
  o.forest.threads = threads;
  o.wrist_forest = o.forest;  // the tiny corpus needs no deeper wrist trees
  return o;
}

const HierarchicalSamplingForest& trained() {
  static const auto model = train_hsf(testing::corpus_frames(true), small_hsf());
  return *model;
}

TEST(HsfForest, BeatsTheMeanPoseOnHeldOutFrames) {
  const TrainingFrames train = testing::corpus_frames(true), test = testing::corpus_frames(false);
  const auto mean = train_mean_pose(train);
  auto hsf = train_hsf(train, small_hsf());
  HsoOptions search = hsf->search();
  search.samples = 16, search.hypotheses = 8;
  hsf->set_search(search);
  const HeldoutError h = heldout_error(*hsf, test), m = heldout_error(*mean, test);
  ASSERT_EQ(h.frames, testing::kCorpusTest);
  EXPECT_EQ(h.not_found, 0u);
  EXPECT_LT(h.mean_mm, 0.9 * m.mean_mm) << "hsf " << brief(h) << " vs mean pose " << brief(m);
}

TEST(HsfForest, SaveLoadGivesIdenticalBytesAndEstimates) {
  const TrainingFrames test = testing::corpus_frames(false);
  handforge::testing::TempDir tmp;
  trained().save(tmp / "h.model");
  const auto loaded = load_estimator(tmp / "h.model");
  ASSERT_EQ(loaded->kind(), "hsf");
  const auto& hsf = dynamic_cast<const HierarchicalSamplingForest&>(*loaded);
  EXPECT_EQ(hsf.encode(), trained().encode());
  EXPECT_EQ(hsf.shape(), trained().shape());
  int compared = 0;
  test.for_each([&](size_t i, const LoadedFrame& f) {
    if (i >= 8) return;
    const cv::Mat1f hand = segment_by_labels(f.depth_m, f.labels);
    const JointEstimate a = trained().estimate(hand, test.camera()), b = loaded->estimate(hand, test.camera());
    ASSERT_TRUE(a.found && b.found);
    for (int k = 0; k < render::kJointCount; ++k) ASSERT_EQ(a.xyz_m[k], b.xyz_m[k]);  // bit-identical
    ++compared;
  });
  EXPECT_EQ(compared, 8);
}

// The temporal term (§7.6.1): told the frame's own true pose as the previous frame's, a one-sample,
// one-hypothesis search scores it beside its draw at every node and keeps it where the silver
// energy prefers it, so its joints come closer to the labels than the draws' alone (on these
// frames 31 against 46 mm); the pose it chose comes back.
TEST(HsfForest, TemporalTermKeepsAPreviousPoseThatFits) {
  const TrainingFrames test = testing::corpus_frames(false);
  auto hsf = train_hsf(testing::corpus_frames(true), small_hsf());
  HsoOptions search = hsf->search();
  search.samples = 1, search.hypotheses = 1;
  hsf->set_search(search);
  double plain_mm = 0, following_mm = 0;
  int frames = 0;
  test.for_each([&](size_t i, const LoadedFrame& f) {
    if (i >= 12) return;
    const cv::Mat1f hand = segment_by_labels(f.depth_m, f.labels);
    const JointEstimate plain = hsf->estimate(hand, test.camera());
    const JointEstimate following = hsf->estimate_following(hand, test.camera(), *f.record->pose);
    ASSERT_TRUE(plain.found && following.found && plain.pose && following.pose);
    for (int k = 0; k < render::kJointCount; ++k) {
      plain_mm += 1000 * (plain.xyz_m[k] - f.joints[k]).norm();
      following_mm += 1000 * (following.xyz_m[k] - f.joints[k]).norm();
    }
    ++frames;
  });
  ASSERT_EQ(frames, 12);
  plain_mm /= frames * render::kJointCount, following_mm /= frames * render::kJointCount;
  EXPECT_LT(following_mm, 0.8 * plain_mm) << "following " << following_mm << " mm, plain " << plain_mm << " mm";
}

TEST(HsfForest, ModelBytesDoNotDependOnThreads) {
  TrainingFrameOptions fo;
  fo.max_frames = 60;
  const TrainingFrames frames(testing::tiny_corpus(), fo);
  HsfOptions one = small_hsf(1), two = small_hsf(2);
  one.forest.tree.max_depth = two.forest.tree.max_depth = 6;
  EXPECT_EQ(train_hsf(frames, one)->encode(), train_hsf(frames, two)->encode());
}

TEST(HsfForest, RefusesTruncatedAndCorruptModelsWithOneLine) {
  handforge::testing::TempDir tmp;
  const std::string path = tmp / "h.model";
  const std::vector<uint8_t> payload = trained().encode();
  auto refusal = [&](const std::vector<uint8_t>& bytes) {
    write_model_file(path, "hsf", bytes);
    return error_of([&] { load_estimator(path); });
  };
  for (size_t n : {size_t{0}, size_t{3}, size_t{60}, payload.size() / 2, payload.size() - 1}) {
    const std::string e = refusal(std::vector<uint8_t>(payload.begin(), payload.begin() + n));
    EXPECT_EQ(e.rfind(path + ": ", 0), 0u) << n << ": " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  // A model of the previous layout (version 1: finger probes not in the parent frame).
  std::vector<uint8_t> old = payload;
  old[0] = 1;
  EXPECT_NE(refusal(old).find("hsf model version 1, this build reads 2"), std::string::npos) << refusal(old);
  // A valid container around wrong values: the search's M (after version, record, camera, shape).
  std::vector<uint8_t> bad = payload;
  const size_t record = bad[4] | bad[5] << 8 | bad[6] << 16 | size_t{bad[7]} << 24;
  const size_t samples_at = 4 + 4 + record + 8 + 32 + 1 + 9 * 8;
  std::fill(bad.begin() + samples_at, bad.begin() + samples_at + 4, 0);
  EXPECT_NE(refusal(bad).find("hso samples 0, expected 1..1000"), std::string::npos) << refusal(bad);
  // A leaf mixture whose dimension disagrees with its node (node 11's q has 2 parameters).
  std::array<Forest, kHsfNodeCount> forests = trained().forests();
  size_t forest_bytes = 0;
  for (const Forest& f : forests) {
    BinaryWriter w;
    write_forest(w, f);
    forest_bytes += w.bytes().size();
  }
  forests[11].trees[0].payload_data[1] = 3.0f;
  BinaryWriter w;
  w.bytes().assign(payload.begin(), payload.end() - static_cast<std::ptrdiff_t>(forest_bytes));
  for (const Forest& f : forests) write_forest(w, f);
  const std::string leaf = refusal(w.bytes());
  EXPECT_NE(leaf.find(path + ": hsf node 11 leaf 0: gaussian mixture leaf"), std::string::npos) << leaf;
  // Flipped payload byte: the checksum.
  write_model_file(path, "hsf", payload);
  std::string bytes = handforge::testing::slurp(path);
  bytes[bytes.size() / 2] ^= 0x5a;
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_NE(error_of([&] { load_estimator(path); }).find("checksum"), std::string::npos);
}

TEST(HsfForest, RefusesAnotherCameraAndOutOfRangeSearch) {
  const TrainingFrames test = testing::corpus_frames(false);
  render::CameraIntrinsics other = test.camera();
  other.fx *= 2;
  const cv::Mat1f depth(other.height, other.width, 0.0f);
  const std::string e = error_of([&] { trained().estimate(depth, other); });
  EXPECT_NE(e.find("hsf model trained for the camera 320x240"), std::string::npos) << e;

  auto model = train_hsf(testing::corpus_frames(true), [] {
    HsfOptions o = small_hsf();
    o.forest.trees = 1;
    o.forest.tree.max_depth = 3;
    return o;
  }());
  const HsoOptions before = model->search();
  for (auto [m, n] : {std::pair{-1, 0}, {1001, 0}, {0, -2}, {0, 1001}}) {
    const std::string r = error_of([&, m = m, n = n] { apply_hso_overrides(*model, {.samples = m, .hypotheses = n}, "x.model"); });
    EXPECT_NE(r.find(m ? "--samples" : "--hypotheses"), std::string::npos) << r;
  }
  EXPECT_EQ(model->search().samples, before.samples);
  apply_hso_overrides(*model, {.samples = 3, .hypotheses = 2}, "x.model");
  EXPECT_EQ(model->search().samples, 3);
  EXPECT_EQ(model->search().hypotheses, 2);
  const auto mean = train_mean_pose(testing::corpus_frames(true));
  EXPECT_NE(error_of([&] { apply_hso_overrides(*mean, {.samples = 3}, "m.model"); }).find("m.model is a mean-pose model"),
            std::string::npos);
}

}  // namespace
}  // namespace handforge::estimator
