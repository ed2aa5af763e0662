// Interruption and resume (generator/batch/generate.h): a real `handforge generate` child process
// killed with SIGKILL mid-run, then the same command again, gives the bytes of an uninterrupted run;
// Ctrl-C (SIGINT) stops it at a frame boundary with one error line that says how to resume.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "render/hand/pose_io.h"
#include "tests/generator/batch_support.h"

namespace handforge::generator {
namespace {

using handforge::testing::run_cli;
using handforge::testing::TempDir;

size_t records_in(const std::filesystem::path& parts) {
  std::error_code ec;
  size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(parts, ec))
    n += e.path().extension() == ".json" && e.path().filename() != "run.json";
  return n;
}

TEST(BatchResume, KilledRunResumesToTheBytesOfAnUninterruptedRun) {
  TempDir tmp;
  render::write_json_file(generator_config_to_json(testing::small_config(400)), tmp / "config.json");
  const std::string out = tmp / "killed";
  const std::string args = "generate --config " + tmp / "config.json" + " --threads 2 --quiet --out ";

  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    execl(HANDFORGE_CLI, HANDFORGE_CLI, "generate", "--config", (tmp / "config.json").c_str(),
          "--threads", "2", "--quiet", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it once some frames are complete (model build + a few frames), long before the end.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  int status = 0;
  bool exited = false;
  while (records_in(std::filesystem::path(out) / ".parts") < 8 && std::chrono::steady_clock::now() < deadline) {
    if (waitpid(child, &status, WNOHANG) == child) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_FALSE(exited) << "the run ended before it could be killed";
  ASSERT_EQ(kill(child, SIGKILL), 0);
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  const size_t kept = records_in(std::filesystem::path(out) / ".parts");
  ASSERT_GE(kept, 8u);
  ASSERT_LT(kept, 400u) << "killed too late to test resuming";
  EXPECT_FALSE(std::filesystem::exists(out + "/dataset.json"));

  const auto resumed = run_cli(args + out);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto reference = run_cli(args + tmp / "reference");
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  EXPECT_TRUE(testing::same_folders(out, tmp / "reference"));

  // Running it once more is a no-op on a finished dataset.
  const auto again = run_cli("generate --config " + tmp / "config.json" + " --out " + out);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("already complete"), std::string::npos) << again.out;
  EXPECT_TRUE(testing::same_folders(out, tmp / "reference"));
}

TEST(BatchResume, CtrlCStopsCleanlyAndSaysHowToResume) {
  TempDir tmp;
  render::write_json_file(generator_config_to_json(testing::small_config(4000)), tmp / "config.json");
  const std::string out = tmp / "stopped", err = tmp / "err.txt";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    freopen(err.c_str(), "w", stderr);
    execl(HANDFORGE_CLI, HANDFORGE_CLI, "generate", "--config", (tmp / "config.json").c_str(), "--threads", "1",
          "--quiet", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (records_in(std::filesystem::path(out) / ".parts") < 4 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(kill(child, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string message = handforge::testing::slurp(err);
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  EXPECT_NE(message.find("run the same command again to resume"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(out + "/dataset.json"));
}

}  // namespace
}  // namespace handforge::generator
