#pragma once
// --samples, --hypotheses, --bone-points, --finger-golden, --wrist-draws and --blend, HSO's
// test-time search options, shared by the verbs that estimate (run, eval, bench estimate):
// estimator/hsf/hierarchical_sampling_forest.h, HsoOptions.
#include <CLI/CLI.hpp>
#include <string>

#include "estimator/hsf/hierarchical_sampling_forest.h"

namespace handforge::apps {

struct HsoFlags {
  estimator::HsoOverrides values;

  void add_to(CLI::App& cmd) {
    estimator::HsoOverrides& v = values;
    cmd.add_option("--samples", v.samples,
                   "hsf models: samples M drawn per kinematic node and ranked by the silver energy (1..1000; 0 = the model's)")
        ->capture_default_str();
    cmd.add_option("--hypotheses", v.hypotheses,
                   "hsf models: full pose hypotheses N ranked by the golden energy (1..1000; 0 = the model's)")
        ->capture_default_str();
    cmd.add_option("--bone-points", v.bone_points,
                   "hsf models: silver-energy points scored inside each bone besides the joints (0..16; -1 = not given: 0, "
                   "the thesis' joints only)")
        ->capture_default_str();
    cmd.add_option("--finger-golden", v.finger_golden,
                   "hsf models: weight of the finger-level golden energy added to the silver energy of finger samples "
                   "(0..100; -1 = not given: 0, the thesis' silver energy alone)")
        ->capture_default_str();
    cmd.add_option("--wrist-draws", v.wrist_draws,
                   "hsf models: distinct draws K of the wrist layers among the N hypotheses; hypothesis n >= K reuses "
                   "hypothesis (n mod K)'s wrist and palm rotation and draws only its fingers (1..N; 0 = N: every "
                   "hypothesis draws its own, the thesis' search)")
        ->capture_default_str();
    cmd.add_option("--blend", v.blend,
                   "hsf models: the joints are the mean of the N hypotheses' joints weighted by exp(-(E - E_best) / "
                   "(R E_best)), E the golden energy, for R = this value (0..10; recommended 0.08; -1 = not given: 0, "
                   "the thesis' best hypothesis alone)")
        ->capture_default_str();
  }

  void apply_to(estimator::Estimator& estimator, const std::string& model_path) const {
    estimator::apply_hso_overrides(estimator, values, model_path);
  }
};

}  // namespace handforge::apps
