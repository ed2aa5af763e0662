#include "annotator/web/path_guard.h"

#include <algorithm>

#include "core/error.h"

namespace handforge::annotator::web {

namespace fs = std::filesystem;

PathGuard::PathGuard(const std::string& root) {
  std::error_code ec;
  root_ = fs::canonical(root, ec);
  if (ec) fail(root, "cannot resolve the dataset folder (" + ec.message() + ")");
}

fs::path PathGuard::resolve(const std::string& relative) const {
  if (relative.empty()) fail("(empty path)", "expected a path relative to the dataset folder");
  if (relative.size() > 1024) fail(relative.substr(0, 40) + "...", "path longer than 1024 characters");
  for (const char c : relative)
    if (c == '\0' || c == '\\' || static_cast<unsigned char>(c) < 0x20) {
      // Not echoed: a NUL would cut the message short and control characters garble a terminal.
      fail("path of " + std::to_string(relative.size()) + " characters", "control character or backslash in the path");
    }
  if (relative.front() == '/') fail(relative, "absolute path; expected a path relative to the dataset folder");
  const fs::path p(relative);
  for (const auto& part : p) {
    if (part == "..") fail(relative, "'..' component; expected a path inside the dataset folder");
    if (part.has_root_name() || part.has_root_directory())
      fail(relative, "absolute path; expected a path relative to the dataset folder");
  }
  // Resolve symlinks of every existing prefix: a link inside the dataset may point anywhere.
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(root_ / p, ec);
  if (ec) fail(relative, "cannot resolve (" + ec.message() + ")");
  const auto [r, q] = std::mismatch(root_.begin(), root_.end(), real.begin(), real.end());
  if (r != root_.end()) fail(relative, "leaves the dataset folder (a symlink out of it)");
  return real;
}

}  // namespace handforge::annotator::web
