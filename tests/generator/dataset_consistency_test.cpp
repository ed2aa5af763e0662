// Readers refuse what would make them write wrong data (docs/reliability.md "What is validated
// where"): records that disagree with dataset.json (null joints, duplicated, swapped or missing
// frames), a truncated NYU joint_data.mat, numbers beyond float range, stray temporaries. Each case
// is refused by every reader with one line naming the file and line, and nothing is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/json_lines.h"
#include "render/hand/pose_io.h"
#include "tests/generator/formats_support.h"

namespace handforge::generator {
namespace {

namespace fs = std::filesystem;
using namespace handforge::generator::testing;

void write_lines(const std::string& path, const std::vector<std::string>& lines) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  for (const std::string& l : lines) out << l << '\n';
}

// A copy of `dir` at `to` whose frame record `line` (0-based) has `key` set to `value`.
void edit_record(const std::string& dir, const std::string& to, size_t line, const std::string& key,
                 const nlohmann::json& value) {
  fs::remove_all(to);
  fs::copy(dir, to, fs::copy_options::recursive);
  std::vector<std::string> lines = lines_of(to + "/frames.jsonl");
  nlohmann::json record = nlohmann::json::parse(lines.at(line));
  record[nlohmann::json::json_pointer(key)] = value;
  lines[line] = record.dump();
  write_lines(to + "/frames.jsonl", lines);
}

TEST(DatasetConsistency, NullJointsAreRefusedByExportOfEveryLayoutAndByVerify) {
  TempDir tmp;
  for (const std::string format : {"icvl", "nyu", "msra"}) {
    const std::string g = tmp / format, bad = tmp / (format + "-null");
    generate_small(g, format, 3);
    edit_record(g, bad, 1, "/joints", nullptr);
    const std::string where = "frames.jsonl:2: joints: null, expected a value in a generated dataset";
    expect_error(run_cli("dataset export " + bad + " --format " + format + " --quiet --out " + tmp / "x"), where);
    EXPECT_FALSE(fs::exists(tmp / "x"));
    expect_error(run_cli("dataset verify " + bad), where);
  }
  // An imported dataset whose dataset.json counts joints for every frame: one null record among them.
  export_to(tmp / "icvl", "icvl", tmp / "icvl-l");
  import_from(tmp / "icvl-l", "icvl", tmp / "imported");
  edit_record(tmp / "imported", tmp / "imported-null", 0, "/joints", nullptr);
  const std::string where = "frames.jsonl:1: joints: null, but dataset.json counts every frame with joints";
  expect_error(run_cli("dataset export " + tmp / "imported-null" + " --format icvl --quiet --out " + tmp / "y"), where);
  EXPECT_FALSE(fs::exists(tmp / "y"));
  expect_error(run_cli("dataset verify " + tmp / "imported-null"), where);
}

TEST(DatasetConsistency, DuplicatedSwappedOrMissingRecordsAreRefusedByEveryReader) {
  TempDir tmp;
  const std::string g = tmp / "g";
  generate_small(g, "icvl", 4);
  const std::vector<std::string> lines = lines_of(g + "/frames.jsonl");
  struct Case {
    std::string name;
    std::vector<std::string> lines;
    std::string error;
  };
  const Case cases[] = {
      {"duplicated", {lines[0], lines[1], lines[1], lines[3]}, "frames.jsonl:3: frame index 1, expected 2"},
      {"swapped", {lines[1], lines[0], lines[2], lines[3]}, "frames.jsonl:1: frame index 1, expected 0"},
      {"missing", {lines[0], lines[1], lines[2]}, "frames.jsonl: 3 frames, expected 4"},
      {"extra", {lines[0], lines[1], lines[2], lines[3], lines[3]}, "frames.jsonl:5: more frames than dataset.json's 4"},
  };
  for (const Case& c : cases) {
    const std::string dir = tmp / c.name;
    fs::copy(g, dir, fs::copy_options::recursive);
    write_lines(dir + "/frames.jsonl", c.lines);
    expect_error(run_cli("dataset verify " + dir), c.error);
    expect_error(run_cli("dataset export " + dir + " --format icvl --quiet --out " + tmp / "x"), c.error);
    expect_error(run_cli("dataset stats " + dir + " --quiet"), c.error);
    EXPECT_FALSE(fs::exists(tmp / "x"));
    // A preview reads the records up to the last frame it shows: a record after them is not its concern.
    if (c.name == "extra") continue;
    expect_error(run_cli("dataset preview " + dir + " --frames 4 --out " + tmp / "p.png"), c.error);
    EXPECT_FALSE(fs::exists(tmp / "p.png"));
  }
  // An id that disagrees with the index, and joints whose uvd is not their projection.
  edit_record(g, tmp / "id", 2, "/id", "00000009");
  expect_error(run_cli("dataset verify " + tmp / "id"), "frames.jsonl:3: id '00000009', expected '00000002'");
  edit_record(g, tmp / "uvd", 0, "/joints/uvd/4/0", 1.0);
  expect_error(run_cli("dataset verify " + tmp / "uvd"), "frames.jsonl:1: joints.uvd[4]: [1, ");
  edit_record(g, tmp / "denormal", 0, "/joints/xyz_m/7/2", 4.9e-320);
  expect_error(run_cli("dataset verify " + tmp / "denormal"), "frames.jsonl:1: joints.xyz_m[7]: ");
}

TEST(DatasetConsistency, TruncatedNyuJointDataIsRefused) {
  TempDir tmp;
  generate_small(tmp / "g", "nyu", 3);
  export_to(tmp / "g", "nyu", tmp / "n");
  const std::string mat = tmp / "n/joint_data.mat";
  const std::string bytes = slurp(mat);
  // joint_xyz is the last variable: cut inside its values.
  std::ofstream(mat, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 200);
  expect_error(run_cli("dataset import " + tmp / "n" + " --format nyu --quiet --out " + tmp / "i"),
               "joint_data.mat: truncated MAT-file: the element at byte ");
  EXPECT_FALSE(fs::exists(tmp / "i"));
  std::ofstream(mat, std::ios::binary | std::ios::trunc) << bytes << "12345";
  expect_error(run_cli("dataset import " + tmp / "n" + " --format nyu --quiet --out " + tmp / "i"),
               "joint_data.mat: truncated MAT-file: 5 bytes at byte ");
}

// The fuzzer's input (fuzz/findings/nyu-mat-open-allocates-1.2GB, its byte 0 chose the label file)
// made matio read the bytes as a MAT v4 header and allocate 1.2 GB; so would any header of an
// unknown version. Both are refused before matio opens the file.
TEST(DatasetConsistency, NyuJointDataThatMatioWouldReadAsMatV4IsRefused) {
  TempDir tmp;
  generate_small(tmp / "g", "nyu", 1);
  export_to(tmp / "g", "nyu", tmp / "n");
  const std::string mat = tmp / "n/joint_data.mat";
  const std::string finding = slurp(std::string(HANDFORGE_SOURCE_DIR) + "/fuzz/findings/nyu-mat-open-allocates-1.2GB");
  const std::string import = "dataset import " + tmp / "n" + " --format nyu --quiet --out " + tmp / "i";
  std::ofstream(mat, std::ios::binary | std::ios::trunc) << finding.substr(1);
  expect_error(run_cli(import), "joint_data.mat: 34 bytes, expected a MAT-file header of 128 bytes at least");
  std::string header = finding.substr(1) + std::string(128 - 34 + 64, '\0');
  header.replace(124, 4, std::string("\0\0IM", 4));  // version 0, little-endian
  std::ofstream(mat, std::ios::binary | std::ios::trunc) << header;
  expect_error(run_cli(import), "joint_data.mat: MAT-file version 0x0000 at byte 124, expected 0x0100");
  EXPECT_FALSE(fs::exists(tmp / "i"));
}

TEST(DatasetConsistency, NumbersBeyondFloatRangeAreRefusedWhereTheyAreRead) {
  TempDir tmp;
  generate_small(tmp / "g", "icvl", 2);
  export_to(tmp / "g", "icvl", tmp / "l");
  std::vector<std::string> labels = lines_of(tmp / "l/labels.txt");
  const size_t last = labels[1].rfind(' ');
  labels[1] = labels[1].substr(0, last) + " 1e308";
  write_lines(tmp / "l/labels.txt", labels);
  expect_error(run_cli("dataset import " + tmp / "l" + " --format icvl --quiet --out " + tmp / "i"),
               "labels.txt:2: joint 16 d: '1e308' is outside the float range");
  EXPECT_FALSE(fs::exists(tmp / "i"));
  // JSON: a frame record and a generator config.
  edit_record(tmp / "g", tmp / "palm", 1, "/palm/depth_m", 1e308);
  expect_error(run_cli("dataset verify " + tmp / "palm"), "frames.jsonl:2: palm.depth_m: 1e+308, expected a number within the float range");
  std::ofstream(tmp / "config.json") << R"({"count": 2, "sampling": {"placement": {"distance_m": [0.3, 1e308]}}})";
  expect_error(run_cli("generate --config " + tmp / "config.json" + " --out " + tmp / "c"),
               "config.json: sampling.placement.distance_m[1]: 1e+308");
  EXPECT_FALSE(fs::exists(tmp / "c"));
}

TEST(DatasetConsistency, VerifyReportsStrayTemporaries) {
  TempDir tmp;
  generate_small(tmp / "g", "icvl", 2);
  ASSERT_EQ(run_cli("dataset verify " + tmp / "g").exit_code, 0);
  std::ofstream(tmp / "g/depth/00000001.png.tmp") << "half a frame";
  expect_error(run_cli("dataset verify " + tmp / "g"),
               "depth/00000001.png.tmp: leftover of an interrupted write, expected none in a finished dataset");
}

// A merge killed after it linked a frame's files but before it wrote the frame's record: the
// rerun finishes with the bytes of an uninterrupted merge and leaves no temporary behind.
TEST(DatasetConsistency, MergeRerunAfterAKillLeavesNoTemporaries) {
  TempDir tmp;
  for (int k = 0; k < 2; ++k) {
    GenerateOptions o = small_run(tmp / ("s" + std::to_string(k)), 6, 1);
    o.shard = ShardSpec{k, 2};
    generate(o);
  }
  const std::string shards = " " + tmp / "s0" + " " + tmp / "s1";
  ASSERT_EQ(run_cli("dataset merge " + tmp / "whole" + shards).exit_code, 0);
  const auto whole = folder_bytes(tmp.path / "whole");
  // The killed state: every frame's files linked, records for frames 0..2 only, no dataset.json.
  const std::string m = tmp / "m";
  ASSERT_EQ(run_cli("dataset merge " + m + shards).exit_code, 0);
  const std::vector<std::string> records = lines_of(m + "/frames.jsonl");
  fs::create_directories(m + "/.parts");
  nlohmann::json identity = render::read_json_file(m + "/dataset.json");
  identity.erase("counts");
  render::write_json_file(identity, m + "/.parts/run.json");
  for (int i = 0; i < 3; ++i) std::ofstream(m + "/.parts/" + frame_id(i) + ".json") << records[i] << '\n';
  fs::remove(m + "/dataset.json");
  fs::remove(m + "/frames.jsonl");
  ASSERT_EQ(run_cli("dataset merge " + m + shards).exit_code, 0);
  EXPECT_EQ(folder_bytes(tmp.path / "m"), whole);
  EXPECT_EQ(run_cli("dataset verify " + m).exit_code, 0);
}

// A run that failed before completing a frame leaves only its claim (.parts/run.json): the
// corrected command takes the folder over; a claim with a complete frame stays refused.
TEST(DatasetConsistency, AClaimWithoutFramesDoesNotBlockTheCorrectedCommand) {
  TempDir tmp;
  const std::string other = tmp / "other";
  ASSERT_EQ(run_cli("generate --count 2 --seed 5 --quiet --out " + other).exit_code, 0);
  const std::string out = tmp / "d";
  fs::create_directories(out + "/.parts");
  fs::create_directories(out + "/depth");
  fs::create_directories(out + "/label");
  fs::copy_file(other + "/dataset.json", out + "/.parts/run.json");
  std::ofstream(out + "/depth/00000000.png.tmp") << "interrupted";
  ASSERT_EQ(run_cli("generate --count 3 --seed 1 --quiet --out " + out).exit_code, 0);
  EXPECT_EQ(run_cli("dataset verify " + out).exit_code, 0);
  // With a complete frame of the other run the folder holds data: refused and untouched.
  const std::string half = tmp / "half";
  fs::create_directories(half + "/.parts");
  fs::copy_file(other + "/dataset.json", half + "/.parts/run.json");
  fs::create_directories(half + "/depth");
  fs::copy_file(other + "/depth/00000000.png", half + "/depth/00000000.png");
  const auto before = folder_bytes(tmp.path / "half");
  expect_error(run_cli("generate --count 3 --seed 1 --out " + half), "different dataset");
  EXPECT_EQ(folder_bytes(tmp.path / "half"), before);
}

}  // namespace
}  // namespace handforge::generator
