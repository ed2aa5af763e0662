// JsonLinesReader: 1-based line numbers, blank lines skipped only where asked, a bad line named by
// file and line.
#include "core/json_lines.h"

#include <gtest/gtest.h>

#include <fstream>
#include <vector>

#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge {
namespace {

using testing::error_of;
using testing::TempDir;

std::string write_lines(const TempDir& dir, const std::string& text) {
  const std::string path = dir / "records.jsonl";
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

struct ReadLine {
  int n;
  uint64_t line;
  std::string where, text;
};

std::vector<ReadLine> read_all(const std::string& path, BlankLines blank) {
  std::vector<ReadLine> out;
  for (JsonLinesReader in(path, "the test records", blank); in.next();)
    out.push_back({in.value().at("n").get<int>(), in.line(), in.where(), in.text()});
  return out;
}

TEST(JsonLines, LinesAreNumberedFromOneAndBlankLinesSkippedWhereAsked) {
  TempDir dir;
  const std::string path = write_lines(dir, "{\"n\": 1}\n\n  \t\n{\"n\": 2}\r\n{\"n\": 3}");
  const std::vector<ReadLine> lines = read_all(path, BlankLines::kSkip);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].n, 1);
  EXPECT_EQ(lines[0].line, 1u);
  EXPECT_EQ(lines[0].text, "{\"n\": 1}");
  EXPECT_EQ(lines[1].n, 2);
  EXPECT_EQ(lines[1].where, path + ":4");  // the blank lines count
  EXPECT_EQ(lines[2].n, 3);               // the last line needs no newline
  EXPECT_EQ(lines[2].line, 5u);
  // Where blank lines are not allowed, the first one is named.
  const std::string e = error_of([&] { read_all(path, BlankLines::kInvalid); });
  EXPECT_EQ(e.rfind(path + ":2: not a JSON line (", 0), 0u) << e;
}

TEST(JsonLines, ACorruptLineIsNamedByFileAndLine) {
  TempDir dir;
  const std::string path = write_lines(dir, "{\"n\": 1}\n{\"n\": 2}\n{\"n\": 3, oops}\n{\"n\": 4}\n");
  const std::string e = error_of([&] { read_all(path, BlankLines::kSkip); });
  EXPECT_EQ(e.rfind(path + ":3: not a JSON line (", 0), 0u) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_EQ(error_of([&] { read_all(dir / "missing.jsonl", BlankLines::kSkip); }),
            dir / "missing.jsonl" + ": cannot read the test records");
  // One record file is read the same way.
  EXPECT_EQ(parse_json_line("[1, 2]", "r.json"), nlohmann::json({1, 2}));
  EXPECT_EQ(error_of([&] { parse_json_line("{", "r.json"); }).rfind("r.json: not a JSON line (", 0), 0u);
}

}  // namespace
}  // namespace handforge
