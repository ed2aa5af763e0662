#pragma once
// Shared by the libFuzzer harnesses (docs/reliability.md, "Fuzzing and sanitizers"). The readers
// under test take paths, so each input is written to files in a scratch folder of this process
// (under $TMPDIR, /tmp by default), and the reader runs on them. The property every harness checks:
// bad input ends in handforge::Error (one line naming the file); anything else, another exception, a
// crash, a leak or undefined behaviour, is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace handforge::fuzz {

// A folder only this process writes, emptied for each input.
class Scratch {
 public:
  Scratch() {
    const char* tmp = std::getenv("TMPDIR");
    dir_ = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") / ("handforge-fuzz-" + std::to_string(::getpid()));
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  // Empties the folder; returns its path.
  const std::filesystem::path& reset() {
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    return dir_;
  }
  // Writes `bytes` to dir/relative (parents created); returns the path.
  std::string write(const std::string& relative, std::string_view bytes) const {
    const std::filesystem::path p = dir_ / relative;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p.string();
  }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

// The input as text.
inline std::string_view as_text(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The input cut at each kSeparator line, for harnesses whose reader needs several files; a seed
// holds the files one after the other with the separator between them.
inline constexpr std::string_view kSeparator = "\n--8<--\n";
inline std::vector<std::string_view> split_files(std::string_view input, size_t parts) {
  std::vector<std::string_view> out;
  while (out.size() + 1 < parts) {
    const size_t at = input.find(kSeparator);
    if (at == std::string_view::npos) break;
    out.push_back(input.substr(0, at));
    input.remove_prefix(at + kSeparator.size());
  }
  out.push_back(input);
  out.resize(parts);
  return out;
}

// Runs `read`; a handforge::Error is the expected outcome of bad input, anything else propagates
// and libFuzzer reports it (an uncaught exception aborts the harness).
template <class F>
void expect_errors_only(F read) {
  try {
    read();
  } catch (const handforge::Error&) {
  }
}

}  // namespace handforge::fuzz
