#pragma once
// Helpers shared by the batch engine tests: small fast runs and byte-wise folder comparison.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>

#include "generator/batch/generate.h"
#include "tests/support/cli.h"

namespace handforge::generator::testing {

// A small run at 320x240 (icvl preset, its ToF noise), with forearms and background planes so
// every code path of a frame is exercised.
inline GeneratorConfig small_config(int64_t count, uint64_t seed = 7) {
  GeneratorConfig c;
  c.count = count;
  c.seed = seed;
  c.camera = "icvl";
  c.sampling.forearm.probability = 0.5;
  c.sampling.background.probability = 0.3;
  return c;
}

inline GenerateOptions small_run(const std::string& out, int64_t count, int threads = 2) {
  GenerateOptions o;
  o.config = small_config(count);
  o.out = out;
  o.threads = threads;
  o.progress = false;
  return o;
}

// Relative path -> bytes of every file below `dir`.
inline std::map<std::string, std::string> folder_bytes(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      files[std::filesystem::relative(e.path(), dir).string()] = handforge::testing::slurp(e.path());
  return files;
}

// Same file names and same bytes; reports the first difference.
inline ::testing::AssertionResult same_folders(const std::filesystem::path& a, const std::filesystem::path& b) {
  const auto fa = folder_bytes(a), fb = folder_bytes(b);
  for (const auto& [name, bytes] : fa) {
    auto it = fb.find(name);
    if (it == fb.end()) return ::testing::AssertionFailure() << name << " only in " << a;
    if (it->second != bytes) return ::testing::AssertionFailure() << name << " differs";
  }
  for (const auto& [name, bytes] : fb)
    if (!fa.count(name)) return ::testing::AssertionFailure() << name << " only in " << b;
  return ::testing::AssertionSuccess() << fa.size() << " files identical";
}

}  // namespace handforge::generator::testing
