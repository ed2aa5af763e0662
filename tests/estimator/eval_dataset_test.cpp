// Dataset evaluation end to end on a small generated corpus: the numbers equal a brute-force
// computation, do not depend on the thread count, survive the public-format export round trip,
// and the CLI (eval --json, --report, --gt/--pred) prints them or one clear error line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>

#include <nlohmann/json.hpp>

#include "estimator/baselines/mean_pose.h"
#include "estimator/baselines/patch_forest.h"
#include "estimator/eval/dataset_evaluation.h"
#include "estimator/eval/public_scorer.h"
#include "estimator/hand_centroid.h"
#include "estimator/training/label_segmentation.h"
#include "generator/batch/generate.h"
#include "generator/dataset/dataset_reader.h"
#include "render/hand/joint_sets.h"
#include "render/image/image_io.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::estimator {
namespace {

using handforge::testing::error_of;
using handforge::testing::run_cli;
using handforge::testing::TempDir;

// The hand centroid plus a fixed offset for every joint; no hand -> no estimate.
class CentroidEstimator : public Estimator {
 public:
  std::string kind() const override { return "test-centroid"; }
  JointEstimate estimate(const cv::Mat1f& depth, const render::CameraIntrinsics& camera) const override {
    JointEstimate e;
    const auto c = hand_centroid(depth, camera);
    if (!c) return e;
    e.found = true;
    for (int j = 0; j < render::kJointCount; ++j) e.xyz_m[j] = c->xyz_m + Eigen::Vector3d(0.004 * j, 0.0, 0.01);
    return e;
  }
};

// The centroid estimator's hand on the left half of the image only: a failure for the others.
class LeftHandsOnlyEstimator : public CentroidEstimator {
 public:
  JointEstimate estimate(const cv::Mat1f& depth, const render::CameraIntrinsics& camera) const override {
    const auto c = hand_centroid(depth, camera);
    return c && c->xyz_m.x() < 0.0 ? CentroidEstimator::estimate(depth, camera) : JointEstimate{};
  }
};

// One small corpus for the whole file (generating costs about a second).
const std::string& corpus() {
  static TempDir dir;
  static const std::string path = [] {
    generator::GenerateOptions o;
    generator::GeneratorConfig c;
    c.count = 12;
    c.seed = 5;
    c.camera = "icvl";
    c.sampling.forearm.probability = 0.5;
    c.sampling.background.probability = 0.5;
    o.config = c;
    o.out = dir / "corpus";
    o.threads = 2;
    o.progress = false;
    generator::generate(o);
    return o.out;
  }();
  return path;
}

TEST(EvalDataset, MatchesABruteForceComputation) {
  CentroidEstimator est;
  DatasetEvalOptions o;
  o.joint_set = "icvl16";
  const DatasetEvaluation ev = evaluate_dataset(est, corpus(), o);
  EXPECT_EQ(ev.depth, "noisy");
  EXPECT_EQ(ev.errors.frames(), 12u);

  generator::DatasetReader reader(corpus());
  const render::JointSet& set = render::joint_set("icvl16");
  generator::DatasetFrame f;
  double sum = 0, sum_max = 0;
  int frames = 0, within_40 = 0;
  while (reader.next(f)) {
    const cv::Mat1f depth = render::read_depth_png(reader.path(*f.files.depth_noisy));
    const cv::Mat1b labels = render::read_label_png(reader.path(*f.files.label));
    const JointEstimate e = est.estimate(segment_by_labels(depth, labels), reader.info().camera);
    ASSERT_TRUE(e.found);
    const auto p = render::map_joints(set, e.xyz_m), t = render::map_joints(set, f.joints->xyz_m);
    double m = 0;
    for (size_t j = 0; j < p.size(); ++j) {
      sum += (p[j] - t[j]).norm() * 1000;
      m = std::max(m, (p[j] - t[j]).norm() * 1000);
    }
    sum_max += m;
    within_40 += m <= 40.0;
    ++frames;
  }
  EXPECT_NEAR(ev.errors.mean_error_mm(), sum / (frames * 16.0), 1e-9);
  EXPECT_NEAR(ev.errors.mean_max_error_mm(), sum_max / frames, 1e-9);
  EXPECT_DOUBLE_EQ(ev.errors.within_max().fractions()[40], within_40 / double(frames));
  EXPECT_FALSE(ev.segmentation_accuracy);  // ground-truth segmentation is not scored
  ASSERT_EQ(ev.examples.size(), 2u);
  EXPECT_EQ(ev.examples[1].max_error_mm, ev.errors.worst_max_error_mm());
}

TEST(EvalDataset, SameNumbersAndExportBytesAtAnyThreadCountAndThroughThePublicFormat) {
  CentroidEstimator est;
  TempDir dir;
  DatasetEvalOptions o;
  o.joint_set = "nyu14";
  o.export_format = "nyu";
  o.segmentation = HandSegmentation::from_name("blob", "test");
  o.segmentation.refine_blob = false;  // the centroid "joints" have no hand geometry to cut by
  std::vector<DatasetEvaluation> runs;
  for (int threads : {1, 2}) {
    o.threads = threads;
    o.chunk_frames = threads == 1 ? 5 : 256;  // chunking must not matter either
    o.export_predictions = dir / ("pred" + std::to_string(threads) + ".txt");
    o.export_truth = dir / ("gt" + std::to_string(threads) + ".txt");
    runs.push_back(evaluate_dataset(est, corpus(), o));
  }
  EXPECT_EQ(runs[0].errors.mean_error_mm(), runs[1].errors.mean_error_mm());
  EXPECT_EQ(runs[0].errors.joint_mean_mm(), runs[1].errors.joint_mean_mm());
  EXPECT_EQ(handforge::testing::slurp(dir / "pred1.txt"), handforge::testing::slurp(dir / "pred2.txt"));
  EXPECT_EQ(handforge::testing::slurp(dir / "gt1.txt"), handforge::testing::slurp(dir / "gt2.txt"));
  // Blob segmentation is scored against the labels (eq. 4.1, hand vs non-hand).
  ASSERT_TRUE(runs[0].segmentation_accuracy);
  EXPECT_GT(runs[0].segmentation_accuracy->truth_pixels(1), 0u);
  EXPECT_GT(runs[0].segmentation_accuracy->class_accuracy(1), 0.5);
  EXPECT_EQ(runs[0].segmentation_accuracy->mean_class_accuracy(), runs[1].segmentation_accuracy->mean_class_accuracy());

  PublicScoreOptions po;
  po.format = "nyu";
  const PublicScore s = score_public_files(dir / "gt1.txt", dir / "pred1.txt", po);
  EXPECT_EQ(s.errors.frames(), runs[0].errors.frames());
  EXPECT_NEAR(s.errors.mean_error_mm(), runs[0].errors.mean_error_mm(), 0.01);  // 3-decimal files
  EXPECT_NEAR(s.errors.mean_max_error_mm(), runs[0].errors.mean_max_error_mm(), 0.02);
}

TEST(EvalDataset, PatchForestPartAccuracyIsEquation41OverItsClassification) {
  PatchOptions po;
  po.forest.trees = 1;
  po.forest.tree.max_depth = 8;
  po.forest.threads = 2;
  po.pixels_per_frame = 50;
  const auto patch = train_patch(TrainingFrames(corpus(), TrainingFrameOptions{}), po);
  // A named default, not a temporary: GCC 12's -Wmaybe-uninitialized misreads the temporary's
  // std::string members once evaluate_dataset is inlined.
  const DatasetEvalOptions defaults;
  const DatasetEvaluation ev = evaluate_dataset(*patch, corpus(), defaults);
  ASSERT_TRUE(ev.part_accuracy);
  // Brute force: per part, the share of its ground-truth pixels that classify() labels right.
  generator::DatasetReader reader(corpus());
  std::vector<double> right(17, 0), total(17, 0);
  generator::DatasetFrame f;
  while (reader.next(f)) {
    const cv::Mat1b labels = render::read_label_png(reader.path(*f.files.label));
    const cv::Mat1f hand = segment_by_labels(render::read_depth_png(reader.path(*f.files.depth_noisy)), labels);
    const cv::Mat1b parts = patch->classify(hand, reader.info().camera);
    for (int v = 0; v < labels.rows; ++v)
      for (int u = 0; u < labels.cols; ++u)
        if (hand(v, u) > 0) {
          total[labels(v, u)] += 1;
          right[labels(v, u)] += parts(v, u) == labels(v, u);
        }
  }
  double sum = 0;
  int present = 0;
  for (int p = 1; p <= 16; ++p)
    if (total[p] > 0) {
      EXPECT_NEAR(ev.part_accuracy->class_accuracy(p), right[p] / total[p], 1e-12) << "part " << p;
      sum += right[p] / total[p];
      ++present;
    }
  EXPECT_NEAR(ev.part_accuracy->mean_class_accuracy(), sum / present, 1e-12);
  EXPECT_GT(ev.part_accuracy->overall_accuracy(), 1.0 / 16);  // better than chance: it learnt something
  EXPECT_EQ(part_class_names()[1], "P");
}

TEST(EvalDataset, PerFrameScoresAreEachFramesErrorsInFrameOrderWithFailuresEmpty) {
  LeftHandsOnlyEstimator est;
  DatasetEvalOptions o;
  EXPECT_TRUE(evaluate_dataset(est, corpus(), o).per_frame.empty());  // kept only when asked for
  o.per_frame = true;
  o.chunk_frames = 5;  // frame order across chunks
  const DatasetEvaluation ev = evaluate_dataset(est, corpus(), o);
  ASSERT_GT(ev.errors.failures(), 0u);
  ASSERT_GT(ev.errors.scored(), 0u);
  ASSERT_EQ(ev.per_frame.size(), ev.errors.frames());
  generator::DatasetReader reader(corpus());
  generator::DatasetFrame f;
  double sum = 0, sum_max = 0;
  uint64_t failures = 0;
  for (size_t i = 0; reader.next(f); ++i) {
    const FrameScore& s = ev.per_frame[i];
    EXPECT_EQ(s.frame, f.id);
    ASSERT_EQ(s.mean_mm.has_value(), s.max_mm.has_value());
    if (!s.mean_mm) {
      EXPECT_TRUE(s.joint_mm.empty());
      ++failures;
      continue;
    }
    EXPECT_LE(*s.mean_mm, *s.max_mm);
    ASSERT_FALSE(s.joint_mm.empty());
    EXPECT_NEAR(std::accumulate(s.joint_mm.begin(), s.joint_mm.end(), 0.0) / s.joint_mm.size(), *s.mean_mm, 1e-9);
    EXPECT_EQ(*std::max_element(s.joint_mm.begin(), s.joint_mm.end()), *s.max_mm);
    sum += *s.mean_mm;
    sum_max += *s.max_mm;
    if (i == ev.errors.worst_frame()) {
      EXPECT_EQ(*s.max_mm, ev.errors.worst_max_error_mm());
    }
  }
  EXPECT_EQ(failures, ev.errors.failures());
  EXPECT_NEAR(sum / ev.errors.scored(), ev.errors.mean_error_mm(), 1e-9);
  EXPECT_NEAR(sum_max / ev.errors.scored(), ev.errors.mean_max_error_mm(), 1e-9);
}

TEST(EvalDataset, BadOptionsAreRefused) {
  CentroidEstimator est;
  DatasetEvalOptions o;
  o.joint_set = "mano";
  EXPECT_NE(error_of([&] { evaluate_dataset(est, corpus(), o); }).find("joint set 'mano'"), std::string::npos);
  o = {};
  o.threads = -1;
  EXPECT_NE(error_of([&] { evaluate_dataset(est, corpus(), o); }).find("threads -1"), std::string::npos);
  o = {};
  EXPECT_NE(error_of([&] { evaluate_dataset(est, "/nonexistent/data", o); }).find("dataset.json"), std::string::npos);
}

// The mean-pose reference model of the corpus, trained once through the library (no CLI start-up).
const std::string& mean_pose_model() {
  static TempDir dir;
  static const std::string path = [] {
    const std::string p = dir / "mean.hfm";
    train_mean_pose(TrainingFrames(corpus(), TrainingFrameOptions{}))->save(p);
    return p;
  }();
  return path;
}

TEST(EvalDataset, CliPrintsJsonWritesAReportAndScoresPublicFiles) {
  TempDir dir;
  const auto r = run_cli("eval --model " + mean_pose_model() + " --data " + corpus() + " --json --joints icvl16 --report " +
                         dir / "report" + " --export-pred " + dir / "pred.txt" + " --export-gt " + dir / "gt.txt" +
                         " --format icvl");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["estimator"], "mean-pose");
  EXPECT_EQ(j["frames"], 12);
  EXPECT_GT(j["mean_error_mm"].get<double>(), 0.0);
  EXPECT_GE(j["max_error_mm"].get<double>(), j["mean_error_mm"].get<double>());
  ASSERT_EQ(j["fraction_within"].size(), 81u);
  EXPECT_LE(j["fraction_within"]["20"].get<double>(), j["fraction_within"]["80"].get<double>());
  EXPECT_EQ(j["joints"].size(), 16u);
  for (const char* f : {"report.md", "report.html", "metrics.json", "fraction_within.png", "fraction_within.svg",
                        "joint_errors.png", "cumulative_average.svg", "example_0.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / ("report/" + std::string(f)))) << f;
  EXPECT_NE(handforge::testing::slurp(dir / "report/report.html").find("<svg"), std::string::npos);

  const auto p = run_cli("eval --gt " + dir / "gt.txt" + " --pred " + dir / "pred.txt" + " --format icvl --json");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NEAR(nlohmann::json::parse(p.out)["mean_error_mm"].get<double>(), j["mean_error_mm"].get<double>(), 0.01);
}

TEST(EvalDataset, CliPerFramePrintsEachFramesErrorsWithJsonOnly) {
  const auto r = run_cli("eval --model " + mean_pose_model() + " --data " + corpus() + " --json --per-frame");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["per_frame"].size(), 12u);
  EXPECT_EQ(j["per_frame"][3]["frame"], "00000003");
  double sum = 0;
  for (const auto& f : j["per_frame"]) sum += f["mean_error_mm"].get<double>();
  EXPECT_NEAR(sum / 12, j["mean_error_mm"].get<double>(), 1e-9);
  EXPECT_FALSE(nlohmann::json::parse(run_cli("eval --model " + mean_pose_model() + " --data " + corpus() + " --json").out)
                   .contains("per_frame"));
  const auto no_json = run_cli("eval --model " + mean_pose_model() + " --data " + corpus() + " --per-frame");
  EXPECT_NE(no_json.exit_code, 0);
  EXPECT_TRUE(no_json.error_is_one_line()) << no_json.err;
  EXPECT_NE(no_json.err.find("--per-frame requires --json"), std::string::npos) << no_json.err;
}

TEST(EvalDataset, CliBadInputsGiveOneLineAndExitOne) {
  TempDir dir;
  CentroidEstimator est;
  DatasetEvalOptions o;
  o.export_predictions = dir / "pred.txt";
  o.export_truth = dir / "gt.txt";
  evaluate_dataset(est, corpus(), o);
  {
    std::ofstream out(dir / "short.txt");
    const std::string pred = handforge::testing::slurp(dir / "pred.txt");
    out << pred.substr(0, pred.find('\n') + 1);
  }
  const auto bad = run_cli("eval --gt " + dir / "gt.txt" + " --pred " + dir / "short.txt" + " --format icvl");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_TRUE(bad.error_is_one_line()) << bad.err;
  EXPECT_NE(bad.err.find("gt.txt:2: frame 2 has no line in"), std::string::npos) << bad.err;
  const auto no_format = run_cli("eval --gt " + dir / "gt.txt" + " --pred " + dir / "pred.txt");
  EXPECT_EQ(no_format.exit_code, 1);
  EXPECT_TRUE(no_format.error_is_one_line()) << no_format.err;
  EXPECT_NE(no_format.err.find("--format is required"), std::string::npos) << no_format.err;
}

TEST(EvalDataset, BenchEstimatePrintsFramesPerSecond) {
  const auto bench = run_cli("bench estimate --model " + mean_pose_model() + " --data " + corpus() + " --json --seconds 0.05");
  ASSERT_EQ(bench.exit_code, 0) << bench.err;
  const auto b = nlohmann::json::parse(bench.out);
  EXPECT_GT(b["frames_per_second"].get<double>(), 0.0);
  EXPECT_EQ(b["threads"], 1);
  EXPECT_EQ(b["frames"], 12);
  EXPECT_EQ(b["estimator"], "mean-pose");
}

}  // namespace
}  // namespace handforge::estimator
