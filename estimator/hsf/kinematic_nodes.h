#pragma once
// The kinematic tree of thesis Algorithm 8 / Fig. 7.3: 12 nodes in 4 layers, each predicting one
// partial pose q_l from an evaluation position x_l (eq. 7.3) and determining the positions y_l of
// its children, which the silver energy (eq. 7.4) scores and the child nodes start from:
//   node 0       layer 1  input: hand centroid   q: wrist translation from it (3)   y: wrist
//   node 1       layer 2  input: wrist           q: wrist rotation, unit quaternion w x y z (4)
//                                                y: the five finger roots (thumb CMC, four MCPs)
//   node 2 + f   layer 3  input: finger f's root q: root flexion, abduction (2)     y: next joint
//   node 7 + f   layer 4  input: that joint      q: the two distal flexions (2)     y: last two joints
// For the thumb (f = 0) the root is the CMC, so its layers 3 and 4 predict CMC flexion + abduction,
// then MCP + IP flexion (render/hand/pose.h); the optional thumb MCP abduction has no node.
#include <array>
#include <vector>

#include <Eigen/Core>

#include "render/camera/camera.h"
#include "render/hand/kinematics.h"
#include "render/hand/pose.h"

namespace handforge::estimator {

inline constexpr int kHsfNodeCount = 12;

struct KinematicNode {
  int layer = 1;              // 1..4
  int input_joint = -1;       // render::Joint the node is evaluated at; -1 = the hand centroid
  std::vector<int> outputs;   // render::Joint of each child position in y_l
  std::vector<int> children;  // node indices evaluated from this node's outputs
  int dims = 0;               // size of q_l
  bool quaternion = false;    // q_l is a unit quaternion (sign-aligned when fitted, §7.6.5)
  // Smallest standard deviation a leaf component gets, in q_l's units (m, quaternion units, rad):
  // a cluster of one frame's jittered samples still samples around its mean, by about a pixel's
  // worth of translation or half a degree, not collapsing onto it.
  double min_std = 0;
};

const std::array<KinematicNode, kHsfNodeCount>& hsf_nodes();

// The frame a node reads its input in (thesis §7.6.3: "offsets and probes in the parent joint's
// frame"). Layers 3 and 4 know their parent bone, from the input joint's parent P to the input
// joint: their offsets j_l are expressed in P's rigid frame (R^T (y - x)), so a leaf clusters the
// local articulation its partial pose describes instead of the global rotation (§7.6.4, Fig. 7.2),
// and their probes are turned so that the bone's image direction is "up", so the same finger pose
// reads the same pixels at any in-plane rotation. Layers 1 and 2 have no parent rotation: identity.
struct NodeFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // camera from parent frame
  float cos_a = 1, sin_a = 0;                              // probe rotation (FeaturePoint)
};
NodeFrame node_frame(int node, const render::PosedSkeleton& posed, const render::CameraIntrinsics& camera);

// q_l of `pose`; centroid: x_1 of eq. 7.3 (only node 0 reads it).
Eigen::VectorXd partial_pose(int node, const render::HandPose& pose, const Eigen::Vector3d& centroid);
// Writes q_l into `pose` (a quaternion is normalised; node 0 adds the centroid back).
void set_partial_pose(int node, const Eigen::VectorXd& q, const Eigen::Vector3d& centroid, render::HandPose& pose);

}  // namespace handforge::estimator
