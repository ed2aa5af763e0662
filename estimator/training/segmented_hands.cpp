#include "estimator/training/segmented_hands.h"

#include <tbb/info.h>
#include <tbb/task_arena.h>

#include "estimator/training/label_segmentation.h"

namespace handforge::estimator {

void for_each_segmented_hand(
    const TrainingFrames& frames, int threads,
    const std::function<void(size_t, const LoadedFrame&, const cv::Mat1f& hand, const HandCentroid&)>& fn) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::info::default_concurrency());
  arena.execute([&] {
    frames.for_each([&](size_t i, const LoadedFrame& f) {
      const cv::Mat1f hand = segment_by_labels(f.depth_m, f.labels);
      const auto c = hand_centroid(hand, frames.camera());
      if (c) fn(i, f, hand, *c);
    });
  });
}

}  // namespace handforge::estimator
