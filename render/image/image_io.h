#pragma once
// Image files (docs/design.md §3): 16-bit depth PNG in millimetres, 8-bit label PNG, RGB preview
// PNG, and a multi-channel EXR with intrinsics and frame metadata as attributes. Every write is
// atomic (name.tmp, then rename). The grey depth and label PNGs are encoded by
// render/image/png_encoder.h (libdeflate): at hand-image sizes the PNG encoder is a quarter of a
// generated frame (docs/design.md §9, docs/PERFORMANCE.md "Generation"); everything else is written
// and everything is read through OpenImageIO. Readers reject a wrong bit depth, channel count,
// truncated or corrupt file with a one-line Error naming the file, e.g. "depth.png: 8-bit image,
// expected 16-bit millimetres".
#include <opencv2/core.hpp>
#include <string>

#include "render/camera/camera.h"

namespace handforge::render {

// Depth (m) to millimetres: round to nearest, clamp to 65535, 0 stays 0 (missing), and a positive
// depth below 0.5 mm becomes 1 mm so that it is not mistaken for missing. Throws Error naming
// `what` on NaN, infinite or negative depth.
cv::Mat_<uint16_t> depth_to_millimetres(const cv::Mat1f& depth_m, const std::string& what);

// Readers check the file before decoding it (docs/reliability.md): a regular file within the image
// size limit (core/checked_file.h), a header of at most kMaxImagePixels pixels and, when `expected`
// is not empty (the camera's width x height), of exactly that size, so that a header claiming
// 20000x20000 pixels is refused before any pixel is decoded.
inline constexpr int64_t kMaxImagePixels = int64_t{16384} * 16384;

// depth_m: H x W, m, 0 = missing. Single-channel 16-bit PNG in mm.
void write_depth_png(const std::string& path, const cv::Mat1f& depth_m);
// H x W depth in m (mm / 1000; 0 = missing). Requires a single-channel 16-bit image.
cv::Mat1f read_depth_png(const std::string& path, cv::Size expected = {});
// The camera's image size, the `expected` size of the readers.
inline cv::Size image_size(const CameraIntrinsics& camera) { return {camera.width, camera.height}; }

// labels: H x W. Single-channel 8-bit PNG.
void write_label_png(const std::string& path, const cv::Mat1b& labels);
cv::Mat1b read_label_png(const std::string& path, cv::Size expected = {});  // requires single-channel 8-bit

// amodal: H x W amodal part mask (render/raycast/amodal_mask.h: bit k - 1 = hand part k).
// Single-channel 16-bit PNG of the bits as they are.
void write_amodal_png(const std::string& path, const cv::Mat_<uint16_t>& amodal);
cv::Mat_<uint16_t> read_amodal_png(const std::string& path, cv::Size expected = {});  // requires single-channel 16-bit

// rgb: H x W, channel order R, G, B (not OpenCV's BGR). 8-bit RGB PNG.
void write_rgb_png(const std::string& path, const cv::Mat3b& rgb);

// One rendered frame as a multi-channel EXR: channels Z (float, m, 0 = missing), label and mask
// (half floats holding the integer values exactly), attributes handforge:fx, :fy, :cx, :cy (double,
// pixels), handforge:width, :height (int) and handforge:frame (a JSON string: pose, shape, ...).
struct ExrFrame {
  cv::Mat1f depth;           // H x W, m
  cv::Mat1b labels;          // H x W
  cv::Mat1b mask;            // H x W (0 / 255)
  CameraIntrinsics camera;   // must match the image size
  std::string frame_json;    // free-form metadata, typically {"pose": ..., "shape": ...}
};
void write_exr(const std::string& path, const ExrFrame& frame);
// Requires the Z, label and mask channels and the handforge: intrinsics attributes.
ExrFrame read_exr(const std::string& path, cv::Size expected = {});

}  // namespace handforge::render
