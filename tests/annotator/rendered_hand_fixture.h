#pragma once
// A hand rendered by HandRenderer for the annotator tests: the default model, a posture placed by a
// viewpoint and distance, optionally a forearm and a background plane.
#include <memory>
#include <optional>
#include <string>

#include "render/hand/default_model.h"
#include "render/hand/postures.h"
#include "render/raycast/hand_placement.h"
#include "render/raycast/hand_renderer.h"
#include "render/sensor/camera_presets.h"

namespace handforge::annotator::testing {

inline render::HandRenderer& right_hand_renderer() {
  static std::unique_ptr<render::HandRenderer> r =
      std::make_unique<render::HandRenderer>(render::load_model_or_default("", render::Side::kRight));
  return *r;
}

inline render::CameraIntrinsics icvl_camera() { return render::CameraIntrinsics{}; }

struct RenderedHand {
  render::HandPose pose;
  render::HandShape shape;
  render::HandRenderResult result;
};

inline RenderedHand render_hand(const std::string& posture, const Eigen::Vector3d& view_deg, double distance_m,
                                std::optional<render::ForearmParams> forearm = std::nullopt,
                                std::optional<double> background_m = std::nullopt,
                                const render::HandShape& shape = {}) {
  auto& renderer = right_hand_renderer();
  RenderedHand h;
  h.shape = shape;
  h.pose = render::place_hand(render::posture(posture), renderer.model().skeleton_for(shape), view_deg, distance_m);
  render::HandRenderOptions o;
  o.forearm = forearm;
  o.background_depth_m = background_m;
  h.result = renderer.render(h.pose, shape, icvl_camera(), o);
  return h;
}

}  // namespace handforge::annotator::testing
