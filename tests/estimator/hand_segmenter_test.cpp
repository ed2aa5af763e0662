// `--segment blob` for the estimators: the wrist cut removes the forearm the forests never saw in
// training, and refining it with the estimate (the estimated wrist and MCPs, as the annotator's
// hints) removes more of it than the blob's principal axis alone, keeping the hand. An oracle
// estimator (the frame's true joints) isolates the segmentation from any forest's error. Frames:
// the tiny corpus' noisy test frames with a forearm (labels 17) and a background plane.
#include <gtest/gtest.h>

#include <mutex>

#include "estimator/eval/hand_segmenter.h"
#include "estimator/training/label_segmentation.h"
#include "tests/estimator/corpus_fixture.h"

namespace handforge::estimator {
namespace {

class OracleEstimator : public Estimator {
 public:
  explicit OracleEstimator(const std::array<Eigen::Vector3d, render::kJointCount>& joints) : joints_(joints) {}
  std::string kind() const override { return "test-oracle"; }
  JointEstimate estimate(const cv::Mat1f& depth, const render::CameraIntrinsics&) const override {
    JointEstimate e;
    e.found = cv::countNonZero(depth) > 0;
    e.xyz_m = joints_;
    return e;
  }

 private:
  std::array<Eigen::Vector3d, render::kJointCount> joints_;
};

struct Kept {
  long hand = 0, hand_kept = 0, forearm = 0, forearm_kept = 0;
  double hand_fraction() const { return static_cast<double>(hand_kept) / hand; }
  double forearm_fraction() const { return static_cast<double>(forearm_kept) / forearm; }
};

// Pixels with depth, by ground-truth label, kept by each of three blob settings.
std::array<Kept, 3> kept_by_setting() {
  const TrainingFrames frames = testing::corpus_frames(false, DepthSource::kNoisy);
  std::array<HandSegmentation, 3> settings;
  for (auto& s : settings) s = HandSegmentation::from_name("blob", "--segment");
  settings[0].blob.wrist_cut = generator::WristCut::kOff;
  settings[1].refine_blob = false;  // the principal axis alone
  // The palm's labels reach ~1 cm below the wrist joint: with the true wrist, a 1 cm margin keeps
  // the palm. (The default margin is 0: with a forest's estimated wrist, forearm left in costs the
  // estimate more than a palm edge cut off, docs/evaluation.md.)
  settings[2].blob.forearm_keep_m = 0.01;
  std::array<Kept, 3> kept;
  std::mutex mutex;
  frames.for_each([&](size_t, const LoadedFrame& f) {
    if (!f.record->forearm) return;
    const OracleEstimator oracle(f.joints_xyz());
    for (size_t k = 0; k < settings.size(); ++k) {
      const cv::Mat1f hand = settings[k].segment_and_estimate(oracle, f.depth_m, f.labels, frames.camera()).segmented;
      Kept n;
      for (int v = 0; v < hand.rows; ++v)
        for (int u = 0; u < hand.cols; ++u) {
          if (!(f.depth_m(v, u) > 0.0f)) continue;
          const int label = f.labels(v, u);
          const bool in = hand(v, u) > 0.0f;
          if (is_hand_label(label)) ++n.hand, n.hand_kept += in;
          if (label == render::kPartForearm) ++n.forearm, n.forearm_kept += in;
        }
      std::lock_guard lock(mutex);
      kept[k].hand += n.hand, kept[k].hand_kept += n.hand_kept;
      kept[k].forearm += n.forearm, kept[k].forearm_kept += n.forearm_kept;
    }
  });
  return kept;
}

TEST(BlobSegmentation, WristCutRefinedByTheEstimateRemovesTheForearmAndKeepsTheHand) {
  const auto kept = kept_by_setting();
  ASSERT_GT(kept[0].forearm, 1000);
  const Kept &uncut = kept[0], &axis = kept[1], &refined = kept[2];
  // Without the cut the band keeps most of the forearm.
  EXPECT_GT(uncut.forearm_fraction(), 0.8);
  EXPECT_GT(uncut.hand_fraction(), 0.97);
  // The principal-axis cut removes some; the estimate's wrist removes most, hand kept.
  EXPECT_LT(axis.forearm_fraction(), uncut.forearm_fraction());
  EXPECT_LT(refined.forearm_fraction(), 0.5 * axis.forearm_fraction());
  EXPECT_LT(refined.forearm_fraction(), 0.05);
  EXPECT_GT(refined.hand_fraction(), 0.96);
  std::printf("forearm kept: uncut %.3f, axis %.3f, refined %.3f; hand kept: %.3f %.3f %.3f\n",
              uncut.forearm_fraction(), axis.forearm_fraction(), refined.forearm_fraction(), uncut.hand_fraction(),
              axis.hand_fraction(), refined.hand_fraction());
}

TEST(BlobSegmentation, OtherSegmentationsAreNotRefined) {
  // Labels: one estimate, from the ground-truth hand pixels.
  cv::Mat1f depth(24, 32, 0.5f);
  cv::Mat1b labels(24, 32, uint8_t{0});
  labels(cv::Rect(4, 4, 8, 8)) = 1;
  std::array<Eigen::Vector3d, render::kJointCount> zero;
  zero.fill(Eigen::Vector3d::Zero());  // Eigen does not zero-initialise: {} would copy indeterminate values
  const OracleEstimator oracle(zero);
  const auto s = HandSegmentation::from_name("labels", "--segment").segment_and_estimate(oracle, depth, labels,
                                                                                        render::CameraIntrinsics{32, 24, 30, 30, 16, 12});
  EXPECT_EQ(cv::countNonZero(s.segmented), 64);
}

}  // namespace
}  // namespace handforge::estimator
