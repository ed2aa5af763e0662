#include "annotator/track/subject_shape.h"

#include <algorithm>

#include "annotator/track/annotation_record.h"
#include "core/error.h"
#include "render/hand/pose_io.h"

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

render::HandShape read_subject_shape(const std::string& path) {
  if (!path.ends_with(".jsonl")) return render::read_shape_json(path);
  const std::vector<AnnotationRecord> records = read_annotations(path);
  if (records.empty()) throw Error(path + ": holds no annotated frame, expected annotate fit's annotations");
  for (size_t i = 1; i < records.size(); ++i)
    if (!(records[i].shape == records[0].shape))
      throw Error(path + ": frame " + records[i].frame + "'s shape differs from frame " + records[0].frame +
                  "'s: expected the frames of one subject (or give one shape JSON)");
  return records[0].shape;
}

}  // namespace handforge::annotator
