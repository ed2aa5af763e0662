#pragma once
// Fixtures of the public-layout tests: a tiny generated dataset in a format's camera, export and import.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "generator/dataset/dataset_reader.h"
#include "generator/formats/dataset_export.h"
#include "generator/formats/dataset_import.h"
#include "generator/formats/layout_io.h"
#include "tests/generator/batch_support.h"

namespace handforge::generator::testing {

// The CLI helpers every layout test uses (tests/support/cli.h), so `using namespace` brings them.
using handforge::testing::CliResult;
using handforge::testing::expect_error;
using handforge::testing::run_cli;
using handforge::testing::slurp;
using handforge::testing::TempDir;

// `count` frames through the camera preset `camera` (its own noise), forearms and background planes
// on some frames, into `out`.
inline void generate_small(const std::string& out, const std::string& camera, int64_t count = 6,
                           double left_fraction = 0.5) {
  GenerateOptions o = small_run(out, count, 1);
  o.config->camera = camera;
  o.config->sampling.shape.left_fraction = left_fraction;
  generate(o);
}

inline ExportSummary export_to(const std::string& dataset, const std::string& format, const std::string& out,
                               const std::string& depth = "") {
  ExportOptions o;
  o.dataset = dataset;
  o.format = format;
  o.out = out;
  o.depth = depth;
  o.progress = false;
  return export_dataset(o);
}

inline ImportSummary import_from(const std::string& src, const std::string& format, const std::string& out) {
  ImportOptions o;
  o.source = src;
  o.format = format;
  o.out = out;
  o.progress = false;
  return import_dataset(o);
}

// Every frame of a finished native dataset, in order.
inline std::vector<DatasetFrame> read_frames(const std::string& dir) {
  DatasetReader reader(dir);
  std::vector<DatasetFrame> frames;
  DatasetFrame f;
  while (reader.next(f)) frames.push_back(f);
  return frames;
}

inline cv::Mat_<uint16_t> depth_mm(const std::string& dir, const std::string& file, const render::CameraIntrinsics& k) {
  return read_depth_png_mm(dir + "/" + file, k);
}

inline bool same_image(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

// The lines of a text file, without their newlines.
inline std::vector<std::string> lines_of(const std::string& path) {
  std::vector<std::string> lines;
  std::istringstream in(handforge::testing::slurp(path));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace handforge::generator::testing
