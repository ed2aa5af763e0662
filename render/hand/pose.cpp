#include "render/hand/pose.h"

#include "core/error.h"

namespace handforge::render {
namespace {

constexpr std::array<std::string_view, kAngleCount> kAngleNames = {
    "thumb_cmc_flex", "thumb_cmc_abd", "thumb_mcp_flex", "thumb_ip_flex",
    "index_mcp_flex", "index_mcp_abd", "index_pip_flex", "index_dip_flex",
    "middle_mcp_flex", "middle_mcp_abd", "middle_pip_flex", "middle_dip_flex",
    "ring_mcp_flex", "ring_mcp_abd", "ring_pip_flex", "ring_dip_flex",
    "little_mcp_flex", "little_mcp_abd", "little_pip_flex", "little_dip_flex",
    "thumb_mcp_abd"};

}  // namespace

std::string_view angle_name(int angle) { return kAngleNames.at(angle); }

int angle_from_name(std::string_view name) {
  for (int a = 0; a < kAngleCount; ++a)
    if (kAngleNames[a] == name) return a;
  return -1;
}

bool HandPose::operator==(const HandPose& other) const {
  return translation == other.translation && rotation.coeffs() == other.rotation.coeffs() &&
         angles == other.angles;
}

Eigen::VectorXd pose_to_vector(const HandPose& pose, bool extended) {
  Eigen::VectorXd v(extended ? kParamCountExtended : kParamCount);
  v.head<3>() = pose.translation;
  v.segment<4>(3) << pose.rotation.w(), pose.rotation.x(), pose.rotation.y(), pose.rotation.z();
  for (int a = 0; a < kCoreAngleCount; ++a) v[7 + a] = pose.angles[a];
  if (extended) v[kParamCount] = pose.angles[kThumbMcpAbd];
  return v;
}

HandPose pose_from_vector(const Eigen::VectorXd& params) {
  if (params.size() != kParamCount && params.size() != kParamCountExtended)
    throw Error("pose vector: " + std::to_string(params.size()) + " values, expected " +
                std::to_string(kParamCount) + " or " + std::to_string(kParamCountExtended));
  HandPose pose;
  pose.translation = params.head<3>();
  pose.rotation = Eigen::Quaterniond(params[3], params[4], params[5], params[6]);
  if (pose.rotation.norm() < 1e-12) throw Error("pose vector: zero quaternion, expected a rotation");
  pose.rotation.normalize();
  for (int a = 0; a < kCoreAngleCount; ++a) pose.angles[a] = params[7 + a];
  if (params.size() == kParamCountExtended) pose.angles[kThumbMcpAbd] = params[kParamCount];
  return pose;
}

HandPose blend_poses(const HandPose& a, const HandPose& b, double t) {
  HandPose out;
  out.translation = (1.0 - t) * a.translation + t * b.translation;
  out.rotation = a.rotation.slerp(t, b.rotation).normalized();  // Eigen's slerp takes the shorter arc
  for (int k = 0; k < kAngleCount; ++k) out.angles[k] = (1.0 - t) * a.angles[k] + t * b.angles[k];
  return out;
}

}  // namespace handforge::render
