#pragma once
// The memory a training run needs, estimated before any image is read, so that `handforge train`
// refuses a corpus that would not fit instead of being killed half way (docs/reproduction/
// scaling.md compares the estimates with the measured peaks). A pose trainer keeps, per frame it
// sees, the hand's depth crop (measured here on a few frames) plus its targets and samples (sizes
// of the structures in estimator/forest/training_set.h), and the process needs a fixed part.
#include <cstddef>
#include <cstdint>
#include <string>

#include "estimator/training/training_frames.h"

namespace handforge::estimator {

// What a pose trainer keeps per frame besides the crop.
struct FrameCost {
  size_t samples = 1;         // training samples per frame: holistic 1, patch its pixels, lrf ~ LTM vertices
  double sample_bytes = 0;    // per sample, with the tree trainer's working copies of it
  size_t target_points = 0;   // regression points stored per frame
  double forest_bytes = 0;    // the grown trees' share of a frame (their leaves grow with the data), besides its samples'
};

// Per-frame costs of the pose forests, growing `trees` trees (a --trees K/N task grows its subset):
// holistic (one sample at the centroid, 21 joints), patch (`pixels` samples with a label each, its
// trees grown at once), lrf (a sample per LTM vertex a frame passes through, `parts` parts).
FrameCost holistic_frame_cost(int trees);
FrameCost patch_frame_cost(int pixels, int trees);
FrameCost lrf_frame_cost(int parts, int trees);

struct TrainingFootprint {
  size_t frames = 0;            // frames the trainer sees (rotated copies included)
  double crop_bytes = 0;        // measured mean of a frame's hand crop
  double frame_bytes = 0;       // per frame besides its samples: crop, targets, its record's share, forest
  size_t samples = 0;           // samples per frame
  double sample_bytes = 0;      // per sample
  double fixed_bytes = 0;       // the process and the split searches
  double bytes_per_frame() const { return frame_bytes + static_cast<double>(samples) * sample_bytes; }
  uint64_t bytes() const;
  // The most frames that fit `budget` bytes (0 when not even the fixed part fits).
  size_t frames_within(uint64_t budget) const;
  // The most samples per frame with which all frames fit `budget` bytes (0 when none do).
  size_t samples_within(uint64_t budget) const;
};

// The mean bytes of a hand crop, measured on up to `probes` frames spread evenly over `frames`
// (decoded, segmented by their labels and cropped as the trainers do).
double mean_crop_bytes(const TrainingFrames& frames, size_t probes = 64);

TrainingFootprint training_footprint(const TrainingFrames& frames, const FrameCost& cost);

}  // namespace handforge::estimator
