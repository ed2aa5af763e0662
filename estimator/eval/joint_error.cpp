#include "estimator/eval/joint_error.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace handforge::estimator {

FrameError frame_error(const std::vector<Eigen::Vector3d>& predicted,
                       const std::vector<Eigen::Vector3d>& truth, double to_mm) {
  if (predicted.empty() || predicted.size() != truth.size())
    throw Error("frame error: " + std::to_string(predicted.size()) + " predicted joints for " +
                std::to_string(truth.size()) + " true joints, expected the same non-zero count");
  FrameError e;
  e.joint_mm.resize(truth.size());
  double sum = 0.0;
  for (size_t j = 0; j < truth.size(); ++j) {
    if (!predicted[j].allFinite() || !truth[j].allFinite())
      throw Error("frame error: joint " + std::to_string(j) + " has a non-finite coordinate");
    e.joint_mm[j] = (predicted[j] - truth[j]).norm() * to_mm;
    sum += e.joint_mm[j];
    e.max_mm = std::max(e.max_mm, e.joint_mm[j]);
  }
  e.mean_mm = sum / static_cast<double>(truth.size());
  return e;
}

}  // namespace handforge::estimator
