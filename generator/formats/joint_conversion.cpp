#include "generator/formats/joint_conversion.h"

#include <Eigen/Geometry>
#include <string>

#include "core/error.h"
#include "render/hand/joint_sets.h"
#include "render/hand/kinematics.h"
#include "render/hand/pose.h"
#include "render/hand/shape.h"

namespace handforge::generator {

using Eigen::Vector3d;

namespace {

const render::JointSet& set_of(PublicFormat format) { return render::joint_set(format_joint_set(format)); }

// For each canonical joint, the dataset joint that is exactly it (a single term of weight 1), or -1.
std::array<int, render::kJointCount> single_joint_index(const render::JointSet& set) {
  std::array<int, render::kJointCount> index;
  index.fill(-1);
  for (int i = 0; i < static_cast<int>(set.joints.size()); ++i) {
    const auto& terms = set.joints[i].terms;
    if (terms.size() == 1 && terms[0].weight == 1.0 && index[terms[0].joint] < 0) index[terms[0].joint] = i;
  }
  return index;
}

// The reference hand (HandShape{}) at rest: the source of ICVL's interpolation constants.
struct IcvlConstants {
  std::array<double, render::kFingerCount> dip_ratio{};  // |PIP DIP| / (|PIP DIP| + |DIP tip|)
  Vector3d cmc_in_palm;  // thumb CMC in the palm frame, in units of |wrist middle MCP|
};

// Orthonormal palm frame: x from the wrist towards the middle of the index and little MCPs, y from
// the little towards the index MCP (orthogonal to x), z = x cross y for a right hand and its opposite
// for a left one (a left hand is a mirrored right hand: only the palm normal's handedness differs).
Eigen::Matrix3d palm_frame(const Vector3d& wrist, const Vector3d& index_mcp, const Vector3d& little_mcp,
                           render::Side side) {
  const Vector3d x = (0.5 * (index_mcp + little_mcp) - wrist).normalized();
  const Vector3d across = index_mcp - little_mcp;
  const Vector3d y = (across - across.dot(x) * x).normalized();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = (side == render::Side::kLeft ? -1.0 : 1.0) * x.cross(y);
  return r;
}

const IcvlConstants& icvl_constants() {
  static const IcvlConstants c = [] {
    IcvlConstants k;
    const auto rest = render::forward_kinematics(render::make_rest_skeleton(render::HandShape{}), render::HandPose{}).joints;
    for (int f = 1; f < render::kFingerCount; ++f) {
      const int root = render::finger_root_joint(f);
      const double a = (rest[root + 2] - rest[root + 1]).norm(), b = (rest[root + 3] - rest[root + 2]).norm();
      k.dip_ratio[f] = a / (a + b);
    }
    using namespace render;
    const Eigen::Matrix3d r = palm_frame(rest[kWrist], rest[kIndexMcp], rest[kLittleMcp], Side::kRight);
    const double scale = (rest[kMiddleMcp] - rest[kWrist]).norm();
    k.cmc_in_palm = r.transpose() * (rest[kThumbCmc] - rest[kWrist]) / scale;
    return k;
  }();
  return c;
}

void interpolate_icvl(CanonicalJoints& j, render::Side side) {
  using namespace render;
  const IcvlConstants& k = icvl_constants();
  for (int f = 1; f < kFingerCount; ++f) {
    const int root = finger_root_joint(f);
    j[root + 2] = j[root + 1] + k.dip_ratio[f] * (j[root + 3] - j[root + 1]);
  }
  const Eigen::Matrix3d r = palm_frame(j[kWrist], j[kIndexMcp], j[kLittleMcp], side);
  j[kThumbCmc] = j[kWrist] + (j[kMiddleMcp] - j[kWrist]).norm() * (r * k.cmc_in_palm);
}

}  // namespace

std::vector<Vector3d> format_joints(PublicFormat format, const CanonicalJoints& xyz_m) {
  return render::map_joints(set_of(format), xyz_m);
}

std::vector<int> interpolated_joints(PublicFormat format) {
  std::vector<int> out;
  const auto index = single_joint_index(set_of(format));
  for (int j = 0; j < render::kJointCount; ++j)
    if (index[j] < 0) out.push_back(j);
  return out;
}

CanonicalJoints canonical_joints(PublicFormat format, const std::vector<Vector3d>& format_xyz_m, render::Side side) {
  const render::JointSet& set = set_of(format);
  if (format_xyz_m.size() != set.joints.size())
    throw Error(std::string(set.name) + ": " + std::to_string(format_xyz_m.size()) + " joints, expected " +
                std::to_string(set.joints.size()));
  const auto index = single_joint_index(set);
  CanonicalJoints out{};
  for (int j = 0; j < render::kJointCount; ++j)
    if (index[j] >= 0) out[j] = format_xyz_m[index[j]];
  if (format == PublicFormat::kIcvl) interpolate_icvl(out, side);
  return out;
}

Vector3d nyu_xyz_from_camera(const Vector3d& p) { return {1000.0 * p.x(), -1000.0 * p.y(), 1000.0 * p.z()}; }
Vector3d camera_from_nyu_xyz(const Vector3d& q) { return {q.x() / 1000.0, -q.y() / 1000.0, q.z() / 1000.0}; }
Vector3d msra_xyz_from_camera(const Vector3d& p) { return {1000.0 * p.x(), -1000.0 * p.y(), -1000.0 * p.z()}; }
Vector3d camera_from_msra_xyz(const Vector3d& q) { return {q.x() / 1000.0, -q.y() / 1000.0, -q.z() / 1000.0}; }

}  // namespace handforge::generator
