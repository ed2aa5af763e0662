#pragma once
// Which depth image of a native dataset frame evaluation and replay read (docs/formats.md): the
// exact rendered depth or the same frame through the sensor noise model (the DepthSource of the
// trainers, estimator/training/training_frames.h). Without an explicit choice the noisy depth is
// taken when the dataset has it, because that is what a sensor would report.
#include <optional>
#include <string>

#include "estimator/training/training_frames.h"
#include "generator/dataset/dataset_frame.h"
#include "generator/dataset/dataset_info.h"

namespace handforge::estimator {

// The choice made concrete for a dataset. Throws Error when noisy depth is asked of a dataset
// generated without noise.
DepthSource resolve_depth_source(const std::optional<DepthSource>& choice, const generator::DatasetInfo& info,
                                 const std::string& dir);

// The frame's depth file, relative to the dataset folder. `where` ("frames.jsonl:12") names the
// frame record in errors.
const std::string& depth_file(const generator::DatasetFrame& frame, DepthSource source, const std::string& where);

}  // namespace handforge::estimator
