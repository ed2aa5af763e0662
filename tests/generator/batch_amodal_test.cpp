// Amodal part masks in generated datasets (generate --amodal, docs/formats.md): named in the frame
// records and dataset.json, deterministic, verified, merged, resumed, in tar shards, and leaving
// every other file of the run as it is without them.
#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <chrono>
#include <fstream>
#include <thread>

#include "core/error.h"
#include "core/json_lines.h"
#include "generator/dataset/dataset_merge.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/dataset/dataset_verify.h"
#include "generator/dataset/tar_archive.h"
#include "render/hand/pose_io.h"
#include "render/image/image_io.h"
#include "render/raycast/amodal_mask.h"
#include "tests/generator/batch_support.h"

namespace handforge::generator {
namespace {

using handforge::testing::slurp;
using handforge::testing::TempDir;
namespace fs = std::filesystem;

GenerateOptions amodal_run(const std::string& out, int64_t count, int threads = 2) {
  GenerateOptions o = testing::small_run(out, count, threads);
  o.amodal = true;
  return o;
}

TEST(BatchAmodal, MasksAreNamedHoldTheVisiblePartsAndChangeNoOtherFile) {
  TempDir tmp;
  generate(testing::small_run(tmp / "plain", 8));
  generate(amodal_run(tmp / "amodal", 8));
  // Off: nothing names the masks (the bytes of runs before them).
  EXPECT_EQ(slurp(tmp.path / "plain/dataset.json").find("amodal"), std::string::npos);
  EXPECT_EQ(slurp(tmp.path / "plain/frames.jsonl").find("amodal"), std::string::npos);
  EXPECT_FALSE(fs::exists(tmp.path / "plain/amodal"));

  const DatasetInfo info = read_dataset_info(tmp / "amodal/dataset.json");
  EXPECT_TRUE(info.amodal);
  EXPECT_EQ(info.generator["output"]["amodal"], true);
  DatasetReader with(tmp / "amodal"), without(tmp / "plain");
  DatasetFrame a, b;
  int hidden = 0;
  while (with.next(a)) {
    ASSERT_TRUE(without.next(b));
    ASSERT_EQ(a.files.amodal, "amodal/" + a.id + ".png");
    // The same frame but for the mask's name; the same images.
    nlohmann::json record = frame_to_json(a);
    record["files"].erase("amodal");
    EXPECT_EQ(record, frame_to_json(b));
    for (const std::string& file : {a.files.depth, *a.files.depth_noisy, *a.files.label})
      EXPECT_EQ(slurp(tmp.path / "amodal" / file), slurp(tmp.path / "plain" / file)) << file;
    const cv::Mat1b labels = render::read_label_png(with.path(*a.files.label));
    const cv::Mat_<uint16_t> amodal = render::read_amodal_png(with.path(*a.files.amodal), labels.size());
    for (int v = 0; v < labels.rows; ++v)
      for (int u = 0; u < labels.cols; ++u) {
        const int label = labels(v, u);
        if (label >= 1 && label <= render::kAmodalPartCount) {
          ASSERT_NE(amodal(v, u) & render::amodal_bit(label), 0) << a.id << " " << u << "," << v;
        }
        hidden += std::popcount(static_cast<unsigned>(amodal(v, u))) > 1;
      }
  }
  EXPECT_GT(hidden, 100);  // pixels where a part lies behind the visible one
}

TEST(BatchAmodal, OneAndTwoThreadsAndFourShardsMergedWriteTheSameBytes) {
  TempDir tmp;
  constexpr int kCount = 12;
  generate(amodal_run(tmp / "one", kCount, 1));
  generate(amodal_run(tmp / "two", kCount, 2));
  EXPECT_TRUE(testing::same_folders(tmp.path / "one", tmp.path / "two"));
  std::vector<std::string> shards;
  for (int k = 0; k < 4; ++k) {
    GenerateOptions o = amodal_run(tmp / ("s" + std::to_string(k)), kCount);
    o.shard = {k, 4};
    generate(o);
    shards.push_back(tmp / ("s" + std::to_string(k)));
  }
  merge_datasets(tmp / "merged", shards);
  EXPECT_TRUE(testing::same_folders(tmp.path / "one", tmp.path / "merged"));
  const VerifySummary v = verify_dataset(tmp / "merged");
  EXPECT_EQ(v.frames, static_cast<uint64_t>(kCount));
  EXPECT_EQ(v.files, 4u * kCount);  // depth, noisy depth, labels, amodal
}

TEST(BatchAmodal, ResumeRendersTheFramesWhoseMaskIsMissing) {
  TempDir tmp;
  generate(amodal_run(tmp / "reference", 40, 1));
  // A run stopped part way (as by Ctrl-C), one complete frame's mask lost.
  std::atomic<bool> cancel{false};
  GenerateOptions o = amodal_run(tmp / "resumed", 40, 1);
  o.cancel = &cancel;
  std::thread stopper([&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!fs::exists(tmp.path / "resumed/.parts/00000003.json") && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    cancel = true;
  });
  const GenerateSummary stopped = generate(o);
  stopper.join();
  ASSERT_EQ(stopped.stopped, "interrupted") << "the run ended before it could be stopped";
  ASSERT_TRUE(fs::remove(tmp.path / "resumed/amodal/00000001.png"));
  o.cancel = nullptr;
  const GenerateSummary resumed = generate(o);
  EXPECT_TRUE(resumed.complete);
  EXPECT_EQ(resumed.kept + resumed.rendered, 40u);
  EXPECT_LT(resumed.kept, stopped.rendered);  // frame 1 was rendered again
  EXPECT_TRUE(testing::same_folders(tmp.path / "reference", tmp.path / "resumed"));
}

TEST(BatchAmodal, TarShardsHoldTheMaskBeforeTheRecord) {
  TempDir tmp;
  GenerateOptions o = amodal_run(tmp / "w", 6);
  o.format = "webdataset";
  o.frames_per_shard = 4;
  generate(o);
  generate(amodal_run(tmp / "n", 6));
  const std::vector<TarMember> members = read_tar(tmp / "w/shard-000001.tar");
  ASSERT_EQ(members.size(), 10u);
  EXPECT_EQ(members[3].name, frame_id(4) + ".amodal.png");
  EXPECT_EQ(members[3].data, slurp(tmp.path / "n/amodal" / (frame_id(4) + ".png")));
  EXPECT_EQ(members[4].name, frame_id(4) + ".json");
  const DatasetInfo info = read_dataset_info(tmp / "w/dataset.json");
  EXPECT_TRUE(info.amodal);
  EXPECT_EQ(verify_dataset(tmp / "w").files, 5u * 6);
}

TEST(BatchAmodal, VerifyNamesAMissingUnreadableOrMisSizedMask) {
  TempDir tmp;
  generate(amodal_run(tmp / "d", 3));
  const std::string mask = tmp / "d/amodal/00000002.png";
  auto refused = [&](const std::string& needle) {
    try {
      verify_dataset(tmp / "d");
      ADD_FAILURE() << "verify accepted " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const std::string bytes = slurp(mask);
  fs::remove(mask);
  refused("amodal/00000002.png");
  render::write_label_png(mask, cv::Mat1b::zeros(240, 320));  // 8-bit
  refused("00000002.png: 8-bit image");
  render::write_amodal_png(mask, cv::Mat_<uint16_t>::zeros(120, 160));
  refused("00000002.png");
  std::ofstream(mask, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  refused("00000002.png");
  std::ofstream(mask, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_EQ(verify_dataset(tmp / "d").frames, 3u);
}

TEST(BatchAmodal, ConfigKeyRoundTripsAndIsTyped) {
  GeneratorConfig c = testing::small_config(2);
  EXPECT_FALSE(generator_config_to_json(c)["output"].contains("amodal"));
  c.amodal = true;
  const GeneratorConfig back = generator_config_from_json(generator_config_to_json(c), "c.json");
  EXPECT_TRUE(back.amodal);
  nlohmann::json bad = generator_config_to_json(c);
  bad["output"]["amodal"] = "yes";
  try {
    generator_config_from_json(bad, "c.json");
    FAIL() << "accepted a string";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("c.json: output.amodal: expected true or false"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace handforge::generator
