// Training at corpus scale (docs/reproduction/scaling.md): in-plane augmentation rotates image and
// joints together and is deterministic in (seed, frame, copy) at any thread count; the memory
// estimate grows with the frames and `train` refuses a run over --max-memory before reading it.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/memory.h"
#include "estimator/baselines/holistic_forest.h"
#include "estimator/baselines/patch_forest.h"
#include "estimator/forest/depth_image.h"
#include "estimator/forest/forest_trainer.h"
#include "estimator/forest/offset_modes_leaf.h"
#include "estimator/forest/quality_function.h"
#include "estimator/hsf/hierarchical_sampling_forest.h"
#include "estimator/training/inplane_rotation.h"
#include "estimator/training/memory_estimate.h"
#include "estimator/training/segmented_hands.h"
#include "tests/estimator/corpus_fixture.h"
#include "tests/estimator/forest_fixtures.h"
#include "tests/support/cli.h"

namespace handforge::estimator {
namespace {

using handforge::testing::run_cli;
using handforge::testing::TempDir;

// The split searches of `train` at its defaults: all cores, the forests' node reservoir.
const SearchCost kSearch{0, TreeOptions{}.node_reservoir};

TrainingFrames augmented(size_t frames, int copies, double deg, uint64_t seed) {
  TrainingFrameOptions o;
  o.max_frames = frames;
  o.augment = {deg, copies, seed};
  return TrainingFrames(testing::tiny_corpus(), o);
}

TEST(InplaneAugmentation, AnglesDependOnSeedFrameAndCopyOnly) {
  const InplaneAugmentation a{30, 2, 7};
  EXPECT_EQ(inplane_angle_deg(a, 5, 1), inplane_angle_deg(a, 5, 1));
  EXPECT_NE(inplane_angle_deg(a, 5, 1), inplane_angle_deg(a, 5, 2));
  EXPECT_NE(inplane_angle_deg(a, 5, 1), inplane_angle_deg(a, 6, 1));
  EXPECT_NE(inplane_angle_deg(a, 5, 1), inplane_angle_deg({30, 2, 8}, 5, 1));
  for (uint64_t i = 0; i < 200; ++i) EXPECT_LE(std::abs(inplane_angle_deg(a, i, 1)), 30.0);
}

// A copy's joints are the recorded joints turned by its angle about the optical axis, and its
// image turned the same way: the hand's centroid (from the rotated pixels) is the rotated centroid.
TEST(InplaneAugmentation, CopyJointsAreTheRotatedJointsAndMatchTheRotatedImage) {
  const TrainingFrames frames = augmented(6, 2, 40, 3);
  ASSERT_EQ(frames.size(), 18u);
  int checked = 0;
  for (size_t r = 0; r < 6; ++r) {
    const LoadedFrame original = frames.load(3 * r);
    cv::Mat1f hand;
    const auto c0 = segmented_hand(original, frames.camera(), hand);
    ASSERT_EQ(original.copy, 0u);
    EXPECT_EQ(original.joints, original.record->joints->xyz_m);
    for (uint64_t copy = 1; copy <= 2; ++copy) {
      const LoadedFrame f = frames.load(3 * r + copy);
      ASSERT_EQ(f.copy, copy);
      ASSERT_EQ(f.record, original.record);
      const double a = inplane_angle_deg(frames.augmentation(), f.record->index, copy) * std::numbers::pi / 180;
      const Eigen::Matrix3d rz = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      for (int k = 0; k < render::kJointCount; ++k)
        EXPECT_LT((f.joints[k] - rz * original.joints[k]).norm(), 1e-12) << "joint " << k;
      const auto c = segmented_hand(f, frames.camera(), hand);
      if (!c0 || !c) continue;
      // Nearest-neighbour resampling moves pixels by under a pixel (~1.5 mm at 0.4 m).
      EXPECT_LT((c->xyz_m - rz * c0->xyz_m).norm(), 0.004) << "frame " << r << " copy " << copy << " angle " << a;
      ++checked;
    }
  }
  EXPECT_GE(checked, 8);
}

TEST(InplaneAugmentation, SameModelBytesAtOneAndTwoThreads) {
  const TrainingFrames frames = augmented(40, 1, 45, 9);
  std::vector<uint8_t> holistic[2], patch[2];
  for (int t = 0; t < 2; ++t) {
    HolisticOptions h;
    h.forest.trees = 2;
    h.forest.tree.max_depth = 6;
    h.forest.tree.search.candidate_features = 30;
    h.forest.seed = 9;
    h.forest.threads = t + 1;
    holistic[t] = train_holistic(frames, h)->encode();
    PatchOptions p;
    p.forest.trees = 2;
    p.forest.tree.max_depth = 6;
    p.forest.tree.search.candidate_features = 20;
    p.pixels_per_frame = 20;
    p.forest.seed = 9;
    p.forest.threads = t + 1;
    patch[t] = train_patch(frames, p)->encode();
  }
  EXPECT_EQ(holistic[0], holistic[1]);
  EXPECT_EQ(patch[0], patch[1]);
  // The copies are trained on: without them the model differs.
  HolisticOptions h;
  h.forest.trees = 2;
  h.forest.tree.max_depth = 6;
  h.forest.tree.search.candidate_features = 30;
  h.forest.seed = 9;
  EXPECT_NE(train_holistic(augmented(40, 0, 0, 9), h)->encode(), holistic[0]);
}

// The crop keeps a row's span of pixels only: every probe, inside the hand, in a gap between its
// fingers or outside the frame, reads what the whole frame reads.
TEST(TrainingMemory, CropReadsWhatTheFrameReads) {
  const TrainingFrames frames = augmented(8, 0, 0, 0);
  for (size_t i = 0; i < frames.size(); ++i) {
    const LoadedFrame f = frames.load(i);
    cv::Mat1f hand;
    if (!segmented_hand(f, frames.camera(), hand)) continue;
    const DepthCrop crop = DepthCrop::from_depth(hand);
    const DepthMatView whole(hand);
    EXPECT_LT(crop.bytes(), static_cast<size_t>(cv::countNonZero(hand)) * 4) << "frame " << i;
    for (int v = -3; v < hand.rows + 3; ++v)
      for (int u = -3; u < hand.cols + 3; ++u) ASSERT_EQ(crop.at(u, v), whole.at(u, v)) << u << ", " << v;
  }
}

// Counts the split searches in flight: a node's objective lives from before its search to after
// it (tree_trainer.cpp), so the most objectives alive at once are the most searches.
class CountingQuality final : public QualityFunction {
 public:
  std::string name() const override { return "counting"; }
  std::unique_ptr<NodeObjective> objective(const TrainingSet& data, std::span<const uint32_t> samples,
                                           generator::Rng& rng) const override {
    return std::make_unique<Counted>(inner_.objective(data, samples, rng), *this);
  }
  int most() const { return most_; }

 private:
  class Counted final : public NodeObjective {
   public:
    Counted(std::unique_ptr<NodeObjective> inner, const CountingQuality& q) : inner_(std::move(inner)), q_(q) {
      const int now = ++q_.alive_;
      for (int m = q_.most_; now > m && !q_.most_.compare_exchange_weak(m, now);) {
      }
    }
    ~Counted() override { --q_.alive_; }
    int row_size() const override { return inner_->row_size(); }
    void row(const TrainingSet& d, uint32_t s, double* r) const override { inner_->row(d, s, r); }
    double gain(const double* p, const double* l, const double* r) const override { return inner_->gain(p, l, r); }

   private:
    std::unique_ptr<NodeObjective> inner_;
    const CountingQuality& q_;
  };
  CovarianceTrace inner_;
  mutable std::atomic<int> alive_{0}, most_{0};
};

// Each search holds a row per sample it evaluates (up to the node reservoir's), and the memory
// estimate counts one search per thread (memory_estimate.cpp): in no measured run did a thread
// waiting in a search's parallel loop start another node's or tree's search (docs/reproduction/
// scaling.md, section 2). This fails if a change lets searches nest.
TEST(TrainingMemory, AtMostOneSplitSearchPerThreadInFlight) {
  const TrainingSet data = testing::step_edges(3000, 11);
  ForestOptions o;
  o.trees = 8;
  o.threads = 2;
  o.tree.max_depth = 6;
  o.tree.min_samples_leaf = 5;
  o.tree.node_reservoir = 2000;  // rows in blocks of 1,024: both loops of a search split
  o.tree.search.candidate_features = 40;
  o.tree.search.candidate_thresholds = 5;
  const CountingQuality quality;
  train_forest(data, quality, OffsetModesLeaf(OffsetModesOptions{}), o);
  EXPECT_GE(quality.most(), 1);
  EXPECT_LE(quality.most(), o.threads);
}

// A grown forest is counted at its bytes (memory_estimate.cpp): its trees hold no spare capacity.
TEST(TrainingMemory, GrownTreesHoldNoSpareCapacity) {
  ForestOptions o;
  o.trees = 3;
  o.tree.max_depth = 8;
  o.tree.search.candidate_features = 20;
  OffsetModesOptions leaf;
  leaf.mean_shift.max_modes = 2;
  const Forest forest = train_forest(testing::step_edges(500, 3), CovarianceTrace(), OffsetModesLeaf(leaf), o);
  for (const Tree& t : forest.trees) {
    EXPECT_GT(t.nodes.size(), 7u);
    EXPECT_EQ(t.nodes.capacity(), t.nodes.size());
    EXPECT_EQ(t.payload_data.capacity(), t.payload_data.size());
    EXPECT_EQ(t.payload_offsets.capacity(), t.payload_offsets.size());
  }
}

TEST(TrainingMemory, EstimateGrowsWithFramesCopiesAndPixels) {
  const TrainingFootprint small = training_footprint(augmented(20, 0, 0, 0), holistic_frame_cost(16), kSearch);
  const TrainingFootprint large = training_footprint(augmented(160, 0, 0, 0), holistic_frame_cost(16), kSearch);
  EXPECT_GT(small.crop_bytes, 1000);  // a segmented 320x240 hand is tens of KB
  EXPECT_GT(large.bytes(), small.bytes());
  EXPECT_EQ(large.frames, 160u);
  EXPECT_EQ(training_footprint(augmented(20, 3, 30, 0), holistic_frame_cost(16), kSearch).frames, 80u);
  EXPECT_GT(large.bytes_per_frame(), training_footprint(augmented(160, 0, 0, 0), holistic_frame_cost(1), kSearch).bytes_per_frame());
  const TrainingFootprint patch = training_footprint(augmented(20, 0, 0, 0), patch_frame_cost(100, 3), kSearch);
  EXPECT_GT(training_footprint(augmented(20, 0, 0, 0), patch_frame_cost(200, 3), kSearch).bytes_per_frame(),
            patch.bytes_per_frame());
  EXPECT_EQ(patch.samples_within(patch.bytes() + 1000), 100u);
  EXPECT_GE(large.frames_within(large.bytes()), 159u);
  EXPECT_LE(large.frames_within(large.bytes()), 161u);
  EXPECT_EQ(large.frames_within(static_cast<uint64_t>(large.fixed_bytes / 2)), 0u);
  // A search per thread, each up to the reservoir's rows (63-D: 65 doubles), or without a
  // reservoir up to every sample's.
  const auto holistic = [&](SearchCost s) { return training_footprint(augmented(20, 0, 0, 0), holistic_frame_cost(1), s); };
  EXPECT_NEAR(holistic({4, 20000}).fixed_bytes - holistic({2, 20000}).fixed_bytes, 2 * 20000 * (65 * 8 + 8), 1);
  EXPECT_NEAR(holistic({2, 0}).sample_bytes - holistic({1, 0}).sample_bytes, 65 * 8 + 8, 1e-9);
  EXPECT_LT(holistic({2, 0}).fixed_bytes, holistic({2, 20000}).fixed_bytes);
}

TEST(TrainingMemory, TrainRefusesARunOverMaxMemoryBeforeReadingIt) {
  const std::string data = testing::tiny_corpus();
  TempDir tmp;
  // A limit with room for 100 of the 160 frames: refused, the message names that bound.
  const TrainingFootprint f = training_footprint(augmented(160, 0, 0, 0), holistic_frame_cost(1), kSearch);
  const uint64_t limit = static_cast<uint64_t>(f.fixed_bytes + 100.5 * f.bytes_per_frame());
  const auto r = run_cli("train --kind holistic --data " + data + " --frames 160 --trees 1 --max-memory " +
                         std::to_string(limit) + " --out " + (tmp / "h.model"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.error_is_one_line()) << r.err;
  EXPECT_NE(r.err.find("needs about " + memory_text(f.bytes())), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("more than --max-memory " + memory_text(limit)), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bound it with --frames 100"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "h.model"));
  // Patch: room for all frames at half the pixels; the message names both bounds.
  const TrainingFootprint p = training_footprint(augmented(200, 0, 0, 0), patch_frame_cost(100, 3), kSearch);
  const uint64_t patch_limit = static_cast<uint64_t>(p.fixed_bytes + 200 * (p.frame_bytes + 50.5 * p.sample_bytes));
  const auto patch = run_cli("train --kind patch --data " + data + " --max-memory " + std::to_string(patch_limit) +
                             " --out " + (tmp / "p.model"));
  EXPECT_EQ(patch.exit_code, 1);
  EXPECT_TRUE(patch.error_is_one_line()) << patch.err;
  EXPECT_NE(patch.err.find("bound it with --frames "), std::string::npos) << patch.err;
  EXPECT_NE(patch.err.find(" or --pixels 50"), std::string::npos) << patch.err;
  // HSF and the segmentation forest: their own per-frame structures, the same refusal.
  TrainingFrameOptions all;
  all.max_frames = 160;
  const TrainingFrames frames(data, all);
  const HsfOptions hsf;
  const TrainingFootprint h = training_footprint(frames, hsf_frame_cost(hsf), hsf_search_cost(hsf));
  EXPECT_GT(h.bytes_per_frame(), f.bytes_per_frame());  // every frame's pose and posed skeleton, kept three times
  const uint64_t hsf_limit = static_cast<uint64_t>(h.fixed_bytes + 100.5 * h.bytes_per_frame());
  const auto hr = run_cli("train --kind hsf --data " + data + " --frames 160 --max-memory " + std::to_string(hsf_limit) +
                          " --out " + (tmp / "hsf.model"));
  EXPECT_EQ(hr.exit_code, 1);
  EXPECT_TRUE(hr.error_is_one_line()) << hr.err;
  EXPECT_NE(hr.err.find("needs about " + memory_text(h.bytes())), std::string::npos) << hr.err;
  EXPECT_NE(hr.err.find("bound it with --frames 100"), std::string::npos) << hr.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "hsf.model"));
  // Rotation clusters train from the same frames: the same bound, not a silent accept.
  const auto rr = run_cli("train --kind hsf --rotation-clusters 2 --data " + data + " --frames 160 --max-memory " +
                          std::to_string(hsf_limit) + " --out " + (tmp / "rot.model"));
  EXPECT_EQ(rr.exit_code, 1);
  EXPECT_NE(rr.err.find("bound it with --frames 100"), std::string::npos) << rr.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "rot.model"));
  const TrainingFootprint sg = training_footprint(frames, segmentation_frame_cost(200, 3), kSearch);
  EXPECT_GT(sg.crop_bytes, 4 * h.crop_bytes);  // the whole frame's depth, not the hand's
  const uint64_t seg_limit = static_cast<uint64_t>(sg.fixed_bytes + 160 * (sg.frame_bytes + 100.5 * sg.sample_bytes));
  const auto sr = run_cli("train --kind segmentation --data " + data + " --frames 160 --max-memory " +
                          std::to_string(seg_limit) + " --out " + (tmp / "s.model"));
  EXPECT_EQ(sr.exit_code, 1);
  EXPECT_TRUE(sr.error_is_one_line()) << sr.err;
  EXPECT_NE(sr.err.find("bound it with --frames "), std::string::npos) << sr.err;
  EXPECT_NE(sr.err.find(" or --pixels 100"), std::string::npos) << sr.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "s.model"));
  const auto bad = run_cli("train --kind lrf --data " + data + " --max-memory 8X --out " + (tmp / "l.model"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--max-memory '8X'"), std::string::npos) << bad.err;
  const auto other = run_cli("train --kind mean-pose --data " + data + " --max-memory 1G --out " + (tmp / "m.model"));
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_TRUE(other.error_is_one_line()) << other.err;
  EXPECT_NE(other.err.find("--max-memory applies to --kind holistic, patch, lrf, hsf or segmentation, not mean-pose"), std::string::npos) << other.err;
  const auto ok = run_cli("train --kind holistic --data " + data + " --frames 40 --trees 1 --depth-max 4 --features 20 "
                          "--max-memory 1G --out " + (tmp / "h.model"));
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("peak memory "), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("(estimated "), std::string::npos) << ok.out;
}

TEST(InplaneAugmentation, BadOptionsAreOneLine) {
  const std::string data = testing::tiny_corpus();
  TempDir tmp;
  for (const std::string args : {"--kind holistic --augment-copies 2", "--kind lrf --augment-inplane 200 --augment-copies 1",
                                 "--kind hsf --augment-inplane 30 --augment-copies 1", "--kind patch --augment-inplane 30 --augment-copies -1"}) {
    const auto r = run_cli("train " + args + " --data " + data + " --frames 10 --out " + (tmp / "x.model"));
    EXPECT_EQ(r.exit_code, 1) << args;
    EXPECT_TRUE(r.error_is_one_line()) << args << ": " << r.err;
    EXPECT_NE(r.err.find("augment"), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(tmp / "x.model")) << args;
  }
}

}  // namespace
}  // namespace handforge::estimator
