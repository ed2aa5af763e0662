#pragma once
// Placing a hand in front of a camera by a viewpoint and a distance (the `render` verb's --view and
// --distance): the articulation stays, the global rotation and translation are set.
#include <Eigen/Core>
#include <optional>

#include "render/hand/kinematics.h"
#include "render/hand/pose.h"

namespace handforge::render {

// Palm centre: the mean of the wrist and the four long-finger MCP joints (m, frame of `posed`).
Eigen::Vector3d palm_centre(const PosedSkeleton& posed);

// Rotation of a viewpoint given as roll, pitch, yaw in degrees about the camera axes:
// R = Rz(roll) * Ry(yaw) * Rx(pitch), i.e. pitch about the camera's x axis first, then yaw about its
// y axis, then roll about the optical axis. (0, 0, 0) keeps the model frame: an upright right hand
// with its palm towards the camera (kinematics.h).
Eigen::Quaterniond view_rotation(const Eigen::Vector3d& roll_pitch_yaw_deg);

// `pose` with its global transform changed: the view rotation is applied on top of the pose's own
// rotation, about the palm centre; with a distance, the palm centre is then moved onto the optical
// axis at that depth (m, > 0), otherwise it stays where `pose` put it. Throws Error on a
// non-positive or non-finite distance.
HandPose place_hand(const HandPose& pose, const RestSkeleton& skeleton,
                    const Eigen::Vector3d& roll_pitch_yaw_deg, std::optional<double> distance_m);

}  // namespace handforge::render
