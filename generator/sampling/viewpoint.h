#pragma once
// Viewpoints: the thesis' 135 viewpoint classes (§5.4.1: roll, pitch and yaw "quantised into 3, 5
// and 9 steps"), or uniform over all rotations (the MSHD setting, §4.2.2), plus in-plane rotation
// augmentation (§4.1.2: ICVL v2 applies in-plane rotations to its training set).
//
// Composition (angles in degrees, rotations about the camera axes x right, y down, z forward):
//     R = Rz(inplane) * Rz(roll) * Rx(pitch) * Ry(yaw)        (model -> camera)
// applied to the upright, palm-facing hand of the model frame (render/hand/kinematics.h: fingers
// -y, palm facing -z = towards the camera, thumb +x for a right hand). So yaw turns the hand about
// its long (finger) axis (+-90 deg shows the thumb or the little-finger side), pitch tilts the
// fingers towards / away from the camera, and roll turns it in the image plane (positive roll turns
// +x towards +y: clockwise on screen). The in-plane augmentation is one more rotation about the
// optical axis; it does not change the view class, since labels are shared across in-plane
// rotations (§5.6.1 "same yaw and pitch, but different roll").
//
// Class ids are 0-based here: id = (roll_bin * 5 + pitch_bin) * 9 + yaw_bin in 0..134; the thesis'
// label a in 1..135 is id + 1. Each range is split into equal bins, the upper bound belonging to
// the last bin; an angle outside its range has class -1.
#include <Eigen/Geometry>
#include <cstdint>

#include "generator/sampling/random.h"
#include "generator/sampling/range.h"

namespace handforge::generator {

inline constexpr int kRollSteps = 3;
inline constexpr int kPitchSteps = 5;
inline constexpr int kYawSteps = 9;
inline constexpr int kViewClassCount = kRollSteps * kPitchSteps * kYawSteps;  // 135

enum class ViewMode {
  kGrid,     // frame i has class i mod 135, exact angles uniform within the class's bins
  kUniform,  // a uniform random rotation (Shoemake 1992); class of its angles, or -1
};

struct ViewOptions {
  ViewMode mode = ViewMode::kGrid;
  Range roll_deg{-30.0, 30.0};    // deg, split into 3 bins of the grid
  Range pitch_deg{-60.0, 60.0};   // deg, 5 bins; within [-90, 90]
  Range yaw_deg{-90.0, 90.0};     // deg, 9 bins
  Range inplane_deg{0.0, 0.0};    // deg, extra rotation about the optical axis, uniform

  bool operator==(const ViewOptions&) const = default;
  // Throws Error naming the field (view.<field>): roll, yaw, in-plane within [-180, 180], pitch
  // within [-90, 90], min <= max; grid ranges must have a positive width.
  void validate() const;
};

struct Viewpoint {
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;  // of Rz(roll) Rx(pitch) Ry(yaw)
  double inplane_deg = 0.0;
  int view_class = -1;                                     // 0..134, -1 outside the grid
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // the full R above
};

// R = Rz(inplane) Rz(roll) Rx(pitch) Ry(yaw), angles in degrees.
Eigen::Quaterniond view_rotation(double roll_deg, double pitch_deg, double yaw_deg,
                                 double inplane_deg = 0.0);
// The inverse of view_rotation without in-plane part: roll, yaw in (-180, 180], pitch in
// [-90, 90] with R = Rz(roll) Rx(pitch) Ry(yaw) (at pitch +-90, yaw is 0 and roll takes all).
void view_angles(const Eigen::Matrix3d& r, double& roll_deg, double& pitch_deg, double& yaw_deg);

// Bin of an angle in a range split into n steps (-1 outside the range).
int angle_bin(double angle_deg, const Range& range, int steps);
// The class id of (roll, pitch, yaw) in the grid of `options` (-1 outside).
int view_class(const ViewOptions& options, double roll_deg, double pitch_deg, double yaw_deg);
inline constexpr int view_class_id(int roll_bin, int pitch_bin, int yaw_bin) {
  return (roll_bin * kPitchSteps + pitch_bin) * kYawSteps + yaw_bin;
}
// Bin ranges of a class: e.g. its roll range is roll_deg split into 3, bin class_roll_bin(id).
inline constexpr int class_roll_bin(int id) { return id / (kPitchSteps * kYawSteps); }
inline constexpr int class_pitch_bin(int id) { return (id / kYawSteps) % kPitchSteps; }
inline constexpr int class_yaw_bin(int id) { return id % kYawSteps; }

// The viewpoint of frame `index` (draws from stream_seed(run_seed, index, stream)).
Viewpoint sample_viewpoint(const ViewOptions& options, uint64_t run_seed, uint64_t index,
                           uint64_t stream = kStreamView);
// A viewpoint of the class `view_class` (grid) or uniform (view_class < 0 in uniform mode) from rng.
Viewpoint draw_viewpoint(const ViewOptions& options, int view_class, Rng& rng);

// How many of the frames 0 .. count-1 fall into each class in grid mode (i mod 135): every class
// gets floor(count / 135) or one more.
int64_t grid_class_count(int64_t count, int view_class);

}  // namespace handforge::generator
