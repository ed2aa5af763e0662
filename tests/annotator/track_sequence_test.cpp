// Tracking through a sequence and the dataset run (annotator/track/annotate_dataset.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "annotator/click/simulated_clicks.h"
#include "annotator/track/annotate_dataset.h"
#include "generator/dataset/dataset_reader.h"
#include "render/image/image_io.h"
#include "tests/annotator/sequence_fixture.h"
#include "tests/support/cli.h"

namespace handforge::annotator {
namespace {

using handforge::testing::slurp;
using handforge::testing::TempDir;

// Fast settings for tests: a smaller swarm than the 64 x 30 default.
AnnotateRunOptions fast_run(const std::string& clicks, const std::string& out) {
  const auto& f = testing::sequence_fixture();
  AnnotateRunOptions o;
  o.data = f.data;
  o.posedb = f.posedb;
  o.clicks = clicks;
  o.out = out;
  o.progress = false;
  o.threads = 2;
  o.annotate.fit.swarm.particles = 16;
  o.annotate.fit.swarm.generations = 10;
  o.annotate.nn_seeds = 3;
  return o;
}

std::map<std::string, std::array<Eigen::Vector3d, render::kJointCount>> truth() {
  generator::DatasetReader r(testing::sequence_fixture().data);
  std::map<std::string, std::array<Eigen::Vector3d, render::kJointCount>> t;
  for (generator::DatasetFrame f; r.next(f);) t[f.id] = f.joints->xyz_m;
  return t;
}

double mean_error_mm(const AnnotationRecord& r, const std::array<Eigen::Vector3d, render::kJointCount>& t) {
  double e = 0.0;
  for (int j = 0; j < render::kJointCount; ++j) e += (r.xyz_m[j] - t[j]).norm();
  return e / render::kJointCount * 1000.0;
}

TEST(TrackSequence, SparseClicksTrackTheWholeSequenceWithinTolerance) {
  TempDir dir;
  SimulatedClickOptions so;
  so.every = 4;  // frames 0, 4, 8 of 12
  write_clicks_file(dir / "clicks.jsonl", simulate_clicks(testing::sequence_fixture().data, so));
  AnnotateRunOptions o = fast_run(dir / "clicks.jsonl", dir / "ann.jsonl");
  o.track = true;
  const AnnotateSummary s = annotate_dataset(o);
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.fitted, 12u);
  EXPECT_EQ(s.tracked, 9u);
  const auto records = read_annotations(dir / "ann.jsonl");
  ASSERT_EQ(records.size(), 12u);
  const auto t = truth();
  double sum = 0.0;
  for (const auto& r : records) {
    const double e = mean_error_mm(r, t.at(r.frame));
    sum += e;
    EXPECT_LT(e, 20.0) << r.frame << " (" << r.source << ")";
    EXPECT_EQ(r.source, std::stoi(r.frame) % 4 == 0 ? "clicks" : "tracked") << r.frame;
    ASSERT_TRUE(r.labels);
    const cv::Mat1b labels = render::read_label_png(std::filesystem::path(dir.path) / *r.labels);
    EXPECT_GT(cv::countNonZero(labels), 500) << r.frame;
  }
  EXPECT_LT(sum / records.size(), 10.0);
}

TEST(TrackSequence, AFrameThatDoesNotShowTheTrackedHandIsFlagged) {
  TempDir dir;
  // A copy of the fixture whose frame 6 shows another hand pose: frame 6's depth replaced by frame 0's
  // mirrored left-right (same sensor, same distance, a different place and posture).
  const std::string data = dir / "seq";
  std::filesystem::copy(testing::sequence_fixture().data, data, std::filesystem::copy_options::recursive);
  cv::Mat1f other = render::read_depth_png(data + "/depth/00000000.noisy.png");
  cv::flip(other, other, 1);
  render::write_depth_png(data + "/depth/00000006.noisy.png", other);
  SimulatedClickOptions so;
  so.every = 4;
  write_clicks_file(dir / "clicks.jsonl", simulate_clicks(data, so));
  AnnotateRunOptions o = fast_run(dir / "clicks.jsonl", dir / "ann.jsonl");
  o.data = data;
  o.track = true;
  annotate_dataset(o);
  const auto records = read_annotations(dir / "ann.jsonl");
  int flagged_others = 0;
  for (const auto& r : records) {
    if (r.frame == "00000006") EXPECT_TRUE(r.flagged()) << "energy " << r.energy.total << ", depth " << r.energy.depth;
    else flagged_others += r.flagged();
  }
  EXPECT_LE(flagged_others, 2);
}

TEST(TrackSequence, SameSeedSameBytesAtAnyThreadCountAndAfterResume) {
  TempDir dir;
  SimulatedClickOptions so;
  so.every = 6;
  write_clicks_file(dir / "clicks.jsonl", simulate_clicks(testing::sequence_fixture().data, so));
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b");
  std::filesystem::create_directories(dir / "d");
  AnnotateRunOptions a = fast_run(dir / "clicks.jsonl", dir / "a/ann.jsonl");
  a.threads = 1;
  annotate_dataset(a);
  AnnotateRunOptions b = fast_run(dir / "clicks.jsonl", dir / "b/ann.jsonl");
  b.threads = 2;
  annotate_dataset(b);
  EXPECT_TRUE(slurp(dir / "a/ann.jsonl") == slurp(dir / "b/ann.jsonl"));
  EXPECT_TRUE(slurp(dir / "a/ann.labels/00000006.png") == slurp(dir / "b/ann.labels/00000006.png"));
  EXPECT_FALSE(slurp(dir / "a/ann.jsonl").empty());
  // Resume: a run interrupted before its first frame leaves d.jsonl.partial (its identity line); add
  // the first record and a torn line as a crash would, then run again: same bytes as one run.
  const std::string lines = slurp(dir / "a/ann.jsonl");
  AnnotateRunOptions d = fast_run(dir / "clicks.jsonl", dir / "d/ann.jsonl");
  std::atomic<bool> stop{true};
  d.cancel = &stop;
  const AnnotateSummary interrupted = annotate_dataset(d);
  EXPECT_EQ(interrupted.stopped, "interrupted");
  EXPECT_FALSE(std::filesystem::exists(dir / "d/ann.jsonl"));
  {
    std::ofstream(dir / "d/ann.jsonl.partial", std::ios::app) << lines.substr(0, lines.find('\n') + 1) << "{\"torn";
  }
  d.cancel = nullptr;
  const AnnotateSummary resumed = annotate_dataset(d);
  EXPECT_EQ(resumed.resumed, 1u);
  EXPECT_TRUE(slurp(dir / "d/ann.jsonl") == slurp(dir / "a/ann.jsonl"));
}

}  // namespace
}  // namespace handforge::annotator
