// handforge compare's reading and writing (estimator/eval/evaluation_comparison.h): the curve is in
// threshold order whatever order the JSON keys come in, and what is not an evaluation, or scores
// other joints, is refused with the file named.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "estimator/eval/evaluation_comparison.h"
#include "tests/support/cli.h"

namespace handforge::estimator {
namespace {

std::string evaluation_json(double mean, const std::string& joint) {
  nlohmann::json j = {{"mean_error_mm", mean}, {"max_error_mm", 2 * mean}, {"joints", {{{"name", joint}, {"mean_error_mm", mean}}}}};
  for (int t = 0; t <= 80; ++t) j["fraction_within"][std::to_string(t)] = t / 80.0;
  return j.dump();
}

TEST(EvalCompare, WritesTheTableAndRefusesWhatIsNotComparable) {
  handforge::testing::TempDir tmp;
  std::ofstream(tmp / "a.json") << evaluation_json(20, "wrist");
  std::ofstream(tmp / "b.json") << evaluation_json(30, "wrist");
  std::ofstream(tmp / "c.json") << evaluation_json(30, "palm");
  std::ofstream(tmp / "d.json") << R"({"mean_error_mm": 1})";
  const std::vector<ComparedRun> runs = {read_compared_run("A=" + (tmp / "a.json")), read_compared_run("B=" + (tmp / "b.json"))};
  const std::string md = write_comparison(runs, "T", tmp / "out");
  EXPECT_NE(md.find("| A | 20.0 | 40.0 | 25.0 % | 50.0 % | 75.0 % | 100.0 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("| B | 30.0 | 60.0 |"), std::string::npos) << md;
  for (const char* f : {"compare.md", "compare.json", "fraction_within.png", "fraction_within.svg", "joint_errors.png"})
    EXPECT_TRUE(std::filesystem::exists(tmp / (std::string("out/") + f))) << f;
  // The SVG polyline's x coordinates increase: "10" does not come before "2".
  const std::string svg = handforge::testing::slurp(tmp / "out/fraction_within.svg");
  // The longest polyline is a curve (grid lines have two points).
  std::vector<double> longest;
  for (size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) {
    const size_t p = svg.find("points=\"", at) + 8;
    std::istringstream points(svg.substr(p, svg.find('"', p) - p));
    std::vector<double> xs;
    double x = 0, y = 0;
    char comma = 0;
    while (points >> x >> comma >> y) xs.push_back(x);
    if (xs.size() > longest.size()) longest = xs;
  }
  ASSERT_EQ(longest.size(), 81u);
  for (size_t i = 1; i < longest.size(); ++i) EXPECT_GT(longest[i], longest[i - 1]) << "point " << i;
  try {
    write_comparison({runs[0], read_compared_run("C=" + (tmp / "c.json"))}, "T", tmp / "out2");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("c.json: scores other joints"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_compared_run("D=" + (tmp / "d.json")), Error);
  EXPECT_THROW(read_compared_run("no-equals-sign"), Error);
  EXPECT_THROW(read_compared_run("E=" + (tmp / "missing.json")), Error);
}

}  // namespace
}  // namespace handforge::estimator
