#pragma once
// The evaluation report of `handforge eval --report OUT`: a folder a person opens.
//   OUT/report.md              summary table, per-joint errors, fraction within, pictures
//   OUT/report.html            the same, self-contained except the example PNGs (SVG plots inline)
//   OUT/metrics.json           estimator/eval/evaluation_json.h, plus the report's facts
//   OUT/fraction_within.{png,svg}       eq. 4.5: fraction of frames with D_max (and D_avg) <= D, 0..80 mm
//   OUT/joint_errors.{png,svg}          mean error per joint (bars) with the overall mean
//   OUT/cumulative_average.{png,svg}    eq. 4.4: CMA of D_avg and D_max against the frame number
//   OUT/example_<k>.png                 example frames: depth, estimate, ground truth in white
// Plots go through generator/report/plot.h. Every file is written atomically.
#include <string>
#include <utility>
#include <vector>

#include "estimator/eval/example_frame.h"
#include "estimator/eval/pixel_accuracy.h"
#include "estimator/eval/pose_error_accumulator.h"
#include "render/camera/camera.h"

namespace handforge::estimator {

struct EvaluationReport {
  std::string title;                                         // e.g. "holistic on out/test"
  std::vector<std::pair<std::string, std::string>> facts;    // (what, value) rows: model, data, depth, ...
  const PoseErrorAccumulator* errors = nullptr;              // required
  const PixelAccuracy* segmentation_accuracy = nullptr;      // hand / non-hand, optional
  const PixelAccuracy* part_accuracy = nullptr;              // hand parts, optional
  std::vector<std::string> part_names;                       // names of part_accuracy's classes
  const std::vector<ExampleFrame>* examples = nullptr;       // optional
  render::CameraIntrinsics camera;                           // of the examples
};

struct ReportFiles {
  std::string markdown, html, json;
  std::vector<std::string> pictures;
};

// A few lines for people: mean / max errors and the fraction of frames within 20, 40, 60, 80 mm.
std::string brief_pose_errors(const PoseErrorAccumulator& errors);

// Creates out_dir if needed. Throws Error naming the file that cannot be written.
ReportFiles write_evaluation_report(const EvaluationReport& report, const std::string& out_dir);

}  // namespace handforge::estimator
