#include "generator/batch/frame_renderer.h"

#include "core/stage_profile.h"

#include "generator/sampling/scene_sampler.h"
#include "render/noise/apply_noise.h"

namespace handforge::generator {

using namespace handforge::render;

FrameRenderer::FrameRenderer(const HandModel& right, const HandModel& left,
                             const CameraIntrinsics& camera, const NoiseModel& noise, bool amodal)
    : right_(right), left_(left), camera_(camera), noise_(noise) {
  options_.render.threads = 1;  // parallelism is over frames
  options_.render.amodal = amodal;
  const NoiseInputs needs = noise_.needs();
  options_.render.normals = needs.normals;
  options_.noise_queries = needs.occluder_extents;
}

void FrameRenderer::render(const FrameSpec& spec, uint64_t index, FrameImages& images, DatasetFrame& frame) {
  HandRenderer& renderer = spec.shape.side == Side::kLeft ? left_ : right_;
  HandRenderOptions options = options_;
  options.background_depth_m = spec.background_depth_m;
  if (spec.forearm) options.forearm = spec.forearm_params;
  options.clutter = spec.clutter;
  const std::optional<HandShape> shape =
      renderer.model().shape ? std::optional<HandShape>(spec.shape) : std::nullopt;
  HandRenderResult r = renderer.render(spec.pose, shape, camera_, options);

  images.depth = r.image.depth;
  images.labels = r.image.labels;
  images.mask = r.image.mask;
  images.amodal = r.image.amodal;
  {
    const StageScope stage(Stage::kNoise);
    images.noisy_depth = noise_.kind == NoiseKind::kNone
                             ? cv::Mat1f()
                             : apply_noise(noise_, camera_, r.image.depth, r.image.labels, r.image.normals,
                                           &renderer.scene(), spec.noise_seed, index);
  }

  frame.id = frame_id(index);
  frame.index = index;
  frame.joints = FrameJoints{r.joints, r.uvd, r.visible};
  frame.pose = spec.pose;
  frame.shape = spec.shape;
  frame.view = FrameView{spec.view_class, spec.roll_deg, spec.pitch_deg, spec.yaw_deg, spec.inplane_deg};
  frame.palm = FramePalm{spec.palm_u, spec.palm_v, spec.palm_depth_m};
  frame.forearm.reset();
  if (spec.forearm)
    frame.forearm = FrameForearm{spec.forearm_params.length_m, spec.forearm_params.flexion_deg,
                                 spec.forearm_params.deviation_deg};
  frame.background_depth_m = spec.background_depth_m;
  frame.noise = std::string(noise_kind_name(noise_.kind));
  frame.noise_seed = spec.noise_seed;
  frame.sequence = spec.sequence_id;
  frame.frame_in_sequence = spec.frame_in_sequence;
}

}  // namespace handforge::generator
