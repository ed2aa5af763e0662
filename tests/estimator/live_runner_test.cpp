// The live runner: a slow estimator drops frames (never queues them) and the summary says so;
// every source frame is either estimated or dropped; Ctrl-C (the cancel flag) ends a run cleanly,
// and SIGINT does so for `handforge run` with its outputs written; raw frames through a FIFO reach
// the estimator; bad sources are refused with one line.
#include <gtest/gtest.h>

#include <cmath>

#include <fcntl.h>
#include <fstream>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "estimator/live/directory_source.h"
#include "estimator/live/live_runner.h"
#include "estimator/live/pipe_source.h"
#include "estimator/live/source_spec.h"
#include "render/image/image_io.h"
#include "tests/estimator/corpus_fixture.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::estimator {
namespace {

using handforge::testing::error_of;
using handforge::testing::TempDir;

// Sleeps, then reports the nearest pixel's depth as every joint's z (so the test can see which
// frame it got). Counts concurrent calls: the runner must never estimate two frames at once.
class SleepyEstimator : public Estimator {
 public:
  explicit SleepyEstimator(std::chrono::milliseconds nap) : nap_(nap) {}
  std::string kind() const override { return "test-sleepy"; }
  JointEstimate estimate(const cv::Mat1f& depth, const render::CameraIntrinsics&) const override {
    if (++inside_ > 1) overlapped_ = true;
    std::this_thread::sleep_for(nap_);
    JointEstimate e;
    double lo = 1e9;
    for (int v = 0; v < depth.rows; ++v)
      for (int u = 0; u < depth.cols; ++u)
        if (depth(v, u) > 0) lo = std::min<double>(lo, depth(v, u));
    e.found = lo < 1e9;
    for (auto& p : e.xyz_m) p = {0, 0, lo};
    --inside_;
    return e;
  }
  mutable std::atomic<int> inside_{0};
  mutable std::atomic<bool> overlapped_{false};

 private:
  std::chrono::milliseconds nap_;
};

render::CameraIntrinsics tiny_camera() {
  render::CameraIntrinsics c;
  c.width = 32;
  c.height = 24;
  c.fx = c.fy = 30;
  c.cx = 16;
  c.cy = 12;
  return c;
}

// frames PNGs of a 10 x 10 "hand" at 0.4 m + 1 mm per frame in front of nothing.
void write_frames(const std::string& dir, int frames) {
  std::filesystem::create_directories(dir);
  for (int i = 0; i < frames; ++i) {
    cv::Mat1f d(24, 32, 0.0f);
    d(cv::Rect(10, 7, 10, 10)) = 0.4f + 0.001f * i;
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%03d.png", i);
    render::write_depth_png(dir + name, d);
  }
}

// Frames held in memory, released on the clock of a `fps` camera. The drop-policy tests use it
// rather than a PNG folder so that they measure the runner, not how fast a loaded CI host decodes
// files (a DirectorySource read took ~80 ms there and no frame was ever dropped).
class PacedMemorySource : public FrameSource {
 public:
  PacedMemorySource(int frames, double fps) : fps_(fps) {
    for (int i = 0; i < frames; ++i) {
      cv::Mat1f d(24, 32, 0.0f);
      d(cv::Rect(10, 7, 10, 10)) = 0.4f + 0.001f * i;
      frames_.push_back(d);
    }
  }
  bool next(SourceFrame& frame, const std::atomic<bool>& stop) override {
    if (stop.load() || next_ >= frames_.size()) return false;
    if (next_ == 0) start_ = LiveClock::now();
    const auto due = start_ + std::chrono::duration_cast<LiveClock::duration>(
                                  std::chrono::duration<double>(static_cast<double>(next_) / fps_));
    std::this_thread::sleep_until(due);
    frame.depth_m = frames_[next_].clone();
    frame.captured = std::max(due, LiveClock::now());
    frame.name = "memory";
    frame.index = next_++;
    return true;
  }
  render::CameraIntrinsics camera() const override { return tiny_camera(); }
  std::string describe() const override { return "memory"; }

 private:
  std::vector<cv::Mat1f> frames_;
  double fps_;
  size_t next_ = 0;
  LiveClock::time_point start_;
};

TEST(LiveRunner, SlowEstimatorDropsFramesAndReportsIt) {
  TempDir dir;
  PacedMemorySource source(40, 400.0);                   // a frame every 2.5 ms
  SleepyEstimator slow(std::chrono::milliseconds(20));   // takes 8 frame periods
  LiveOptions o;
  o.out_dir = dir / "out";
  const LiveSummary s = run_live(source, slow, o);
  EXPECT_EQ(s.frames_read, 40u);
  EXPECT_EQ(s.frames_estimated + s.frames_dropped, s.frames_read);  // nothing queued, nothing lost
  EXPECT_GT(s.frames_dropped, 20u);
  EXPECT_GE(s.frames_estimated, 2u);
  EXPECT_FALSE(slow.overlapped_);
  EXPECT_GE(s.processing_ms.p50, 19.0);
  EXPECT_GE(s.latency_ms.p99, s.processing_ms.p50);
  EXPECT_EQ(s.stop_reason, "end of source");
  EXPECT_EQ(s.frames_with_hand, s.frames_estimated);
  // One overlay and one log line per estimated frame; the last frame is always estimated.
  std::ifstream log(dir / "out/estimates.jsonl");
  std::string line, last;
  uint64_t lines = 0;
  while (std::getline(log, line)) last = line, ++lines;
  EXPECT_EQ(lines, s.frames_estimated);
  const auto j = nlohmann::json::parse(last);
  EXPECT_EQ(j["index"], 39);
  EXPECT_NEAR(j["xyz_m"][0][2].get<double>(), 0.439, 1e-6);
  EXPECT_TRUE(std::filesystem::exists(dir / "out/00000039.png"));
  const auto json = s.to_json();
  EXPECT_EQ(json["frames_dropped"], s.frames_dropped);
  EXPECT_TRUE(json["latency_ms"].contains("p90"));
}

TEST(LiveRunner, FastEstimatorKeepsEveryFrame) {
  PacedMemorySource source(10, 40.0);  // 25 ms per frame, estimates take ~0
  SleepyEstimator fast(std::chrono::milliseconds(0));
  const LiveSummary s = run_live(source, fast, LiveOptions{});
  EXPECT_EQ(s.frames_estimated + s.frames_dropped, 10u);
  EXPECT_LE(s.frames_dropped, 1u);  // at most a scheduling hiccup on a loaded (sanitizer) machine
  EXPECT_GT(s.source_fps, 25.0);    // paced by the source (10 frames over 9 periods: ~44 fps)
  EXPECT_LT(s.source_fps, 60.0);
}

TEST(LiveRunner, DirectorySourceReplaysEveryFrameInOrder) {
  TempDir dir;
  write_frames(dir / "frames", 12);
  DirectorySource source(dir / "frames", 1000.0, tiny_camera());
  std::atomic<bool> stop{false};
  SourceFrame f;
  for (int i = 0; i < 12; ++i) {
    ASSERT_TRUE(source.next(f, stop));
    EXPECT_EQ(f.index, static_cast<uint64_t>(i));
    EXPECT_NEAR(f.depth_m(12, 15), 0.4 + 0.001 * i, 1e-6);
    EXPECT_EQ(f.depth_m(0, 0), 0.0f);
  }
  EXPECT_FALSE(source.next(f, stop));
}

TEST(LiveRunner, CancelFlagEndsTheRunCleanly) {
  TempDir dir;
  write_frames(dir / "frames", 50);
  DirectorySource source(dir / "frames", 20.0, tiny_camera());  // would take 2.5 s
  SleepyEstimator est(std::chrono::milliseconds(1));
  std::atomic<bool> cancel{false};
  LiveOptions o;
  o.cancel = &cancel;
  std::thread ctrl_c([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    cancel = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  const LiveSummary s = run_live(source, est, o);
  ctrl_c.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(1));
  EXPECT_EQ(s.stop_reason, "interrupted");
  EXPECT_GT(s.frames_read, 0u);
  EXPECT_LT(s.frames_read, 50u);
}

// The verb itself (apps/cancel_on_interrupt.h): SIGINT ends the stream, and `handforge run` still
// commits estimates.jsonl, prints its summary and exits 0.
TEST(LiveRunner, SigintStopsTheRunVerbWithItsOutputsWritten) {
  TempDir dir;
  const std::string data = testing::tiny_corpus();
  const auto trained = handforge::testing::run_cli("train --kind mean-pose --data " + data + " --out " + dir / "m.model");
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const std::string model = dir / "m.model", source = "dir:" + data + ":10";  // 200 frames: 20 s
  const std::string out = dir / "live", summary = dir / "summary.json";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (!freopen(summary.c_str(), "w", stdout)) _exit(126);
    execl(HANDFORGE_CLI, HANDFORGE_CLI, "run", "--model", model.c_str(), "--source", source.c_str(), "--json",
          "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Interrupt once the first estimate is on disk (the handler is installed by then).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!std::filesystem::exists(out + "/00000000.png") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(kill(child, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const auto s = nlohmann::json::parse(handforge::testing::slurp(summary));
  EXPECT_EQ(s.at("stop_reason"), "interrupted") << s.dump();
  EXPECT_GT(s.at("frames_estimated").get<int>(), 0);
  EXPECT_LT(s.at("frames_read").get<int>(), 200);
  std::ifstream log(out + "/estimates.jsonl");
  std::string line;
  int lines = 0;
  while (std::getline(log, line)) ++lines;
  EXPECT_EQ(lines, s.at("frames_estimated").get<int>());
}

TEST(LiveRunner, PipeFramesReachTheEstimator) {
  TempDir dir;
  const std::string fifo = dir / "depth.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  PipeSource source(fifo, tiny_camera());
  std::thread producer([&] {
    const int fd = ::open(fifo.c_str(), O_WRONLY);
    for (int i = 0; i < 5; ++i) {
      std::vector<uint16_t> mm(32 * 24, 0);
      for (int v = 7; v < 17; ++v)
        for (int u = 10; u < 20; ++u) mm[v * 32 + u] = static_cast<uint16_t>(500 + i);
      ASSERT_EQ(::write(fd, mm.data(), mm.size() * 2), static_cast<ssize_t>(mm.size() * 2));  // x86: little endian
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::close(fd);
  });
  SleepyEstimator est(std::chrono::milliseconds(0));
  LiveOptions o;
  o.out_dir = dir / "out";
  const LiveSummary s = run_live(source, est, o);
  producer.join();
  EXPECT_EQ(s.frames_read, 5u);
  // 20 ms apart, an instant estimator takes every frame; on a starved machine the mailbox may still
  // replace one (as designed), so the check is that every frame is accounted for and that the
  // estimates are of the frames sent, in order.
  EXPECT_EQ(s.frames_estimated + s.frames_dropped, 5u);
  EXPECT_GE(s.frames_estimated, 3u);
  std::ifstream log(dir / "out/estimates.jsonl");
  std::string line;
  int previous = -1, lines = 0;
  while (std::getline(log, line)) {
    const double z = nlohmann::json::parse(line)["xyz_m"][0][2].get<double>();
    const int frame = static_cast<int>(std::lround((z - 0.5) / 0.001));
    EXPECT_NEAR(z, 0.5 + 0.001 * frame, 1e-6);
    EXPECT_GT(frame, previous);
    EXPECT_LT(frame, 5);
    previous = frame;
    ++lines;
  }
  EXPECT_EQ(lines, static_cast<int>(s.frames_estimated));
}

TEST(LiveRunner, BadSourcesAreRefused) {
  TempDir dir;
  SourceOptions o;
  EXPECT_NE(error_of([&] { open_frame_source("usb:0", o); }).find("expected dir:PATH[:FPS], pipe:PATH"), std::string::npos);
  EXPECT_NE(error_of([&] { open_frame_source("pipe:" + dir / "x", o); }).find("needs --camera"), std::string::npos);
  write_frames(dir / "frames", 1);
  EXPECT_NE(error_of([&] { open_frame_source("dir:" + dir / "frames", o); }).find("needs --camera"), std::string::npos);
  o.camera = tiny_camera();
  EXPECT_NE(error_of([&] { open_frame_source("dir:" + dir / "frames:fast", o); }).find("frame rate 'fast'"), std::string::npos);
  EXPECT_EQ(error_of([&] { open_frame_source("dir:" + dir / "frames:15", o); }), "");
  EXPECT_NE(error_of([&] { open_frame_source("dir:" + dir / "empty", o); }).find("no such folder"), std::string::npos);
  render::CameraIntrinsics big = tiny_camera();
  big.width = 64;
  o.camera = big;
  auto wrong_size = open_frame_source("dir:" + dir / "frames", o);
  std::atomic<bool> stop{false};
  SourceFrame f;
  EXPECT_NE(error_of([&] { wrong_size->next(f, stop); }).find("32x24 image, expected the camera size 64x24"), std::string::npos);
  // The CLI: one line, exit 1 (the model is checked before the source is opened).
  const auto r = handforge::testing::run_cli("run --model " + dir / "none.hfm" + " --source dir:" + dir / "frames");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.error_is_one_line()) << r.err;
}

}  // namespace
}  // namespace handforge::estimator
