// The evaluation report folder: every file written, the numbers in the documents are the
// accumulator's, the HTML embeds its plots as inline SVG, and a report without any scored frame
// (every estimate failed) is still written without plots rather than refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "estimator/eval/evaluation_json.h"
#include "estimator/eval/evaluation_report.h"
#include "tests/support/cli.h"

namespace handforge::estimator {
namespace {

using handforge::testing::slurp;
using handforge::testing::TempDir;

TEST(EvalReport, WritesDocumentsPlotsAndMetrics) {
  PoseErrorAccumulator e({"wrist", "tip"});
  e.add({{10.0, 30.0}, 20.0, 30.0});
  e.add({{4.0, 12.0}, 8.0, 12.0});
  e.add_failure();
  ExampleFrame x;
  x.what = "first frame";
  x.id = "00000000";
  x.max_error_mm = 30.0;
  x.depth_m = cv::Mat1f(24, 32, 0.0f);
  x.depth_m(cv::Rect(10, 8, 8, 8)) = 0.4f;
  x.estimate.found = true;
  render::CameraIntrinsics cam;
  cam.width = 32;
  cam.height = 24;
  cam.cx = 16;
  cam.cy = 12;
  for (int j = 0; j < render::kJointCount; ++j) x.estimate.xyz_m[j] = x.truth_xyz_m[j] = {0.001 * j, 0.0, 0.4};
  const std::vector<ExampleFrame> examples{x};
  PixelAccuracy seg(2);
  seg.add(cv::Mat1b(1, 4, uint8_t{1}), cv::Mat1b(1, 4, uint8_t{1}));

  EvaluationReport r;
  r.title = "test model on test data";
  r.facts = {{"model", "m.hfm"}};
  r.errors = &e;
  r.segmentation_accuracy = &seg;
  r.examples = &examples;
  r.camera = cam;
  TempDir dir;
  const ReportFiles files = write_evaluation_report(r, dir / "report");
  for (const char* f : {"report.md", "report.html", "metrics.json", "fraction_within.png", "fraction_within.svg",
                        "joint_errors.png", "joint_errors.svg", "cumulative_average.png", "cumulative_average.svg",
                        "example_0.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / ("report/" + std::string(f)))) << f;
  EXPECT_EQ(files.pictures.size(), 7u);
  const std::string md = slurp(files.markdown), html = slurp(files.html);
  EXPECT_NE(md.find("| mean joint error (eq. 4.2) | 14.0 mm |"), std::string::npos) << md;
  EXPECT_NE(md.find("| mean of the largest joint error (eq. 4.3) | 21.0 mm |"), std::string::npos);
  EXPECT_NE(md.find("| 20 mm | 33.3 % |"), std::string::npos);  // 1 of 3 frames: the failure never counts
  EXPECT_NE(md.find("| tip | 21.0 | 30.0 |"), std::string::npos);
  EXPECT_NE(md.find("![Fraction of frames within D (eq. 4.5)](fraction_within.png)"), std::string::npos);
  EXPECT_EQ(std::count(html.begin(), html.end(), '\0'), 0);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  EXPECT_NE(html.find("<img src=\"example_0.png\""), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(files.json));
  EXPECT_EQ(j["mean_error_mm"], 14.0);
  EXPECT_EQ(j["failures"], 1);
  EXPECT_EQ(j["facts"]["model"], "m.hfm");
  EXPECT_EQ(j["segmentation_accuracy"]["mean_class_accuracy"], 1.0);
  EXPECT_EQ(j["fraction_within"], nlohmann::json::parse(pose_errors_json(e)["fraction_within"].dump()));
  EXPECT_NE(brief_pose_errors(e).find("mean joint error 14.0 mm"), std::string::npos);

  PoseErrorAccumulator none({"wrist"});
  none.add_failure();
  r.errors = &none;
  r.segmentation_accuracy = nullptr;
  r.examples = nullptr;
  const ReportFiles empty = write_evaluation_report(r, dir / "empty");
  EXPECT_TRUE(empty.pictures.empty());
  EXPECT_EQ(nlohmann::json::parse(slurp(empty.json))["mean_error_mm"], nullptr);
}

}  // namespace
}  // namespace handforge::estimator
