#pragma once
// The two halves every public layout implements (icvl_layout.cpp, nyu_layout.cpp, msra_layout.cpp):
// a LayoutWriter that export_dataset() feeds frame by frame, and a LayoutReader that
// import_dataset() pulls frames from. Depth crosses this boundary in whole millimetres (uint16,
// 0 = missing): every layout stores millimetres, so nothing is lost in between.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "generator/dataset/dataset_frame.h"
#include "generator/formats/joint_conversion.h"
#include "generator/formats/public_format.h"
#include "render/hand/shape.h"

namespace handforge::generator {

struct ExportFrame {
  uint64_t position = 0;            // 0-based position in the export (frames.jsonl order)
  cv::Mat_<uint16_t> depth_mm;      // H x W, mm, 0 = missing
  cv::Mat1b labels;                 // H x W part labels, or empty (imported datasets)
  std::optional<CanonicalJoints> xyz_m;  // canonical joints, m, camera frame
  const FrameSource* source = nullptr;   // set when the frame was imported from this same format
};

class LayoutWriter {
 public:
  virtual ~LayoutWriter() = default;
  // Writes the frame's depth file (atomically) and keeps what the label files need.
  virtual void add(const ExportFrame& frame) = 0;
  // Writes the label files (atomically); returns their paths relative to the output folder.
  virtual std::vector<std::string> finish() = 0;
};

// `dir`: the (staging) output folder, created by the caller; `with_joints`: write label files (all
// frames then carry joints); `camera`: the format's camera.
std::unique_ptr<LayoutWriter> make_layout_writer(PublicFormat format, const std::string& dir,
                                                 const render::CameraIntrinsics& camera, bool with_joints);

struct ImportedFrame {
  cv::Mat_<uint16_t> depth_mm;          // H x W, mm (empty when next() was told not to decode)
  FrameSource source;                   // file, joints as in the label file, box
  std::optional<CanonicalJoints> xyz_m; // canonical joints (m, camera frame) when labelled
  int64_t sequence = -1, frame_in_sequence = -1;  // ICVL folder, MSRA subject/gesture
  uint64_t rounded_pixels = 0;          // MSRA: depth values that were not whole mm (rounded)
};

class LayoutReader {
 public:
  virtual ~LayoutReader() = default;
  virtual uint64_t count() const = 0;      // frames in the source, known up front
  virtual bool has_joints() const = 0;     // the source has a label file
  // Identity of the source for the dataset fingerprint (files found, options).
  virtual nlohmann::json description() const = 0;
  // The next frame in order; `decode` = false skips reading the depth file (resumed frames).
  // Throws Error naming the file (and line) of bad input. False at the end.
  virtual bool next(ImportedFrame& frame, bool decode) = 0;
};

struct LayoutReaderOptions {
  int nyu_camera = 1;  // NYU: which of the three Kinects (depth_<k>_*.png, joint_data.mat camera k)
  render::Side side = render::Side::kRight;  // ICVL: the hand's side, for the thumb CMC (joint_conversion.h)
};

// Opens the source folder `src` of `format`; `camera` is the dataset camera the frames are read with
// (image size checked per file; uvd <-> xyz through its intrinsics).
std::unique_ptr<LayoutReader> make_layout_reader(PublicFormat format, const std::string& src,
                                                 const render::CameraIntrinsics& camera,
                                                 const LayoutReaderOptions& options);

}  // namespace handforge::generator
