#pragma once
// POSIX ustar archives (IEEE Std 1003.1-1988 "ustar Interchange Format"), written by hand for the
// WebDataset layout (docs/formats.md): each member is a 512-byte header (name, mode 0644, uid / gid 0,
// size in octal, mtime 0, checksum, type '0', magic "ustar\0" version "00") followed by the data,
// padded with zeros to a multiple of 512 bytes; the archive ends with two zero blocks. Fixed
// metadata makes the bytes a function of the member names and contents only (deterministic runs).
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace handforge::generator {

// Streams members into `path`.tmp; close() finishes the archive and renames it to `path`
// (atomic, docs/design.md §3). Destroying an unclosed writer removes the .tmp file.
class TarWriter {
 public:
  explicit TarWriter(std::string path);
  ~TarWriter();
  TarWriter(const TarWriter&) = delete;
  TarWriter& operator=(const TarWriter&) = delete;

  // name: at most 100 bytes, or up to 255 with a '/' splitting it into ustar prefix + name.
  void add(const std::string& name, const std::string& data);
  void close();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool closed_ = false;
};

struct TarMember {
  std::string name;
  std::string data;
};

// Reads every regular-file member of a ustar archive (checks magic, checksum and sizes). Throws
// Error naming the file and the byte offset of a bad header.
std::vector<TarMember> read_tar(const std::string& path);

}  // namespace handforge::generator
