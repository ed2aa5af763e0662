#pragma once
// Sequences (`generate --sequence`): smooth trajectories of articulation, viewpoint and position
// between random keyframes at a frame rate, the test material for tracking. Frame f of sequence s
// (run frame i = s * frames + f) is computed from (seed, i) alone: keyframes derive from
// (seed, s, keyframe index), so shards and resumed runs agree.
//
// Keyframes. Articulation keyframes come from the pose sampler (collision-free like single
// frames) every pose_keyframe_interval_s. View / position keyframes -- roll, pitch, yaw (uniform
// within the view ranges; in uniform view mode from a uniform rotation), in-plane angle, and the
// palm centre's camera-frame position -- come every keyframe_interval_s or later (below). One shape,
// forearm and background per sequence.
//
// Interpolation. Every scalar channel (20 angles, roll, pitch, yaw, in-plane, x, y, z) is a
// piecewise cubic Hermite curve through its keyframes with Catmull-Rom tangents limited as by
// Fritsch & Carlson (1980): zero at a local extremum, at most 3x either neighbouring secant. Hence
// each segment is monotone between its two keyframes (no overshoot: angles stay within joint limits
// and view ranges, the position stays in the box below) and its speed is at most 3x the secant's.
// Roll and yaw are unwrapped (shortest way round) in uniform view mode. In-between articulations
// interpolate collision-free keyframes joint by joint: they are within the joint limits but are not
// re-tested for self-intersection (a re-draw would break the smoothness).
//
// Speed caps (thesis §1.2: wrist up to 5 m/s and 300 deg/s, Erol et al. 2007). With R = Rz(inplane
// + roll) Rx(pitch) Ry(yaw), |omega| <= |roll'| + |inplane'| + |pitch'| + |yaw'|, and the wrist
// moves at most |palm centre'| + |omega| * |wrist - palm centre|. Each view segment lasts
//   T_k = max(keyframe_interval_s, 3 |dP| / v_palm, 3 (|droll| + |dpitch| + |dyaw| + |dinplane|) / w)
// with w = min(max_angular_speed, max_wrist_speed / (2 |wrist - palm centre|)) and v_palm =
// max_wrist_speed - w |wrist - palm centre|, so both caps hold everywhere. Articulation keyframes
// are spaced at least 3 x (widest joint range) / max_joint_speed apart.
//
// Inside the image. The palm centre stays in a camera-frame box [x0, x1] x [y0, y1] x [z0, z1]
// chosen so that a sphere of radius R (bounding the hand around its palm centre in any pose) is
// inside the image with the margin at every point of the box; z0 is raised above
// placement.distance_m.min when the image is too small for the hand there (error when the whole
// range is too near). The u / v fraction ranges are applied at depth z0.
#include <cstdint>

#include "generator/sampling/placement.h"
#include "generator/sampling/pose_sampler.h"
#include "generator/sampling/shape_sampler.h"
#include "generator/sampling/viewpoint.h"
#include "render/camera/camera.h"

namespace handforge::generator {

struct SequenceOptions {
  bool enabled = false;                  // frames form sequences instead of independent samples
  int frames = 300;                      // frames per sequence, >= 2
  double fps = 30.0;                     // frame rate, Hz
  double keyframe_interval_s = 1.0;      // s, shortest time between view / position keyframes
  double pose_keyframe_interval_s = 0.8; // s, time between articulation keyframes (see above)
  double max_wrist_speed_m_s = 5.0;      // m/s, cap on the wrist's speed, <= 5 (thesis §1.2)
  double max_angular_speed_deg_s = 300.0;  // deg/s, cap on the hand's rotation speed, <= 300
  double max_joint_speed_deg_s = 600.0;  // deg/s, cap on each joint angle's speed

  bool operator==(const SequenceOptions&) const = default;
  // Throws Error naming the field (sequence.<field>): frames in [2, 1000000], fps in (0, 1000],
  // intervals in [1 / fps, 60] s, speeds > 0 and at most the thesis extremes (joint <= 5000 deg/s).
  void validate() const;
  // The articulation keyframe spacing actually used (stretched to respect max_joint_speed).
  double effective_pose_interval_s() const;
};

struct SequenceFrame {
  render::HandPose pose;     // articulation and global transform (camera frame)
  render::HandShape shape;   // the sequence's shape
  Viewpoint view;            // angles of this frame; view_class from the grid ranges (-1 outside)
  int64_t sequence_id = 0;
  int64_t frame_in_sequence = 0;
};

// The camera-frame box of the palm centre of a sequence with this skeleton (see above), and the
// radius R bounding the hand around its palm centre.
struct PositionBox {
  Eigen::Vector3d lo, hi;  // m
  double hand_radius_m = 0.0;
};
PositionBox sequence_position_box(const PlacementOptions& placement,
                                  const render::CameraIntrinsics& camera,
                                  const render::RestSkeleton& skeleton);

class SequenceSampler {
 public:
  // All options are validated; `pose_sampler` must outlive this object.
  SequenceSampler(const SequenceOptions& sequence, const ViewOptions& view,
                  const PlacementOptions& placement, const ShapeSamplerOptions& shape,
                  const PoseSamplerOptions& pose_options, const PoseSampler& pose_sampler,
                  const render::CameraIntrinsics& camera);

  // Run frame `index` = sequence index / frames, frame index % frames.
  SequenceFrame frame(uint64_t run_seed, uint64_t index) const;
  // The shape of sequence `sequence_id`.
  render::HandShape shape(uint64_t run_seed, uint64_t sequence_id) const;

  // Keyframe k of sequence s and its time from the sequence's start (exposed for tests: the
  // trajectory passes through them). View keyframe k sits at view_keyframe_time(k); articulation
  // keyframe k at (k - 1) * effective_pose_interval_s(); frame f at f / fps. Keyframe 0 lies before
  // the start (it shapes the first segment's tangent).
  struct ViewKey {
    double roll, pitch, yaw, inplane;  // deg; roll, yaw unwrapped (may pass +-180) in uniform mode
    Eigen::Vector3d position;          // m, palm centre, camera frame
  };
  ViewKey view_keyframe(uint64_t run_seed, uint64_t sequence_id, uint64_t k) const;
  double view_keyframe_time(uint64_t run_seed, uint64_t sequence_id, uint64_t k) const;
  render::HandPose pose_keyframe(uint64_t run_seed, uint64_t sequence_id, uint64_t k) const;

 private:
  struct Context;
  Context context(uint64_t run_seed, uint64_t sequence_id) const;
  ViewKey draw_view_key(const Context& c, uint64_t run_seed, uint64_t sequence_id, uint64_t k) const;
  // Keyframe k with roll and yaw unwrapped relative to keyframe k - 1 (uniform view mode).
  ViewKey next_view_key(const Context& c, uint64_t run_seed, uint64_t sequence_id, uint64_t k,
                        const ViewKey& prev) const;
  double segment_duration(const Context& c, const ViewKey& a, const ViewKey& b) const;

  SequenceOptions sequence_;
  ViewOptions view_;
  PlacementOptions placement_;
  ShapeSamplerOptions shape_;
  PoseSamplerOptions pose_options_;
  const PoseSampler& pose_sampler_;
  render::CameraIntrinsics camera_;
};

}  // namespace handforge::generator
