#pragma once
// Everything random about one frame (docs/design.md §6), as a pure function of (config, camera,
// run seed, frame index): the batch engine calls FrameSampler::frame(seed, i) per frame from any
// thread, in any order, on any shard, and always gets the same FrameSpec.
//
// Independent frames: shape, articulation (collision-free for that shape), viewpoint, placement
// (whole hand inside the image) and scene parts are drawn from separate streams of
// frame_seed(seed, i, stream) (random.h). Sequences (config.sequence.enabled): frame i is frame
// i % frames of sequence i / frames (sequence.h); shape, forearm, background and clutter are per
// sequence.
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "generator/sampling/sampling_config.h"
#include "render/camera/camera.h"
#include "render/hand/pose.h"
#include "render/hand/shape.h"

namespace handforge::generator {

struct FrameSpec {
  render::HandPose pose;            // articulation + global transform, camera frame (m)
  render::HandShape shape;          // incl. side
  int view_class = -1;              // 0..134 (thesis label = id + 1), -1 outside the grid
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;  // R = Rz(inplane + roll) Rx(pitch) Ry(yaw)
  double inplane_deg = 0.0;         // the in-plane augmentation part of the rotation
  double palm_u = 0.0, palm_v = 0.0;  // pixels, projection of the palm centre
  double palm_depth_m = 0.0;        // m, camera z of the palm centre
  bool forearm = false;
  ForearmParams forearm_params;     // scene_sampler.h; all 0 without a forearm
  std::optional<double> background_depth_m;  // m, camera z of a fronto-parallel background plane
  std::vector<ClutterObject> clutter;        // clutter_sampler.h; empty without clutter
  uint64_t noise_seed = 0;          // seed for the sensor noise model of this frame
  int64_t sequence_id = -1;         // -1 unless config.sequence.enabled
  int64_t frame_in_sequence = -1;

  bool operator==(const FrameSpec&) const = default;
};

class FrameSampler {
 public:
  // Validates the config and the camera; reads a pose list (pose.sampler = *.jsonl) here.
  FrameSampler(const SamplingConfig& config, const render::CameraIntrinsics& camera);
  ~FrameSampler();
  FrameSampler(const FrameSampler&) = delete;
  FrameSampler& operator=(const FrameSampler&) = delete;

  // The frame `index` of the run `run_seed`. Thread-safe (no mutable state).
  FrameSpec frame(uint64_t run_seed, uint64_t index) const;

  const SamplingConfig& config() const { return config_; }
  const render::CameraIntrinsics& camera() const { return camera_; }

 private:
  FrameSpec independent_frame(uint64_t run_seed, uint64_t index) const;
  FrameSpec sequence_frame(uint64_t run_seed, uint64_t index) const;

  SamplingConfig config_;
  render::CameraIntrinsics camera_;
  std::unique_ptr<PoseSampler> pose_sampler_;
  std::unique_ptr<SequenceSampler> sequence_sampler_;
};

}  // namespace handforge::generator
