#include "estimator/training/segmented_hands.h"

#include "estimator/training/label_segmentation.h"

namespace handforge::estimator {

std::optional<HandCentroid> segmented_hand(const LoadedFrame& frame, const render::CameraIntrinsics& camera,
                                           cv::Mat1f& hand) {
  hand = segment_by_labels(frame.depth_m, frame.labels);
  return hand_centroid(hand, camera);
}

void for_each_segmented_hand(
    const TrainingFrames& frames, int threads,
    const std::function<void(size_t, const LoadedFrame&, const cv::Mat1f& hand, const HandCentroid&)>& fn) {
  tbb::task_arena arena(threads > 0 ? threads : tbb::info::default_concurrency());
  arena.execute([&] {
    frames.for_each([&](size_t i, const LoadedFrame& f) {
      cv::Mat1f hand;
      if (const auto c = segmented_hand(f, frames.camera(), hand)) fn(i, f, hand, *c);
    });
  });
}

}  // namespace handforge::estimator
