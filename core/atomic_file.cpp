#include "core/atomic_file.h"

#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace handforge {

namespace fs = std::filesystem;

void commit_temporary(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw Error(path + ": cannot move the finished file into place (" + ec.message() + ")");
  }
}

void write_file_atomic(const std::string& path, std::initializer_list<std::string_view> parts) {
  const std::string tmp = temporary_path(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write file (is the folder there and writable?)");
    for (const std::string_view part : parts) out.write(part.data(), static_cast<std::streamsize>(part.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw Error(path + ": write failed (disk full?)");
    }
  }
  commit_temporary(tmp, path);
}

void copy_atomic(const std::string& from, const std::string& to, bool hard_link) {
  const std::string tmp = temporary_path(to);
  std::error_code ec;
  fs::remove(tmp, ec);
  // `to` already is `from` (linked by a run that was killed before it recorded the frame): done. A
  // rename of a link onto another link of the same file does nothing and would leave `tmp` (POSIX
  // rename()), a stray temporary in the finished folder.
  if (fs::equivalent(from, to, ec)) return;
  ec.clear();
  if (hard_link) fs::create_hard_link(from, tmp, ec);
  if (!hard_link || ec) {
    ec.clear();
    fs::copy_file(from, tmp, fs::copy_options::overwrite_existing, ec);
    if (ec) throw Error(from + ": cannot copy to " + to + " (" + ec.message() + ")");
  }
  commit_temporary(tmp, to);
}

}  // namespace handforge
