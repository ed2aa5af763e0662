#pragma once
// Loads any pose-estimator model file written by `handforge train` and returns it behind the one
// Estimator interface (estimator/estimator.h), dispatching on the kind stored in the file:
//   "holistic"   holistic regression forest (thesis §6.3.1)
//   "patch"      patch-based classification + voting forest (thesis §6.3.2)
//   "mean-pose"  the mean-pose reference (training mean of joint offsets from the centroid)
//   "hsf-rotation" one hsf per global rotation cluster and a rotation classifier (thesis §7.7.2)
// A "segmentation" model is not a pose estimator: load it with load_segmenter()
// (estimator/segmentation/segmentation_forest.h). Pose estimators expect a SEGMENTED hand (every
// pixel > 0 is hand, thesis §6.3): segment first with segment_by_labels() (ground truth,
// estimator/training/label_segmentation.h) or the segmentation forest.
//
// Throws Error with one line naming the file: missing, not a model, unknown version or kind,
// truncated, checksum mismatch, or inconsistent contents.
#include <memory>
#include <string>
#include <vector>

#include "estimator/estimator.h"

namespace handforge::estimator {

std::unique_ptr<Estimator> load_estimator(const std::string& path);

// The kinds load_estimator() accepts.
std::vector<std::string> estimator_kinds();

}  // namespace handforge::estimator
