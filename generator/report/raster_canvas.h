#pragma once
// Paints a Drawing into an RGB image with OpenCV imgproc (antialiased lines, dots and Hershey
// text). Deterministic: the same drawing gives the same pixels on every run and thread count.
#include <opencv2/core.hpp>

#include "generator/report/drawing.h"

namespace handforge::generator {

// drawing.height x drawing.width, channel order R, G, B (as render::write_rgb_png expects).
cv::Mat3b rasterize(const Drawing& drawing);

}  // namespace handforge::generator
