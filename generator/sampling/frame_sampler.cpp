#include "generator/sampling/frame_sampler.h"

#include <algorithm>

#include "generator/sampling/hand_keepout.h"
#include "render/hand/kinematics.h"

namespace handforge::generator {

using namespace handforge::render;
using Eigen::Vector3d;

namespace {

std::optional<ForearmParams> forearm_of(const FrameSpec& f) {
  return f.forearm ? std::optional<ForearmParams>(f.forearm_params) : std::nullopt;
}

}  // namespace

FrameSampler::FrameSampler(const SamplingConfig& config, const CameraIntrinsics& camera)
    : config_(config), camera_(camera) {
  config_.validate();
  camera_.validate();
  pose_sampler_ = make_pose_sampler(config_.pose);
  if (config_.sequence.enabled)
    sequence_sampler_ = std::make_unique<SequenceSampler>(
        config_.sequence, config_.view, config_.placement, config_.shape, config_.pose,
        *pose_sampler_, camera_);
}

FrameSampler::~FrameSampler() = default;

FrameSpec FrameSampler::frame(uint64_t run_seed, uint64_t index) const {
  return sequence_sampler_ ? sequence_frame(run_seed, index) : independent_frame(run_seed, index);
}

FrameSpec FrameSampler::independent_frame(uint64_t seed, uint64_t i) const {
  FrameSpec f;
  f.shape = sample_shape(config_.shape, seed, i);
  const RestSkeleton skeleton = make_rest_skeleton(f.shape);
  f.pose = sample_pose(*pose_sampler_, config_.pose, skeleton, seed, i);
  const Viewpoint view = sample_viewpoint(config_.view, seed, i);
  f.pose.rotation = view.rotation;
  const Placement place = place_hand(config_.placement, camera_, skeleton, f.pose, seed, i);
  f.pose.translation = place.translation;
  f.view_class = view.view_class;
  f.roll_deg = view.roll_deg;
  f.pitch_deg = view.pitch_deg;
  f.yaw_deg = view.yaw_deg;
  f.inplane_deg = view.inplane_deg;
  f.palm_u = place.u;
  f.palm_v = place.v;
  f.palm_depth_m = place.depth_m;

  Rng rng(stream_seed(seed, i, kStreamScene));
  const SceneParts parts = draw_scene_parts(config_.forearm, config_.background, rng);
  f.forearm = parts.forearm;
  f.forearm_params = parts.forearm_params;
  if (parts.background_gap_m) {
    // Behind the farthest point of the hand and of the forearm's far end.
    const PosedSkeleton posed = forward_kinematics(skeleton, f.pose);
    double far = 0.0;
    for (const Sphere& s : hand_spheres(skeleton, posed)) far = std::max(far, s.centre.z() + s.radius);
    if (f.forearm) {
      const Vector3d end = posed.joints[kWrist] + f.pose.rotation * (forearm_direction(
                                                       f.forearm_params, f.shape.side) *
                                                   f.forearm_params.length_m);
      far = std::max(far, end.z() + kForearmBoundRadiusM);
    }
    f.background_depth_m = far + *parts.background_gap_m;
  }
  if (config_.clutter.probability > 0.0) {
    // Its own stream, drawn after the background plane it must stay in front of.
    const PosedSkeleton posed = forward_kinematics(skeleton, f.pose);
    const ClutterScene scene{hand_keepout(skeleton, posed, f.pose, f.shape.side, forearm_of(f)),
                             palm_centre(posed), f.background_depth_m};
    Rng clutter_rng(stream_seed(seed, i, kStreamClutter));
    f.clutter = draw_clutter(config_.clutter, camera_, scene, clutter_rng);
  }
  f.noise_seed = frame_seed(seed, i, kStreamNoise);
  return f;
}

FrameSpec FrameSampler::sequence_frame(uint64_t seed, uint64_t i) const {
  const SequenceFrame s = sequence_sampler_->frame(seed, i);
  FrameSpec f;
  f.pose = s.pose;
  f.shape = s.shape;
  f.view_class = s.view.view_class;
  f.roll_deg = s.view.roll_deg;
  f.pitch_deg = s.view.pitch_deg;
  f.yaw_deg = s.view.yaw_deg;
  f.inplane_deg = s.view.inplane_deg;
  const RestSkeleton skeleton = make_rest_skeleton(s.shape);
  const Vector3d pc = s.pose.translation +
                      s.pose.rotation * palm_centre(forward_kinematics(skeleton, HandPose{}));
  const Eigen::Vector2d uv = camera_.project(pc);
  f.palm_u = uv.x();
  f.palm_v = uv.y();
  f.palm_depth_m = pc.z();
  f.sequence_id = s.sequence_id;
  f.frame_in_sequence = s.frame_in_sequence;

  // One forearm and background per sequence; the plane lies behind everything the sequence can
  // reach (the far end of the position box plus the hand's radius and the forearm).
  Rng rng(stream_seed(seed, static_cast<uint64_t>(s.sequence_id), kStreamSequenceScene));
  const SceneParts parts = draw_scene_parts(config_.forearm, config_.background, rng);
  f.forearm = parts.forearm;
  f.forearm_params = parts.forearm_params;
  if (parts.background_gap_m) {
    const PositionBox box = sequence_position_box(config_.placement, camera_, skeleton);
    const double reach = box.hand_radius_m +
                         (f.forearm ? f.forearm_params.length_m + kForearmBoundRadiusM : 0.0);
    f.background_depth_m = box.hi.z() + reach + *parts.background_gap_m;
  }
  if (config_.clutter.probability > 0.0) {
    // Static for the whole sequence: clear of everywhere its hand can reach.
    const PositionBox box = sequence_position_box(config_.placement, camera_, skeleton);
    const ClutterScene scene{{sequence_keepout(box, forearm_of(f))}, 0.5 * (box.lo + box.hi), f.background_depth_m};
    Rng clutter_rng(stream_seed(seed, static_cast<uint64_t>(s.sequence_id), kStreamSequenceClutter));
    f.clutter = draw_clutter(config_.clutter, camera_, scene, clutter_rng);
  }
  f.noise_seed = frame_seed(seed, i, kStreamNoise);
  return f;
}

}  // namespace handforge::generator
