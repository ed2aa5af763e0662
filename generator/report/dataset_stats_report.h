#pragma once
// The report of `handforge dataset stats DIR --out FOLDER`: PNG charts of a dataset's coverage
// (plot.h) and a stats.md that embeds them beside the numbers, plus stats.json (the --json
// document). Charts, each written only when the dataset has the data for it:
//   viewpoints.png        heatmap of frames per view class: rows roll x pitch bins, columns yaw bins
//                         (the 3 x 5 x 9 grid of thesis §5.4.1)
//   view_angles.png       fraction of frames per 10 deg bin of roll, pitch, yaw and in-plane angle
//   angle_histograms.png  heatmap: per joint angle, frames per twentieth of its anatomical range
//   angle_coverage.png    per joint angle, the fraction of its limit range the dataset spans
//   palm_depth.png        histogram of the palm centre's depth (all frames)
//   pixel_depth.png       histogram of clean depth pixels (the sampled frames)
//   joint_visibility.png  per joint, the fraction of frames in which it is visible
// Every file is written atomically; the same stats give the same bytes.
#include <string>
#include <vector>

#include "generator/dataset/dataset_stats.h"
#include "generator/report/chart.h"

namespace handforge::generator {

struct StatsReportSummary {
  std::string folder;
  std::vector<std::string> files;  // names inside folder, in writing order (stats.md last)
};

// The charts the report draws (file name without folder -> chart), in report order.
std::vector<std::pair<std::string, Chart>> dataset_stats_charts(const DatasetStats& stats);

// Creates `folder` if needed. Throws Error naming the file that cannot be written.
StatsReportSummary write_dataset_stats_report(const DatasetStats& stats, const std::string& folder);

}  // namespace handforge::generator
