#include "estimator/training/memory_estimate.h"

#include <algorithm>
#include <cmath>

#include "estimator/forest/depth_image.h"
#include "estimator/forest/training_set.h"
#include "estimator/training/segmented_hands.h"

namespace handforge::estimator {

namespace {

// What does not grow with the frames: code, libraries, TBB's and the allocator's arenas and the
// split searches' per-node sample rows, bounded by the node reservoir (fitted to the measured
// peaks: docs/reproduction/scaling.md).
constexpr double kFixedBytes = 300e6;
// The grown forest per tree and training frame at the default options: the model files' bytes
// per tree and frame at 80K frames (holistic, lrf) and per tree and sample at 5K (patch), whose
// leaves hold about as many frames at every size (docs/reproduction/scaling.md, section 4).
constexpr double kHolisticTreeBytes = 115;
constexpr double kLrfTreeBytes = 97;
constexpr double kPatchTreeSampleBytes = 15;
// One heap block's bookkeeping (glibc malloc: 16 bytes a block).
constexpr double kBlockBytes = 16;
// Per sample: the sample, its 3-D point, and per tree growing at once its index into the samples
// and std::stable_partition's buffer of the same size.
constexpr double kSampleBytes = sizeof(TrainingSample) + 3 * sizeof(float);
constexpr double kIndexBytes = 2 * sizeof(uint32_t);

}  // namespace

FrameCost holistic_frame_cost(int trees) {
  // 16 trees on a few threads: TBB's nested parallelism may start a few trees at once.
  return {1, kSampleBytes + 4 * kIndexBytes, 21, trees * kHolisticTreeBytes};
}

FrameCost patch_frame_cost(int pixels, int trees) {
  // The trees' leaves grow with the samples, so their share is a sample's (--pixels bounds it).
  return {static_cast<size_t>(pixels), kSampleBytes + sizeof(uint16_t) + trees * (kIndexBytes + kPatchTreeSampleBytes),
          21};
}

FrameCost lrf_frame_cost(int parts, int trees) {
  // Trees grow one at a time; a frame has a sample at every vertex of the binary LTM over the
  // centroid and the parts (2 (parts + 1) - 1 vertices), each listed once by the node it reaches.
  const size_t vertices = 2 * (static_cast<size_t>(parts) + 1) - 1;
  return {vertices, kSampleBytes + sizeof(uint32_t), vertices, trees * kLrfTreeBytes};
}

uint64_t TrainingFootprint::bytes() const {
  return static_cast<uint64_t>(std::llround(fixed_bytes + bytes_per_frame() * static_cast<double>(frames)));
}

size_t TrainingFootprint::frames_within(uint64_t budget) const {
  const double room = static_cast<double>(budget) - fixed_bytes;
  return room <= 0 ? 0 : static_cast<size_t>(room / bytes_per_frame());
}

size_t TrainingFootprint::samples_within(uint64_t budget) const {
  const double room = (static_cast<double>(budget) - fixed_bytes) / static_cast<double>(frames) - frame_bytes;
  return room <= 0 || sample_bytes <= 0 ? 0 : static_cast<size_t>(room / sample_bytes);
}

double mean_crop_bytes(const TrainingFrames& frames, size_t probes) {
  const size_t n = std::min(probes, frames.size());
  double sum = 0;
  for (size_t k = 0; k < n; ++k) {
    const LoadedFrame f = frames.load(k * frames.size() / n);
    cv::Mat1f hand;
    if (segmented_hand(f, frames.camera(), hand)) sum += static_cast<double>(DepthCrop::from_depth(hand).bytes());
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

TrainingFootprint training_footprint(const TrainingFrames& frames, const FrameCost& cost) {
  TrainingFootprint f;
  f.frames = frames.size();
  f.crop_bytes = mean_crop_bytes(frames);
  const double record = sizeof(generator::DatasetFrame) + 3 * (32 + kBlockBytes);  // three paths on the heap
  const double copies = 1.0 + frames.augmentation().copies;
  f.frame_bytes = f.crop_bytes + sizeof(DepthCrop) + 2 * kBlockBytes + 3 * sizeof(float) * cost.target_points +
                  record / copies + cost.forest_bytes;
  f.samples = cost.samples;
  f.sample_bytes = cost.sample_bytes;
  f.fixed_bytes = kFixedBytes;
  return f;
}

}  // namespace handforge::estimator
