#include "estimator/training/heldout_error.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <tbb/task_arena.h>

#include "estimator/training/label_segmentation.h"

namespace handforge::estimator {

HeldoutError heldout_error(const Estimator& estimator, const TrainingFrames& frames) {
  struct Slot {
    bool found = false, has_hand = false;
    std::array<double, render::kJointCount> err{};
    double seconds = 0;
  };
  std::vector<Slot> slots(frames.size());
  // One thread: the timing is a per-core figure and the loop order is the frame order.
  tbb::task_arena single(1);
  single.execute([&] {
    frames.for_each([&](size_t i, const LoadedFrame& f) {
      const cv::Mat1f hand = segment_by_labels(f.depth_m, f.labels);
      if (cv::countNonZero(hand) == 0) return;
      slots[i].has_hand = true;
      const auto start = std::chrono::steady_clock::now();
      const JointEstimate e = estimator.estimate(hand, frames.camera());
      slots[i].seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!e.found) return;
      slots[i].found = true;
      for (int k = 0; k < render::kJointCount; ++k) slots[i].err[k] = 1000.0 * (e.xyz_m[k] - f.joints_xyz()[k]).norm();
    });
  });
  HeldoutError out;
  double seconds = 0;
  size_t timed = 0;
  for (const Slot& s : slots) {
    if (!s.has_hand) continue;
    seconds += s.seconds;
    ++timed;
    if (!s.found) {
      ++out.not_found;
      continue;
    }
    ++out.frames;
    double sum = 0, mx = 0;
    for (int k = 0; k < render::kJointCount; ++k) {
      out.joint_mean_mm[k] += s.err[k];
      sum += s.err[k];
      mx = std::max(mx, s.err[k]);
    }
    out.mean_mm += sum / render::kJointCount;
    out.mean_max_mm += mx;
  }
  if (out.frames) {
    for (double& j : out.joint_mean_mm) j /= static_cast<double>(out.frames);
    out.mean_mm /= static_cast<double>(out.frames);
    out.mean_max_mm /= static_cast<double>(out.frames);
  }
  out.seconds_per_frame = timed ? seconds / static_cast<double>(timed) : 0.0;
  return out;
}

std::string brief(const HeldoutError& e) {
  char b[200];
  std::snprintf(b, sizeof b, "mean joint error %.1f mm, mean max joint error %.1f mm over %zu frames%s, %.2f ms/frame",
                e.mean_mm, e.mean_max_mm, e.frames,
                e.not_found ? (" (" + std::to_string(e.not_found) + " without a hand found)").c_str() : "",
                1000.0 * e.seconds_per_frame);
  return b;
}

}  // namespace handforge::estimator
