#pragma once
// `openni2` (the first OpenNI2 depth device) and `oni:FILE` (an OpenNI2 recording, replayed at its
// recorded speed), available when handforge is built with OpenNI2 (CMake option HANDFORGE_OPENNI2,
// on when libopenni2-dev is found). Depth is requested in 1 mm units. The intrinsics come from the
// stream's field of view (fx = W / 2 / tan(hfov / 2), principal point at the image centre) unless
// the caller gives a camera of the same size (--camera), which is then used instead.
#include <memory>
#include <optional>
#include <string>

#include "estimator/live/frame_source.h"

namespace handforge::estimator {

// True when this build has OpenNI2 support.
bool openni2_available();

// uri: "" = any device, else an .oni file path or a device URI (e.g. "Dummy", the test device that
// Debian's libopenni2 ships). label: how messages name the source (the --source spec). Throws Error
// when the build has no OpenNI2 ("built without OpenNI2: ...") or the device / file cannot be
// opened, delivers no 1 mm depth, or reports no field of view and no camera is given.
std::unique_ptr<FrameSource> open_openni2_source(const std::string& uri, const std::string& label,
                                                 const std::optional<render::CameraIntrinsics>& camera);

}  // namespace handforge::estimator
