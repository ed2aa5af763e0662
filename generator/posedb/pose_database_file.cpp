#include "generator/posedb/pose_database_file.h"

#include <bit>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include "core/atomic_file.h"
#include "core/checked_file.h"
#include "core/error.h"
#include "render/hand/skeleton.h"

namespace handforge::generator {
namespace {

static_assert(std::endian::native == std::endian::little, "the pose database file is little endian");

constexpr char kMagic[8] = {'H', 'F', 'P', 'O', 'S', 'E', 'D', 'B'};
constexpr size_t kHeaderSize = 8 + 4 + 8 + 8;

uint64_t fnv1a64(const uint8_t* data, size_t size) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 0x100000001b3ULL;
  return h;
}

class Writer {
 public:
  template <class T>
  void put(T v) {
    const size_t at = bytes_.size();
    bytes_.resize(at + sizeof v);
    std::memcpy(bytes_.data() + at, &v, sizeof v);
  }
  void str(const std::string& s) {
    put<uint32_t>(static_cast<uint32_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  template <class T>
  void array(const std::vector<T>& v) {
    const size_t at = bytes_.size();
    bytes_.resize(at + v.size() * sizeof(T));
    if (!v.empty()) std::memcpy(bytes_.data() + at, v.data(), v.size() * sizeof(T));
  }
  std::vector<uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
};

// Bounds-checked reads: every field names itself in the error.
class Reader {
 public:
  Reader(const uint8_t* data, size_t size, std::string path) : data_(data), size_(size), path_(std::move(path)) {}
  [[noreturn]] void fail(const std::string& what) const { throw Error(path_ + ": " + what); }
  template <class T>
  T get(const char* field) {
    need(sizeof(T), field);
    T v;
    std::memcpy(&v, data_ + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  std::string str(const char* field, uint32_t max_length) {
    const uint32_t n = get<uint32_t>(field);
    if (n > max_length) fail(std::string(field) + " length " + std::to_string(n) + ", expected <= " + std::to_string(max_length));
    need(n, field);
    std::string s(reinterpret_cast<const char*>(data_ + at_), n);
    at_ += n;
    return s;
  }
  template <class T>
  std::vector<T> array(size_t count, const char* field) {
    if (count > (size_ - at_) / sizeof(T)) fail(std::string(field) + ": " + std::to_string(count) +
                                                " values do not fit in the remaining " +
                                                std::to_string(size_ - at_) + " bytes");
    std::vector<T> v(count);
    if (count) std::memcpy(v.data(), data_ + at_, count * sizeof(T));
    at_ += count * sizeof(T);
    return v;
  }
  size_t remaining() const { return size_ - at_; }

 private:
  void need(size_t n, const char* field) const {
    if (n > size_ - at_) fail(std::string("truncated at ") + field);
  }
  const uint8_t* data_;
  size_t size_;
  size_t at_ = 0;
  std::string path_;
};

}  // namespace

void write_pose_database(const PoseDatabase& db, const std::string& path) {
  const PoseDatabase::Storage s = db.storage();
  Writer p;
  p.str(s.identity.joint_set);
  p.put<uint32_t>(render::kJointCount);
  for (int j = 0; j < render::kJointCount; ++j) p.put<int32_t>(render::joint_parent(j));
  p.str(s.identity.kind);
  p.put<uint64_t>(s.identity.fingerprint);
  p.put<uint32_t>(render::kAngleCount);
  p.put<uint32_t>(static_cast<uint32_t>(s.count));
  p.put<uint32_t>(static_cast<uint32_t>(s.shapes.size() / PoseDatabase::kShapeValues));
  p.array(s.angles);
  p.array(s.shapes);
  p.array(s.frames);
  p.array(s.joints);

  Writer h;
  for (char c : kMagic) h.put<char>(c);
  h.put<uint32_t>(kPoseDatabaseVersion);
  h.put<uint64_t>(p.bytes().size());
  h.put<uint64_t>(fnv1a64(p.bytes().data(), p.bytes().size()));
  write_file_atomic(path, {std::string_view(reinterpret_cast<const char*>(h.bytes().data()), h.bytes().size()), std::string_view(reinterpret_cast<const char*>(p.bytes().data()), p.bytes().size())});
}

PoseDatabase read_pose_database(const std::string& path) {
  const std::string file = read_checked_file(path, "a pose database", kMaxModelFileBytes);
  const std::vector<uint8_t> bytes(file.begin(), file.end());
  Reader header(bytes.data(), bytes.size(), path);
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    header.fail("not a handforge pose database (magic \"HFPOSEDB\" missing)");
  header.array<char>(sizeof kMagic, "magic");
  const uint32_t version = header.get<uint32_t>("format version");
  if (version != kPoseDatabaseVersion)
    header.fail("pose database version " + std::to_string(version) + ", this build reads version " +
                std::to_string(kPoseDatabaseVersion));
  const uint64_t size = header.get<uint64_t>("payload size");
  const uint64_t checksum = header.get<uint64_t>("checksum");
  if (size != header.remaining())
    header.fail("payload of " + std::to_string(header.remaining()) + " bytes, header says " + std::to_string(size) +
                (size > header.remaining() ? " (truncated file)" : " (trailing bytes)"));
  const uint8_t* payload = bytes.data() + kHeaderSize;
  if (fnv1a64(payload, size) != checksum) header.fail("checksum mismatch: the file is corrupt");

  Reader r(payload, size, path);
  PoseDatabase::Storage s;
  s.identity.joint_set = r.str("joint set", 64);
  const uint32_t joints = r.get<uint32_t>("joint count");
  if (s.identity.joint_set != "canonical21" || joints != render::kJointCount)
    r.fail("joint set '" + s.identity.joint_set + "' with " + std::to_string(joints) +
           " joints, expected 'canonical21' with 21 joints (render/hand/skeleton.h)");
  for (int j = 0; j < render::kJointCount; ++j) {
    const int32_t parent = r.get<int32_t>("parent table");
    if (parent != render::joint_parent(j))
      r.fail("parent of joint " + std::to_string(j) + " is " + std::to_string(parent) + ", this skeleton has " +
             std::to_string(render::joint_parent(j)) + ": the database is from another skeleton");
  }
  s.identity.kind = r.str("skeleton kind", 64);
  if (s.identity.kind != "parametric" && s.identity.kind != "rig")
    r.fail("skeleton kind '" + s.identity.kind + "', expected parametric or rig");
  s.identity.fingerprint = r.get<uint64_t>("skeleton fingerprint");
  const uint32_t angles = r.get<uint32_t>("angle count");
  if (angles != render::kAngleCount)
    r.fail(std::to_string(angles) + " angles per pose, expected " + std::to_string(render::kAngleCount));
  const uint32_t count = r.get<uint32_t>("pose count");
  const uint32_t shape_rows = r.get<uint32_t>("shape rows");
  if (count > (1u << 24)) r.fail("pose count " + std::to_string(count) + ", expected <= 16777216");
  if (shape_rows != 1 && shape_rows != count)
    r.fail("shape rows " + std::to_string(shape_rows) + ", expected 1 or the pose count " + std::to_string(count));
  s.count = static_cast<int>(count);
  s.angles = r.array<double>(size_t(count) * angles, "angles");
  s.shapes = r.array<double>(size_t(shape_rows) * PoseDatabase::kShapeValues, "shapes");
  s.frames = r.array<double>(size_t(count) * 7, "canonical frames");
  s.joints = r.array<float>(size_t(count) * render::kJointCount * 3, "joints");
  if (r.remaining() != 0) r.fail(std::to_string(r.remaining()) + " unexpected bytes after the joints");
  try {
    return PoseDatabase::from_storage(std::move(s));
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

}  // namespace handforge::generator
