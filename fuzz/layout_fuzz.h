#pragma once
// The public-layout import path (generator/formats/layout.h) under fuzzing: a folder of one layout
// with a valid one-frame capture written by the layout's own writer, in which the input replaces
// either the label file or the frame's depth file (the input's first byte chooses), then every frame
// read and decoded as `dataset import` does.
#include <opencv2/core.hpp>

#include "fuzz/fuzz_support.h"
#include "generator/formats/layout.h"
#include "render/sensor/camera_presets.h"

namespace handforge::fuzz {

struct LayoutFiles {
  generator::PublicFormat format;
  std::string labels;  // the label file, relative to the folder
};

// The frame's depth file of a capture (the one .png or .bin).
inline std::string depth_file(const std::vector<std::pair<std::string, std::string>>& capture) {
  for (const auto& [name, bytes] : capture)
    if (name.size() > 4 && (name.ends_with(".png") || name.ends_with(".bin"))) return name;
  throw Error("fuzz capture: no depth file written");
}

// Reads every frame (at most a few hundred: a fuzzed count must not turn into a long run).
inline void read_layout(generator::PublicFormat format, const std::string& dir) {
  const render::CameraIntrinsics camera =
      render::camera_preset(generator::format_camera_preset(format)).intrinsics;
  const auto reader = generator::make_layout_reader(format, dir, camera, {});
  generator::ImportedFrame frame;
  for (int i = 0; i < 256 && reader->next(frame, true); ++i) {
  }
}

// Byte contents of the layout's files for one labelled frame: the palm-down mean pose is not needed,
// any finite joints do; depth: a square of 500 mm in the middle of the image.
inline std::vector<std::pair<std::string, std::string>> valid_capture(const LayoutFiles& files, Scratch& scratch) {
  const auto& dir = scratch.reset();
  const render::CameraIntrinsics camera =
      render::camera_preset(generator::format_camera_preset(files.format)).intrinsics;
  auto writer = generator::make_layout_writer(files.format, dir.string(), camera, true);
  generator::ExportFrame frame;
  frame.depth_mm = cv::Mat_<uint16_t>::zeros(camera.height, camera.width);
  frame.depth_mm(cv::Rect(camera.width / 2 - 20, camera.height / 2 - 20, 40, 40)) = 500;
  generator::CanonicalJoints joints;
  for (int j = 0; j < static_cast<int>(joints.size()); ++j) joints[j] = Eigen::Vector3d(0.01 * j, 0.005 * j, 0.5);
  frame.xyz_m = joints;
  writer->add(frame);
  writer->finish();
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    out.emplace_back(std::filesystem::relative(e.path(), dir).string(),
                     std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
  }
  return out;
}

// One input: byte 0 even = the rest replaces the label file, odd = it replaces the depth file.
inline void fuzz_layout(const LayoutFiles& files, const uint8_t* data, size_t size) {
  static Scratch scratch;
  static const auto capture = valid_capture(files, scratch);
  static const std::string depth = depth_file(capture);
  if (size == 0) return;
  const std::string& replaced = data[0] % 2 == 0 ? files.labels : depth;
  scratch.reset();
  for (const auto& [name, bytes] : capture)
    if (name != replaced) scratch.write(name, bytes);
  scratch.write(replaced, as_text(data + 1, size - 1));
  expect_errors_only([&] { read_layout(files.format, scratch.dir().string()); });
}

}  // namespace handforge::fuzz
