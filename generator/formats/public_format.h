#pragma once
// The public depth-hand datasets handforge exports to and imports from (thesis §4.2, Table 4.1;
// docs/formats.md "Public layouts"): ICVL (Tang et al. 2014), NYU (Tompson et al. 2014), MSRA 2015
// (Sun et al. 2015) and HANDS 2017 / BigHand2.2M (Yuan et al. 2017). Each comes with its camera (render/sensor/camera_presets.h) and its
// joint order (render/hand/joint_sets.h).
#include <string>
#include <string_view>

#include "render/camera/camera.h"

namespace handforge::generator {

enum class PublicFormat { kIcvl, kNyu, kMsra, kHands2017 };

std::string_view format_name(PublicFormat format);  // "icvl", "nyu", "msra", "hands2017"
// Throws Error "<what> 'x': unknown, expected icvl, nyu, msra or hands2017".
PublicFormat format_from_name(std::string_view name, const std::string& what);
// Camera preset of the dataset: "icvl", "nyu", "msra", "hands2017".
std::string_view format_camera_preset(PublicFormat format);
// Joint order of the label files: "icvl16", "nyu36", "msra21", "hands21".
std::string_view format_joint_set(PublicFormat format);

// Exports write the format's own camera only: depth pixels and uvd labels mean nothing under other
// intrinsics. Throws Error naming `dataset`, both cameras and what to do when `camera` differs from
// the format's preset (size or any intrinsic).
void require_format_camera(PublicFormat format, const render::CameraIntrinsics& camera, const std::string& dataset);

}  // namespace handforge::generator
