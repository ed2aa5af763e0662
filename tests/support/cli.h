#pragma once
// Runs the handforge binary from a test and captures exit code, stdout and stderr.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

#include <gtest/gtest.h>

namespace handforge::testing {

struct CliResult {
  int exit_code;
  std::string out;
  std::string err;
  // stderr as one line without the trailing newline (errors must be a single line)
  bool error_is_one_line() const {
    const auto n = err.find('\n');
    return !err.empty() && (n == std::string::npos || n == err.size() - 1);
  }
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `args` is appended to the binary path as given (quote paths yourself if needed).
inline CliResult run_cli(const std::string& args) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("handforge_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::create_directories(dir);
  const std::string cmd = std::string(HANDFORGE_CLI) + " " + args + " >" + (dir / "out").string() +
                          " 2>" + (dir / "err").string();
  const int status = std::system(cmd.c_str());
  CliResult r{WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), slurp(dir / "out"),
              slurp(dir / "err")};
  std::filesystem::remove_all(dir);
  return r;
}

// Exit status of a shell command (a script of scripts/) run with HANDFORGE set to the binary under
// test, its output discarded.
inline int script_exit_status(const std::string& command) {
  const std::string full = "HANDFORGE=" + std::string(HANDFORGE_CLI) + " " + command + " >/dev/null 2>&1";
  const int status = std::system(full.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

// The CLI refused: non-zero exit and a one-line error that contains `needle`.
inline void expect_error(const CliResult& r, const std::string& needle) {
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(r.error_is_one_line()) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

// A fresh temporary folder, removed when the object goes out of scope.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    static int counter = 0;
    path = std::filesystem::temp_directory_path() /
           ("handforge_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string operator/(const std::string& name) const { return (path / name).string(); }
};

}  // namespace handforge::testing
