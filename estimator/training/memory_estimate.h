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

// What a trainer keeps per frame besides the crop.
struct FrameCost {
  size_t samples = 1;         // training samples per frame: holistic 1, patch its pixels, lrf ~ LTM vertices
  double sample_bytes = 0;    // per sample, with the tree trainer's working copies of it
  size_t target_points = 0;   // regression points stored per frame
  double forest_bytes = 0;    // the grown trees' share of a frame (their leaves grow with the data), besides its samples'
  double held_bytes = 0;      // anything else the trainer holds per frame (HSF's poses, segmentation's pixel lists)
  bool whole_frame = false;   // the trainer keeps the whole depth image's crop (segmentation), not the hand's
  int search_row = 0;         // doubles a split search keeps per sample it evaluates (the node objective's row)
};

// The split searches in flight: at most one per thread (split_search.cpp isolates each search's
// parallel loops), each holding its row and a response per sample it evaluates, at most the
// node reservoir's (docs/reproduction/scaling.md, section 2).
struct SearchCost {
  int threads = 0;         // threads growing the trees (0 = all cores)
  int node_reservoir = 0;  // samples a search evaluates at most (0 = all of a node's, every sample at the root)
};

// Per-frame costs of the pose forests, growing `trees` trees (a --trees K/N task grows its subset):
// holistic (one sample at the centroid, 21 joints), patch (`pixels` samples with a label each, its
// trees grown at once), lrf (a sample per LTM vertex a frame passes through, `parts` parts), and
// the hand segmentation forest (`pixels` labelled pixels of the whole frame). HSF's is beside its
// trainer (estimator/hsf/hierarchical_sampling_forest.h).
FrameCost holistic_frame_cost(int trees);
FrameCost patch_frame_cost(int pixels, int trees);
FrameCost lrf_frame_cost(int parts, int trees);
FrameCost segmentation_frame_cost(int pixels, int trees);

// Bytes of a sample's index into the samples and std::stable_partition's buffer, per tree growing
// at once (estimator/forest/tree_trainer.cpp).
inline constexpr double kTreeIndexBytes = 2 * sizeof(uint32_t);

struct TrainingFootprint {
  size_t frames = 0;            // frames the trainer sees (rotated copies included)
  double crop_bytes = 0;        // measured mean of a frame's hand crop
  double frame_bytes = 0;       // per frame besides its samples: crop, targets, its record's share, forest
  size_t samples = 0;           // samples per frame
  double sample_bytes = 0;      // per sample
  double fixed_bytes = 0;       // the process and the split searches in flight
  double bytes_per_frame() const { return frame_bytes + static_cast<double>(samples) * sample_bytes; }
  uint64_t bytes() const;
  // The most frames that fit `budget` bytes (0 when not even the fixed part fits).
  size_t frames_within(uint64_t budget) const;
  // The most samples per frame with which all frames fit `budget` bytes (0 when none do).
  size_t samples_within(uint64_t budget) const;
};

// The mean bytes of a hand crop (or with `whole_frame` of the whole depth image's), measured on up
// to `probes` frames spread evenly over `frames` (decoded, segmented by their labels and cropped as
// the trainers do).
double mean_crop_bytes(const TrainingFrames& frames, bool whole_frame = false, size_t probes = 64);

TrainingFootprint training_footprint(const TrainingFrames& frames, const FrameCost& cost, const SearchCost& search);

}  // namespace handforge::estimator
