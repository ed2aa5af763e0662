#pragma once
// `handforge dataset export DIR --format icvl|nyu|msra|hands2017 --out OUT`: a finished native dataset written
// in a public layout (generator/formats/layout.h, docs/formats.md "Public layouts"), exactly as that
// dataset lays its files out, for training code that reads it.
//   - The dataset's camera must be the format's (require_format_camera): no resampling.
//   - Depth: the noisy depth when the dataset has it, else the clean one (`depth` chooses).
//   - Joints: label files are written when every frame has joints, none when no frame has; frames
//     imported from the same format give back their original label values.
//   - OUT is written as OUT.partial and renamed at the end: a failed or killed export leaves no OUT
//     (a stale OUT.partial is replaced by the next export).
#include <cstdint>
#include <string>
#include <vector>

namespace handforge::generator {

struct ExportOptions {
  std::string dataset;  // finished native dataset folder
  std::string format;   // icvl, nyu, msra, hands2017
  std::string out;      // new (or empty) folder
  std::string depth;    // "clean", "noisy"; empty = noisy when the dataset has noisy depth, else clean
  bool progress = true;
  // Throws Error naming the option: dataset, format and out set, out not the dataset, depth valid.
  void validate() const;
};

struct ExportSummary {
  std::string out, format, depth;
  uint64_t frames = 0;
  bool joints = false;                   // label files written
  std::vector<std::string> label_files;  // relative to out
  double seconds = 0.0;
};

ExportSummary export_dataset(const ExportOptions& options);

}  // namespace handforge::generator
