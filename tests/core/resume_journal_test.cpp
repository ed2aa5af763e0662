// ResumeJournal: a run continues after the last complete record; a torn last line, a rejected
// record, another identity or a torn identity line are not resumed from.
#include "core/resume_journal.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "tests/support/cli.h"

namespace handforge {
namespace {

using nlohmann::json;
using testing::slurp;
using testing::TempDir;

const json kIdentity = {{"inputs", "abc"}, {"seed", 1}};

// The records a new run with `identity` resumes from, as "WHERE LINE" strings.
std::vector<std::string> resume_records(ResumeJournal& journal, int reject_n = -1) {
  std::vector<std::string> seen;
  journal.resume([&](const json& record, const std::string& line, const std::string& where) {
    if (record.at("n") == reject_n) throw std::runtime_error("rejected");
    seen.push_back(where + " " + line);
  });
  return seen;
}

std::string identity_line(const json& identity) { return json{{"identity", identity}}.dump() + "\n"; }

// A journal holding the identity line and records n = 1..count, written by an interrupted run.
std::string interrupted_run(const TempDir& dir, int count) {
  const std::string path = dir / "out.jsonl.partial";
  ResumeJournal journal(path, kIdentity);
  EXPECT_TRUE(resume_records(journal).empty());
  for (int n = 1; n <= count; ++n) journal.append(json{{"n", n}}.dump());
  return path;
}

TEST(ResumeJournal, ARunContinuesAfterTheLastCompleteRecord) {
  TempDir dir;
  const std::string path = interrupted_run(dir, 2);
  EXPECT_EQ(slurp(path), identity_line(kIdentity) + "{\"n\":1}\n{\"n\":2}\n");
  // The interruption tore the third record.
  std::ofstream(path, std::ios::app) << "{\"n\":";
  ResumeJournal again(path, kIdentity);
  EXPECT_EQ(resume_records(again), (std::vector<std::string>{path + ":2 {\"n\":1}", path + ":3 {\"n\":2}"}));
  again.append("{\"n\":3}");
  EXPECT_EQ(slurp(path), identity_line(kIdentity) + "{\"n\":1}\n{\"n\":2}\n{\"n\":3}\n");
  again.remove();
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(ResumeJournal, ARejectedRecordEndsWhatIsResumed) {
  TempDir dir;
  const std::string path = interrupted_run(dir, 3);
  ResumeJournal again(path, kIdentity);
  EXPECT_EQ(resume_records(again, 2).size(), 1u);
  EXPECT_EQ(slurp(path), identity_line(kIdentity) + "{\"n\":1}\n");
}

TEST(ResumeJournal, ChangedInputsOrATornIdentityStartOver) {
  TempDir dir;
  const std::string path = interrupted_run(dir, 2);
  const json other = {{"inputs", "abd"}, {"seed", 1}};
  ResumeJournal changed(path, other);
  EXPECT_TRUE(resume_records(changed).empty());
  EXPECT_EQ(slurp(path), identity_line(other));
  std::ofstream(path, std::ios::trunc) << identity_line(kIdentity).substr(0, 10);
  ResumeJournal torn(path, kIdentity);
  EXPECT_TRUE(resume_records(torn).empty());
  EXPECT_EQ(slurp(path), identity_line(kIdentity));
}

}  // namespace
}  // namespace handforge
