#include "generator/sampling/scene_sampler.h"

#include <cmath>
#include <numbers>

namespace handforge::generator {

void ForearmOptions::validate() const {
  check_value("forearm.probability", probability, 0.0, 1.0);
  check_range("forearm.length_m", length_m, 0.0, 0.5, "m");
  check_range("forearm.flexion_deg", flexion_deg, -80.0, 80.0, "deg");
  check_range("forearm.deviation_deg", deviation_deg, -40.0, 40.0, "deg");
}

void BackgroundOptions::validate() const {
  check_value("background.probability", probability, 0.0, 1.0);
  check_range("background.gap_m", gap_m, 0.0, 20.0, "m");
}

SceneParts draw_scene_parts(const ForearmOptions& fo, const BackgroundOptions& bo, Rng& rng) {
  SceneParts s;
  // Every draw is made whether or not the part is present, so toggling one probability does not
  // shift the other parameters.
  const bool forearm = rng.bernoulli(fo.probability);
  ForearmParams p;
  p.length_m = rng.uniform(fo.length_m.min, fo.length_m.max);
  p.flexion_deg = rng.uniform(fo.flexion_deg.min, fo.flexion_deg.max);
  p.deviation_deg = rng.uniform(fo.deviation_deg.min, fo.deviation_deg.max);
  if (forearm) {
    s.forearm = true;
    s.forearm_params = p;
  }
  const bool background = rng.bernoulli(bo.probability);
  const double gap = rng.uniform(bo.gap_m.min, bo.gap_m.max);
  if (background) s.background_gap_m = gap;
  return s;
}

}  // namespace handforge::generator
