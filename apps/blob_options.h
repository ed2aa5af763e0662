#pragma once
// --band and --hand-length, the blob segmentation's options, shared by the verbs that segment
// frames from depth (run, eval, bench estimate): estimator/eval/hand_segmenter.h.
#include <CLI/CLI.hpp>
#include <string>

#include "core/error.h"
#include "estimator/eval/hand_segmenter.h"

namespace handforge::apps {

struct BlobOptions {
  double band_mm = 150.0;         // depth band behind the near edge
  double hand_length_mm = 200.0;  // the wrist cut keeps this much from the hand end; 0 = no cut

  void add_to(CLI::App& cmd) {
    cmd.add_option("--band", band_mm, "Blob segmentation: depth band kept behind the nearest point (mm)")
        ->capture_default_str();
    cmd.add_option("--hand-length", hand_length_mm,
                   "Blob segmentation: the first wrist cut keeps this length (mm) from the hand's end along the "
                   "blob's principal axis, then the first estimate's wrist cuts again (the forearm removed); 0 = no cut")
        ->capture_default_str();
  }

  void apply_to(estimator::HandSegmentation& s) const {
    if (!(band_mm > 0.0)) throw Error("--band " + std::to_string(band_mm) + ": expected > 0 mm");
    if (!(hand_length_mm >= 0.0)) throw Error("--hand-length " + std::to_string(hand_length_mm) + ": expected >= 0 mm");
    s.blob.band_m = band_mm / 1000.0;
    s.blob.wrist_cut = hand_length_mm > 0.0 ? generator::WristCut::kAuto : generator::WristCut::kOff;
    if (hand_length_mm > 0.0) s.blob.hand_extent_m = hand_length_mm / 1000.0;
  }
};

}  // namespace handforge::apps
