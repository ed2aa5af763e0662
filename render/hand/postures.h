#pragma once
// Named postures (open, fist, point, ...): articulation only, identity global transform.
#include <string>
#include <string_view>
#include <vector>

#include "render/hand/pose.h"

namespace handforge::render {

std::vector<std::string> posture_names();
// Throws Error listing the known names on an unknown one. Every posture is within limits.
HandPose posture(std::string_view name);

}  // namespace handforge::render
