#pragma once
// The live loop (docs/design.md §8 "Live"): a source thread reads frames at the source's pace and hands
// them to the estimator thread through a single-slot mailbox (estimator/live/frame_mailbox.h); the
// estimator thread segments, estimates and optionally writes an overlay per frame. When the
// estimator is slower than the source, frames are dropped (counted), never queued. Latency is
// measured per estimated frame from the moment the source delivered it to the moment its estimate
// was ready (waiting in the mailbox included); processing time is segmentation + estimation alone.
#include <atomic>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "estimator/estimator.h"
#include "estimator/eval/hand_segmenter.h"
#include "estimator/live/frame_source.h"

namespace handforge::estimator {

struct LiveOptions {
  // How frames are segmented before estimation: blob (default), none or custom (e.g. the
  // segmentation forest); live frames have no labels, so not kLabels.
  HandSegmentation segmentation = [] {
    HandSegmentation s;
    s.kind = SegmentationKind::kBlob;
    return s;
  }();
  std::string out_dir;          // "" = no overlays; else <out_dir>/<index>.png per estimated frame
                                // and <out_dir>/estimates.jsonl (one line per estimated frame)
  int overlay_scale = 2;        // magnification of the overlay pictures (1..8)
  uint64_t max_frames = 0;      // stop after this many source frames (0 = until the source ends)
  const std::atomic<bool>* cancel = nullptr;  // set (e.g. by Ctrl-C) to end the run early
  bool progress = false;        // a line per second on stderr: frames, fps, dropped
  // Tell a SequenceEstimator (HSO) the pose it chose for the last estimated frame (thesis §7.6.1's
  // temporal term; run --temporal). Other estimators are refused.
  bool temporal = false;
  void validate() const;        // throws Error naming the field
};

struct LiveSummary {
  std::string source;           // FrameSource::describe()
  std::string segmentation;     // what segmented the frames
  std::string estimator;        // Estimator::kind()
  uint64_t frames_read = 0;     // delivered by the source
  uint64_t frames_estimated = 0;
  uint64_t frames_dropped = 0;  // replaced in the mailbox before the estimator took them
  uint64_t frames_with_hand = 0;  // estimates with found = true
  double seconds = 0.0;         // first frame delivered to last estimate done
  double source_fps = 0.0;      // frames_read / seconds
  double estimated_fps = 0.0;   // frames_estimated / seconds
  struct Percentiles {
    double p50 = 0, p90 = 0, p99 = 0, mean = 0, max = 0;  // ms
  };
  Percentiles latency_ms;       // delivered -> estimate ready
  Percentiles processing_ms;    // segmentation + estimate
  std::string stop_reason;      // "end of source", "interrupted", "max frames"
  std::string warning;          // from the source, e.g. a truncated last frame

  nlohmann::ordered_json to_json() const;
  std::string brief_report() const;  // a few lines for people
};

// Runs until the source ends, max_frames were read, or *options.cancel is set. Errors of either
// thread (a bad frame, an unwritable --out) stop both and are rethrown here as Error.
LiveSummary run_live(FrameSource& source, const Estimator& estimator, const LiveOptions& options);

}  // namespace handforge::estimator
