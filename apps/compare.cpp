// handforge compare: several evaluations (handforge eval --json outputs or report metrics.json
// files) in one table and one set of plots (estimator/eval/evaluation_comparison.h).
#include <cstdio>

#include "apps/verb.h"
#include "estimator/eval/evaluation_comparison.h"

namespace handforge::apps {
namespace {

struct CompareArgs {
  std::vector<std::string> runs;
  std::string out, title = "Comparison";
  bool quiet = false;
};

const Verb compare_verb("compare", [](CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  auto* cmd = app.add_subcommand(
      "compare",
      "Put several evaluations side by side: a Markdown table (mean error eq. 4.2, mean max error eq. 4.3, frames within "
      "20/40/60/80 mm eq. 4.5), the fraction-within curves of all runs in one plot and the per-joint errors as grouped "
      "bars. Writes OUT/compare.md, compare.json, fraction_within.{png,svg}, joint_errors.{png,svg}; prints the table.");
  cmd->add_option("--run", a->runs, "NAME=FILE, repeated: FILE is 'handforge eval --json' output or a report's metrics.json")
      ->required();
  cmd->add_option("--out", a->out, "Output folder")->required();
  cmd->add_option("--title", a->title, "Title of the table")->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "Do not print the table");
  cmd->callback([a] {
    std::vector<estimator::ComparedRun> runs;
    for (const auto& r : a->runs) runs.push_back(estimator::read_compared_run(r));
    const std::string md = estimator::write_comparison(runs, a->title, a->out);
    if (!a->quiet) std::printf("%swrote %s/compare.md\n", md.c_str(), a->out.c_str());
  });
});

}  // namespace
}  // namespace handforge::apps
