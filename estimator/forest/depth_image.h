#pragma once
// Depth images as the forest's features read them (eq. 3.12 / 6.3): every probe that falls outside
// the image or on missing depth (0) reads as one large constant depth, kBackgroundDepthM, so a
// feature never sees "no value" and a probe beyond the hand looks like far background (Shotton et
// al. 2011). Two views with the same probe semantics:
//   DepthMatView  — a whole cv::Mat1f frame (test time),
//   DepthCrop     — the bounding box of a frame's non-missing pixels in millimetres (training: a
//                   segmented 320x240 hand is ~100x100 px, so 20K frames fit in memory; a probe
//                   outside the box reads the same constant it would read in the full frame).
// Both return identical values for the same frame: crop depth is the PNG's millimetres, and
// DepthMatView frames read from that PNG hold exactly mm / 1000 as float.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace handforge::estimator {

// Depth a probe reads outside the image or on missing depth (m).
inline constexpr float kBackgroundDepthM = 10.0f;

class DepthMatView {
 public:
  // depth_m: H x W, m, 0 = missing. The Mat must outlive the view.
  explicit DepthMatView(const cv::Mat1f& depth_m) : depth_(&depth_m) {}
  int width() const { return depth_->cols; }
  int height() const { return depth_->rows; }
  float at(int u, int v) const {
    if (u < 0 || v < 0 || u >= depth_->cols || v >= depth_->rows) return kBackgroundDepthM;
    const float z = (*depth_)(v, u);
    return z > 0.0f ? z : kBackgroundDepthM;
  }

 private:
  const cv::Mat1f* depth_;
};

class DepthCrop {
 public:
  DepthCrop() = default;
  // The bounding box of depth_m's non-missing pixels, stored as rounded millimetres (depth_m is
  // expected to hold whole millimetres, as read from a 16-bit PNG). An empty frame gives an empty crop.
  static DepthCrop from_depth(const cv::Mat1f& depth_m);

  float at(int u, int v) const {
    const int x = u - u0_, y = v - v0_;
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return kBackgroundDepthM;
    const uint16_t mm = mm_[static_cast<size_t>(y) * width_ + x];
    return mm ? static_cast<float>(mm) * 0.001f : kBackgroundDepthM;
  }
  int u0() const { return u0_; }
  int v0() const { return v0_; }
  int width() const { return width_; }
  int height() const { return height_; }
  size_t bytes() const { return mm_.size() * sizeof(uint16_t); }

 private:
  int u0_ = 0, v0_ = 0, width_ = 0, height_ = 0;
  std::vector<uint16_t> mm_;
};

}  // namespace handforge::estimator
