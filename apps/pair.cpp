// handforge pair: real-synthetic pairs from an annotation run (thesis §4.1.1 "Pairing data", Fig. 4.2).
#include <iostream>

#include "annotator/pair/pair_dataset.h"
#include "apps/verb.h"

namespace handforge::apps {
namespace {

using namespace handforge::annotator;

struct PairArgs {
  std::string data, annotations, out;
  PairOptions options;
  bool clean = false, quiet = false;
};

const Verb pair_verb("pair", [](CLI::App& app) {
  auto a = std::make_shared<PairArgs>();
  auto* cmd = app.add_subcommand(
      "pair",
      "Re-render every annotated real frame at its fitted pose and shape with the same camera and store both "
      "(thesis Fig. 4.2): PAIRS/real/ (real depth, transferred labels, fitted joints) and PAIRS/synthetic/ "
      "(rendered depth and labels) as native datasets whose frame i form pair i, PAIRS/pairs.jsonl (pair -> "
      "source frame) and PAIRS/preview.png (real | synthetic). Flagged frames are left out unless "
      "--include-flagged. Resumable; atomic.");
  cmd->add_option("--data", a->data, "The annotated native dataset")->required();
  cmd->add_option("--annotations", a->annotations, "Annotations file of 'handforge annotate fit' (with label maps)")
      ->required();
  cmd->add_option("--out", a->out, "Output folder PAIRS (new, or an interrupted run of the same)")->required();
  cmd->add_flag("--include-flagged", a->options.include_flagged, "Also pair frames flagged for review");
  cmd->add_option("--model", a->options.model, "Hand model file (default: the bundled default hand)");
  cmd->add_option("--preview-frames", a->options.preview_frames, "Pairs on the preview sheet, 0 = none")->default_val(8);
  cmd->add_flag("--clean", a->clean, "Real half: the clean depth even where a frame has a noisy one");
  cmd->add_flag("--quiet", a->quiet, "No progress and no summary");
  cmd->callback([a] {
    a->options.noisy = !a->clean;
    a->options.progress = !a->quiet;
    const PairSummary s = write_pairs(a->data, a->annotations, a->out, a->options);
    if (!a->quiet) std::cout << s.brief_report() << "\n";
  });
});

}  // namespace
}  // namespace handforge::apps
