#include "annotator/click/centre_offset.h"

#include <algorithm>
#include <vector>

#include "render/camera/camera.h"
#include "render/hand/postures.h"
#include "render/raycast/hand_placement.h"
#include "render/raycast/hand_renderer.h"

namespace handforge::annotator {

std::array<double, render::kJointCount> measure_centre_offsets(const render::HandModel& model,
                                                               const ClickDepthOptions& depth) {
  render::HandRenderer renderer(model);
  const render::CameraIntrinsics camera;  // ICVL 320x240
  const std::optional<render::HandShape> shape = model.shape;
  const render::RestSkeleton skeleton = model.skeleton_for(shape);
  const Eigen::Vector3d views[] = {{0, 0, 0},   {0, 30, 0},  {0, -30, 0}, {0, 0, 30},    {0, 0, -30},
                                   {30, 0, 0},  {0, 0, 180}, {0, 30, 160}, {20, -20, 200}};
  std::array<std::vector<double>, render::kJointCount> samples;
  for (const auto& name : render::posture_names())
    for (const auto& view : views) {
      const render::HandPose pose = render::place_hand(render::posture(name), skeleton, view, 0.4);
      const render::HandRenderResult r = renderer.render(pose, shape, camera);
      for (int j = 0; j < render::kJointCount; ++j) {
        if (!r.visible[j] || !(r.joints[j].z() > 0.0)) continue;
        const auto z = click_depth(r.image.depth, r.uvd[j].x(), r.uvd[j].y(), depth);
        if (z) samples[j].push_back(r.joints[j].z() - *z);
      }
    }
  std::array<double, render::kJointCount> out{};
  for (int j = 0; j < render::kJointCount; ++j) {
    auto& s = samples[j];
    if (s.empty()) {
      out[j] = skeleton.radius[j];
      continue;
    }
    std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
    out[j] = std::clamp(s[s.size() / 2], 0.0, 0.05);
  }
  return out;
}

}  // namespace handforge::annotator
