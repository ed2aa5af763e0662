#pragma once
// `handforge dataset import SRC --format icvl|nyu|msra|hands2017 --out DIR`: a public layout (a real capture or
// an export) as a native dataset (format v1, source "imported:<format>"), for the annotator and the
// estimators. Depth always; joints when the layout's label file exists (converted to the canonical
// 21, see joint_conversion.h, and kept exactly as the file had them in each frame's `source`); no
// part labels, pose, shape or view.
//   - Written through DatasetWriter: atomic per file, resumable (running the same command again
//     after an interruption keeps the complete frames), refused on a folder holding another dataset.
//   - Streams: label files are read line by line (NYU's joint_data.mat in blocks of frames), one
//     frame's depth is in memory at a time.
//   - Bad input (a truncated PNG or .bin, a label line with the wrong number of values, another
//     bit depth or image size) throws one Error naming the file and line; the output folder of a
//     fresh import is removed again, so no partial dataset is left.
#include <atomic>
#include <cstdint>
#include <string>

namespace handforge::generator {

struct ImportOptions {
  std::string source;  // folder of the public layout
  std::string format;  // icvl, nyu, msra, hands2017
  std::string out;     // the native dataset folder (new, empty, or an interrupted import of the same)
  std::string camera;  // camera preset of the capture; empty = the format's own (icvl, nyu, msra, hands2017)
  int nyu_camera = 1;  // NYU: which Kinect's files (depth_<k>_*.png) and joints (camera k of joint_data.mat)
  std::string side = "right";  // ICVL: right or left hands (places the interpolated thumb CMC)
  bool progress = true;
  const std::atomic<bool>* cancel = nullptr;  // set by a signal handler: stop after the current frame
  // Throws Error naming the option: source, format, out set; nyu_camera in 1..3; side right or left.
  void validate() const;
};

struct ImportSummary {
  std::string out, format, camera, fingerprint;
  uint64_t frames = 0;          // frames of the dataset
  uint64_t imported = 0;        // frames converted by this run
  uint64_t kept = 0;            // complete frames found from an interrupted run
  bool joints = false;          // the source had a label file
  bool already_complete = false;
  bool complete = false;        // dataset.json written
  bool stopped_early = false;   // interrupted (cancel): run the same command again to finish
  uint64_t rounded_pixels = 0;  // MSRA depth values that were not whole millimetres (rounded to mm)
  double seconds = 0.0;
};

ImportSummary import_dataset(const ImportOptions& options);

}  // namespace handforge::generator
