// A frame record names files inside its dataset folder only (docs/formats.md, frames.jsonl): a
// record pointing outside it ('..', absolute) is refused by every reader with one line naming the
// line and the field, even when the file it names exists.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/generator/formats_support.h"

namespace handforge::generator {
namespace {

namespace fs = std::filesystem;
using namespace handforge::generator::testing;

// The dataset at `dir` with the first frame's clean depth renamed to `path` in frames.jsonl.
void point_first_depth_at(const std::string& dir, const std::string& path) {
  std::string records = slurp(dir + "/frames.jsonl");
  const std::string from = "\"depth\":\"depth/00000000.png\"";
  const size_t at = records.find(from);
  ASSERT_NE(at, std::string::npos);
  records.replace(at, from.size(), "\"depth\":\"" + path + "\"");
  std::ofstream(dir + "/frames.jsonl", std::ios::binary | std::ios::trunc) << records;
}

TEST(DatasetPaths, RecordsNamingFilesOutsideTheDatasetAreRefused) {
  TempDir tmp;
  generate_small(tmp / "g", "icvl", 2);
  // The file the record points at exists: only the path rule can refuse it.
  fs::copy_file(tmp / "g/depth/00000000.png", tmp / "outside.png");
  const std::string abs = fs::absolute(tmp / "outside.png").string();
  const std::string cases[][2] = {{"../outside.png", "'..' component"},
                                  {"depth/../../outside.png", "'..' component"},
                                  {abs, "absolute path"},
                                  {"", "empty"}};
  int n = 0;
  for (const auto& [path, why] : cases) {
    const std::string dir = tmp / ("case" + std::to_string(n++));
    fs::copy(tmp / "g", dir, fs::copy_options::recursive);
    point_first_depth_at(dir, path);
    const std::string where = "frames.jsonl:1: files.depth: '" + path + "': " + why;
    expect_error(run_cli("dataset verify " + dir), where);
    expect_error(run_cli("dataset export " + dir + " --format icvl --quiet --out " + tmp / "x"), where);
    expect_error(run_cli("dataset stats " + dir + " --quiet --out " + tmp / "s"), where);
    EXPECT_FALSE(fs::exists(tmp / "x"));
  }
  // Names that merely contain dots stay valid paths (readers then require the layout's own names,
  // dataset_consistency_test.cpp).
  nlohmann::json record = nlohmann::json::parse(slurp(tmp / "g/frames.jsonl").substr(0, slurp(tmp / "g/frames.jsonl").find('\n')));
  record["files"]["depth"] = "depth/..00000000.png";
  EXPECT_EQ(frame_from_json(record, "frames.jsonl:1").files.depth, "depth/..00000000.png");
}

}  // namespace
}  // namespace handforge::generator
