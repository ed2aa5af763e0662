#pragma once
// `handforge dataset stats DIR`: what a dataset covers, computed in one streaming pass over
// frames.jsonl (DatasetReader; memory does not grow with the frame count):
//   - counts: frames, right / left, forearm, background, ground truth present (imported real
//     captures have depth only: frames without joints, labels, pose, shape or view are counted and
//     skipped by the sections that need them);
//   - viewpoints: the histogram over the 135 classes of thesis §5.4.1 (generator/sampling/viewpoint.h),
//     distributions of roll, pitch, yaw and in-plane angle (§4.1.2);
//   - articulation: per joint angle min / max / mean / std and a histogram over its anatomical limits
//     (render/hand/joint_limits.h), plus counts outside the limits;
//   - shape parameters (thesis §1.2, §5.6.1 ranges), palm depth, per-joint visibility rate;
//   - images of a bounded, evenly spaced subset of frames (DatasetStatsOptions::image_frames, all
//     frames with 0): depth range and pixel depth histogram of the clean depth, the noisy depth's
//     range and its fraction of missing pixels (where the clean depth has a value, and on the hand),
//     hand pixels per frame.
// Only the native layout is read (tar shards: extract them or regenerate with --format native).
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/summary_stats.h"
#include "generator/sampling/viewpoint.h"
#include "render/hand/pose.h"
#include "render/hand/skeleton.h"

namespace handforge::generator {

struct DatasetStatsOptions {
  // Frames whose images (clean depth, noisy depth, labels) are decoded, spread evenly over the
  // dataset (frame positions floor(j n / m)); 0 = every frame. Reading images costs ~1-3 ms per
  // frame, the records alone ~20 us, so the default keeps a 1M-frame dataset at about the cost of
  // reading its frames.jsonl. Default 1000.
  uint64_t image_frames = 1000;
  bool progress = true;  // progress bar / lines on stderr
  // Throws Error naming the field (nothing to check beyond the type today; kept for the convention).
  void validate() const;
};

// A distribution of one quantity: summary and histogram.
struct Distribution {
  RunningStats stats;
  Histogram histogram;
};

// One joint angle of the pose against its anatomical limits (degrees).
struct AngleCoverage {
  double limit_min_deg = 0.0, limit_max_deg = 0.0;
  RunningStats deg;
  Histogram histogram;  // 20 bins over [limit_min, limit_max]; below / above = outside the limits
  // Fraction of the limit range between the observed min and max (0 when no value).
  double range_coverage() const;
};

inline constexpr int kAngleHistogramBins = 20;

struct DatasetStats {
  std::string dir;
  std::string source;          // "synthetic" or "imported:<format>"
  std::string camera;          // preset name
  int width = 0, height = 0;   // px
  std::string noise;           // noise kind of the noisy depth
  uint64_t frames = 0;
  uint64_t right = 0, left = 0, without_shape = 0;
  uint64_t with_forearm = 0, with_background = 0;
  uint64_t with_joints = 0, with_visibility = 0, with_labels = 0, with_pose = 0, with_view = 0;
  uint64_t in_sequences = 0;   // frames that belong to a sequence

  // Viewpoints (frames with a view).
  std::optional<ViewOptions> view_grid;  // the generator's grid ranges (synthetic datasets)
  std::array<uint64_t, kViewClassCount> view_classes{};
  uint64_t outside_grid = 0;             // view class -1
  Distribution roll_deg, pitch_deg, yaw_deg, inplane_deg;  // 10 deg bins over the full ranges

  // Articulation (frames with a pose), index = render::Angle.
  std::array<AngleCoverage, render::kAngleCount> angles;

  // Shape (frames with a shape), mm.
  RunningStats hand_length_mm, hand_width_mm, palm_width_delta_mm, palm_height_delta_mm;
  std::array<RunningStats, render::kFingerCount> finger_length_delta_mm;

  // Placement (frames with a palm record): palm centre depth, m; 20 mm bins over [0, 2) m.
  Distribution palm_depth_m;
  // Visibility (frames with joint visibility): frames in which joint j is visible.
  std::array<uint64_t, render::kJointCount> joint_visible{};

  // Images of the sampled frames.
  uint64_t image_frames = 0;       // frames whose images were read
  uint64_t image_stride_hint = 1;  // about every k-th frame (1 = all)
  RunningStats clean_depth_m;      // over valid pixels of the clean depth: min / max / mean
  Histogram clean_depth_histogram; // valid clean-depth pixels, 20 mm bins over [0, 2) m
  Histogram hand_depth_histogram;  // clean depth of hand pixels (labels 1..16), same bins
  RunningStats noisy_depth_m;      // valid pixels of the noisy depth
  uint64_t noisy_frames = 0;       // sampled frames that have a noisy depth
  uint64_t clean_valid_pixels = 0, noisy_missing_of_valid = 0;  // clean > 0, and noisy = 0 there
  uint64_t hand_pixels = 0, noisy_missing_on_hand = 0;          // labels 1..16, and noisy = 0 there
  uint64_t label_frames = 0;       // sampled frames with a label image
  RunningStats hand_pixels_per_frame;

  double seconds = 0.0;            // wall time of the pass

  double noisy_missing_fraction() const;          // of clean-valid pixels; 0 without noisy depth
  double noisy_missing_hand_fraction() const;     // of hand pixels
};

// Throws Error naming the file (and line) when DIR is not a readable native dataset.
DatasetStats compute_dataset_stats(const std::string& dir, const DatasetStatsOptions& options = {});

// Every number above except the wall time (deterministic: the same dataset gives the same text):
// what `--json` prints.
nlohmann::json dataset_stats_to_json(const DatasetStats& stats);
// A readable summary table for a terminal (fixed-width columns).
std::string format_dataset_stats(const DatasetStats& stats);

}  // namespace handforge::generator
