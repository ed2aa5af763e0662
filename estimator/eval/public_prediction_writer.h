#pragma once
// Writes joints in the public "u v d per line" format (estimator/eval/public_format.h) so that the
// public evaluation scripts, and `handforge eval --gt --pred`, can score them: the 21 canonical
// joints are mapped to the dataset's joint order (render/hand/joint_sets.h) and projected with the
// dataset's intrinsics. Three decimals, as in the published files. A frame without an estimate is
// written as all zeros (x = y = z = 0 after conversion: far from any hand, so it scores as a
// failure, as it should). Atomic: the file appears complete on finish(), or not at all.
#include <Eigen/Core>
#include <array>
#include <fstream>
#include <optional>
#include <string>

#include "estimator/eval/public_format.h"
#include "render/hand/skeleton.h"

namespace handforge::estimator {

class PublicPredictionWriter {
 public:
  // Opens path.tmp; throws Error naming the file when it cannot be created.
  PublicPredictionWriter(std::string path, const PublicFormat& format);
  ~PublicPredictionWriter();  // removes the temporary file when finish() was not called

  // xyz_m: the 21 canonical joints in the camera frame (m); nullopt = no estimate. name: an
  // optional leading file name (no whitespace).
  void write(const std::optional<std::array<Eigen::Vector3d, render::kJointCount>>& xyz_m,
             const std::string& name = "");
  void finish();  // flushes and renames into place; throws Error on a write failure
  uint64_t lines() const { return lines_; }

 private:
  std::string path_, tmp_;
  PublicFormat format_;
  std::ofstream out_;
  uint64_t lines_ = 0;
  bool finished_ = false;
};

}  // namespace handforge::estimator
