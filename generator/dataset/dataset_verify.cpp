#include "generator/dataset/dataset_verify.h"

#include <unistd.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/checked_file.h"
#include "core/error.h"
#include "core/json_numbers.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/dataset/frame_record_checks.h"
#include "generator/dataset/tar_archive.h"
#include "render/image/image_io.h"
#include "render/raycast/ray_caster.h"

namespace handforge::generator {

namespace fs = std::filesystem;

namespace {

uint32_t crc32(const unsigned char* p, size_t n) {
  static const auto table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xffffffffu;
  for (size_t i = 0; i < n; ++i) c = table[(c ^ p[i]) & 0xff] ^ (c >> 8);
  return c ^ 0xffffffffu;
}

uint32_t be32(const unsigned char* p) {
  return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3];
}

}  // namespace

// The chunk structure of a PNG (ISO/IEC 15948: signature, chunks of length + type + data + CRC-32,
// IHDR first, IEND last) and its IHDR against the expected size and bit depth. Checked before the
// decoder sees the file: it finds truncation and corruption with a precise one-line message (the PNG
// library would print its own messages to stderr).
void check_png_structure(const std::string& bytes, const std::string& path, int width, int height, int bit_depth,
                         int colour_type) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 8 || std::memcmp(b, kSignature, 8) != 0) throw Error(path + ": not a PNG file");
  size_t at = 8;
  bool first = true;
  while (true) {
    if (at + 12 > bytes.size()) throw Error(path + ": truncated PNG at byte " + std::to_string(at) + " (no IEND chunk)");
    const uint32_t length = be32(b + at);
    if (length > bytes.size() - at - 12)
      throw Error(path + ": truncated PNG: chunk at byte " + std::to_string(at) + " of " + std::to_string(length) +
                  " bytes runs past the end of the file");
    const std::string type(bytes, at + 4, 4);
    if (crc32(b + at + 4, length + 4) != be32(b + at + 8 + length))
      throw Error(path + ": corrupt PNG: CRC mismatch in the " + type + " chunk at byte " + std::to_string(at));
    if (first) {
      if (type != "IHDR" || length != 13) throw Error(path + ": corrupt PNG: first chunk is not IHDR");
      const int w = static_cast<int>(be32(b + at + 8)), h = static_cast<int>(be32(b + at + 12));
      const int depth = b[at + 16], colour = b[at + 17];
      if (w != width || h != height)
        throw Error(path + ": " + std::to_string(w) + "x" + std::to_string(h) +
                    " image, expected the dataset's camera size " + std::to_string(width) + "x" + std::to_string(height));
      if (depth != bit_depth || colour != colour_type)
        throw Error(path + ": " + std::to_string(depth) + "-bit image of PNG colour type " + std::to_string(colour) +
                    ", expected " + std::to_string(bit_depth) + "-bit " + (colour_type == 2 ? "RGB" : "greyscale") +
                    " (colour type " + std::to_string(colour_type) + ")");
      first = false;
    }
    at += 12 + length;
    if (type == "IEND") break;
  }
}

namespace {

void check_labels(const cv::Mat1b& labels, const std::string& path) {
  double lo, hi;
  cv::Point at_hi;
  cv::minMaxLoc(labels, &lo, &hi, nullptr, &at_hi);
  if (hi > render::kLabelSceneObject)
    throw Error(path + ": label " + std::to_string(static_cast<int>(hi)) + " at pixel (" +
                std::to_string(at_hi.x) + ", " + std::to_string(at_hi.y) + "), expected 0..18");
}


// Checks one image file; `kind` is depth, label, amodal or exr. Every value of an amodal mask is a
// valid set of hand parts (16 bits, 16 parts): it is checked for its type and size.
uint64_t check_file(const std::string& path, const std::string& kind, const render::CameraIntrinsics& k) {
  const uint64_t size = checked_file_size(path, "an image file", kMaxImageFileBytes);
  if (kind != "exr")
    check_png_structure(read_checked_file(path, "an image file", kMaxImageFileBytes), path, k.width, k.height,
                        kind == "depth" || kind == "amodal" ? 16 : 8, 0);
  if (kind == "depth") render::read_depth_png(path, render::image_size(k));
  else if (kind == "label") check_labels(render::read_label_png(path, render::image_size(k)), path);
  else if (kind == "amodal") render::read_amodal_png(path, render::image_size(k));
  else check_labels(render::read_exr(path, render::image_size(k)).labels, path);
  return size;
}

VerifySummary verify_native(const std::string& dir) {
  // The reader checks every record and the counts against dataset.json (frame_record_checks.h).
  DatasetReader reader(dir);
  VerifySummary s;
  for (DatasetFrame f; reader.next(f);) {
    check_frame_details(f, reader.info(), reader.frames_path() + ":" + std::to_string(reader.line()));
    const render::CameraIntrinsics& camera = reader.info().camera;
    s.bytes += check_file(reader.path(f.files.depth), "depth", camera);
    if (f.files.depth_noisy) s.bytes += check_file(reader.path(*f.files.depth_noisy), "depth", camera);
    if (f.files.label) s.bytes += check_file(reader.path(*f.files.label), "label", camera);
    if (f.files.exr) s.bytes += check_file(reader.path(*f.files.exr), "exr", camera);
    if (f.files.amodal) s.bytes += check_file(reader.path(*f.files.amodal), "amodal", camera);
    s.files += 1 + f.files.depth_noisy.has_value() + f.files.label.has_value() + f.files.exr.has_value() +
               f.files.amodal.has_value();
    ++s.frames;
  }
  return s;
}

// Leftovers of an interrupted atomic write (name.tmp, core/atomic_file.h) are never part of a
// finished dataset: the command that wrote the folder removes them when it is run again.
void check_no_temporaries(const std::string& dir) {
  for (const char* sub : {"", "/depth", "/label", "/exr", "/amodal"}) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir + sub, ec))
      if (e.path().extension() == ".tmp")
        throw Error(e.path().string() + ": leftover of an interrupted write, expected none in a finished dataset "
                    "(run the command that wrote the folder again)");
  }
}

// Images inside a tar are checked through a temporary file (the image readers take paths).
uint64_t check_member(const TarMember& m, const std::string& kind, const render::CameraIntrinsics& k,
                      const std::string& tar, const std::string& tmp) {
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(m.data.data(), static_cast<std::streamsize>(m.data.size()));
    if (!out) throw Error(tmp + ": cannot write a temporary file");
  }
  try {
    check_file(tmp, kind, k);
  } catch (const Error& e) {
    std::string what = e.what();
    if (what.rfind(tmp, 0) == 0) what = what.substr(tmp.size());
    throw Error(tar + ": " + m.name + what);
  }
  return m.data.size();
}

VerifySummary verify_webdataset(const std::string& dir, const DatasetInfo& info) {
  VerifySummary s;
  DatasetCounts counts;
  const uint64_t per = static_cast<uint64_t>(info.frames_per_shard);
  const std::string tmp = (fs::temp_directory_path() / ("handforge_verify_" + std::to_string(::getpid()) + ".png")).string();
  struct Cleanup {
    std::string p;
    ~Cleanup() { std::error_code ec; fs::remove(p, ec); }
  } cleanup{tmp};
  if (info.end() > info.first())
    for (uint64_t t = info.first() / per; t <= (info.end() - 1) / per; ++t) {
      char name[32];
      std::snprintf(name, sizeof name, "shard-%06llu.tar", static_cast<unsigned long long>(t));
      const std::string tar = dir + "/" + name;
      const std::vector<TarMember> members = read_tar(tar);
      size_t m = 0;
      for (uint64_t i = std::max(info.first(), t * per); i < std::min(info.end(), (t + 1) * per); ++i) {
        const FramePaths p = frame_paths(info, i);
        std::vector<std::pair<std::string, std::string>> want = {{p.depth, "depth"}};
        if (p.depth_noisy) want.push_back({*p.depth_noisy, "depth"});
        if (p.label) want.push_back({*p.label, "label"});
        if (p.amodal) want.push_back({*p.amodal, "amodal"});
        want.push_back({frame_id(i) + ".json", "json"});
        for (const auto& [member, kind] : want) {
          if (m >= members.size() || members[m].name != member)
            throw Error(tar + ": member " + std::to_string(m) + " is '" +
                        (m < members.size() ? members[m].name : std::string("<end>")) + "', expected '" + member + "'");
          if (kind == "json") {
            const std::string where = tar + ": " + member;
            nlohmann::json j;
            try {
              j = nlohmann::json::parse(members[m].data);
            } catch (const nlohmann::json::exception& e) {
              throw Error(where + ": invalid JSON (" + std::string(e.what()) + ")");
            }
            require_float_range(j, where);
            const DatasetFrame f = frame_from_json(j, where);
            check_frame_record(f, info, i, where);
            check_frame_details(f, info, where);
            counts.add(f);
            s.bytes += members[m].data.size();
          } else {
            s.bytes += check_member(members[m], kind, info.camera, tar, tmp);
          }
          ++s.files;
          ++m;
        }
      }
      if (m != members.size()) throw Error(tar + ": " + std::to_string(members.size() - m) + " unexpected extra members");
    }
  check_frame_counts(counts, info, dir);
  s.frames = counts.frames;
  return s;
}

}  // namespace

VerifySummary verify_dataset(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir + "/.parts", ec))
    throw Error(dir + "/.parts: unfinished run (run the same generate command again to finish it)");
  check_no_temporaries(dir);
  const std::string info_path = dir + "/dataset.json";
  if (!fs::exists(info_path, ec)) throw Error(info_path + ": no such file (not a finished handforge dataset)");
  const DatasetInfo info = read_dataset_info(info_path);
  return info.layout == DatasetLayout::kNative ? verify_native(dir) : verify_webdataset(dir, info);
}

}  // namespace handforge::generator
