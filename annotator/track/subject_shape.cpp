#include "annotator/track/subject_shape.h"

#include <algorithm>

namespace handforge::annotator {

IkTarget shape_target_of_clicks(const FrameClicks& clicks, const cv::Mat1f& depth,
                                const render::CameraIntrinsics& camera, const ClickObservationOptions& click_options,
                                const generator::PoseDatabase* db, NnFitOptions nn, render::Side side,
                                const std::string& where) {
  const ClickObservations obs = observe_clicks(clicks, depth, camera, click_options);
  ClickObservations clean = obs;
  if (db && obs.count(JointClick::kVisible) >= 3) {
    nn.side = side;
    clean = nn_fit(*db, obs, camera, nn, where).clicks;
  }
  IkTarget target;
  for (int j = 0; j < render::kJointCount; ++j)
    if (clean.joints[j].kind == JointClick::kVisible) target.joints[j] = clean.joints[j].xyz;
  return target;
}

int target_joint_count(const IkTarget& target) {
  return static_cast<int>(std::count_if(target.joints.begin(), target.joints.end(), [](const auto& j) { return j.has_value(); }));
}

}  // namespace handforge::annotator
