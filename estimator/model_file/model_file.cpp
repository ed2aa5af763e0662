#include "estimator/model_file/model_file.h"

#include <cstring>
#include <fstream>
#include <iterator>

#include "core/atomic_file.h"
#include "core/checked_file.h"
#include "core/error.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/model_file/binary_writer.h"

namespace handforge::estimator {

namespace {
constexpr char kMagic[8] = {'H', 'F', 'M', 'O', 'D', 'E', 'L', '\n'};
}

uint64_t fnv1a64(const uint8_t* data, size_t size) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (size_t i = 0; i < size; ++i) {
    h ^= data[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

void write_model_file(const std::string& path, const std::string& kind, const std::vector<uint8_t>& payload) {
  BinaryWriter header;
  for (char c : kMagic) header.u8(static_cast<uint8_t>(c));
  header.u32(kModelContainerVersion);
  header.str(kind);
  header.u64(payload.size());
  header.u64(fnv1a64(payload.data(), payload.size()));
  write_file_atomic(path, {std::string_view(reinterpret_cast<const char*>(header.bytes().data()), header.bytes().size()), std::string_view(reinterpret_cast<const char*>(payload.data()), payload.size())});
}

ModelFile read_model_file(const std::string& path) {
  const std::string file = read_checked_file(path, "a model file", kMaxModelFileBytes);
  const std::vector<uint8_t> bytes(file.begin(), file.end());
  BinaryReader r(bytes, path);
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    r.fail("not a handforge model file (magic \"HFMODEL\" missing)");
  for (size_t i = 0; i < sizeof kMagic; ++i) r.u8("magic");
  const uint32_t version = r.u32("container version");
  if (version != kModelContainerVersion)
    r.fail("model container version " + std::to_string(version) + ", this build reads version " +
           std::to_string(kModelContainerVersion));
  ModelFile m;
  m.kind = r.str("kind");
  const uint64_t size = r.u64("payload size");
  const uint64_t checksum = r.u64("checksum");
  if (size != r.remaining())
    r.fail("payload of " + std::to_string(r.remaining()) + " bytes, header says " + std::to_string(size) +
           (size > r.remaining() ? " (truncated file)" : " (trailing bytes)"));
  const uint8_t* payload = bytes.data() + r.position();
  if (fnv1a64(payload, size) != checksum) r.fail("checksum mismatch: the file is corrupt");
  m.payload.assign(payload, payload + size);
  return m;
}

std::string model_kind(const std::string& path) { return read_model_file(path).kind; }

}  // namespace handforge::estimator
