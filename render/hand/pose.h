#pragma once
// Hand pose: 26 DoF as in thesis §1.1 / §7.4 plus one optional thumb DoF (Lee & Kunii 1993).
//
// Global: translation of the wrist (m, camera frame) and a unit quaternion (model -> camera).
// Articulation (radians), 4 per finger:
//   thumb: CMC flexion, CMC abduction, MCP flexion, IP flexion   (+ optional MCP abduction)
//   index, middle, ring, little: MCP flexion, MCP abduction, PIP flexion, DIP flexion
// Sign conventions: flexion > 0 curls towards the palm; finger abduction > 0 moves the finger away
// from the middle finger (the middle finger itself: towards the thumb); thumb CMC abduction > 0
// moves the thumb out of the palm plane towards the palm side.
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <string_view>

#include "render/hand/skeleton.h"

namespace handforge::render {

enum Angle : int {
  kThumbCmcFlex = 0, kThumbCmcAbd = 1, kThumbMcpFlex = 2, kThumbIpFlex = 3,
  kIndexMcpFlex = 4, kIndexMcpAbd = 5, kIndexPipFlex = 6, kIndexDipFlex = 7,
  kMiddleMcpFlex = 8, kMiddleMcpAbd = 9, kMiddlePipFlex = 10, kMiddleDipFlex = 11,
  kRingMcpFlex = 12, kRingMcpAbd = 13, kRingPipFlex = 14, kRingDipFlex = 15,
  kLittleMcpFlex = 16, kLittleMcpAbd = 17, kLittlePipFlex = 18, kLittleDipFlex = 19,
  kThumbMcpAbd = 20,  // the optional 27th DoF; 0 unless a caller enables it
};
inline constexpr int kCoreAngleCount = 20;  // the 20 articulation DoF of the 26-DoF model
inline constexpr int kAngleCount = 21;      // with the optional thumb MCP abduction
// Parameter vector: 3 translation + 4 quaternion (w, x, y, z) + angles.
inline constexpr int kParamCount = 3 + 4 + kCoreAngleCount;  // 27 numbers, 26 DoF
inline constexpr int kParamCountExtended = kParamCount + 1;  // with the extra thumb DoF

// Angle index of a finger's k-th angle (k = 0..3, in the order listed above).
inline constexpr int finger_angle(int finger, int k) { return 4 * finger + k; }

std::string_view angle_name(int angle);  // e.g. "index_pip_flex"
int angle_from_name(std::string_view name);  // -1 when unknown

struct HandPose {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();           // m, wrist in camera frame
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();    // unit, model -> camera
  std::array<double, kAngleCount> angles{};                        // radians

  bool operator==(const HandPose& other) const;
};

// Flat parameter vector (see kParamCount); `extended` appends the extra thumb DoF.
Eigen::VectorXd pose_to_vector(const HandPose& pose, bool extended = false);
// Inverse of pose_to_vector; the quaternion is normalised. Throws Error on a wrong length.
HandPose pose_from_vector(const Eigen::VectorXd& params);

// The pose a fraction t of the way from a to b (t = 0: a, t = 1: b): translation and angles
// linearly, the rotation by spherical linear interpolation (shortest way round). Used to merge two
// fits of one frame (annotator/track/annotate_dataset.h).
HandPose blend_poses(const HandPose& a, const HandPose& b, double t);

}  // namespace handforge::render
