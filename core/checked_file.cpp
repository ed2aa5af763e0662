#include "core/checked_file.h"

#include <sys/stat.h>

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "core/error.h"
#include "core/number_text.h"

namespace handforge {

namespace {

std::string file_type_text(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// stat() follows symbolic links and never opens the file: a FIFO cannot block it. `missing` is the
// message for a path that names nothing.
struct stat checked_stat(const std::string& path, const std::string& missing = "no such file") {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int error = errno;
    if (error == ENOENT) fail(path, missing);
    fail(path, std::string("cannot read (") + std::strerror(error) + ")");
  }
  if (!S_ISREG(st.st_mode)) fail(path, file_type_text(st.st_mode) + ", expected a regular file");
  return st;
}

}  // namespace

uint64_t file_size_limit(uint64_t default_bytes) {
  const char* text = std::getenv("HANDFORGE_MAX_FILE_MB");
  if (text == nullptr || *text == '\0') return default_bytes;
  const std::string_view s(text);
  uint64_t mb = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), mb);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || mb == 0 || mb > (UINT64_MAX >> 20))
    fail("HANDFORGE_MAX_FILE_MB", "'" + std::string(s) + "', expected a whole number of mebibytes >= 1");
  return mb << 20;
}

std::string byte_size_text(uint64_t bytes) {
  if (bytes < kMiB) return std::to_string(bytes) + " bytes";
  const double mb = static_cast<double>(bytes) / static_cast<double>(kMiB);
  return mb < 1024.0 ? fixed_text(mb, mb < 10.0 ? 1 : 0) + " MB" : fixed_text(mb / 1024.0, 1) + " GB";
}

namespace {

uint64_t size_within_limit(const struct stat& st, const std::string& path, const std::string& what, uint64_t max_bytes) {
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  const uint64_t limit = file_size_limit(max_bytes);
  if (size > limit)
    fail(path, byte_size_text(size) + ", more than the " + byte_size_text(limit) + " limit for " + what +
                   " (raise it with HANDFORGE_MAX_FILE_MB)");
  return size;
}

}  // namespace

uint64_t checked_file_size(const std::string& path, const std::string& what, uint64_t max_bytes) {
  return size_within_limit(checked_stat(path), path, what, max_bytes);
}

std::string read_checked_file(const std::string& path, const std::string& what, uint64_t max_bytes) {
  const uint64_t size = size_within_limit(checked_stat(path, "cannot open " + what + " (no such file)"), path, what, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open " + what);
  std::string bytes(size, '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size)))
    fail(path, "read error (" + std::to_string(in.gcount()) + " of " + std::to_string(size) + " bytes)");
  return bytes;
}

void open_checked_stream(std::ifstream& in, const std::string& path, const std::string& cannot_open) {
  checked_stat(path, cannot_open);
  in.open(path, std::ios::binary);
  if (!in) fail(path, cannot_open);
}

}  // namespace handforge
