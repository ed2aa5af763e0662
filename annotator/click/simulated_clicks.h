#pragma once
// Clicks simulated from ground truth (`handforge annotate simulate-clicks`), so the accuracy study of
// docs/annotator.md is reproducible: a person clicking every joint of every K-th frame, left click on
// the visible joints and right click on the occluded ones (thesis §4.1.1: "the annotators need to
// visually decide whether the current joint is visible or self-occluded"), each click off the true
// pixel by Gaussian noise. Visibility is the frame's own (frames.jsonl "visible": nothing in front of
// the joint's surface); frames without it count every joint as visible.
#include <cstdint>
#include <string>
#include <vector>

#include "annotator/click/click_file.h"

namespace handforge::annotator {

struct SimulatedClickOptions {
  double noise_px = 2.0;   // standard deviation of each click coordinate, px, >= 0
  uint64_t every = 1;      // click frames whose position (frame_in_sequence within a sequence,
                           // else the global index) is a multiple of this, >= 1
  bool occluded = true;    // also click the occluded joints (right click); false: visible only
  uint64_t seed = 1;       // noise of frame i from frame_seed(seed, i)
  void validate() const;   // throws Error naming the option
};

struct SimulatedClickSummary {
  uint64_t frames = 0;       // frames clicked
  uint64_t visible = 0;      // visible clicks
  uint64_t occluded = 0;     // occluded clicks
  uint64_t without_truth = 0;  // frames skipped: no joints in the dataset
};

// Clicks for the native dataset in `dir` (frames with joints only). Clicks are clamped into the image.
std::vector<FrameClicks> simulate_clicks(const std::string& dir, const SimulatedClickOptions& options,
                                         SimulatedClickSummary* summary = nullptr);

}  // namespace handforge::annotator
