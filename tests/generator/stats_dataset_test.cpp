// handforge dataset stats (generator/dataset/dataset_stats.h, generator/report/dataset_stats_report.h):
// the numbers of datasets whose contents are known, a generated one's view-class histogram, frames
// without ground truth, the report folder, and bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "generator/dataset/dataset_stats.h"
#include "generator/report/dataset_stats_report.h"
#include "tests/generator/stats_fixture.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::generator {
namespace {

using handforge::testing::error_of;
using handforge::testing::run_cli;
using handforge::testing::slurp;
using handforge::testing::TempDir;

DatasetStatsOptions quiet() {
  DatasetStatsOptions o;
  o.progress = false;
  return o;
}

TEST(StatsDataset, CountsAnglesDepthAndVisibilityOfAKnownDataset) {
  TempDir tmp;
  testing::write_known_dataset(tmp / "d");
  const DatasetStats s = compute_dataset_stats(tmp / "d", quiet());
  EXPECT_EQ(s.frames, 4u);
  EXPECT_EQ(s.right, 2u);
  EXPECT_EQ(s.left, 2u);
  EXPECT_EQ(s.with_forearm, 1u);
  EXPECT_EQ(s.with_background, 1u);
  EXPECT_EQ(s.with_labels, 4u);
  EXPECT_EQ(s.with_pose, 4u);
  // View classes 0, 10, 20, 30 once each, nothing else.
  for (int c = 0; c < kViewClassCount; ++c) EXPECT_EQ(s.view_classes[c], c % 10 == 0 && c <= 30 ? 1u : 0u) << c;
  EXPECT_EQ(s.outside_grid, 0u);
  EXPECT_DOUBLE_EQ(s.roll_deg.stats.min, -20.0);
  EXPECT_DOUBLE_EQ(s.roll_deg.stats.max, 10.0);
  EXPECT_DOUBLE_EQ(s.yaw_deg.stats.mean, -20.0);  // -80, -40, 0, 40
  EXPECT_EQ(s.yaw_deg.histogram.bins[(40 + 180) / 10], 1u);
  // index_pip_flex: 10, 20, 30, 40 deg of [0, 110]; index_mcp_abd 20 deg once: outside its limit.
  const AngleCoverage& pip = s.angles[render::kIndexPipFlex];
  EXPECT_NEAR(pip.deg.min, 10.0, 1e-9);
  EXPECT_NEAR(pip.deg.max, 40.0, 1e-9);
  EXPECT_NEAR(pip.deg.mean, 25.0, 1e-9);
  EXPECT_NEAR(pip.deg.stddev(), std::sqrt(125.0), 1e-9);
  EXPECT_NEAR(pip.range_coverage(), 30.0 / 110.0, 1e-9);
  EXPECT_EQ(pip.histogram.bins[static_cast<size_t>(10.0 / 5.5)], 1u);  // 20 bins of 5.5 deg
  EXPECT_EQ(s.angles[render::kIndexMcpAbd].histogram.above, 1u);
  EXPECT_EQ(s.angles[render::kIndexMcpAbd].histogram.total(), 3u);
  EXPECT_NEAR(s.hand_length_mm.mean, 190.0, 1e-9);
  EXPECT_NEAR(s.palm_depth_m.stats.max, 0.6, 1e-12);
  // Joint j is visible in the frames i with j < 10 + i.
  EXPECT_EQ(s.joint_visible[0], 4u);
  EXPECT_EQ(s.joint_visible[10], 3u);
  EXPECT_EQ(s.joint_visible[12], 1u);
  EXPECT_EQ(s.joint_visible[13], 0u);
  // Images (all 4 frames read by default): depth 0.4 .. 0.9 m; the palm block's top row missing.
  EXPECT_EQ(s.image_frames, 4u);
  EXPECT_NEAR(s.clean_depth_m.min, 0.4, 1e-6);
  EXPECT_NEAR(s.clean_depth_m.max, 0.9, 1e-6);
  EXPECT_EQ(s.clean_valid_pixels, 4u * 150u);
  EXPECT_EQ(s.noisy_missing_of_valid, 4u * 10u);
  EXPECT_NEAR(s.noisy_missing_fraction(), 10.0 / 150.0, 1e-12);
  EXPECT_NEAR(s.noisy_missing_hand_fraction(), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(s.hand_pixels_per_frame.mean, 100.0);
  EXPECT_EQ(s.hand_depth_histogram.total(), 400u);
  EXPECT_EQ(s.hand_depth_histogram.bins[static_cast<size_t>(0.6 / 0.02 + 0.5)], 100u);  // frame 2 at 0.6 m
  // The JSON carries the same numbers.
  const nlohmann::json j = dataset_stats_to_json(s);
  EXPECT_EQ(j["view"]["classes"][20], 1);
  EXPECT_EQ(j["view"]["classes_covered"], 4);
  EXPECT_EQ(j["counts"]["left"], 2);
  EXPECT_DOUBLE_EQ(j["joint_visibility"]["middle_tip"].get<double>(), 0.25);  // joint 12: frame 3 only
}

TEST(StatsDataset, ImagesOfAnEvenlySpacedSubset) {
  TempDir tmp;
  testing::write_known_dataset(tmp / "d");
  DatasetStatsOptions o = quiet();
  o.image_frames = 2;  // positions 0 and 2: palm depths 0.4 and 0.6 m
  const DatasetStats s = compute_dataset_stats(tmp / "d", o);
  EXPECT_EQ(s.image_frames, 2u);
  EXPECT_EQ(s.frames, 4u);  // records are still all read
  EXPECT_EQ(s.hand_depth_histogram.bins[20], 100u);
  EXPECT_EQ(s.hand_depth_histogram.bins[30], 100u);
  EXPECT_EQ(s.hand_depth_histogram.total(), 200u);
}

TEST(StatsDataset, FramesWithoutGroundTruthAreCountedAndSkipped) {
  TempDir tmp;
  testing::write_depth_only_dataset(tmp / "d");
  const DatasetStats s = compute_dataset_stats(tmp / "d", quiet());
  EXPECT_EQ(s.frames, 3u);
  EXPECT_EQ(s.source, "imported:icvl");
  EXPECT_EQ(s.without_shape, 3u);
  EXPECT_EQ(s.with_labels + s.with_joints + s.with_pose + s.with_view, 0u);
  EXPECT_EQ(s.angles[0].deg.count, 0u);
  EXPECT_EQ(s.noisy_frames, 0u);
  EXPECT_NEAR(s.clean_depth_m.min, 0.5, 1e-6);
  EXPECT_NEAR(s.clean_depth_m.max, 0.6, 1e-6);
  EXPECT_EQ(s.clean_depth_m.count, 3u * 1600u);
  // Only the charts the data supports: the depth histogram.
  const auto charts = dataset_stats_charts(s);
  ASSERT_EQ(charts.size(), 1u);
  EXPECT_EQ(charts[0].first, "pixel_depth.png");
  const std::string table = format_dataset_stats(s);
  EXPECT_NE(table.find("3 without shape"), std::string::npos) << table;
  EXPECT_EQ(table.find("joint angles"), std::string::npos);
}

TEST(StatsDataset, GeneratedGridDatasetHasTheRequestedClassHistogram) {
  TempDir tmp;
  // Grid views: frame i has class i mod 135, so 136 frames give class 0 twice, the rest once.
  const auto gen = run_cli("generate --count 136 --seed 3 --threads 2 --quiet --out " + (tmp / "g"));
  ASSERT_EQ(gen.exit_code, 0) << gen.err;
  const auto r = run_cli("dataset stats " + (tmp / "g") + " --json --quiet --images 5 --out " + (tmp / "report"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 136);
  for (int c = 0; c < kViewClassCount; ++c) EXPECT_EQ(j["view"]["classes"][c], grid_class_count(136, c)) << c;
  EXPECT_EQ(j["view"]["classes_covered"], 135);
  EXPECT_EQ(j["images"]["frames_read"], 5);
  DatasetStatsOptions o = quiet();
  o.image_frames = 5;
  EXPECT_NE(format_dataset_stats(compute_dataset_stats(tmp / "g", o)).find("135 / 135 covered, 1 .. 2 frames per class"),
            std::string::npos);
  // Counts agree with the ones the generator wrote into dataset.json.
  const nlohmann::json info = nlohmann::json::parse(slurp(tmp.path / "g" / "dataset.json"));
  EXPECT_EQ(j["counts"]["right"], info["counts"]["right"]);
  EXPECT_EQ(j["counts"]["with_forearm"], info["counts"]["with_forearm"]);
  EXPECT_EQ(j["view"]["classes"], info["counts"]["view_classes"]);
  // Sampled poses lie within their limits (the generator's sampler guarantees it).
  for (const auto& [name, a] : j["angles"].items()) EXPECT_EQ(a["histogram"]["below"].get<int>() + a["histogram"]["above"].get<int>(), 0) << name;
  EXPECT_NE(r.err.find("report: " + (tmp / "report") + "/stats.md"), std::string::npos) << r.err;
  for (const char* f : {"viewpoints.png", "view_angles.png", "angle_histograms.png", "angle_coverage.png", "palm_depth.png",
                        "pixel_depth.png", "joint_visibility.png", "stats.json", "stats.md"})
    EXPECT_TRUE(std::filesystem::exists(tmp.path / "report" / f)) << f;
}

TEST(StatsDataset, ReportIsDeterministicAndEmbedsItsCharts) {
  TempDir tmp;
  testing::write_known_dataset(tmp / "d");
  const DatasetStats s = compute_dataset_stats(tmp / "d", quiet());
  const StatsReportSummary a = write_dataset_stats_report(s, tmp / "a");
  write_dataset_stats_report(compute_dataset_stats(tmp / "d", quiet()), tmp / "b");
  ASSERT_EQ(a.files.back(), "stats.md");
  const std::string md = slurp(tmp.path / "a" / "stats.md");
  for (const std::string& f : a.files) {
    EXPECT_EQ(slurp(tmp.path / "a" / f), slurp(tmp.path / "b" / f)) << f;
    if (f.ends_with(".png")) { EXPECT_NE(md.find("](" + f + ")"), std::string::npos) << f; }
  }
  EXPECT_NE(md.find("| index_pip_flex | 0 .. 110 | 10.0 .. 40.0 | 25.0 |"), std::string::npos) << md;
  EXPECT_EQ(nlohmann::json::parse(slurp(tmp.path / "a" / "stats.json")), dataset_stats_to_json(s));
}

TEST(StatsDataset, BadInputIsOneClearLine) {
  TempDir tmp;
  std::filesystem::create_directories(tmp.path / "empty");
  const auto r = run_cli("dataset stats " + (tmp / "empty") + " --quiet");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.error_is_one_line()) << r.err;
  EXPECT_NE(r.err.find("dataset.json"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  // A frame record that is not JSON: the file and line are named.
  testing::write_known_dataset(tmp / "d");
  {
    std::ofstream out(tmp.path / "d" / "frames.jsonl", std::ios::app);
    out << "{not json\n";
  }
  const std::string e = error_of([&] { compute_dataset_stats(tmp / "d", quiet()); });
  EXPECT_NE(e.find("frames.jsonl:5"), std::string::npos) << e;
  // A missing image of a sampled frame.
  testing::write_known_dataset(tmp / "m");
  std::filesystem::remove(tmp.path / "m" / "depth" / "00000002.noisy.png");
  const auto missing = run_cli("dataset stats " + (tmp / "m") + " --quiet");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_TRUE(missing.error_is_one_line()) << missing.err;
  EXPECT_NE(missing.err.find("00000002.noisy.png"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace handforge::generator
