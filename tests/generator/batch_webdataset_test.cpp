// WebDataset output (generator/dataset/tar_archive.h): ustar shards that `tar -tf` lists with the
// members of each frame in order, that read back byte-exactly, and that verify.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/error.h"
#include "generator/dataset/dataset_verify.h"
#include "generator/dataset/tar_archive.h"
#include "tests/generator/batch_support.h"

namespace handforge::generator {
namespace {

using handforge::testing::TempDir;

std::string command_output(const std::string& command) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return out;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, p)) > 0) out.append(buffer, n);
  pclose(p);
  return out;
}

TEST(TarArchive, SystemTarListsAndExtractsMembers) {
  TempDir tmp;
  const std::string big(1500, 'x');  // spans blocks, exercises padding
  {
    TarWriter tar(tmp / "a.tar");
    tar.add("one.txt", "hello\n");
    tar.add("empty", "");
    tar.add("big.bin", big);
    tar.add(std::string(120, 'd') + "/long_name_in_the_prefix.txt", "p");
    tar.close();
  }
  EXPECT_FALSE(std::filesystem::exists(tmp / "a.tar.tmp"));
  EXPECT_EQ(std::filesystem::file_size(tmp / "a.tar") % 512, 0u);
  EXPECT_EQ(command_output("tar -tf " + tmp / "a.tar"),
            "one.txt\nempty\nbig.bin\n" + std::string(120, 'd') + "/long_name_in_the_prefix.txt\n");
  EXPECT_EQ(command_output("tar -xOf " + tmp / "a.tar" + " big.bin"), big);
  const auto members = read_tar(tmp / "a.tar");
  ASSERT_EQ(members.size(), 4u);
  EXPECT_EQ(members[0].data, "hello\n");
  EXPECT_EQ(members[2].data, big);
  // Deterministic metadata: mtime 0, uid/gid 0, mode 0644.
  EXPECT_NE(command_output("tar -tvf " + tmp / "a.tar").find("-rw-r--r-- 0/0"), std::string::npos);
  // A corrupted header is found.
  {
    std::fstream f(tmp / "a.tar", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(10);
    f.put('Z');
  }
  EXPECT_THROW(read_tar(tmp / "a.tar"), Error);
}

TEST(BatchWebDataset, ShardsHoldEachFramesMembersInOrder) {
  TempDir tmp;
  GenerateOptions o = testing::small_run(tmp / "w", 12);
  o.format = "webdataset";
  o.frames_per_shard = 5;
  const GenerateSummary s = generate(o);
  ASSERT_TRUE(s.complete);
  for (int t = 0; t < 3; ++t) {
    char name[32];
    std::snprintf(name, sizeof name, "shard-%06d.tar", t);
    std::string expected;
    for (int i = t * 5; i < std::min(12, t * 5 + 5); ++i)
      for (const char* suffix : {".depth.png", ".noisy.png", ".label.png", ".json"})
        expected += frame_id(i) + suffix + "\n";
    EXPECT_EQ(command_output("tar -tf " + tmp / ("w/" + std::string(name))), expected) << name;
  }
  EXPECT_FALSE(std::filesystem::exists(tmp / "w/shard-000003.tar"));
  EXPECT_FALSE(std::filesystem::exists(tmp / "w/.parts"));
  EXPECT_EQ(verify_dataset(tmp / "w").frames, 12u);
  // The depth member is the same PNG the native layout writes for that frame.
  generate(testing::small_run(tmp / "n", 12));
  const auto members = read_tar(tmp / "w/shard-000001.tar");
  EXPECT_EQ(members[0].name, frame_id(5) + ".depth.png");
  EXPECT_EQ(members[0].data, handforge::testing::slurp(tmp.path / "n/depth" / (frame_id(5) + ".png")));
}

}  // namespace
}  // namespace handforge::generator
