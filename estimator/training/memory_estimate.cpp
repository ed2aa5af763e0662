#include "estimator/training/memory_estimate.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <tbb/info.h>

#include "estimator/forest/depth_image.h"
#include "estimator/forest/training_set.h"
#include "estimator/training/segmented_hands.h"

namespace handforge::estimator {

namespace {

// What does not grow with the frames besides the split searches: code, libraries, TBB's and the
// allocator's arenas (fitted to the measured peaks: docs/reproduction/scaling.md, section 2).
constexpr double kProcessBytes = 280e6;
// The grown forest per tree and training frame at the default options: the model files' bytes
// per tree and frame at 80K frames (holistic, lrf) and per tree and sample at 5K (patch), whose
// leaves hold about as many frames at every size (docs/reproduction/scaling.md, section 4).
constexpr double kHolisticTreeBytes = 115;
constexpr double kLrfTreeBytes = 97;
constexpr double kPatchTreeSampleBytes = 15;
// One heap block's bookkeeping (glibc malloc: 16 bytes a block).
constexpr double kBlockBytes = 16;
// Per sample: the sample and its 3-D point (and per tree growing at once kTreeIndexBytes).
constexpr double kSampleBytes = sizeof(TrainingSample) + 3 * sizeof(float);
// Rows of the node objectives (estimator/forest/quality_function.cpp: CovarianceTrace dims + 2,
// InformationGain classes + 1; estimator/lrf/lrf_objective.h: 8).
constexpr int kJointsRow = 3 * 21 + 2;
constexpr int kLrfRow = 8;
constexpr int kHandOrNotRow = 2 + 1;
// Per sample a search evaluates, besides its row: its index in the node's reservoir and its
// response to the feature being scored (split_search.cpp).
constexpr double kSearchSampleBytes = sizeof(uint32_t) + sizeof(float);

double search_bytes_per_sample(const FrameCost& cost) { return cost.search_row * sizeof(double) + kSearchSampleBytes; }

int searching_threads(const SearchCost& search) {
  return search.threads > 0 ? search.threads : tbb::info::default_concurrency();
}

}  // namespace

FrameCost holistic_frame_cost(int trees) {
  // 16 trees on a few threads: TBB's nested parallelism may start a few trees at once.
  FrameCost c{1, kSampleBytes + 4 * kTreeIndexBytes, 21, trees * kHolisticTreeBytes};
  c.search_row = kJointsRow;
  return c;
}

FrameCost patch_frame_cost(int pixels, int trees) {
  // The trees' leaves grow with the samples, so their share is a sample's (--pixels bounds it).
  // The search row is the offsets objective's, the larger of the two (--objective).
  FrameCost c{static_cast<size_t>(pixels), kSampleBytes + sizeof(uint16_t) + trees * (kTreeIndexBytes + kPatchTreeSampleBytes),
              21};
  c.search_row = kJointsRow;
  return c;
}

FrameCost lrf_frame_cost(int parts, int trees) {
  // Trees grow one at a time; a frame has a sample at every vertex of the binary LTM over the
  // centroid and the parts (2 (parts + 1) - 1 vertices), each listed once by the node it reaches.
  const size_t vertices = 2 * (static_cast<size_t>(parts) + 1) - 1;
  FrameCost c{vertices, kSampleBytes + sizeof(uint32_t), vertices, trees * kLrfTreeBytes};
  c.search_row = kLrfRow;
  return c;
}

FrameCost segmentation_frame_cost(int pixels, int trees) {
  // estimator/segmentation/segmentation_forest.cpp keeps every frame's depth crop, in a vector grown
  // by doubling, and the frame's emptied slot (a crop and two pixel lists; the pixels are freed as
  // their samples are taken); the samples and labels also grow by doubling (up to twice their
  // size), and all `trees` trees grow at once.
  FrameCost c;
  c.samples = static_cast<size_t>(pixels);
  c.sample_bytes = 2 * (sizeof(TrainingSample) + sizeof(uint16_t)) + trees * kTreeIndexBytes;
  c.held_bytes = 2 * sizeof(DepthCrop) + 2 * sizeof(std::vector<float>);
  c.whole_frame = true;
  c.search_row = kHandOrNotRow;
  return c;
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

double mean_crop_bytes(const TrainingFrames& frames, bool whole_frame, size_t probes) {
  const size_t n = std::min(probes, frames.size());
  double sum = 0;
  for (size_t k = 0; k < n; ++k) {
    const LoadedFrame f = frames.load(k * frames.size() / n);
    cv::Mat1f hand;
    if (whole_frame)
      sum += static_cast<double>(DepthCrop::from_depth(f.depth_m).bytes());
    else if (segmented_hand(f, frames.camera(), hand))
      sum += static_cast<double>(DepthCrop::from_depth(hand).bytes());
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

TrainingFootprint training_footprint(const TrainingFrames& frames, const FrameCost& cost, const SearchCost& search) {
  TrainingFootprint f;
  f.frames = frames.size();
  f.crop_bytes = mean_crop_bytes(frames, cost.whole_frame);
  const double record = sizeof(generator::DatasetFrame) + 3 * (32 + kBlockBytes);  // three paths on the heap
  const double copies = 1.0 + frames.augmentation().copies;
  f.frame_bytes = f.crop_bytes + sizeof(DepthCrop) + 2 * kBlockBytes + 3 * sizeof(float) * cost.target_points +
                  record / copies + cost.forest_bytes + cost.held_bytes;
  f.samples = cost.samples;
  f.sample_bytes = cost.sample_bytes;
  // The searches in flight: one per thread, each with up to the reservoir's samples (a fixed
  // part), or without a reservoir up to all of them (a part per sample).
  const double searches = searching_threads(search) * search_bytes_per_sample(cost);
  if (search.node_reservoir > 0)
    f.fixed_bytes = kProcessBytes + searches * search.node_reservoir;
  else
    f.fixed_bytes = kProcessBytes, f.sample_bytes += searches;
  return f;
}

}  // namespace handforge::estimator
