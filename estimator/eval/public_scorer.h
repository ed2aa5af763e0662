#pragma once
// Scores a public-format prediction file against a ground-truth file of the same format
// (estimator/eval/public_format.h), line by line, the way the public evaluation scripts do
// (awesome-hand-pose-estimation evaluation/src/util.py get_errors + compute_error.py): both files
// converted uvd -> xyz mm with the dataset's intrinsics, per-joint Euclidean errors, then the §4.3
// set metrics. Streams both files: memory does not grow with the frame count.
#include <string>

#include "estimator/eval/pose_error_accumulator.h"
#include "estimator/eval/public_format.h"

namespace handforge::estimator {

struct PublicScoreOptions {
  std::string format = "icvl";    // icvl, nyu, msra
  int max_threshold_mm = 80;      // fraction-within curve at 0..max mm (the plots' usual range)
  void validate() const;          // throws Error naming the field
};

struct PublicScore {
  PublicFormat format;
  std::string truth_path, prediction_path;
  PoseErrorAccumulator errors;    // joint names of the format's joint set
  double seconds = 0.0;
};

// Throws Error naming file and line on: a different number of lines in the two files, a line
// with a wrong number of values, a value that is not a finite number, or leading file names that
// differ between the two files on the same line (the frames would not correspond).
PublicScore score_public_files(const std::string& truth_path, const std::string& prediction_path,
                               const PublicScoreOptions& options);

}  // namespace handforge::estimator
