// The live runner's parts: the single-slot mailbox drops, never queues; latency percentiles;
// the pipe source reads raw frames a test writes (file and FIFO); nearest-blob segmentation.
#include <gtest/gtest.h>

#include <cmath>
#include <fcntl.h>
#include <fstream>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

#include "estimator/eval/hand_segmenter.h"
#include "estimator/live/frame_mailbox.h"
#include "estimator/live/latency_histogram.h"
#include "estimator/live/pipe_source.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::estimator {
namespace {

using handforge::testing::error_of;
using handforge::testing::TempDir;

SourceFrame numbered(uint64_t i) {
  SourceFrame f;
  f.index = i;
  return f;
}

TEST(LiveStreamParts, MailboxKeepsOnlyTheNewestFrame) {
  FrameMailbox box;
  EXPECT_FALSE(box.put(numbered(0)));
  EXPECT_TRUE(box.put(numbered(1)));  // 0 was never taken: dropped
  EXPECT_TRUE(box.put(numbered(2)));
  EXPECT_EQ(box.dropped(), 2u);
  auto f = box.take();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->index, 2u);
  EXPECT_FALSE(box.take_for(std::chrono::milliseconds(1)));  // empty: time-out
  EXPECT_FALSE(box.finished());
  box.put(numbered(3));
  box.close();
  EXPECT_FALSE(box.finished());  // the last frame is still delivered after close
  f = box.take();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->index, 3u);
  EXPECT_TRUE(box.finished());
  EXPECT_FALSE(box.take());
}

TEST(LiveStreamParts, LatencyPercentilesWithinOnePercent) {
  LatencyHistogram h;
  for (int i = 1; i <= 1000; ++i) h.add(i * 1e-3);  // 1 .. 1000 ms
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_NEAR(h.quantile(0.5), 0.500, 0.500 * 0.011);
  EXPECT_NEAR(h.quantile(0.9), 0.900, 0.900 * 0.011);
  EXPECT_NEAR(h.quantile(0.99), 0.990, 0.990 * 0.011);
  EXPECT_DOUBLE_EQ(h.max(), 1.0);
  EXPECT_DOUBLE_EQ(h.min(), 1e-3);
  EXPECT_NEAR(h.mean(), 0.5005, 1e-12);
  EXPECT_DOUBLE_EQ(h.quantile(1.0), 1.0);
  EXPECT_EQ(LatencyHistogram().quantile(0.5), 0.0);
}

std::vector<uint8_t> raw_frame(int w, int h, uint16_t base) {
  std::vector<uint8_t> bytes;
  for (int i = 0; i < w * h; ++i) {
    const uint16_t mm = static_cast<uint16_t>(base + i);
    bytes.push_back(mm & 0xff);
    bytes.push_back(mm >> 8);
  }
  return bytes;
}

render::CameraIntrinsics small_camera() {
  render::CameraIntrinsics c;
  c.width = 4;
  c.height = 3;
  c.cx = 2;
  c.cy = 1.5;
  return c;
}

TEST(LiveStreamParts, PipeSourceReadsLittleEndianMillimetresFromAFile) {
  TempDir dir;
  {
    std::ofstream out(dir / "frames.raw", std::ios::binary);
    for (uint16_t base : {500, 1000}) {
      const auto b = raw_frame(4, 3, base);
      out.write(reinterpret_cast<const char*>(b.data()), b.size());
    }
    out.write("\x01\x02\x03", 3);  // a truncated third frame
  }
  PipeSource source(dir / "frames.raw", small_camera());
  std::atomic<bool> stop{false};
  SourceFrame f;
  ASSERT_TRUE(source.next(f, stop));
  EXPECT_EQ(f.index, 0u);
  EXPECT_FLOAT_EQ(f.depth_m(0, 0), 0.5f);
  EXPECT_FLOAT_EQ(f.depth_m(2, 3), 0.511f);  // row-major: pixel 11
  ASSERT_TRUE(source.next(f, stop));
  EXPECT_FLOAT_EQ(f.depth_m(0, 1), 1.001f);
  EXPECT_FALSE(source.next(f, stop));
  EXPECT_NE(source.warning().find("ended inside frame 2 (3 of 24 bytes)"), std::string::npos);
}

TEST(LiveStreamParts, PipeSourceReadsFramesWrittenIntoAFifo) {
  TempDir dir;
  const std::string fifo = dir / "depth.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  PipeSource source(fifo, small_camera());  // opens without a writer
  std::thread writer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the reader waits for us
    const int fd = ::open(fifo.c_str(), O_WRONLY);
    for (uint16_t base = 100; base < 400; base += 100) {
      const auto b = raw_frame(4, 3, base);
      // Written in two pieces: the reader must assemble partial reads.
      ASSERT_EQ(::write(fd, b.data(), 10), 10);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      ASSERT_EQ(::write(fd, b.data() + 10, b.size() - 10), static_cast<ssize_t>(b.size() - 10));
    }
    ::close(fd);
  });
  std::atomic<bool> stop{false};
  SourceFrame f;
  std::vector<float> first_pixels;
  while (source.next(f, stop)) first_pixels.push_back(f.depth_m(0, 0));
  writer.join();
  EXPECT_EQ(first_pixels, (std::vector<float>{0.1f, 0.2f, 0.3f}));
  EXPECT_EQ(source.warning(), "");
}

TEST(LiveStreamParts, PipeSourceStopsPromptlyWithoutAWriter) {
  TempDir dir;
  const std::string fifo = dir / "idle.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  PipeSource source(fifo, small_camera());
  std::atomic<bool> stop{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stop = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  SourceFrame f;
  EXPECT_FALSE(source.next(f, stop));
  stopper.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  EXPECT_NE(error_of([&] { PipeSource(dir / "absent", small_camera()); }).find("no such file"), std::string::npos);
}

TEST(LiveStreamParts, BlobSegmentationKeepsTheClosestConnectedRegion) {
  // Far wall at 1.5 m, a "hand" square at 0.40-0.42 m, a separate object at 0.50 m, and a few
  // noise pixels at 0.2 m that must not become the near edge. (The wrist cut on real hands is
  // tested in tests/annotator/segment_hand_test.cpp; this square is shorter than a hand.)
  cv::Mat1f depth(60, 80, 1.5f);
  depth(cv::Rect(10, 10, 20, 20)) = 0.40f;
  depth(cv::Rect(10, 25, 20, 5)) = 0.42f;
  depth(cv::Rect(50, 10, 20, 20)) = 0.50f;
  depth(0, 79) = depth(59, 0) = 0.2f;
  depth(30, 40) = 0.0f;
  const render::CameraIntrinsics camera{80, 60, 80.0, 80.0, 40.0, 30.0};
  const HandSegmentation blob = HandSegmentation::from_name("blob", "--segment");
  const cv::Mat1f hand = blob.apply(depth, {}, camera);
  EXPECT_EQ(cv::countNonZero(hand), 400);
  EXPECT_FLOAT_EQ(hand(12, 12), 0.40f);
  EXPECT_FLOAT_EQ(hand(27, 12), 0.42f);
  EXPECT_EQ(hand(12, 55), 0.0f);  // the second object is within the band but not connected
  EXPECT_EQ(hand(0, 79), 0.0f);
  cv::Mat1f empty(60, 80, 0.0f);
  EXPECT_EQ(cv::countNonZero(blob.apply(empty, {}, camera)), 0);
  HandSegmentation bad = blob;
  bad.blob.band_m = -1;
  EXPECT_NE(error_of([&] { bad.validate(); }).find("expected > 0"), std::string::npos);
}

}  // namespace
}  // namespace handforge::estimator
