#pragma once
// The evaluation numbers as JSON, the same for `handforge eval --json`, the report's metrics.json
// and the public-format scorer. Keys (all errors in mm):
//   frames, scored, failures        frames seen; with an estimate; without one
//   mean_error_mm                   D_avg (eq. 4.2) averaged over the scored frames
//   max_error_mm                    D_max (eq. 4.3) averaged over the scored frames
//   worst_max_error_mm, worst_frame the largest D_max of any frame and its 0-based position
//   fraction_within                 {"0": f, "1": f, ..., "80": f}: threshold in mm -> fraction of
//                                   all frames whose D_max <= it (eq. 4.5; failures never count)
//   fraction_within_mean_error      the same for D_avg
//   joints                          [{name, mean_error_mm, max_error_mm}] in joint-set order
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimator/eval/pixel_accuracy.h"
#include "estimator/eval/pose_error_accumulator.h"

namespace handforge::estimator {

nlohmann::ordered_json pose_errors_json(const PoseErrorAccumulator& errors);

// {mean_class_accuracy (eq. 4.1), overall_accuracy, classes: [{name, pixels, accuracy}]};
// class_names[i] names label i (classes without truth pixels have accuracy null).
nlohmann::ordered_json pixel_accuracy_json(const PixelAccuracy& accuracy, const std::vector<std::string>& class_names);

}  // namespace handforge::estimator
