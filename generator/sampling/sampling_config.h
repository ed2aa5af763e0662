#pragma once
// The sampling section of a generator config (docs/design.md §6): every per-frame random choice.
// JSON form (every section and key optional, defaults as in the option structs; ranges are
// [min, max] arrays; unknown keys are errors):
//   {"pose":      {"sampler": "bending", "extra_thumb_dof": false, "dip_coupling": false,
//                  "bending_jitter_deg": 6, "posture_sigma_deg": 8, "postures": [],
//                  "reject_collisions": true, "max_attempts": 200,
//                  "collision": {"tolerance_m": 0.002, "thumb_tolerance_m": 0.012,
//                                "radius_scale": 0.85,
//                                "palm_half_thickness_m": 0.011, "check_palm": true}},
//    "view":      {"mode": "grid" | "uniform", "roll_deg": [-30, 30], "pitch_deg": [-60, 60],
//                  "yaw_deg": [-90, 90], "inplane_deg": [0, 0]},
//    "placement": {"distance_m": [0.25, 0.55], "u_fraction": [0.3, 0.7],
//                  "v_fraction": [0.3, 0.7], "margin_px": 2, "max_attempts": 64},
//    "shape":     {"vary": true, "hand_length_m": [0.1735, 0.208], "hand_width_m": [0.0721, 0.0973],
//                  "finger_length_delta_m": [-0.005, 0.005], "palm_delta_m": [-0.01, 0.01],
//                  "left_fraction": 0.5},
//    "forearm":   {"probability": 0.5, "length_m": [0.05, 0.2], "flexion_deg": [-30, 30],
//                  "deviation_deg": [-15, 15]},
//    "background": {"probability": 0, "gap_m": [0.05, 0.5]},
//    "clutter":   {"probability": 0, "count": [1, 3], "size_m": [0.04, 0.2],
//                  "shapes": ["box", "sphere", "cylinder"], "depth_offset_m": [-0.15, 0.35],
//                  "clearance_m": 0.01, "max_attempts": 32},
//    "sequence":  {"enabled": false, "frames": 300, "fps": 30, "keyframe_interval_s": 1,
//                  "pose_keyframe_interval_s": 0.8, "max_wrist_speed_m_s": 5,
//                  "max_angular_speed_deg_s": 300, "max_joint_speed_deg_s": 600}}
// The meaning of each field is documented at its option struct (pose_sampler.h, collision.h,
// viewpoint.h, placement.h, shape_sampler.h, scene_sampler.h, clutter_sampler.h, sequence.h).
#include <nlohmann/json.hpp>
#include <string>

#include "generator/sampling/clutter_sampler.h"
#include "generator/sampling/collision.h"
#include "generator/sampling/placement.h"
#include "generator/sampling/pose_sampler.h"
#include "generator/sampling/scene_sampler.h"
#include "generator/sampling/sequence.h"
#include "generator/sampling/shape_sampler.h"
#include "generator/sampling/viewpoint.h"

namespace handforge::generator {

struct SamplingConfig {
  PoseSamplerOptions pose;          // articulation sampler and self-intersection rejection
  ViewOptions view;                 // viewpoint grid / uniform rotations, in-plane augmentation
  PlacementOptions placement;       // distance and image position of the palm centre
  ShapeSamplerOptions shape;        // hand shape ranges and left / right ratio
  ForearmOptions forearm;           // forearm on / off and its parameters
  BackgroundOptions background;     // background plane on / off and its gap behind the hand
  ClutterOptions clutter;           // objects near the hand (boxes, spheres, cylinders)
  SequenceOptions sequence;         // smooth sequences instead of independent frames

  bool operator==(const SamplingConfig&) const = default;
  // Validates every section; the Error names the field (e.g. "placement.distance_m = ...").
  void validate() const;
};

// Parses (and validates) a sampling config; `source` (a file name, or "config.sampling") prefixes
// every error: "<source>: view.mode = 'grd': expected grid or uniform".
SamplingConfig sampling_config_from_json(const nlohmann::json& j, const std::string& source);
// Every field written, except the clutter section while its probability is 0 (it then draws
// nothing, and a run without clutter keeps the config bytes it had before clutter existed);
// sampling_config_from_json(sampling_config_to_json(c), s) == c for every config whose clutter
// probability is > 0 or whose clutter section is the default.
nlohmann::json sampling_config_to_json(const SamplingConfig& config);

}  // namespace handforge::generator
