// handforge annotate report: a report of an annotation run for the person reviewing it.
#include <iostream>

#include "annotator/report/annotation_report.h"
#include "apps/verb.h"

namespace handforge::apps {
namespace {

using namespace handforge::annotator;

struct ReportArgs {
  std::string data, annotations, out;
  ReportOptions options;
  bool clean = false;
};

const Verb annotate_report_verb("annotate report", [](CLI::App& annotate) {
  auto a = std::make_shared<ReportArgs>();
  auto* cmd = annotate.add_subcommand(
      "report",
      "Summarise an annotations file: FOLDER/report.md (counts, energies, click residuals, flagged frames; with "
      "ground-truth joints in the dataset the mean joint error, occluded-joint error and how many bad frames the "
      "flags catch), metrics.json, energy.png / click_residual.png / error.png per frame, and overlays/<id>.png "
      "of the highest-energy fits (depth | transferred labels | fitted skeleton).");
  cmd->add_option("--data", a->data, "The native dataset that was annotated")->required();
  cmd->add_option("--annotations", a->annotations, "Annotations file written by 'handforge annotate fit'")->required();
  cmd->add_option("--out", a->out, "Report folder (created; files in it are replaced)")->required();
  cmd->add_option("--overlays", a->options.overlays, "Fit pictures of the N highest-energy frames, 0..1000")
      ->default_val(12);
  cmd->add_option("--bad-error-mm", a->options.bad_error_mm,
                  "With ground truth: frames whose mean joint error exceeds this are 'bad' (flag recall is measured "
                  "on them), mm")
      ->default_val(15.0);
  cmd->add_flag("--clean", a->clean, "Show the clean depth even where a frame has a noisy one");
  cmd->callback([a] {
    a->options.noisy = !a->clean;
    const ReportSummary s = write_annotation_report(a->data, a->annotations, a->out, a->options);
    std::cout << s.brief_report() << "\n";
  });
});

}  // namespace
}  // namespace handforge::apps
