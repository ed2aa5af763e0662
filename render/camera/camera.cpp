#include "render/camera/camera.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/number_text.h"

namespace handforge::render {

namespace {
// The largest image side accepted: larger than any depth sensor, small enough that width * height
// pixel counts and per-pixel buffers stay far from integer overflow.
constexpr int kMaxImageSide = 16384;
// How far outside the image the principal point may lie, in image sizes: a cropped or shifted
// sensor window moves it off-centre, but a point several images away is a typo (e.g. cx in mm).
constexpr double kPrincipalPointSlack = 3.0;

}  // namespace

void CameraIntrinsics::validate() const {
  if (width < 1 || width > kMaxImageSide)
    throw Error("camera.width: " + std::to_string(width) + ", expected 1.." +
                std::to_string(kMaxImageSide) + " pixels");
  if (height < 1 || height > kMaxImageSide)
    throw Error("camera.height: " + std::to_string(height) + ", expected 1.." +
                std::to_string(kMaxImageSide) + " pixels");
  if (!std::isfinite(fx) || fx <= 0.0)
    throw Error("camera.fx: " + number_text(fx) + ", expected a finite focal length > 0 pixels");
  if (!std::isfinite(fy) || fy <= 0.0)
    throw Error("camera.fy: " + number_text(fy) + ", expected a finite focal length > 0 pixels");
  const double cx_lo = -kPrincipalPointSlack * width, cx_hi = (1.0 + kPrincipalPointSlack) * width;
  if (!std::isfinite(cx) || cx < cx_lo || cx > cx_hi)
    throw Error("camera.cx: " + number_text(cx) + ", expected a finite value in [" + number_text(cx_lo) +
                ", " + number_text(cx_hi) + "] pixels for width " + std::to_string(width));
  const double cy_lo = -kPrincipalPointSlack * height, cy_hi = (1.0 + kPrincipalPointSlack) * height;
  if (!std::isfinite(cy) || cy < cy_lo || cy > cy_hi)
    throw Error("camera.cy: " + number_text(cy) + ", expected a finite value in [" + number_text(cy_lo) +
                ", " + number_text(cy_hi) + "] pixels for height " + std::to_string(height));
}

}  // namespace handforge::render
