// handforge annotate simulate-clicks: clicks a person would give, simulated from a dataset's ground
// truth, for reproducible accuracy studies (docs/annotator.md).
#include <iostream>

#include "annotator/click/simulated_clicks.h"
#include "apps/verb.h"

namespace handforge::apps {
namespace {

using namespace handforge::annotator;

struct SimulateArgs {
  std::string data, out;
  SimulatedClickOptions options;
  bool visible_only = false;
};

const Verb annotate_simulate_clicks_verb("annotate simulate-clicks", [](CLI::App& annotate) {
  auto a = std::make_shared<SimulateArgs>();
  auto* cmd = annotate.add_subcommand(
      "simulate-clicks",
      "Write a clicks file for a dataset with ground-truth joints: every joint of every K-th frame clicked at its "
      "true pixel plus Gaussian noise, visible joints (frames.jsonl 'visible') as left clicks, occluded ones as "
      "right clicks. Deterministic for a seed.");
  cmd->add_option("--data", a->data, "Native dataset with joints (e.g. from 'handforge generate')")->required();
  cmd->add_option("--out", a->out, "Clicks file to write (JSONL, docs/annotator.md)")->required();
  cmd->add_option("--noise-px", a->options.noise_px, "Standard deviation of each click coordinate, px")->default_val(2.0);
  cmd->add_option("--every", a->options.every,
                  "Click frames whose frame_in_sequence (or position, outside sequences) is a multiple of K")
      ->default_val(1);
  cmd->add_flag("--visible-only", a->visible_only, "Click only the visible joints");
  cmd->add_option("--seed", a->options.seed, "Seed of the click noise")->default_val(1);
  cmd->callback([a] {
    a->options.occluded = !a->visible_only;
    SimulatedClickSummary s;
    const auto clicks = simulate_clicks(a->data, a->options, &s);
    write_clicks_file(a->out, clicks);
    std::cout << "simulated clicks on " << s.frames << " frames (" << s.visible << " visible, " << s.occluded
              << " occluded)" << (s.without_truth ? ", " + std::to_string(s.without_truth) + " frames without joints skipped" : "")
              << "\n  " << a->out << "\n";
  });
});

}  // namespace
}  // namespace handforge::apps
