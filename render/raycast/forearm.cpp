#include "render/raycast/forearm.h"

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.h"
#include "render/raycast/primitive_meshes.h"

namespace handforge::render {

namespace {
void check(const char* field, double value, double lo, double hi, const char* unit) {
  if (!(value >= lo && value <= hi))
    throw Error(std::string("forearm.") + field + ": " + std::to_string(value) + ", expected " +
                std::to_string(lo) + " .. " + std::to_string(hi) + " " + unit);
}
}  // namespace

void ForearmParams::validate() const {
  check("length_m", length_m, 0.0, 0.5, "m");
  check("flexion_deg", flexion_deg, -80.0, 80.0, "deg");
  check("deviation_deg", deviation_deg, -40.0, 40.0, "deg");
}

Eigen::Vector3d forearm_direction(const ForearmParams& p, Side side) {
  const double f = p.flexion_deg * std::numbers::pi / 180.0;
  const double d = p.deviation_deg * std::numbers::pi / 180.0;
  Eigen::Vector3d dir(std::cos(f) * std::sin(d), std::cos(f) * std::cos(d), -std::sin(f));
  if (side == Side::kLeft) dir.x() = -dir.x();
  return dir;
}

void forearm_mesh(const ForearmParams& params, Side side, double hand_width_m,
                  const Eigen::Vector3d& wrist, const Eigen::Quaterniond& rotation, VerticesF& vertices,
                  TrianglesI& triangles) {
  vertices.resize(0, 3);
  triangles.resize(0, 3);
  params.validate();
  if (!(params.length_m > kForearmStartM)) return;
  const Eigen::Vector3d dir = rotation * forearm_direction(params, side);
  append_capsule((wrist + dir * kForearmStartM).cast<float>(), (wrist + dir * params.length_m).cast<float>(),
                 static_cast<float>(kForearmRadiusPerHandWidth * hand_width_m), 24, 6, 8, vertices, triangles);
}

}  // namespace handforge::render
