#pragma once
// `handforge annotate report`: what an annotation run did, for the person who reviews it.
// Writes into FOLDER:
//   report.md        counts, energy and click-residual statistics, the flagged frames; with ground
//                    truth in the dataset (synthetic studies) the joint errors: mean over the 21
//                    joints, over the truly occluded joints, the fraction of frames within 15 mm,
//                    and how well the review flags catch the bad frames (recall: flagged among
//                    frames with error > 15 mm; precision: bad among flagged)
//   metrics.json     the same numbers, and per frame: id, source, energy terms, residuals, flags,
//                    errors (null without truth)
//   energy.png       energy per frame (flagged frames marked); click_residual.png; error.png (truth)
//   overlays/<id>.png  the fit over the frame for the `overlays` worst frames by energy (depth |
//                    transferred labels | fitted skeleton over depth: render/image/preview.h)
#include <cstdint>
#include <optional>
#include <string>

namespace handforge::annotator {

struct ReportOptions {
  int overlays = 12;             // fit pictures of the highest-energy frames, 0..1000
  double bad_error_mm = 15.0;    // a frame is bad when its mean joint error exceeds this (truth only)
  bool noisy = true;             // show the noisy depth where the frame has one (as annotate fit does)
  void validate() const;
};

struct ReportSummary {
  std::string out;          // the folder
  uint64_t frames = 0;      // annotated frames
  uint64_t flagged = 0;
  uint64_t with_truth = 0;  // frames whose dataset record has joints
  double mean_energy = 0.0;
  std::optional<double> mean_error_mm;           // over 21 joints and the frames with truth
  std::optional<double> mean_occluded_error_mm;  // over the truly occluded joints
  std::optional<double> fraction_within_bad;     // frames with mean error <= bad_error_mm
  std::optional<double> flag_recall;             // flagged / bad (nullopt when no frame is bad)
  std::optional<double> flag_precision;          // bad / flagged (nullopt when none is flagged)
  uint64_t bad = 0;                              // frames with error > bad_error_mm
  std::string brief_report() const;
};

ReportSummary write_annotation_report(const std::string& data_dir, const std::string& annotations,
                                      const std::string& out_dir, const ReportOptions& options = {});

}  // namespace handforge::annotator
