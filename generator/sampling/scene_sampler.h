#pragma once
// Optional scene parts of a frame (docs/design.md §6: optional forearm, background plane): only their
// sampled parameters; the renderer builds the geometry.
#include <Eigen/Core>
#include <optional>

#include "generator/sampling/random.h"
#include "generator/sampling/range.h"
#include "render/hand/shape.h"
#include "render/raycast/forearm.h"

namespace handforge::generator {

struct ForearmOptions {
  double probability = 0.5;         // chance that a frame shows a forearm, [0, 1]
  Range length_m{0.05, 0.20};       // m, visible forearm length from the wrist
  Range flexion_deg{-30.0, 30.0};   // deg, wrist flexion (> 0: hand bent towards the palm side)
  Range deviation_deg{-15.0, 15.0}; // deg, wrist deviation (> 0: radial, towards the thumb)

  bool operator==(const ForearmOptions&) const = default;
  // Throws Error naming the field (forearm.<field>): probability in [0, 1], length within
  // [0, 0.5] m, flexion within [-80, 80] deg, deviation within [-40, 40] deg.
  void validate() const;
};

// The forearm's parameters and geometry belong to the renderer (render/raycast/forearm.h).
using render::ForearmParams;
using render::forearm_direction;

struct BackgroundOptions {
  double probability = 0.0;   // chance of a background plane, [0, 1]
  Range gap_m{0.05, 0.50};    // m, plane depth behind the farthest point of hand and forearm

  bool operator==(const BackgroundOptions&) const = default;
  // Throws Error naming the field (background.<field>): probability in [0, 1], gap within
  // [0, 20] m.
  void validate() const;
};

struct SceneParts {
  bool forearm = false;
  ForearmParams forearm_params;             // all 0 when there is no forearm
  std::optional<double> background_gap_m;   // the plane's gap behind the hand, when present
};

// Forearm on/off and parameters, background on/off and gap, in that order from rng.
SceneParts draw_scene_parts(const ForearmOptions& forearm, const BackgroundOptions& background,
                            Rng& rng);

}  // namespace handforge::generator
