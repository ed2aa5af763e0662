// Inputs of eval, compare and the model loader that used to end in "unexpected error" or a
// misleading line: every one is refused with one line naming the file and field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "estimator/eval/evaluation_comparison.h"
#include "estimator/eval/uvd_file_reader.h"
#include "estimator/model_file/model_file.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::estimator {
namespace {

using handforge::testing::error_of;
using handforge::testing::TempDir;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(EvalInputs, CompareRefusesFieldsOfTheWrongType) {
  TempDir tmp;
  const auto refused = [&](const std::string& text) {
    std::ofstream(tmp / "e.json", std::ios::trunc) << text;
    return error_of([&] { read_compared_run("A=" + (tmp / "e.json")); });
  };
  const std::string ok_rest = R"("max_error_mm": 2, "joints": [{"name": "wrist", "mean_error_mm": 1}])";
  EXPECT_EQ(refused(R"({"mean_error_mm": "1", "fraction_within": {"10": 0.5}, )" + ok_rest + "}"),
            tmp / "e.json" + ": mean_error_mm: expected a number (the output of handforge eval --json)");
  EXPECT_EQ(refused(R"({"mean_error_mm": 1, "fraction_within": {"ten": 0.5}, )" + ok_rest + "}"),
            tmp / "e.json" + ": fraction_within.ten: expected a key of millimetres (the output of handforge eval --json)");
  EXPECT_EQ(refused(R"({"mean_error_mm": 1, "fraction_within": {"10": 0.5}, "max_error_mm": 2, "joints": [{"name": 3}]})"),
            tmp / "e.json" + ": joints[0].name: expected a string (the output of handforge eval --json)");
  EXPECT_EQ(refused(R"({"mean_error_mm": 1, "fraction_within": {"10": 0.5}, )" + ok_rest + "}"), "");
}

TEST(EvalInputs, PredictionsWithWordsSayNotANumber) {
  TempDir tmp;
  std::string words = "abc";
  for (int k = 1; k < 48; ++k) words += " 1.5";
  std::ofstream(tmp / "p.txt") << words << "\n";
  UvdLine line;
  UvdFileReader reader(tmp / "p.txt", 16);
  EXPECT_EQ(error_of([&] { reader.next(line); }),
            tmp / "p.txt" + ":1: value 1 'abc' is not a number (or a file name followed by 47 values, expected 48)");
  std::ofstream(tmp / "q.txt") << "image.png 1.5 x\n";
  UvdFileReader q(tmp / "q.txt", 16);
  EXPECT_EQ(error_of([&] { q.next(line); }), tmp / "q.txt" + ":1: value 2 'x' is not a number");
}

TEST(EvalInputs, ModelFilesThatAreNotRegularFilesAreRefused) {
  TempDir tmp;
  std::filesystem::create_symlink("/dev/zero", tmp / "model.hfm");
  EXPECT_EQ(error_of([&] { read_model_file(tmp / "model.hfm"); }),
            tmp / "model.hfm" + ": a character device, expected a regular file");
  // A hand rig on /dev/zero (model info loads rigs through assimp, which would read it whole).
  const handforge::testing::CliResult r = handforge::testing::run_cli("model info " + tmp / "model.hfm");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(contains(r.err, "a character device")) << r.err;
}

}  // namespace
}  // namespace handforge::estimator
