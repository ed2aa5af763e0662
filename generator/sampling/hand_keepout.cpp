#include "generator/sampling/hand_keepout.h"

#include <algorithm>
#include <cmath>

namespace handforge::generator {

using Eigen::Vector3d;
using namespace handforge::render;

namespace {

constexpr double kBoneStepM = 0.005;
constexpr int kPalmGrid = 6;

// Spheres along a -> b at most kBoneStepM apart, of `radius` grown by half their spacing.
void add_segment(const Vector3d& a, const Vector3d& b, double radius, std::vector<Sphere>& out) {
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / kBoneStepM)));
  const double r = radius + 0.5 * length / steps;
  for (int k = 0; k <= steps; ++k) out.push_back({a + (b - a) * (static_cast<double>(k) / steps), r});
}

double forearm_length(const std::optional<ForearmParams>& forearm) {
  return std::max(forearm ? forearm->length_m : 0.0, kForearmStubM);
}

}  // namespace

std::vector<Sphere> hand_keepout(const RestSkeleton& skeleton, const PosedSkeleton& posed, const HandPose& pose,
                                 Side side, const std::optional<ForearmParams>& forearm) {
  std::vector<Sphere> out;
  const auto& j = posed.joints;
  for (int k = 1; k < kJointCount; ++k) {
    const int p = joint_parent(k);
    add_segment(j[p], j[k], std::max(skeleton.radius[p], skeleton.radius[k]), out);
  }
  // The palm: bilinear over its outline, wrist corners (index side, little side) to MCP corners.
  const auto s = hand_spheres(skeleton, posed);
  const Sphere& wrist_index = s[kJointCount + 0];
  const Sphere& wrist_little = s[kJointCount + 1];
  const Sphere& mcp_index = s[kJointCount + 2];
  const Sphere& mcp_little = s[kJointCount + 3];
  const double radius = std::max({wrist_index.radius, wrist_little.radius, mcp_index.radius, mcp_little.radius});
  const double cell = std::max({(wrist_index.centre - wrist_little.centre).norm(),
                                (mcp_index.centre - mcp_little.centre).norm(),
                                (wrist_index.centre - mcp_index.centre).norm(),
                                (wrist_little.centre - mcp_little.centre).norm()}) /
                      (kPalmGrid - 1);
  for (int a = 0; a < kPalmGrid; ++a)
    for (int b = 0; b < kPalmGrid; ++b) {
      const double x = static_cast<double>(a) / (kPalmGrid - 1), y = static_cast<double>(b) / (kPalmGrid - 1);
      const Vector3d wrist_side = (1 - x) * wrist_index.centre + x * wrist_little.centre;
      const Vector3d mcp_side = (1 - x) * mcp_index.centre + x * mcp_little.centre;
      // Half a cell's diagonal covers the points between the grid's samples.
      out.push_back({(1 - y) * wrist_side + y * mcp_side, radius + cell * std::sqrt(0.5)});
    }
  const ForearmParams params = forearm.value_or(ForearmParams{});
  const Vector3d axis = pose.rotation * forearm_direction(params, side);
  add_segment(j[kWrist], j[kWrist] + axis * forearm_length(forearm), kForearmBoundRadiusM, out);
  return out;
}

Sphere sequence_keepout(const PositionBox& box, const std::optional<ForearmParams>& forearm) {
  return {0.5 * (box.lo + box.hi),
          0.5 * (box.hi - box.lo).norm() + box.hand_radius_m + forearm_length(forearm) + kForearmBoundRadiusM};
}

}  // namespace handforge::generator
