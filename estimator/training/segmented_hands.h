#pragma once
// The first step every pose forest's training shares (thesis §6.3: the inputs are segmented
// hands): each frame's depth cut to its hand-part pixels (labels 1..16) and the centroid of that
// point cloud, decoded in parallel. Frames without hand pixels are skipped.
#include <cstddef>
#include <functional>

#include <opencv2/core.hpp>

#include "estimator/hand_centroid.h"
#include "estimator/training/training_frames.h"

namespace handforge::estimator {

// fn(position, frame, hand, centroid) for every frame with hand pixels, on `threads` workers
// (0 = all cores), concurrently: fn writes its own per-frame slot.
void for_each_segmented_hand(
    const TrainingFrames& frames, int threads,
    const std::function<void(size_t, const LoadedFrame&, const cv::Mat1f& hand, const HandCentroid&)>& fn);

}  // namespace handforge::estimator
