#pragma once
// Frames per second of an estimator alone (`handforge bench estimate`): the frames of a native
// dataset are decoded and segmented first (not timed), then estimated repeatedly until at least
// `min_seconds` have passed and every frame was estimated at least once. With threads > 1 each
// thread estimates whole frames (TBB), as a multi-camera or batch deployment would.
#include <cstdint>
#include <optional>
#include <string>

#include "estimator/estimator.h"
#include "estimator/eval/hand_segmenter.h"
#include "estimator/training/training_frames.h"

namespace handforge::estimator {

struct EstimateBenchmarkOptions {
  std::optional<DepthSource> depth;   // nullopt: noisy when the dataset has it
  HandSegmentation segmentation;      // default: ground-truth labels (the estimator's input as evaluated)
  uint64_t max_frames = 500;          // frames loaded into memory (first N of the dataset; 0 = all)
  int threads = 1;                    // the thesis' figures are one CPU core
  double min_seconds = 1.0;           // time at least this long
  void validate() const;
};

struct EstimateBenchmarkResult {
  std::string estimator, depth;
  uint64_t frames = 0;          // distinct frames in memory
  uint64_t estimates = 0;       // estimate() calls timed
  int threads = 1;
  int width = 0, height = 0;    // frame size, px
  double seconds = 0.0;
  double frames_per_second = 0.0;
  double ms_per_frame = 0.0;    // seconds * threads / estimates: the cost of one frame on one core
};

EstimateBenchmarkResult run_estimate_benchmark(const Estimator& estimator, const std::string& dir,
                                               const EstimateBenchmarkOptions& options);

}  // namespace handforge::estimator
