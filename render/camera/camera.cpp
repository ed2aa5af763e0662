#include "render/camera/camera.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/number_text.h"

namespace handforge::render {

namespace {
// How far outside the image the principal point may lie, in image sizes: a cropped or shifted
// sensor window moves it off-centre, but a point several images away is a typo (e.g. cx in mm).
constexpr double kPrincipalPointSlack = 3.0;
// Focal lengths in image sizes (f / width for fx, f / height for fy): 0.05 is a field of view of
// 169 degrees, wider than any depth sensor's; 1000 is 0.06 degrees. Outside, a value is a typo
// (e.g. in metres), and the rays of a near-zero focal length overflow the ray caster (Embree asserts
// on directions beyond float range).
constexpr double kMinFocalPerSide = 0.05;
constexpr double kMaxFocalPerSide = 1000.0;

void validate_focal(double f, int side, const char* field, const char* side_name) {
  const double lo = kMinFocalPerSide * side, hi = kMaxFocalPerSide * side;
  if (!std::isfinite(f) || f < lo || f > hi)
    throw Error(std::string("camera.") + field + ": " + number_text(f) + ", expected a finite focal length in [" +
                number_text(lo) + ", " + number_text(hi) + "] pixels for " + side_name + " " + std::to_string(side) +
                " (" + number_text(kMinFocalPerSide) + " to " + number_text(kMaxFocalPerSide) + " image " + side_name +
                "s)");
}

}  // namespace

void CameraIntrinsics::validate() const {
  if (width < 1 || width > kMaxSide)
    throw Error("camera.width: " + std::to_string(width) + ", expected 1.." +
                std::to_string(kMaxSide) + " pixels");
  if (height < 1 || height > kMaxSide)
    throw Error("camera.height: " + std::to_string(height) + ", expected 1.." +
                std::to_string(kMaxSide) + " pixels");
  validate_focal(fx, width, "fx", "width");
  validate_focal(fy, height, "fy", "height");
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
