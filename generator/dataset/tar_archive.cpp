#include "generator/dataset/tar_archive.h"
#include "core/atomic_file.h"

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "core/checked_file.h"
#include "core/error.h"

namespace handforge::generator {

namespace {

constexpr size_t kBlock = 512;

// Octal field of `width` bytes: width - 1 digits, zero-padded, NUL-terminated (ustar).
void put_octal(char* field, size_t width, uint64_t value, const std::string& what) {
  std::string digits(width - 1, '0');
  for (size_t i = width - 1; i-- > 0;) {
    digits[i] = static_cast<char>('0' + (value & 7));
    value >>= 3;
  }
  if (value != 0) throw Error(what + ": value too large for a ustar header field");
  std::memcpy(field, digits.data(), width - 1);
  field[width - 1] = '\0';
}

uint64_t get_octal(const char* field, size_t width) {
  uint64_t v = 0;
  for (size_t i = 0; i < width && field[i] != '\0' && field[i] != ' '; ++i) {
    if (field[i] < '0' || field[i] > '7') return UINT64_MAX;
    v = v * 8 + static_cast<uint64_t>(field[i] - '0');
  }
  return v;
}

unsigned checksum(const std::array<char, kBlock>& h) {
  unsigned sum = 0;
  for (size_t i = 0; i < kBlock; ++i)
    sum += (i >= 148 && i < 156) ? static_cast<unsigned>(' ') : static_cast<unsigned char>(h[i]);
  return sum;
}

}  // namespace

TarWriter::TarWriter(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw Error(path_ + ": cannot write file (is the folder there and writable?)");
}

TarWriter::~TarWriter() {
  if (!closed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void TarWriter::add(const std::string& name, const std::string& data) {
  std::array<char, kBlock> h{};
  std::string prefix, base = name;
  if (name.size() > 100) {
    const size_t slash = name.rfind('/', 155);
    if (slash == std::string::npos || name.size() - slash - 1 > 100 || name.size() > 255)
      throw Error(path_ + ": member name '" + name + "' too long for ustar (100 + 155 bytes)");
    prefix = name.substr(0, slash);
    base = name.substr(slash + 1);
  }
  std::memcpy(h.data(), base.data(), base.size());                // name[100]
  put_octal(h.data() + 100, 8, 0644, name);                       // mode
  put_octal(h.data() + 108, 8, 0, name);                          // uid
  put_octal(h.data() + 116, 8, 0, name);                          // gid
  put_octal(h.data() + 124, 12, data.size(), name);               // size
  put_octal(h.data() + 136, 12, 0, name);                         // mtime
  h[156] = '0';                                                   // typeflag: regular file
  std::memcpy(h.data() + 257, "ustar", 6);                        // magic "ustar\0"
  std::memcpy(h.data() + 263, "00", 2);                           // version
  put_octal(h.data() + 329, 8, 0, name);                          // devmajor
  put_octal(h.data() + 337, 8, 0, name);                          // devminor
  std::memcpy(h.data() + 345, prefix.data(), prefix.size());      // prefix[155]
  // chksum: six octal digits, NUL, space (the form GNU and BSD tar write).
  char sum[8];
  std::snprintf(sum, sizeof sum, "%06o", checksum(h));
  std::memcpy(h.data() + 148, sum, 6);
  h[154] = '\0';
  h[155] = ' ';
  out_.write(h.data(), kBlock);
  out_.write(data.data(), static_cast<std::streamsize>(data.size()));
  static const std::array<char, kBlock> zeros{};
  const size_t pad = (kBlock - data.size() % kBlock) % kBlock;
  out_.write(zeros.data(), static_cast<std::streamsize>(pad));
  if (!out_) throw Error(path_ + ": write failed (disk full?)");
}

void TarWriter::close() {
  static const std::array<char, kBlock> zeros{};
  out_.write(zeros.data(), kBlock);
  out_.write(zeros.data(), kBlock);
  out_.close();
  if (!out_) throw Error(path_ + ": write failed (disk full?)");
  commit_temporary(tmp_, path_);
  closed_ = true;
}

std::vector<TarMember> read_tar(const std::string& path) {
  const std::string bytes = read_checked_file(path, "a tar shard", kMaxModelFileBytes);
  std::vector<TarMember> members;
  size_t offset = 0;
  while (true) {
    if (offset + kBlock > bytes.size())
      throw Error(path + ": truncated archive at byte " + std::to_string(offset) + ", expected a header or two zero blocks");
    std::array<char, kBlock> h;
    std::memcpy(h.data(), bytes.data() + offset, kBlock);
    bool zero = true;
    for (char c : h) zero = zero && c == 0;
    if (zero) break;
    if (std::memcmp(h.data() + 257, "ustar", 5) != 0)
      throw Error(path + ": byte " + std::to_string(offset) + ": not a ustar header");
    if (get_octal(h.data() + 148, 8) != checksum(h))
      throw Error(path + ": byte " + std::to_string(offset) + ": header checksum mismatch");
    const uint64_t size = get_octal(h.data() + 124, 12);
    if (size == UINT64_MAX || offset + kBlock + size > bytes.size())
      throw Error(path + ": byte " + std::to_string(offset) + ": member size beyond the end of the file");
    std::string name(h.data(), strnlen(h.data(), 100));
    const std::string prefix(h.data() + 345, strnlen(h.data() + 345, 155));
    if (!prefix.empty()) name = prefix + "/" + name;
    if (h[156] == '0' || h[156] == '\0') members.push_back({name, bytes.substr(offset + kBlock, size)});
    offset += kBlock + (size + kBlock - 1) / kBlock * kBlock;
  }
  return members;
}

}  // namespace handforge::generator
