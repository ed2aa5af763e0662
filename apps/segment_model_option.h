#pragma once
// --segment-model FILE of `annotate fit` and `annotate serve`: a segmentation forest (`handforge
// train --kind segmentation`, thesis §7.6.2) as the annotator's learned foreground. The apps make
// the connection, so the annotator does not depend on the estimators (docs/design.md §1).
#include <filesystem>
#include <string>

#include "annotator/track/frame_annotator.h"
#include "core/error.h"
#include "estimator/eval/hand_segmenter.h"
#include "generator/dataset/dataset_info.h"
#include "generator/formats/layout_io.h"

namespace handforge::apps {

// Sets `foreground` and its name (file + content hash: resume refuses another model) from `path`;
// throws Error naming --segment-model for a missing file or a model of another kind.
inline void use_segment_model(const std::string& path, annotator::ForegroundFunction& foreground, std::string& name) {
  if (std::error_code ec; !std::filesystem::is_regular_file(path, ec))
    throw Error("--segment-model " + path + ": no such file (a model of 'handforge train --kind segmentation')");
  foreground = estimator::HandSegmentation::from_name(path, "--segment-model").custom;
  name = "segmentation forest " + path + " " + generator::fnv1a64_hex(generator::read_file_bytes(path));
}

}  // namespace handforge::apps
