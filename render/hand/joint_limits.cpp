#include "render/hand/joint_limits.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

namespace handforge::render {
namespace {

constexpr std::string_view kLeeKunii = "Lee & Kunii 1993, as tabulated by Pavlovic et al. 1997";
constexpr std::string_view kCobos = "Cobos et al. 2008 (Efficient human hand kinematics)";
constexpr std::string_view kHume = "Hume et al. 1990 (functional range of motion)";

// Degrees. Long fingers: MCP flexion 0..90 extended by 20 deg of hyperextension (Cobos 2008),
// abduction +-15 (Lee & Kunii), PIP 0..110, DIP 0..90 (Lee & Kunii). Thumb ranges from Cobos 2008
// and Hume 1990, expressed in this model's axes (see pose.h for the signs).
constexpr std::array<AngleLimit, kAngleCount> kLimits = {{
    {-20.0, 50.0, kCobos},     // thumb_cmc_flex (across the palm)
    {-15.0, 60.0, kCobos},     // thumb_cmc_abd (palmar abduction)
    {-10.0, 60.0, kHume},      // thumb_mcp_flex
    {-15.0, 80.0, kHume},      // thumb_ip_flex
    {-20.0, 90.0, kCobos}, {-15.0, 15.0, kLeeKunii}, {0.0, 110.0, kLeeKunii}, {0.0, 90.0, kLeeKunii},
    {-20.0, 90.0, kCobos}, {-15.0, 15.0, kLeeKunii}, {0.0, 110.0, kLeeKunii}, {0.0, 90.0, kLeeKunii},
    {-20.0, 90.0, kCobos}, {-15.0, 15.0, kLeeKunii}, {0.0, 110.0, kLeeKunii}, {0.0, 90.0, kLeeKunii},
    {-20.0, 90.0, kCobos}, {-15.0, 15.0, kLeeKunii}, {0.0, 110.0, kLeeKunii}, {0.0, 90.0, kLeeKunii},
    {-15.0, 15.0, kCobos},     // thumb_mcp_abd (the optional 27th DoF)
}};

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

bool is_dip(int angle) { return angle >= kIndexMcpFlex && angle < kThumbMcpAbd && angle % 4 == 3; }

}  // namespace

const AngleLimit& angle_limit(int angle) { return kLimits.at(angle); }

void apply_dip_coupling(HandPose& pose) {
  for (int f = kIndex; f <= kLittle; ++f)
    pose.angles[finger_angle(f, 3)] = kDipPipRatio * pose.angles[finger_angle(f, 2)];
}

bool within_limits(const HandPose& pose, const LimitOptions& options, std::string* violation) {
  auto fail = [&](int a, const std::string& expected) {
    if (violation) {
      std::ostringstream s;
      s << angle_name(a) << " = " << pose.angles[a] * kRadToDeg << " deg, expected " << expected;
      *violation = s.str();
    }
    return false;
  };
  for (int a = 0; a < kAngleCount; ++a) {
    const double deg = pose.angles[a] * kRadToDeg;
    if (!std::isfinite(deg)) return fail(a, "a finite angle");
    if (a == kThumbMcpAbd && !options.extra_thumb_dof) {
      if (std::abs(deg) > options.tolerance_deg) return fail(a, "0 (extra thumb DoF disabled)");
      continue;
    }
    const AngleLimit& l = kLimits[a];
    if (deg < l.min_deg - options.tolerance_deg || deg > l.max_deg + options.tolerance_deg) {
      std::ostringstream range;
      range << "[" << l.min_deg << ", " << l.max_deg << "] deg (" << l.source << ")";
      return fail(a, range.str());
    }
    if (options.dip_coupling && is_dip(a)) {
      const double pip = pose.angles[a - 1] * kRadToDeg;
      if (std::abs(deg - kDipPipRatio * pip) > options.tolerance_deg + 1e-9 * std::abs(pip))
        return fail(a, "2/3 of PIP flexion (DIP coupling)");
    }
  }
  if (!std::isfinite(pose.translation.squaredNorm()) || !std::isfinite(pose.rotation.norm())) {
    if (violation) *violation = "pose translation/rotation: expected finite values";
    return false;
  }
  return true;
}

HandPose clamp_to_limits(const HandPose& pose, const LimitOptions& options) {
  HandPose out = pose;
  for (int a = 0; a < kAngleCount; ++a) {
    const AngleLimit& l = kLimits[a];
    out.angles[a] = std::clamp(out.angles[a], l.min_deg / kRadToDeg, l.max_deg / kRadToDeg);
  }
  if (!options.extra_thumb_dof) out.angles[kThumbMcpAbd] = 0.0;
  if (options.dip_coupling) apply_dip_coupling(out);
  return out;
}

}  // namespace handforge::render
