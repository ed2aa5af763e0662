#include "estimator/hsf/kinematic_nodes.h"

#include "render/hand/skeleton.h"

namespace handforge::estimator {

namespace {

std::array<KinematicNode, kHsfNodeCount> make_nodes() {
  std::array<KinematicNode, kHsfNodeCount> n;
  n[0] = {1, -1, {render::kWrist}, {1}, 3, false, 0.001};
  n[1] = {2, render::kWrist, {}, {}, 4, true, 0.004};
  for (int f = 0; f < render::kFingerCount; ++f) {
    const int root = render::finger_root_joint(f);
    n[1].outputs.push_back(root);
    n[1].children.push_back(2 + f);
    n[2 + f] = {3, root, {root + 1}, {7 + f}, 2, false, 0.01};
    n[7 + f] = {4, root + 1, {root + 2, root + 3}, {}, 2, false, 0.01};
  }
  return n;
}

// First angle index of a layer 3 or 4 node: finger f's angles 4f, 4f + 1 (root) and 4f + 2, 4f + 3.
int first_angle(int node) { return node < 7 ? render::finger_angle(node - 2, 0) : render::finger_angle(node - 7, 2); }

}  // namespace

const std::array<KinematicNode, kHsfNodeCount>& hsf_nodes() {
  static const std::array<KinematicNode, kHsfNodeCount> nodes = make_nodes();
  return nodes;
}

NodeFrame node_frame(int node, const render::PosedSkeleton& posed, const render::CameraIntrinsics& camera) {
  NodeFrame f;
  const int input = hsf_nodes()[node].input_joint;
  if (hsf_nodes()[node].layer < 3) return f;
  const int parent = render::joint_parent(input);
  f.rotation = posed.frames[parent].linear();
  const Eigen::Vector2d bone = camera.project(posed.joints[input]) - camera.project(posed.joints[parent]);
  const double length = bone.norm();
  if (!(length > 1e-6)) return f;  // the bone points at the camera: no image direction, no turn
  // The turn that takes "up" (0, -1) to the bone's direction: (sin, -cos) = bone / |bone|.
  f.sin_a = static_cast<float>(bone.x() / length);
  f.cos_a = static_cast<float>(-bone.y() / length);
  return f;
}

Eigen::VectorXd partial_pose(int node, const render::HandPose& pose, const Eigen::Vector3d& centroid) {
  if (node == 0) return pose.translation - centroid;
  if (node == 1) {
    const Eigen::Quaterniond r = pose.rotation.normalized();
    return Eigen::Vector4d(r.w(), r.x(), r.y(), r.z());
  }
  const int a = first_angle(node);
  return Eigen::Vector2d(pose.angles[a], pose.angles[a + 1]);
}

void set_partial_pose(int node, const Eigen::VectorXd& q, const Eigen::Vector3d& centroid, render::HandPose& pose) {
  if (node == 0) {
    pose.translation = centroid + q.head<3>();
  } else if (node == 1) {
    const Eigen::Quaterniond r(q[0], q[1], q[2], q[3]);
    if (r.norm() > 1e-9) pose.rotation = r.normalized();  // a zero draw keeps the previous rotation
  } else {
    const int a = first_angle(node);
    pose.angles[a] = q[0];
    pose.angles[a + 1] = q[1];
  }
}

}  // namespace handforge::estimator
