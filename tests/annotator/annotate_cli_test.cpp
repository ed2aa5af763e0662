// The annotate fit / report / simulate-clicks and pair verbs end to end, and their bad-input errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>

#include "annotator/click/click_file.h"
#include "generator/posedb/pose_database_file.h"
#include "render/image/image_io.h"
#include "tests/annotator/sequence_fixture.h"
#include "tests/support/cli.h"

namespace handforge::annotator {
namespace {

using handforge::testing::run_cli;
using handforge::testing::slurp;
using handforge::testing::TempDir;

std::string q(const std::string& s) { return "'" + s + "'"; }

std::string fit_args(const std::string& clicks, const std::string& out) {
  const auto& f = testing::sequence_fixture();
  return "annotate fit --data " + q(f.data) + " --clicks " + q(clicks) + " --posedb " + q(f.posedb) + " --out " + q(out) +
         " --particles 16 --generations 8 --nn-seeds 2 --threads 2 --quiet";
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(AnnotateCli, HelpListsEveryOption) {
  const auto fit = run_cli("annotate fit --help");
  EXPECT_EQ(fit.exit_code, 0);
  for (const char* opt : {"--data", "--clicks", "--posedb", "--out", "--track", "--starting-frame", "--shape-frames",
                          "--from-joints", "--full-mesh-fit", "--threads", "--seed", "--max-energy", "--max-click-mm",
                          "--no-labels", "--track-particles", "--track-generations", "--track-merge"})
    EXPECT_NE(fit.out.find(opt), std::string::npos) << opt;
  for (const char* verb : {"annotate report --help", "annotate simulate-clicks --help", "pair --help"})
    EXPECT_EQ(run_cli(verb).exit_code, 0) << verb;
}

TEST(AnnotateCli, FitReportAndPairEndToEnd) {
  TempDir dir;
  const auto& f = testing::sequence_fixture();
  ASSERT_EQ(run_cli("annotate simulate-clicks --data " + q(f.data) + " --every 5 --out " + q(dir / "clicks.jsonl")).exit_code, 0);
  const auto fit = run_cli(fit_args(dir / "clicks.jsonl", dir / "ann.jsonl"));
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const std::string ann = slurp(dir / "ann.jsonl");
  EXPECT_EQ(std::count(ann.begin(), ann.end(), '\n'), 3);  // frames 0, 5, 10
  EXPECT_TRUE(std::filesystem::exists(dir / "ann.labels/00000005.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "ann.jsonl.partial"));

  const auto report = run_cli("annotate report --data " + q(f.data) + " --annotations " + q(dir / "ann.jsonl") +
                              " --out " + q(dir / "report") + " --overlays 2");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  for (const char* file : {"report.md", "metrics.json", "energy.png", "click_residual.png", "error.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / ("report/" + std::string(file)))) << file;
  EXPECT_NE(slurp(dir / "report/report.md").find("mean error, 21 joints"), std::string::npos);
  // Each frame's 21 joint errors, whose mean is the frame's error (the per-joint curves of Figs. 5.6 / 5.7).
  const auto metrics = nlohmann::json::parse(slurp(dir / "report/metrics.json"));
  ASSERT_EQ(metrics["per_frame"].size(), 3u);
  for (const auto& frame : metrics["per_frame"]) {
    const auto joints = frame["joint_errors_mm"].get<std::vector<double>>();
    ASSERT_EQ(joints.size(), 21u);
    EXPECT_NEAR(std::accumulate(joints.begin(), joints.end(), 0.0) / 21, frame["error_mm"].get<double>(), 1e-9);
  }

  const auto pair = run_cli("pair --data " + q(f.data) + " --annotations " + q(dir / "ann.jsonl") + " --out " +
                            q(dir / "pairs") + " --include-flagged --preview-frames 3 --quiet");
  ASSERT_EQ(pair.exit_code, 0) << pair.err;
  EXPECT_EQ(run_cli("dataset verify " + q(dir / "pairs/real")).exit_code, 0);
  EXPECT_EQ(run_cli("dataset verify " + q(dir / "pairs/synthetic")).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "pairs/preview.png"));
  const std::string pairs = slurp(dir / "pairs/pairs.jsonl");
  EXPECT_NE(pairs.find("\"frame\":\"00000010\""), std::string::npos) << pairs;
  // Running pair again on the finished folder changes nothing.
  EXPECT_EQ(run_cli("pair --data " + q(f.data) + " --annotations " + q(dir / "ann.jsonl") + " --out " +
                    q(dir / "pairs") + " --include-flagged --preview-frames 3 --quiet").exit_code, 0);
}

TEST(AnnotateCli, BadClicksAreOneLineErrorsAndWriteNothing) {
  TempDir dir;
  struct Case {
    std::string line, expect;
  };
  const Case cases[] = {
      {R"({"frame": "00000099", "clicks": []})", "clicks.jsonl:1: frame 00000099: not in the dataset"},
      {R"({"frame": "00000001", "clicks": [{"joint": "pinky_tip", "u": 1, "v": 2, "visible": true}]})",
       "clicks.jsonl:1: clicks[0].joint 'pinky_tip': expected a joint name"},
      {R"({"frame": "00000001", "clicks": [{"joint": "wrist", "u": 400, "v": 2, "visible": true}]})",
       "clicks.jsonl:1: wrist (u, v) = (400.0, 2.0): outside the 320x240 image"},
      {R"({"frame": "00000001" "clicks": []})", "clicks.jsonl:1: not a JSON line"},
  };
  for (const auto& c : cases) {
    write_text(dir / "clicks.jsonl", c.line + "\n");
    const auto r = run_cli(fit_args(dir / "clicks.jsonl", dir / "ann.jsonl"));
    EXPECT_EQ(r.exit_code, 1) << c.line;
    EXPECT_TRUE(r.error_is_one_line()) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "ann.jsonl"));
  }
}

TEST(AnnotateCli, TheAnnotationsFolderIsCreated) {
  TempDir dir;
  const auto& f = testing::sequence_fixture();
  ASSERT_EQ(run_cli("annotate simulate-clicks --data " + q(f.data) + " --every 6 --out " + q(dir / "clicks.jsonl")).exit_code, 0);
  // Without labels too (the labels folder beside OUT used to be what created OUT's folder).
  const auto r = run_cli(fit_args(dir / "clicks.jsonl", dir / "new/sub/ann.jsonl") + " --no-labels");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "new/sub/ann.jsonl"));
}

TEST(AnnotateCli, OptionsOutOfRangeAreRefused) {
  TempDir dir;
  const auto& f = testing::sequence_fixture();
  ASSERT_EQ(run_cli("annotate simulate-clicks --data " + q(f.data) + " --every 5 --out " + q(dir / "clicks.jsonl")).exit_code, 0);
  for (const auto& [option, message] : std::vector<std::pair<std::string, std::string>>{
           {" --shape-frames 0", "--shape-frames 0: expected 1..100"},
           {" --track --track-particles 1", "--track-particles 1: expected 2..4096"},
           {" --track --track-generations -2", "--track-generations -2: expected 0..100000"},
           {" --track --track-merge mean", "--track-merge 'mean': expected blend or nearer"}}) {
    const auto r = run_cli(fit_args(dir / "clicks.jsonl", dir / "ann.jsonl") + option);
    EXPECT_EQ(r.exit_code, 1) << option;
    EXPECT_TRUE(r.error_is_one_line()) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "ann.jsonl")) << option;
  }
}

TEST(AnnotateCli, ADatabaseOfAnotherSkeletonIsRefused) {
  TempDir dir;
  generator::PoseEntry e;
  for (int j = 0; j < render::kJointCount; ++j) e.joints[j] = Eigen::Vector3d(0.01 * j, 0.003 * j * j, 0.0);
  generator::SkeletonIdentity other{"canonical21", "rig", 0x1234};
  generator::write_pose_database(generator::PoseDatabase(other, {e}), dir / "rig.hfdb");
  write_text(dir / "clicks.jsonl", R"({"frame": "00000001", "clicks": []})"
                                   "\n");
  const auto& f = testing::sequence_fixture();
  const auto r = run_cli("annotate fit --data " + q(f.data) + " --clicks " + q(dir / "clicks.jsonl") + " --posedb " +
                         q(dir / "rig.hfdb") + " --out " + q(dir / "ann.jsonl") + " --quiet");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.error_is_one_line()) << r.err;
  EXPECT_NE(r.err.find("rig.hfdb"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rig/canonical21"), std::string::npos) << r.err;
}

TEST(AnnotateCli, VisibleClickOnMissingDepthIsReportedAndFlagged) {
  TempDir dir;
  // A copy of the fixture with a hole in frame 0's depth under its first visible joint.
  const std::string data = dir / "seq";
  std::filesystem::copy(testing::sequence_fixture().data, data, std::filesystem::copy_options::recursive);
  ASSERT_EQ(run_cli("annotate simulate-clicks --data " + q(data) + " --every 100 --noise-px 0 --out " +
                    q(dir / "clicks.jsonl")).exit_code, 0);
  std::string line = slurp(dir / "clicks.jsonl");
  const FrameClicks clicks = parse_clicks_line(line.substr(0, line.find('\n')), "t");
  int joint = -1;
  for (int j = 0; j < render::kJointCount && joint < 0; ++j)
    if (clicks.joints[j] && clicks.joints[j]->visible) joint = j;
  ASSERT_GE(joint, 0);
  cv::Mat1f depth = render::read_depth_png(data + "/depth/00000000.noisy.png");
  const int u = static_cast<int>(std::lround(clicks.joints[joint]->u)), v = static_cast<int>(std::lround(clicks.joints[joint]->v));
  depth(cv::Rect(u - 4, v - 4, 9, 9) & cv::Rect(0, 0, depth.cols, depth.rows)) = 0.0f;
  render::write_depth_png(data + "/depth/00000000.noisy.png", depth);
  const auto& f = testing::sequence_fixture();
  const auto r = run_cli("annotate fit --data " + q(data) + " --clicks " + q(dir / "clicks.jsonl") + " --posedb " +
                         q(f.posedb) + " --out " + q(dir / "ann.jsonl") +
                         " --particles 16 --generations 8 --nn-seeds 2 --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string expect = std::string(render::joint_name(joint)) + " visible at";
  EXPECT_NE(r.err.find("warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
  const std::string ann = slurp(dir / "ann.jsonl");
  EXPECT_NE(ann.find(expect), std::string::npos) << ann;
  EXPECT_NE(ann.find("visible-click-without-depth"), std::string::npos);
}

}  // namespace
}  // namespace handforge::annotator
