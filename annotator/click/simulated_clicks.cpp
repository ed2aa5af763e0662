#include "annotator/click/simulated_clicks.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/sampling/random.h"

namespace handforge::annotator {

void SimulatedClickOptions::validate() const {
  if (!(noise_px >= 0.0 && std::isfinite(noise_px)))
    throw Error("--noise-px " + std::to_string(noise_px) + ": expected >= 0 pixels");
  if (every < 1) throw Error("--every 0: expected at least 1");
}

std::vector<FrameClicks> simulate_clicks(const std::string& dir, const SimulatedClickOptions& o,
                                         SimulatedClickSummary* summary) {
  o.validate();
  generator::DatasetReader reader(dir);
  const render::CameraIntrinsics& cam = reader.info().camera;
  SimulatedClickSummary s;
  std::vector<FrameClicks> out;
  uint64_t position = 0;
  for (generator::DatasetFrame f; reader.next(f); ++position) {
    const uint64_t at = f.frame_in_sequence >= 0 ? static_cast<uint64_t>(f.frame_in_sequence) : position;
    if (at % o.every != 0) continue;
    if (!f.joints) {
      ++s.without_truth;
      continue;
    }
    generator::Rng rng(generator::frame_seed(o.seed, f.index));
    FrameClicks c;
    c.frame = f.id;
    for (int j = 0; j < render::kJointCount; ++j) {
      const Eigen::Vector3d& uvd = f.joints->uvd[j];
      // Both draws happen for every joint, so one joint's visibility never shifts another's noise.
      const double du = rng.normal(0.0, 1.0) * o.noise_px, dv = rng.normal(0.0, 1.0) * o.noise_px;
      if (!std::isfinite(uvd.x()) || !std::isfinite(uvd.y())) continue;
      if (uvd.x() < -0.5 || uvd.y() < -0.5 || uvd.x() >= cam.width - 0.5 || uvd.y() >= cam.height - 0.5) continue;
      const bool visible = f.joints->visible ? (*f.joints->visible)[j] : true;
      if (!visible && !o.occluded) continue;
      Click k;
      k.u = std::clamp(uvd.x() + du, 0.0, cam.width - 1.0);
      k.v = std::clamp(uvd.y() + dv, 0.0, cam.height - 1.0);
      k.visible = visible;
      c.joints[j] = k;
      (visible ? s.visible : s.occluded)++;
    }
    ++s.frames;
    out.push_back(std::move(c));
  }
  if (summary) *summary = s;
  return out;
}

}  // namespace handforge::annotator
