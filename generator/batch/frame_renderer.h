#pragma once
// One worker's frame pipeline (docs/design.md §6: sample -> skin -> render -> noise): a FrameSpec to
// its clean depth, labels, mask, noisy depth, optional amodal part mask and the frames.jsonl record. Each worker thread owns
// one FrameRenderer (two HandRenderers: the right-hand model and its mirror for left hands), so no
// state is shared; every pixel is a function of the FrameSpec and the frame index only. The forearm,
// the background plane and the clutter are drawn by the HandRenderer (render/raycast/forearm.h,
// render/raycast/clutter.h).
#include <memory>

#include "generator/dataset/dataset_frame.h"
#include "generator/dataset/dataset_writer.h"
#include "generator/sampling/frame_sampler.h"
#include "render/hand/hand_mesh.h"
#include "render/noise/noise_model.h"
#include "render/raycast/hand_renderer.h"

namespace handforge::generator {

class FrameRenderer {
 public:
  FrameRenderer(const render::HandModel& right, const render::HandModel& left,
                const render::CameraIntrinsics& camera, const render::NoiseModel& noise, bool amodal = false);

  // Renders frame `index` described by `spec`; fills images (noisy_depth empty for noise none,
  // amodal empty unless the constructor was asked for it) and
  // every field of `frame` except `files`.
  void render(const FrameSpec& spec, uint64_t index, FrameImages& images, DatasetFrame& frame);

 private:
  render::HandRenderer right_, left_;
  render::CameraIntrinsics camera_;
  render::NoiseModel noise_;
  render::HandRenderOptions options_;
};

}  // namespace handforge::generator
