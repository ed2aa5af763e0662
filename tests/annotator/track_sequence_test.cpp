// Tracking through a sequence and the dataset run (annotator/track/annotate_dataset.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <thread>

#include "annotator/click/simulated_clicks.h"
#include "annotator/track/annotate_dataset.h"
#include "generator/dataset/dataset_reader.h"
#include "render/hand/pose.h"
#include "render/image/image_io.h"
#include "tests/annotator/sequence_fixture.h"
#include "tests/support/cli.h"

namespace handforge::annotator {
namespace {

using handforge::testing::slurp;
using handforge::testing::TempDir;

// Fast settings for tests: a smaller swarm than the 64 x 30 default, the same for tracked frames.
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
  o.track_particles = 16;
  o.track_generations = 10;
  o.annotate.nn_seeds = 3;
  return o;
}

// Simulated clicks on every `every`-th frame of the fixture (frames 0, every, 2 every, ...).
void write_clicks_every(const std::string& path, int every) {
  SimulatedClickOptions so;
  so.every = every;
  write_clicks_file(path, simulate_clicks(testing::sequence_fixture().data, so));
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
  write_clicks_every(dir / "clicks.jsonl", 4);  // frames 0, 4, 8 of 12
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

// One forward-only run and two two-way runs (the nearer track kept / the tracks blended) of the
// same clicks, frames 0, 4, 8 of 12: 1-3 and 5-7 lie between clicked frames, 9-11 after the last.
// Made once for the tests below; tracks disagree above 1 mm is flagged.
struct TwoWayRuns {
  TempDir dir;
  std::vector<AnnotationRecord> forward, nearer, blend;
  uint64_t nearer_fitted = 0;
};

const TwoWayRuns& two_way_runs() {
  static const TwoWayRuns runs = [] {
    TwoWayRuns r;
    write_clicks_every(r.dir / "clicks.jsonl", 4);
    for (const char* sub : {"one", "nearer", "blend"}) std::filesystem::create_directories(r.dir / sub);
    AnnotateRunOptions one = fast_run(r.dir / "clicks.jsonl", r.dir / "one/ann.jsonl");
    one.track = true;
    one.two_way = false;
    annotate_dataset(one);
    AnnotateRunOptions nearer = one;
    nearer.out = r.dir / "nearer/ann.jsonl";
    nearer.two_way = true;
    nearer.track_merge = "nearer";
    nearer.max_track_disagreement_mm = 1.0;
    r.nearer_fitted = annotate_dataset(nearer).fitted;
    AnnotateRunOptions blend = nearer;
    blend.out = r.dir / "blend/ann.jsonl";
    blend.track_merge = "blend";
    annotate_dataset(blend);
    r.forward = read_annotations(one.out);
    r.nearer = read_annotations(nearer.out);
    r.blend = read_annotations(blend.out);
    return r;
  }();
  return runs;
}

TEST(TrackSequence, TwoWayTracksKeepTheFitFromTheNearerClickAndFlagWhereTheyDisagree) {
  const TwoWayRuns& runs = two_way_runs();
  const TempDir& dir = runs.dir;
  EXPECT_EQ(runs.nearer_fitted, 12u);
  const auto &forward = runs.forward, &both = runs.nearer;
  ASSERT_EQ(forward.size(), 12u);
  ASSERT_EQ(both.size(), 12u);
  int backward_kept = 0;
  for (size_t i = 0; i < both.size(); ++i) {
    const AnnotationRecord &f = forward[i], &b = both[i];
    ASSERT_EQ(f.frame, b.frame);
    const int k = std::stoi(b.frame);
    const bool between = k % 4 != 0 && k < 8;
    if (k % 4 == 0) {
      EXPECT_EQ(b.source, "clicks");
      EXPECT_EQ(b.track, "");
    } else {
      EXPECT_EQ(f.track, "forward") << b.frame;
    }
    if (between) {
      // The forward track is the same in both runs. Frames 1 and 5 are nearer the forward track's
      // clicked frame, 3 and 7 the backward one's, 2 and 6 halfway: the lower energy of the two.
      ASSERT_TRUE(b.tracks_disagree_mm) << b.frame;
      EXPECT_EQ(b.track, k % 4 == 1 ? "forward" : k % 4 == 3 ? "backward" : b.track) << b.frame;
      if (k % 4 == 2) {
        EXPECT_LE(b.energy.total, f.energy.total) << b.frame;
      }
      const bool flagged = std::count(b.flags.begin(), b.flags.end(), kFlagTracksDisagree) > 0;
      EXPECT_EQ(flagged, *b.tracks_disagree_mm > 1.0) << b.frame << ": " << *b.tracks_disagree_mm << " mm";
      if (flagged) {
        EXPECT_TRUE(b.flagged()) << b.frame;  // a review flag
      }
      backward_kept += b.track == "backward";
      if (b.track == "forward") {
        EXPECT_EQ(b.xyz_m, f.xyz_m) << b.frame;
      }
    } else {
      EXPECT_FALSE(b.tracks_disagree_mm) << b.frame;
      EXPECT_EQ(record_to_json(b), record_to_json(f)) << b.frame;
    }
    ASSERT_TRUE(b.labels);
    EXPECT_EQ(*b.labels, "ann.labels/" + b.frame + ".png");
    EXPECT_TRUE(std::filesystem::exists(dir / ("nearer/" + *b.labels)));
  }
  EXPECT_GE(backward_kept, 2);
  for (const auto& e : std::filesystem::directory_iterator(dir / "nearer/ann.labels"))
    EXPECT_EQ(e.path().string().find(".backward."), std::string::npos) << e.path();
}

TEST(TrackSequence, TwoWayTracksBlendThePosesByTheNearnessOfTheirClickedFrames) {
  const TwoWayRuns& runs = two_way_runs();
  const TempDir& dir = runs.dir;
  const auto &forward = runs.forward, &near = runs.nearer, &mixed = runs.blend;
  ASSERT_EQ(mixed.size(), 12u);
  for (size_t i = 0; i < mixed.size(); ++i) {
    const AnnotationRecord& m = mixed[i];
    const int k = std::stoi(m.frame);
    if (k % 4 == 0 || k > 8) {
      EXPECT_EQ(record_to_json(m), record_to_json(near[i])) << m.frame;  // one track only
      continue;
    }
    EXPECT_EQ(m.track, "blend") << m.frame;
    EXPECT_EQ(m.source, "tracked") << m.frame;
    ASSERT_TRUE(m.tracks_disagree_mm && near[i].tracks_disagree_mm);
    EXPECT_EQ(*m.tracks_disagree_mm, *near[i].tracks_disagree_mm) << m.frame;
    // Frames 3 and 7: the nearer run kept the backward fit, so both fits are known; the blend lies
    // 3/4 of the way from the forward fit to it.
    if (k % 4 == 3) {
      ASSERT_EQ(near[i].track, "backward");
      const render::HandPose expected = render::blend_poses(forward[i].pose, near[i].pose, 0.75);
      EXPECT_LT((m.pose.translation - expected.translation).norm(), 1e-9) << m.frame;
      EXPECT_LT(m.pose.rotation.angularDistance(expected.rotation), 1e-9) << m.frame;
      for (int a = 0; a < render::kAngleCount; ++a) EXPECT_NEAR(m.pose.angles[a], expected.angles[a], 1e-9) << m.frame;
    }
    // The energy is that of the blended pose, not copied from either fit; its labels are written.
    EXPECT_NE(m.energy.total, forward[i].energy.total) << m.frame;
    ASSERT_TRUE(m.labels);
    EXPECT_TRUE(std::filesystem::exists(dir / ("blend/" + *m.labels))) << m.frame;
  }
}

TEST(TrackSequence, TwoWayTrackingResumesToTheSameBytes) {
  TempDir dir;
  write_clicks_every(dir / "clicks.jsonl", 4);
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b");
  AnnotateRunOptions a = fast_run(dir / "clicks.jsonl", dir / "a/ann.jsonl");
  a.track = true;
  annotate_dataset(a);
  // Interrupted on the backward track (the 12 forward fits and one backward fit are in the partial
  // file: 14 lines with its identity line), then run again.
  AnnotateRunOptions b = a;
  b.out = dir / "b/ann.jsonl";
  std::atomic<bool> stop{false}, finished{false};
  b.cancel = &stop;
  std::thread watcher([&] {
    while (!finished) {
      std::ifstream in(b.out + ".partial");
      if (std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n') >= 14) stop = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  const AnnotateSummary first = annotate_dataset(b);
  finished = true;
  watcher.join();
  EXPECT_EQ(first.stopped, "interrupted");
  b.cancel = nullptr;
  const AnnotateSummary second = annotate_dataset(b);
  EXPECT_TRUE(second.complete);
  EXPECT_GE(second.resumed, 13u);
  EXPECT_LT(second.resumed, 18u);
  EXPECT_TRUE(slurp(dir / "a/ann.jsonl") == slurp(dir / "b/ann.jsonl"));
  EXPECT_TRUE(slurp(dir / "a/ann.labels/00000006.png") == slurp(dir / "b/ann.labels/00000006.png"));
}

TEST(TrackSequence, ALearnedForegroundRunsBeforeTheBlob) {
  TempDir dir;
  write_clicks_every(dir / "clicks.jsonl", 6);
  for (const char* sub : {"plain", "same", "blank"}) std::filesystem::create_directories(dir / sub);
  AnnotateRunOptions plain = fast_run(dir / "clicks.jsonl", dir / "plain/ann.jsonl");
  annotate_dataset(plain);
  // A foreground that keeps every pixel changes nothing; one that keeps none leaves no hand.
  AnnotateRunOptions same = fast_run(dir / "clicks.jsonl", dir / "same/ann.jsonl");
  same.annotate.foreground = [](const cv::Mat1f& depth, const render::CameraIntrinsics&) { return depth.clone(); };
  same.annotate.foreground_name = "identity";
  annotate_dataset(same);
  EXPECT_TRUE(slurp(dir / "plain/ann.jsonl") == slurp(dir / "same/ann.jsonl"));
  AnnotateRunOptions blank = fast_run(dir / "clicks.jsonl", dir / "blank/ann.jsonl");
  blank.annotate.foreground = [](const cv::Mat1f& depth, const render::CameraIntrinsics&) {
    return cv::Mat1f(depth.size(), 0.0f);
  };
  blank.annotate.foreground_name = "nothing";
  annotate_dataset(blank);
  const auto records = read_annotations(blank.out);
  ASSERT_FALSE(records.empty());
  for (const auto& r : records)
    EXPECT_NE(std::find(r.flags.begin(), r.flags.end(), kFlagSmallHand), r.flags.end()) << r.frame;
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
  write_clicks_every(dir / "clicks.jsonl", 6);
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
