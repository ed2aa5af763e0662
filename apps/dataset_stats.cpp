// handforge dataset stats: what a dataset covers (viewpoints, joint angles, shapes, depth), as a
// table, as JSON, or as a folder of PNG charts with a stats.md (generator/dataset/dataset_stats.h,
// generator/report/dataset_stats_report.h).
#include <iostream>

#include "apps/verb.h"
#include "generator/dataset/dataset_stats.h"
#include "generator/report/dataset_stats_report.h"

namespace handforge::apps {
namespace {

using namespace handforge::generator;

struct StatsArgs {
  std::string dir, out;
  bool json = false, quiet = false;
  DatasetStatsOptions options;
};

const Verb dataset_stats_verb("dataset stats", [](CLI::App& dataset) {
  auto a = std::make_shared<StatsArgs>();
  auto* stats = dataset.add_subcommand(
      "stats",
      "Statistics of a native dataset in one streaming pass: frame counts (right/left, forearm, "
      "background, ground truth present), the histogram over the 135 view classes and roll/pitch/yaw/"
      "in-plane distributions, every joint angle against its anatomical limits, shape parameters, palm "
      "depth, joint visibility, and from the images of a sampled subset of frames the depth range and "
      "the noisy depth's missing pixels. Frames without labels, joints or pose (imported captures) are "
      "counted and skipped by the sections that need them.");
  stats->add_option("DIR", a->dir, "Dataset folder (native layout)")->required();
  stats->add_option("--out", a->out,
                    "Also write a report folder: PNG charts (viewpoints, view angles, joint-angle histograms "
                    "and coverage, palm and pixel depth, joint visibility), stats.json and stats.md embedding them");
  stats->add_flag("--json", a->json, "Print the statistics as JSON instead of the table");
  stats->add_option("--images", a->options.image_frames,
                    "Frames whose images are read (evenly spaced) for depth range and missing pixels; 0 = all")
      ->default_val(a->options.image_frames);
  stats->add_flag("--quiet", a->quiet, "No progress bar");
  stats->callback([a] {
    a->options.progress = !a->quiet;
    const DatasetStats s = compute_dataset_stats(a->dir, a->options);
    if (a->json)
      std::cout << dataset_stats_to_json(s).dump(2) << "\n";
    else
      std::cout << format_dataset_stats(s);
    if (!a->out.empty()) {
      const StatsReportSummary r = write_dataset_stats_report(s, a->out);
      (a->json ? std::cerr : std::cout) << "report: " << a->out << "/stats.md (" << r.files.size() << " files)\n";
    }
  });
});

}  // namespace
}  // namespace handforge::apps
