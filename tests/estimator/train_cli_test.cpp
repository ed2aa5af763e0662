// handforge train: trains and writes a loadable model, prints the summary, refuses frames without
// labels and bad options with one line, and leaves no partial file behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "estimator/registry/load_estimator.h"
#include "tests/estimator/corpus_fixture.h"
#include "tests/support/cli.h"

namespace handforge::estimator {
namespace {

using handforge::testing::run_cli;
using handforge::testing::TempDir;

TEST(TrainCli, TrainsAValidatedModelAndPrintsTheSummary) {
  const std::string data = testing::tiny_corpus();
  TempDir tmp;
  const auto r = run_cli("train --kind holistic --data " + data + " --frames 80 --trees 2 --depth-max 6 --features 40 --out " +
                         (tmp / "h.model") + " --validate " + data + " --depth noisy");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("trained holistic forest: 2 trees"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("max depth"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("held-out"), std::string::npos) << r.out;
  EXPECT_EQ(load_estimator(tmp / "h.model")->kind(), "holistic");
}

TEST(TrainCli, RefusesFramesWithoutLabels) {
  const std::string data = testing::tiny_corpus();
  TempDir tmp;
  const std::string copy = tmp / "data";
  std::filesystem::create_directories(copy);
  std::filesystem::copy_file(data + "/dataset.json", copy + "/dataset.json");
  // Frame 3 as an imported, unannotated capture: no label map.
  std::ifstream in(data + "/frames.jsonl");
  std::ofstream out(copy + "/frames.jsonl");
  std::string line;
  for (int i = 0; std::getline(in, line); ++i) {
    if (i == 3) {
      const auto at = line.find("\"label\":\"");
      const auto end = line.find('"', at + 9);
      line = line.substr(0, at) + "\"label\":null" + line.substr(end + 1);
    }
    out << line << "\n";
  }
  out.close();
  const auto r = run_cli("train --kind mean-pose --data " + copy + " --out " + (tmp / "m.model"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.error_is_one_line()) << r.err;
  EXPECT_NE(r.err.find("frames.jsonl:4"), std::string::npos) << r.err;
  // A generated dataset's record must name the layout's label file: the dataset reader refuses it.
  EXPECT_NE(r.err.find("files differ from the layout of dataset.json"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "m.model"));
}

TEST(TrainCli, BadOptionsAreOneLine) {
  const std::string data = testing::tiny_corpus();
  TempDir tmp;
  for (const std::string args : {"--kind holistic --trees 0", "--kind patch --stride 0", "--kind lrf --min-gain -1", "--kind str"}) {
    const auto r = run_cli("train " + args + " --data " + data + " --frames 10 --out " + (tmp / "x.model"));
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_TRUE(r.error_is_one_line()) << args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(tmp / "x.model")) << args;
  }
  const auto missing = run_cli("train --kind holistic --data " + (tmp / "nope") + " --out " + (tmp / "x.model"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("dataset.json"), std::string::npos) << missing.err;
}

// An option of another kind is refused by name, not ignored: a holistic forest has no test stride,
// LRF no leaf modes, HSF no vote radius, the mean pose no trees.
TEST(TrainCli, OptionsOfAnotherKindAreRefused) {
  const std::string data = testing::tiny_corpus();
  TempDir tmp;
  const std::pair<std::string, std::string> cases[] = {
      {"--kind holistic --stride 2", "--stride applies to --kind patch or str, not holistic"},
      {"--kind lrf --modes 2", "--modes applies to --kind holistic, patch or str, not lrf"},
      {"--kind hsf --vote-radius 0.1", "--vote-radius applies to --kind patch or str, not hsf"},
      {"--kind mean-pose --trees 3", "--trees applies to --kind holistic, patch, lrf, hsf, str or segmentation, not mean-pose"},
      {"--kind patch --jitters 3", "--jitters applies to --kind hsf, not patch"}};
  for (const auto& [args, message] : cases) {
    const auto r = run_cli("train " + args + " --data " + data + " --frames 10 --out " + (tmp / "x.model"));
    EXPECT_EQ(r.exit_code, 1) << args;
    EXPECT_TRUE(r.error_is_one_line()) << args << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(tmp / "x.model")) << args;
  }
}

}  // namespace
}  // namespace handforge::estimator
