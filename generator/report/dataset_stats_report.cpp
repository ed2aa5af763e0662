#include "generator/report/dataset_stats_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "core/number_text.h"
#include "generator/report/plot.h"
#include "generator/report/text_file.h"

namespace handforge::generator {

namespace {

double fraction(uint64_t part, uint64_t whole) {
  return whole ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
}

// Centre of bin `bin` of `steps` over a range, for grid labels.
double bin_centre(const Range& r, int steps, int bin) { return r.min + (r.max - r.min) * (bin + 0.5) / steps; }

Chart viewpoint_chart(const DatasetStats& s) {
  Heatmap h;
  h.rows = kRollSteps * kPitchSteps;
  h.cols = kYawSteps;
  h.values.resize(size_t(h.rows) * h.cols);
  for (int id = 0; id < kViewClassCount; ++id)
    h.values[size_t(class_roll_bin(id) * kPitchSteps + class_pitch_bin(id)) * h.cols + class_yaw_bin(id)] =
        static_cast<double>(s.view_classes[id]);
  for (int r = 0; r < kRollSteps; ++r)
    for (int p = 0; p < kPitchSteps; ++p)
      h.row_labels.push_back(s.view_grid ? "roll " + fixed_text(bin_centre(s.view_grid->roll_deg, kRollSteps, r), 0) + " pitch " +
                                               fixed_text(bin_centre(s.view_grid->pitch_deg, kPitchSteps, p), 0)
                                         : "roll bin " + std::to_string(r) + " pitch bin " + std::to_string(p));
  for (int y = 0; y < kYawSteps; ++y)
    h.col_labels.push_back(s.view_grid ? fixed_text(bin_centre(s.view_grid->yaw_deg, kYawSteps, y), 0) : std::to_string(y));
  h.colour_label = "frames";
  h.annotate = true;
  Chart c;
  uint64_t covered = 0;
  for (uint64_t n : s.view_classes) covered += n > 0;
  c.title = "Frames per view class (" + std::to_string(covered) + " of 135 covered, " + std::to_string(s.outside_grid) +
            " outside the grid)";
  c.x.label = s.view_grid ? "yaw bin centre (deg)" : "yaw bin";
  c.heatmap = std::move(h);
  c.width_px = 720;
  c.height_px = 520;
  return c;
}

LineSeries histogram_series(const std::string& name, const Distribution& d) {
  LineSeries l;
  l.name = name;
  l.markers = true;
  const double total = static_cast<double>(std::max<uint64_t>(1, d.stats.count));
  for (size_t i = 0; i < d.histogram.bins.size(); ++i) {
    l.x.push_back(d.histogram.bin_lo(i) + d.histogram.bin_width() / 2.0);
    l.y.push_back(static_cast<double>(d.histogram.bins[i]) / total);
  }
  return l;
}

Chart view_angle_chart(const DatasetStats& s) {
  Chart c;
  c.title = "Viewpoint angles (" + std::to_string(s.with_view) + " frames)";
  c.x = {"angle (deg), 10 deg bins", -180.0, 180.0};
  c.x.ticks = 9;
  c.y = {"fraction of frames", 0.0, std::nullopt};
  c.lines = {histogram_series("roll", s.roll_deg), histogram_series("pitch", s.pitch_deg),
             histogram_series("yaw", s.yaw_deg)};
  // Without in-plane augmentation every frame is at 0 deg: a spike that would flatten the others.
  if (s.inplane_deg.stats.min == 0.0 && s.inplane_deg.stats.max == 0.0) c.title += ", no in-plane rotation";
  else c.lines.push_back(histogram_series("in-plane", s.inplane_deg));
  return c;
}

// Angles worth drawing: the extra thumb DoF only when a frame used it.
std::vector<int> drawn_angles(const DatasetStats& s) {
  std::vector<int> out;
  for (int a = 0; a < render::kAngleCount; ++a) {
    const AngleCoverage& c = s.angles[a];
    if (a == render::kThumbMcpAbd && c.deg.min == 0.0 && c.deg.max == 0.0) continue;
    out.push_back(a);
  }
  return out;
}

Chart angle_histogram_chart(const DatasetStats& s) {
  const std::vector<int> angles = drawn_angles(s);
  Heatmap h;
  h.rows = static_cast<int>(angles.size());
  h.cols = kAngleHistogramBins;
  for (int a : angles) {
    h.row_labels.push_back(std::string(render::angle_name(a)) + " [" + fixed_text(s.angles[a].limit_min_deg, 0) + ", " +
                           fixed_text(s.angles[a].limit_max_deg, 0) + "]");
    for (uint64_t n : s.angles[a].histogram.bins) h.values.push_back(100.0 * fraction(n, s.with_pose));
  }
  for (int k = 0; k < kAngleHistogramBins; ++k)
    h.col_labels.push_back(k % 5 == 0 ? std::to_string(k * 100 / kAngleHistogramBins) : "");
  h.colour_label = "% of frames";
  Chart c;
  c.title = "Joint angles within their limits (" + std::to_string(s.with_pose) + " poses)";
  c.x.label = "position in the limit range min -> max (%)";
  c.heatmap = std::move(h);
  c.width_px = 760;
  c.height_px = 560;
  return c;
}

Chart angle_coverage_chart(const DatasetStats& s) {
  Chart c;
  c.title = "Fraction of each joint angle's limit range covered";
  c.y = {"% of the limit range", 0.0, 100.0};
  BarSeries b;
  b.name = "observed min .. max";
  for (int a : drawn_angles(s)) {
    c.categories.push_back(std::string(render::angle_name(a)));
    b.values.push_back(100.0 * s.angles[a].range_coverage());
  }
  c.bars.push_back(std::move(b));
  c.legend = LegendPosition::kNone;
  c.width_px = 720;
  c.height_px = 440;
  return c;
}

// A histogram as bars over its occupied bins (one empty bin of margin each side), in mm.
Chart depth_histogram_chart(const std::string& title, const Histogram& h, const std::string& y_label) {
  size_t first = h.bins.size(), last = 0;
  for (size_t i = 0; i < h.bins.size(); ++i)
    if (h.bins[i]) first = std::min(first, i), last = i;
  if (first > last) first = last = 0;
  first = first > 0 ? first - 1 : 0;
  last = std::min(h.bins.size() - 1, last + 1);
  Chart c;
  c.title = title;
  c.x.label = "depth (mm), bins of " + fixed_text(h.bin_width() * 1000.0, 0) + " mm, labelled by their lower edge";
  c.y = {y_label, 0.0, std::nullopt};
  BarSeries b;
  const double total = static_cast<double>(std::max<uint64_t>(1, h.total() + h.below + h.above));
  for (size_t i = first; i <= last; ++i) {
    c.categories.push_back(fixed_text(h.bin_lo(i) * 1000.0, 0));
    b.values.push_back(static_cast<double>(h.bins[i]) / total);
  }
  b.colour = palette_colour(0);
  c.bars.push_back(std::move(b));
  return c;
}

Chart visibility_chart(const DatasetStats& s) {
  Chart c;
  c.title = "Joint visibility (" + std::to_string(s.with_visibility) + " frames)";
  c.y = {"fraction of frames visible", 0.0, 1.0};
  BarSeries b;
  for (int j = 0; j < render::kJointCount; ++j) {
    c.categories.push_back(std::string(render::joint_name(j)));
    b.values.push_back(fraction(s.joint_visible[j], s.with_visibility));
  }
  b.colour = palette_colour(2);
  c.bars.push_back(std::move(b));
  return c;
}

std::string stats_range(const RunningStats& r, double scale, int decimals) {
  if (r.count == 0) return "-";
  return fixed_text(r.min * scale, decimals) + " .. " + fixed_text(r.max * scale, decimals) + " (mean " + fixed_text(r.mean * scale, decimals) +
         ", std " + fixed_text(r.stddev() * scale, decimals) + ")";
}


std::string markdown(const DatasetStats& s, const std::vector<std::pair<std::string, Chart>>& charts) {
  std::ostringstream o;
  uint64_t covered = 0;
  for (uint64_t n : s.view_classes) covered += n > 0;
  o << "# Dataset statistics: " << s.dir << "\n\n"
    << "Made by `handforge dataset stats`. Images were read for " << s.image_frames << " of " << s.frames << " frames"
    << (s.image_stride_hint > 1 ? " (evenly spaced, about every " + std::to_string(s.image_stride_hint) + "th)" : " (all)")
    << "; everything else covers every frame.\n\n"
    << "| quantity | value |\n|---|---|\n"
    << "| frames | " << s.frames << " (" << s.source << ") |\n"
    << "| camera | " << s.camera << ", " << s.width << "x" << s.height << " px, noise " << s.noise << " |\n"
    << "| right / left hands | " << s.right << " / " << s.left << (s.without_shape ? ", " + std::to_string(s.without_shape) + " without shape" : "") << " |\n"
    << "| with forearm / background | " << percent_text(s.with_forearm, s.frames) << " / " << percent_text(s.with_background, s.frames) << " |\n"
    << "| ground truth: joints / labels / pose / view | " << percent_text(s.with_joints, s.frames) << " / "
    << percent_text(s.with_labels, s.frames) << " / " << percent_text(s.with_pose, s.frames) << " / " << percent_text(s.with_view, s.frames) << " |\n";
  if (s.with_view)
    o << "| view classes covered | " << covered << " of 135, " << s.outside_grid << " frames outside the grid |\n"
      << "| roll / pitch / yaw / in-plane (deg) | " << stats_range(s.roll_deg.stats, 1, 1) << " / "
      << stats_range(s.pitch_deg.stats, 1, 1) << " / " << stats_range(s.yaw_deg.stats, 1, 1) << " / "
      << stats_range(s.inplane_deg.stats, 1, 1) << " |\n";
  if (s.hand_length_mm.count)
    o << "| hand length / width (mm) | " << stats_range(s.hand_length_mm, 1, 1) << " / " << stats_range(s.hand_width_mm, 1, 1) << " |\n"
      << "| palm width / height delta (mm) | " << stats_range(s.palm_width_delta_mm, 1, 1) << " / "
      << stats_range(s.palm_height_delta_mm, 1, 1) << " |\n";
  if (s.palm_depth_m.stats.count) o << "| palm depth (mm) | " << stats_range(s.palm_depth_m.stats, 1000, 0) << " |\n";
  o << "| clean depth pixels (mm) | " << stats_range(s.clean_depth_m, 1000, 0) << " |\n";
  if (s.noisy_frames)
    o << "| noisy depth pixels (mm) | " << stats_range(s.noisy_depth_m, 1000, 0) << " |\n"
      << "| missing in noisy depth | " << fixed_text(100.0 * s.noisy_missing_fraction(), 2) << "% of clean-valid pixels"
      << (s.hand_pixels ? ", " + fixed_text(100.0 * s.noisy_missing_hand_fraction(), 2) + "% of hand pixels" : "") << " |\n";
  if (s.hand_pixels_per_frame.count) o << "| hand pixels per frame | " << stats_range(s.hand_pixels_per_frame, 1, 0) << " |\n";
  if (s.with_pose) {
    o << "\n## Joint angles (deg)\n\n| angle | limits | observed | mean | std | range covered | outside limits |\n"
      << "|---|---|---|---|---|---|---|\n";
    for (int a : drawn_angles(s)) {
      const AngleCoverage& c = s.angles[a];
      o << "| " << render::angle_name(a) << " | " << fixed_text(c.limit_min_deg, 0) << " .. " << fixed_text(c.limit_max_deg, 0) << " | "
        << fixed_text(c.deg.min, 1) << " .. " << fixed_text(c.deg.max, 1) << " | " << fixed_text(c.deg.mean, 1) << " | "
        << fixed_text(c.deg.stddev(), 1) << " | " << fixed_text(100.0 * c.range_coverage(), 1) << "% | "
        << c.histogram.below + c.histogram.above << " |\n";
    }
  }
  o << "\n## Plots\n\n";
  for (const auto& [file, chart] : charts) o << "![" << chart.title << "](" << file << ")\n\n";
  return o.str();
}

}  // namespace

std::vector<std::pair<std::string, Chart>> dataset_stats_charts(const DatasetStats& s) {
  std::vector<std::pair<std::string, Chart>> charts;
  if (s.with_view) {
    if (s.outside_grid < s.with_view) charts.emplace_back("viewpoints.png", viewpoint_chart(s));
    charts.emplace_back("view_angles.png", view_angle_chart(s));
  }
  if (s.with_pose) {
    charts.emplace_back("angle_histograms.png", angle_histogram_chart(s));
    charts.emplace_back("angle_coverage.png", angle_coverage_chart(s));
  }
  if (s.palm_depth_m.stats.count)
    charts.emplace_back("palm_depth.png", depth_histogram_chart("Palm centre depth (" + std::to_string(s.palm_depth_m.stats.count) +
                                                                    " frames)",
                                                                s.palm_depth_m.histogram, "fraction of frames"));
  // Hand pixels when the frames have labels (the background plane and forearm would dominate
  // otherwise), else every valid pixel.
  const bool hand = s.hand_depth_histogram.total() > 0;
  if (s.clean_depth_m.count)
    charts.emplace_back("pixel_depth.png",
                        depth_histogram_chart(std::string(hand ? "Clean depth of hand pixels" : "Clean depth pixels") + " (" +
                                                  std::to_string(s.image_frames) + " sampled frames)",
                                              hand ? s.hand_depth_histogram : s.clean_depth_histogram,
                                              hand ? "fraction of hand pixels" : "fraction of valid pixels"));
  if (s.with_visibility) charts.emplace_back("joint_visibility.png", visibility_chart(s));
  return charts;
}

StatsReportSummary write_dataset_stats_report(const DatasetStats& stats, const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw Error(folder + ": cannot create the report folder (" + ec.message() + ")");
  StatsReportSummary summary{folder, {}};
  const auto charts = dataset_stats_charts(stats);
  for (const auto& [file, chart] : charts) {
    render_png(chart, folder + "/" + file);
    summary.files.push_back(file);
  }
  write_text_file(folder + "/stats.json", dataset_stats_to_json(stats).dump(2) + "\n");
  summary.files.push_back("stats.json");
  write_text_file(folder + "/stats.md", markdown(stats, charts));
  summary.files.push_back("stats.md");
  return summary;
}

}  // namespace handforge::generator
