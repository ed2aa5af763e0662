#include "core/data_dir.h"

#include <filesystem>

#include "core/error.h"

// Set for this file only (CMakeLists.txt): the checkout and build tree the library was built from,
// used for binaries that were never installed.
#if !defined(HANDFORGE_SOURCE_DIR) || !defined(HANDFORGE_BUILD_DIR)
#error "HANDFORGE_SOURCE_DIR and HANDFORGE_BUILD_DIR must be defined for core/data_dir.cpp (CMakeLists.txt)"
#endif

namespace handforge {

namespace fs = std::filesystem;

namespace {

fs::path running_binary() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("/proc/self/exe: cannot read the running binary's path (" + ec.message() + ")");
  return exe;
}

bool is_inside(const fs::path& file, const fs::path& dir) {
  const fs::path rel = file.lexically_relative(dir);
  return !rel.empty() && *rel.begin() != "..";
}

std::string find_data_dir() {
  const fs::path exe = running_binary();
  const fs::path installed = (exe.parent_path() / ".." / "share" / "handforge").lexically_normal();
  std::error_code ec;
  if (fs::is_directory(installed, ec)) return installed.string();
  const fs::path build = fs::weakly_canonical(HANDFORGE_BUILD_DIR, ec);
  if (!ec && is_inside(exe, build)) return std::string(HANDFORGE_SOURCE_DIR) + "/assets";
  throw Error(exe.string() + ": no bundled data folder " + installed.string() +
              ", expected an installed handforge (cmake --install, docs/design.md §1) or a binary in its build tree");
}

}  // namespace

std::string data_dir() {
  static const std::string dir = find_data_dir();
  return dir;
}

}  // namespace handforge
