#include "estimator/eval/dataset_depth.h"

#include "core/error.h"

namespace handforge::estimator {

DepthSource resolve_depth_source(const std::optional<DepthSource>& choice, const generator::DatasetInfo& info,
                                 const std::string& dir) {
  const bool has_noisy = info.noise.kind != render::NoiseKind::kNone;
  if (!choice) return has_noisy ? DepthSource::kNoisy : DepthSource::kClean;
  if (*choice == DepthSource::kNoisy && !has_noisy)
    throw Error(dir + "/dataset.json: noise none, the dataset has no noisy depth (use --depth clean)");
  return *choice;
}

const std::string& depth_file(const generator::DatasetFrame& frame, DepthSource source, const std::string& where) {
  if (source == DepthSource::kNoisy) {
    if (!frame.files.depth_noisy) throw Error(where + ": files.depth_noisy is null, expected a noisy depth file");
    return *frame.files.depth_noisy;
  }
  return frame.files.depth;
}

}  // namespace handforge::estimator
