#pragma once
// Depth under a click (docs/design.md §7 step 2: "visible joints are (u, v) plus depth read at that pixel
// -> 3D"). A click lands within a pixel or two of the joint, often on a silhouette edge or a hole of
// the sensor, so the depth is read robustly from the neighbourhood: the median of the valid depths
// within `radius_px` that belong to one surface (within `surface_band_m` of its nearest depth).
// Which surface: the one under the click itself (its pixel's depth, or the nearest valid depth of the
// window when that pixel is missing), unless a surface more than `background_jump_m` nearer lies in
// the window -- then the click fell just beside a finger onto what is behind it, and the nearer
// surface is read. So a click beside a finger reads the finger, not the wall behind it, and a click
// on a finger next to a nearer finger (a few cm in front) reads the clicked finger.
#include <optional>

#include <opencv2/core.hpp>

namespace handforge::annotator {

struct ClickDepthOptions {
  int radius_px = 2;             // square window of (2r + 1)^2 pixels around the click
  double surface_band_m = 0.02;  // depths this far behind a surface's nearest one count as it
  double background_jump_m = 0.05;  // a surface this much nearer than the clicked pixel's wins
};

// depth_m: H x W, m, 0 = missing; (u, v): the click in pixels (camera.h convention: pixel centres at
// integers). nullopt when the click is outside the image or no valid depth lies in the window.
std::optional<double> click_depth(const cv::Mat1f& depth_m, double u, double v,
                                  const ClickDepthOptions& options = {});

}  // namespace handforge::annotator
