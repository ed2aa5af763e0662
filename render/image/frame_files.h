#pragma once
// The files of one rendered frame (the `render` verb's output; docs/design.md §3 conventions):
//   PREFIX.depth.png    16-bit depth in mm (the noisy depth when noise was applied)
//   PREFIX.label.png    8-bit part labels (clean ground truth)
//   PREFIX.exr          Z (m), label, mask + intrinsics and the frame JSON as attributes
//   PREFIX.json         camera, pose, shape, noise and the 21 joints (xyz m, uvd px/px/mm, visible)
//   PREFIX.preview.png  depth | labels | skeleton, side by side
// Every file is written atomically.
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "render/camera/camera.h"
#include "render/hand/pose.h"
#include "render/hand/shape.h"
#include "render/raycast/hand_renderer.h"

namespace handforge::render {

struct FrameRecord {
  std::string camera_name;                // preset name, or "custom"
  CameraIntrinsics camera;
  HandPose pose;                          // as rendered (camera frame)
  std::optional<HandShape> shape;         // nullopt for a non-parametric (imported) model
  std::string model_source;               // model file
  nlohmann::json noise = {{"kind", "none"}};  // noise kind, seed, ...
  const HandRenderResult* result = nullptr;   // joints, visibility, clean images
  const cv::Mat1f* depth = nullptr;           // the depth to write (noisy or clean), m
};

// JSON document of a frame (what PREFIX.json holds; the EXR's handforge:frame attribute is the same
// document without the joints).
nlohmann::json frame_json(const FrameRecord& frame);

// Writes the five files (creating the prefix's directory if needed); returns their paths in the order listed above. Throws Error naming the
// file that failed.
std::array<std::string, 5> write_frame_files(const std::string& prefix, const FrameRecord& frame);

}  // namespace handforge::render
