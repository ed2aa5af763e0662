#pragma once
// One frame of a sequence seen as a plain Estimator (estimator.h): a SequenceEstimator told the
// pose it chose for the previous frame, or, on a sequence's first frame or after a frame without
// a hand, the estimator on its own. `handforge eval --temporal` and `run --temporal` estimate
// through it (thesis §7.6.1, "temporal information can optionally be incorporated").
#include <optional>
#include <string>

#include "core/error.h"
#include "estimator/estimator.h"

namespace handforge::estimator {

class FollowingEstimator final : public Estimator {
 public:
  FollowingEstimator(const Estimator& base, const SequenceEstimator& sequence, const std::optional<render::HandPose>& previous)
      : base_(base), sequence_(sequence), previous_(previous) {}
  std::string kind() const override { return base_.kind(); }
  JointEstimate estimate(const cv::Mat1f& depth_m, const render::CameraIntrinsics& camera) const override {
    return previous_ ? sequence_.estimate_following(depth_m, camera, *previous_) : base_.estimate(depth_m, camera);
  }

 private:
  const Estimator& base_;
  const SequenceEstimator& sequence_;
  const std::optional<render::HandPose>& previous_;
};

// `estimator` as a SequenceEstimator; throws Error naming `option` when it cannot follow a sequence.
inline const SequenceEstimator& sequence_estimator(const Estimator& estimator, const std::string& option) {
  const auto* s = dynamic_cast<const SequenceEstimator*>(&estimator);
  if (!s) throw Error(option + " applies to hsf models (HSO's temporal term), not to a " + estimator.kind() + " model");
  return *s;
}

}  // namespace handforge::estimator
