#include "generator/sampling/viewpoint.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/units.h"

namespace handforge::generator {
namespace {


Eigen::Quaterniond axis_angle(double deg, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, axis));
}

}  // namespace

void ViewOptions::validate() const {
  check_range("view.roll_deg", roll_deg, -180.0, 180.0, "deg");
  check_range("view.pitch_deg", pitch_deg, -90.0, 90.0, "deg");
  check_range("view.yaw_deg", yaw_deg, -180.0, 180.0, "deg");
  check_range("view.inplane_deg", inplane_deg, -180.0, 180.0, "deg");
  if (mode == ViewMode::kGrid) {
    for (const auto& [name, r] : {std::pair{"view.roll_deg", roll_deg},
                                  std::pair{"view.pitch_deg", pitch_deg},
                                  std::pair{"view.yaw_deg", yaw_deg}})
      if (!(r.width() > 0.0))
        throw Error(std::string(name) + " = [" + std::to_string(r.min) + ", " +
                    std::to_string(r.max) + "] deg: expected min < max in grid mode (it is split "
                    "into equal bins)");
  }
}

Eigen::Quaterniond view_rotation(double roll_deg, double pitch_deg, double yaw_deg,
                                 double inplane_deg) {
  const Eigen::Quaterniond q = axis_angle(inplane_deg + roll_deg, Eigen::Vector3d::UnitZ()) *
                               axis_angle(pitch_deg, Eigen::Vector3d::UnitX()) *
                               axis_angle(yaw_deg, Eigen::Vector3d::UnitY());
  return q.normalized();
}

void view_angles(const Eigen::Matrix3d& r, double& roll_deg, double& pitch_deg, double& yaw_deg) {
  // Rz(c) Rx(p) Ry(y): row 2 = (-cos p sin y, sin p, cos p cos y); column 1 = (-sin c cos p,
  // cos c cos p, sin p).
  const double sp = std::clamp(r(2, 1), -1.0, 1.0);
  pitch_deg = std::asin(sp) / kDeg;
  if (std::abs(sp) > 1.0 - 1e-12) {  // gimbal lock: put everything into roll
    yaw_deg = 0.0;
    roll_deg = std::atan2(r(1, 0), r(0, 0)) / kDeg;
  } else {
    yaw_deg = std::atan2(-r(2, 0), r(2, 2)) / kDeg;
    roll_deg = std::atan2(-r(0, 1), r(1, 1)) / kDeg;
  }
}

int angle_bin(double angle, const Range& range, int steps) {
  if (!(angle >= range.min && angle <= range.max)) return -1;
  if (!(range.width() > 0.0)) return 0;
  const int b = static_cast<int>(std::floor((angle - range.min) / range.width() * steps));
  return std::clamp(b, 0, steps - 1);
}

int view_class(const ViewOptions& o, double roll, double pitch, double yaw) {
  const int r = angle_bin(roll, o.roll_deg, kRollSteps);
  const int p = angle_bin(pitch, o.pitch_deg, kPitchSteps);
  const int y = angle_bin(yaw, o.yaw_deg, kYawSteps);
  if (r < 0 || p < 0 || y < 0) return -1;
  return view_class_id(r, p, y);
}

Viewpoint draw_viewpoint(const ViewOptions& o, int cls, Rng& rng) {
  Viewpoint v;
  if (o.mode == ViewMode::kGrid || cls >= 0) {
    if (cls < 0 || cls >= kViewClassCount)
      throw Error("view class " + std::to_string(cls) + ": expected 0 .. 134");
    auto in_bin = [&rng](const Range& r, int bin, int steps) {
      const double w = r.width() / steps;
      return r.min + w * (bin + rng.uniform01());
    };
    v.roll_deg = in_bin(o.roll_deg, class_roll_bin(cls), kRollSteps);
    v.pitch_deg = in_bin(o.pitch_deg, class_pitch_bin(cls), kPitchSteps);
    v.yaw_deg = in_bin(o.yaw_deg, class_yaw_bin(cls), kYawSteps);
    v.view_class = cls;
  } else {
    // Shoemake 1992: uniform on SO(3) from three uniforms.
    const double u1 = rng.uniform01(), u2 = rng.uniform01(), u3 = rng.uniform01();
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    const double t2 = 2.0 * std::numbers::pi * u2, t3 = 2.0 * std::numbers::pi * u3;
    const Eigen::Quaterniond q(b * std::cos(t3), a * std::sin(t2), a * std::cos(t2), b * std::sin(t3));
    view_angles(q.normalized().toRotationMatrix(), v.roll_deg, v.pitch_deg, v.yaw_deg);
    v.view_class = view_class(o, v.roll_deg, v.pitch_deg, v.yaw_deg);
  }
  v.inplane_deg = o.inplane_deg.width() > 0.0 ? rng.uniform(o.inplane_deg.min, o.inplane_deg.max)
                                              : o.inplane_deg.min;
  v.rotation = view_rotation(v.roll_deg, v.pitch_deg, v.yaw_deg, v.inplane_deg);
  return v;
}

Viewpoint sample_viewpoint(const ViewOptions& o, uint64_t run_seed, uint64_t index,
                           uint64_t stream) {
  Rng rng(stream_seed(run_seed, index, stream));
  const int cls = o.mode == ViewMode::kGrid ? static_cast<int>(index % kViewClassCount) : -1;
  return draw_viewpoint(o, cls, rng);
}

int64_t grid_class_count(int64_t count, int cls) {
  if (count <= 0 || cls < 0 || cls >= kViewClassCount) return 0;
  return count / kViewClassCount + (cls < count % kViewClassCount ? 1 : 0);
}

}  // namespace handforge::generator
