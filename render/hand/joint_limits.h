#pragma once
// Anatomical joint limits (thesis §4.1.1: "MCP/PIP/DIP joints follow the kinematic constraints in
// [Pavlovic et al., 1997]"), tabulated once with their sources in joint_limits.cpp.
#include <string>
#include <string_view>

#include "render/hand/pose.h"
#include "render/hand/skeleton.h"

namespace handforge::render {

struct AngleLimit {
  double min_deg;
  double max_deg;
  std::string_view source;  // citation of the range
};

const AngleLimit& angle_limit(int angle);

// DIP = 2/3 PIP (Rijpkema & Girard 1991; Lee & Kunii 1993), the coupling of the long fingers.
inline constexpr double kDipPipRatio = 2.0 / 3.0;

struct LimitOptions {
  bool dip_coupling = false;   // when true, DIP flexion must equal 2/3 of PIP flexion
  bool extra_thumb_dof = false;  // when false, thumb_mcp_abd must be 0
  double tolerance_deg = 1e-6;
};

// True when every angle lies in its range (and the enabled constraints hold). On failure, when
// `violation` is given, it names the first angle, its value and the allowed range.
bool within_limits(const HandPose& pose, const LimitOptions& options = {},
                   std::string* violation = nullptr);
// The nearest pose within limits: each angle clamped, then the coupling applied if enabled.
HandPose clamp_to_limits(const HandPose& pose, const LimitOptions& options = {});
// Sets each long finger's DIP flexion to 2/3 of its PIP flexion.
void apply_dip_coupling(HandPose& pose);

}  // namespace handforge::render
