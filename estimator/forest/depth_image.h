#pragma once
// Depth images as the forest's features read them (eq. 3.12 / 6.3): every probe that falls outside
// the image or on missing depth (0) reads as one large constant depth, kBackgroundDepthM, so a
// feature never sees "no value" and a probe beyond the hand looks like far background (Shotton et
// al. 2011). Two views with the same probe semantics:
//   DepthMatView  — a whole cv::Mat1f frame (test time),
//   DepthCrop     — a frame's non-missing pixels in millimetres, row by row from a row's first to
//                   its last such pixel (training: a segmented 320x240 hand spans ~100 rows and
//                   fills about half of its bounding box, so 320K frames fit in memory,
//                   docs/reproduction/scaling.md; a probe outside the spans reads the same constant
//                   it would read in the full frame).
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
  // The non-missing pixels of depth_m, stored as rounded millimetres (depth_m is expected to hold
  // whole millimetres, as read from a 16-bit PNG). An empty frame gives an empty crop.
  static DepthCrop from_depth(const cv::Mat1f& depth_m);

  float at(int u, int v) const {
    const int y = v - v0_;
    if (y < 0 || y >= static_cast<int>(rows_.size())) return kBackgroundDepthM;
    const Row& row = rows_[static_cast<size_t>(y)];
    const int x = u - row.u0;
    if (x < 0 || x >= row.width) return kBackgroundDepthM;
    const uint16_t mm = mm_[row.offset + static_cast<uint32_t>(x)];
    return mm ? static_cast<float>(mm) * 0.001f : kBackgroundDepthM;
  }
  // Heap bytes held: the spans' millimetres and the rows' table.
  size_t bytes() const { return mm_.size() * sizeof(uint16_t) + rows_.size() * sizeof(Row); }

 private:
  struct Row {
    uint32_t offset = 0;  // first millimetre of the row's span in mm_
    int16_t u0 = 0;       // column of its first pixel
    uint16_t width = 0;   // 0: no pixel in the row
  };
  int v0_ = 0;
  std::vector<Row> rows_;  // rows v0_ .. v0_ + rows_.size() - 1
  std::vector<uint16_t> mm_;
};

}  // namespace handforge::estimator
