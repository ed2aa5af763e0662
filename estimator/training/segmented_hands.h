#pragma once
// The first step every pose forest's training shares (thesis §6.3: the inputs are segmented
// hands): each frame's depth cut to its hand-part pixels (labels 1..16) and the centroid of that
// point cloud, decoded in parallel. Frames without hand pixels are skipped.
#include <algorithm>
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include "estimator/hand_centroid.h"
#include "estimator/training/training_frames.h"

namespace handforge::estimator {

// fn(position, frame, hand, centroid) for every frame with hand pixels, on `threads` workers
// (0 = all cores), concurrently: fn writes its own per-frame slot.
void for_each_segmented_hand(
    const TrainingFrames& frames, int threads,
    const std::function<void(size_t, const LoadedFrame&, const cv::Mat1f& hand, const HandCentroid&)>& fn);

// Frames decoded per block by stream_segmented_hands: small enough that a block's intermediate
// results are negligible beside what a trainer keeps, large enough to keep the workers busy.
inline constexpr size_t kStreamBlock = 1024;

// The hand pixels of `frame` (labels 1..16) and their centroid; empty without hand pixels.
std::optional<HandCentroid> segmented_hand(const LoadedFrame& frame, const render::CameraIntrinsics& camera,
                                           cv::Mat1f& hand);

// What a trainer keeps of each frame, streamed in frame order: keep(frame, hand, centroid) runs in
// parallel on `threads` workers (0 = all cores) for the frames of one block, then take(T&&) on the
// calling thread for that block's frames with hand pixels, in frame order. A trainer holds what it
// keeps, and never more than one block of frames or of keep's results.
template <class T, class Keep, class Take>
void stream_segmented_hands(const TrainingFrames& frames, int threads, Keep keep, Take take) {
  std::vector<std::optional<T>> block(std::min(kStreamBlock, frames.size()));
  tbb::task_arena arena(threads > 0 ? threads : tbb::info::default_concurrency());
  arena.execute([&] {
    frames.for_each_block(
        block.size(),
        [&](size_t i, const LoadedFrame& f) {
          cv::Mat1f hand;
          if (const auto c = segmented_hand(f, frames.camera(), hand)) block[i % block.size()] = keep(f, hand, *c);
        },
        [&](size_t begin, size_t end) {
          for (size_t i = begin; i < end; ++i) {
            std::optional<T>& slot = block[i - begin];
            if (slot) take(std::move(*slot));
            slot.reset();
          }
        });
  });
}

}  // namespace handforge::estimator
