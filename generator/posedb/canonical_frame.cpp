#include "generator/posedb/canonical_frame.h"

#include "core/error.h"
#include "render/hand/kinematics.h"

namespace handforge::generator {

using render::kIndexMcp;
using render::kLittleMcp;
using render::kMiddleMcp;
using render::kWrist;

Eigen::Isometry3d canonical_transform(const JointArray& joints) {
  const Eigen::Vector3d& wrist = joints[kWrist];
  const Eigen::Vector3d along = joints[kMiddleMcp] - wrist;           // becomes -y
  const Eigen::Vector3d across = joints[kIndexMcp] - joints[kLittleMcp];
  if (along.norm() < 1e-6 || across.norm() < 1e-6)
    throw Error("canonical wrist frame: the wrist, middle, index and little MCP joints coincide");
  const Eigen::Vector3d y = -along.normalized();
  // Right hand in the model frame (fingers -y, thumb +x, palm facing -z): little MCP ~ (-a, -h, 0),
  // index MCP ~ (+a, -h, 0), and (little - wrist) x (index - wrist) = (0, 0, 2 a h) points to the
  // back of the hand. Orthogonalised against y.
  Eigen::Vector3d z = (joints[kLittleMcp] - wrist).cross(joints[kIndexMcp] - wrist);
  z -= z.dot(y) * y;
  if (z.norm() < 1e-9)
    throw Error("canonical wrist frame: the wrist, index MCP and little MCP joints are colinear");
  z.normalize();
  const Eigen::Vector3d x = y.cross(z);
  Eigen::Matrix3d to_world;  // columns: canonical axes in the input frame
  to_world.col(0) = x, to_world.col(1) = y, to_world.col(2) = z;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = to_world.transpose();
  t.translation() = -(to_world.transpose() * wrist);
  return t;
}

JointArray to_canonical(const JointArray& joints, render::Side side) {
  JointArray j = joints;
  if (side == render::Side::kLeft)
    for (auto& p : j) p = render::mirror_x() * p;
  const Eigen::Isometry3d t = canonical_transform(j);
  for (auto& p : j) p = t * p;
  return j;
}

}  // namespace handforge::generator
