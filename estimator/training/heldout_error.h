#pragma once
// Held-out joint errors of a pose estimator on labelled frames — the small check `handforge train
// --validate` prints and the estimator tests assert on. Frames are segmented with their label maps
// (hand parts 1..16) before estimation, like the training frames. The full evaluation protocol of
// thesis §4.3 (per-class accuracy, CMA, fraction within thresholds, reports) is `handforge eval`.
#include <array>
#include <string>

#include "estimator/estimator.h"
#include "estimator/training/training_frames.h"

namespace handforge::estimator {

struct HeldoutError {
  size_t frames = 0;       // frames estimated (with hand pixels)
  size_t not_found = 0;    // frames where the estimator found no hand (excluded from the means)
  std::array<double, render::kJointCount> joint_mean_mm{};  // mean error per joint
  double mean_mm = 0;      // eq. 4.2 averaged over frames: mean over joints, then frames
  double mean_max_mm = 0;  // eq. 4.3 averaged over frames: max over joints, then mean over frames
  double seconds_per_frame = 0;  // estimation only (one thread)
};

// Estimates every frame on one thread, in order.
HeldoutError heldout_error(const Estimator& estimator, const TrainingFrames& frames);

// "mean 23.4 mm, max 45.1 mm (mean over 500 frames)".
std::string brief(const HeldoutError& e);

}  // namespace handforge::estimator
