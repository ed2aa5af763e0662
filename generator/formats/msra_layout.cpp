// MSRA 2015 hand gesture dataset layout (Sun et al. 2015; docs/formats.md):
//   P<s>/<gesture>/%06d_depth.bin  little-endian: 6 uint32 (image width, height, box left, top,
//                                  right, bottom; right and bottom exclusive), then
//                                  (right - left) x (bottom - top) float32 depth in mm, row-major;
//                                  pixels outside the box have no depth
//   P<s>/<gesture>/joint.txt       first line: the frame count N of the folder; then N lines of
//                                  21 x "x y z" (mm; x right, y up, z backward = negated depth) in
//                                  msra21 order: wrist, then index, middle, ring, little, thumb,
//                                  each mcp / pip / dip / tip
// The depth of a frame is the segmented hand: handforge's export keeps the pixels whose part label is
// a hand part (1..16) inside their bounding box; frames without labels keep every pixel of the box
// (of the imported box, or of the non-zero pixels).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include "core/atomic_file.h"
#include "core/checked_file.h"
#include "core/error.h"
#include "generator/formats/layout.h"
#include "generator/formats/layout_io.h"
#include "generator/formats/text_numbers.h"
#include "render/hand/skeleton.h"

namespace handforge::generator {

namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace {

constexpr int kMsraJoints = 21;
constexpr const char* kDefaultFolder = "P0/1";  // folder of frames not imported from MSRA

static_assert(sizeof(float) == 4, "MSRA .bin holds float32");

std::string bin_name(uint64_t n) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%06llu_depth.bin", static_cast<unsigned long long>(n));
  return buffer;
}

void put_u32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));  // little-endian
}
uint32_t get_u32(const std::string& b, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(static_cast<unsigned char>(b[at + i])) << (8 * i);
  return v;
}

// Bounding box [left, right) x [top, bottom) of the pixels where keep(v, u); all zero when none.
template <class Keep>
std::array<uint32_t, 4> bounding_box(int rows, int cols, Keep keep) {
  int left = cols, top = rows, right = 0, bottom = 0;
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u)
      if (keep(v, u)) {
        left = std::min(left, u), right = std::max(right, u + 1);
        top = std::min(top, v), bottom = std::max(bottom, v + 1);
      }
  if (right == 0) return {0, 0, 0, 0};
  return {uint32_t(left), uint32_t(top), uint32_t(right), uint32_t(bottom)};
}

class MsraWriter : public LayoutWriter {
 public:
  MsraWriter(std::string dir, const render::CameraIntrinsics& camera, bool with_joints)
      : dir_(std::move(dir)), camera_(camera), with_joints_(with_joints) {}

  void add(const ExportFrame& f) override {
    const bool from_msra = f.source && f.source->format == "msra";
    const std::string folder = from_msra ? fs::path(f.source->file).parent_path().generic_string() : kDefaultFolder;
    Folder& fo = folders_[folder];
    if (!fo.lines && with_joints_) fo.lines = std::make_unique<AtomicTextFile>(dir_ + "/" + folder + "/joint.txt.lines");
    write_bin(dir_ + "/" + folder + "/" + bin_name(fo.frames), f, from_msra);
    ++fo.frames;
    if (!with_joints_) return;
    std::vector<Vector3d> xyz;
    if (from_msra && f.source->xyz.size() == kMsraJoints) {
      xyz = f.source->xyz;  // exactly what the imported joint.txt said
    } else {
      for (const Vector3d& p : format_joints(PublicFormat::kMsra, *f.xyz_m)) xyz.push_back(msra_xyz_from_camera(p));
    }
    std::ofstream& out = fo.lines->out();
    for (int j = 0; j < kMsraJoints; ++j)
      out << (j ? " " : "") << float_text(xyz[j].x()) << ' ' << float_text(xyz[j].y()) << ' ' << float_text(xyz[j].z());
    out << '\n';
  }

  std::vector<std::string> finish() override {
    std::vector<std::string> written;
    if (!with_joints_) return written;
    for (auto& [folder, fo] : folders_) {
      fo.lines->commit();
      const std::string lines_path = dir_ + "/" + folder + "/joint.txt.lines";
      AtomicTextFile joint(dir_ + "/" + folder + "/joint.txt");
      joint.out() << fo.frames << '\n';
      {
        std::ifstream in(lines_path, std::ios::binary);
        joint.out() << in.rdbuf();
      }
      joint.commit();
      std::error_code ec;
      fs::remove(lines_path, ec);
      written.push_back(folder + "/joint.txt");
    }
    return written;
  }

 private:
  struct Folder {
    uint64_t frames = 0;
    std::unique_ptr<AtomicTextFile> lines;  // the joint lines, prefixed by their count at the end
  };

  void write_bin(const std::string& path, const ExportFrame& f, bool from_msra) const {
    const cv::Mat_<uint16_t>& d = f.depth_mm;
    const bool labelled = !f.labels.empty();
    auto keep = [&](int v, int u) {
      if (!labelled) return d(v, u) > 0;
      const int label = f.labels(v, u);
      return label >= 1 && label <= render::kPartCount - 1 && d(v, u) > 0;  // hand parts 1..16, not the forearm
    };
    const std::array<uint32_t, 4> box =
        from_msra && f.source->box ? *f.source->box : bounding_box(d.rows, d.cols, keep);
    std::string bytes;
    bytes.reserve(24 + 4 * size_t(box[2] - box[0]) * (box[3] - box[1]));
    put_u32(bytes, static_cast<uint32_t>(d.cols));
    put_u32(bytes, static_cast<uint32_t>(d.rows));
    for (uint32_t b : box) put_u32(bytes, b);
    for (uint32_t v = box[1]; v < box[3]; ++v)
      for (uint32_t u = box[0]; u < box[2]; ++u) {
        const float mm = (labelled && !keep(int(v), int(u))) ? 0.0f : static_cast<float>(d(int(v), int(u)));
        uint32_t bits;
        std::memcpy(&bits, &mm, 4);
        put_u32(bytes, bits);
      }
    make_parent_dirs(path);
    const std::string tmp = temporary_path(path);
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      if (!out.flush()) throw Error(path + ": write failed (disk full?)");
    }
    commit_temporary(tmp, path);
  }

  std::string dir_;
  render::CameraIntrinsics camera_;
  bool with_joints_;
  std::map<std::string, Folder> folders_;
};

// Numeric order of names like "P10" or "000012_depth.bin"; others after, by name.
bool numeric_less(const std::string& a, const std::string& b) {
  auto number = [](const std::string& s) {
    size_t i = 0;
    while (i < s.size() && !std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
    return i < s.size() ? std::strtoull(s.c_str() + i, nullptr, 10) : ~0ULL;
  };
  const auto na = number(a), nb = number(b);
  return na != nb ? na < nb : a < b;
}

class MsraReader : public LayoutReader {
 public:
  MsraReader(std::string src, const render::CameraIntrinsics& camera) : src_(std::move(src)), camera_(camera) {
    std::error_code ec;
    if (!fs::is_directory(src_, ec)) throw Error(src_ + ": no such folder");
    std::vector<std::string> subjects;
    for (const auto& e : fs::directory_iterator(src_, ec)) {
      const std::string name = e.path().filename().string();
      if (e.is_directory() && name.size() > 1 && name[0] == 'P' &&
          std::all_of(name.begin() + 1, name.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
        subjects.push_back(name);
    }
    std::sort(subjects.begin(), subjects.end(), numeric_less);
    for (const std::string& s : subjects) {
      std::vector<std::string> gestures;
      for (const auto& e : fs::directory_iterator(src_ + "/" + s, ec))
        if (e.is_directory()) gestures.push_back(e.path().filename().string());
      std::sort(gestures.begin(), gestures.end());
      for (const std::string& g : gestures) folders_.push_back(scan_folder(s + "/" + g));
    }
    if (folders_.empty()) throw Error(src_ + ": no P<s>/<gesture>/ folders (an MSRA 2015 layout)");
    const bool any = std::any_of(folders_.begin(), folders_.end(), [](const Folder& f) { return f.labelled; });
    for (const Folder& f : folders_) {
      if (any && !f.labelled)
        throw Error(src_ + "/" + f.name + "/joint.txt: missing, while other folders have one (all or none)");
      count_ += f.files.size();
    }
    has_joints_ = any;
  }

  uint64_t count() const override { return count_; }
  bool has_joints() const override { return has_joints_; }
  nlohmann::json description() const override {
    nlohmann::json folders = nlohmann::json::array();
    for (const Folder& f : folders_) folders.push_back({f.name, f.files.size()});
    return {{"labels", has_joints_ ? nlohmann::json("joint.txt") : nlohmann::json(nullptr)}, {"folders", folders},
            {"frames", count_}};
  }

  bool next(ImportedFrame& f, bool decode) override {
    while (folder_ < folders_.size() && in_folder_ >= folders_[folder_].files.size()) {
      ++folder_;
      in_folder_ = 0;
      joints_.close();
    }
    if (folder_ >= folders_.size()) return false;
    const Folder& fo = folders_[folder_];
    f = ImportedFrame{};
    f.source.format = "msra";
    f.source.file = fo.name + "/" + fo.files[in_folder_];
    if (decode) read_bin(src_ + "/" + f.source.file, f);
    else f.source.box = read_box(src_ + "/" + f.source.file, nullptr);
    if (has_joints_) {
      const std::string path = src_ + "/" + fo.name + "/joint.txt";
      if (in_folder_ == 0) {
        joints_.open(path, std::ios::binary);
        std::string first;
        std::getline(joints_, first);
        line_ = 1;
      }
      std::string line;
      ++line_;
      const std::string where = path + ":" + std::to_string(line_);
      if (!std::getline(joints_, line)) throw Error(where + ": missing (the file ends before frame " + fo.files[in_folder_] + ")");
      const auto fields = split_fields(line);
      if (fields.size() != 3 * kMsraJoints)
        throw Error(where + ": " + std::to_string(fields.size()) + " values, expected 63 (21 joints x x y z)");
      std::vector<Vector3d> xyz_m;
      for (int j = 0; j < kMsraJoints; ++j) {
        Vector3d q;
        for (int k = 0; k < 3; ++k)
          q[k] = parse_number(fields[3 * j + k], where + ": joint " + std::to_string(j + 1) + " " + std::string(1, "xyz"[k]));
        f.source.xyz.push_back(q);
        xyz_m.push_back(camera_from_msra_xyz(q));
      }
      f.source.joint_set = "msra21";
      f.xyz_m = canonical_joints(PublicFormat::kMsra, xyz_m);
    }
    // One subject's gesture is one recorded sequence.
    f.sequence = static_cast<int64_t>(folder_);
    f.frame_in_sequence = static_cast<int64_t>(in_folder_);
    ++in_folder_;
    return true;
  }

 private:
  struct Folder {
    std::string name;                // "P0/1"
    std::vector<std::string> files;  // "000000_depth.bin", ... in frame order
    bool labelled = false;
  };

  Folder scan_folder(const std::string& name) const {
    Folder f{name, {}, false};
    std::error_code ec;
    const std::string dir = src_ + "/" + name;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string file = e.path().filename().string();
      if (file.size() > 10 && file.substr(file.size() - 10) == "_depth.bin") f.files.push_back(file);
    }
    std::sort(f.files.begin(), f.files.end(), numeric_less);
    const std::string joint = dir + "/joint.txt";
    if (fs::exists(joint, ec)) {
      f.labelled = true;
      std::ifstream in;
      open_checked_stream(in, joint, "cannot open file");
      std::string first;
      std::getline(in, first);
      const auto fields = split_fields(first);
      const std::string where = joint + ":1";
      if (fields.size() != 1) throw Error(where + ": expected the frame count alone on the first line");
      const double n = parse_number(fields[0], where);
      if (n != std::floor(n) || n < 0 || n != static_cast<double>(f.files.size()))  // compared as doubles: a huge n does not fit size_t
        throw Error(where + ": frame count " + std::string(fields[0]) + ", but the folder has " +
                    std::to_string(f.files.size()) + " *_depth.bin files");
    }
    return f;
  }

  // Header of a .bin; with `bytes`, the whole file is read into it.
  std::array<uint32_t, 4> read_box(const std::string& path, std::string* bytes) const {
    std::string local;
    std::string& b = bytes ? *bytes : local;
    if (bytes) {
      b = read_file_bytes(path);
    } else {
      std::ifstream in;
      open_checked_stream(in, path, "cannot open file");
      b.resize(24);
      if (!in.read(b.data(), 24)) b.resize(static_cast<size_t>(in.gcount()));
    }
    if (b.size() < 24)
      throw Error(path + ": " + std::to_string(b.size()) + " bytes, expected a 24-byte header (6 uint32) at least: truncated");
    const uint32_t w = get_u32(b, 0), h = get_u32(b, 4);
    const std::array<uint32_t, 4> box = {get_u32(b, 8), get_u32(b, 12), get_u32(b, 16), get_u32(b, 20)};
    if (int64_t(w) != camera_.width || int64_t(h) != camera_.height)
      throw Error(path + ": image " + std::to_string(w) + "x" + std::to_string(h) + ", expected the camera's " +
                  std::to_string(camera_.width) + "x" + std::to_string(camera_.height));
    if (box[0] > box[2] || box[1] > box[3] || box[2] > w || box[3] > h)
      throw Error(path + ": box left " + std::to_string(box[0]) + " top " + std::to_string(box[1]) + " right " +
                  std::to_string(box[2]) + " bottom " + std::to_string(box[3]) + " is not inside the " +
                  std::to_string(w) + "x" + std::to_string(h) + " image");
    return box;
  }

  void read_bin(const std::string& path, ImportedFrame& f) const {
    std::string b;
    const std::array<uint32_t, 4> box = read_box(path, &b);
    const uint64_t cols = box[2] - box[0], rows = box[3] - box[1];
    const uint64_t expected = 24 + 4 * cols * rows;
    if (b.size() != expected)
      throw Error(path + ": " + std::to_string(b.size()) + " bytes, expected 24 + 4 x " + std::to_string(cols) + " x " +
                  std::to_string(rows) + " = " + std::to_string(expected) + (b.size() < expected ? " (truncated)" : ""));
    f.source.box = box;
    f.depth_mm = cv::Mat_<uint16_t>::zeros(camera_.height, camera_.width);
    size_t at = 24;
    for (uint64_t v = 0; v < rows; ++v)
      for (uint64_t u = 0; u < cols; ++u, at += 4) {
        const uint32_t bits = get_u32(b, at);
        float mm;
        std::memcpy(&mm, &bits, 4);
        if (!std::isfinite(mm) || mm < 0.0f || mm > 65535.0f)
          throw Error(path + ": pixel (" + std::to_string(box[0] + u) + ", " + std::to_string(box[1] + v) + ") depth " +
                      std::to_string(mm) + ", expected 0..65535 mm");
        const float whole = std::round(mm);
        f.rounded_pixels += whole != mm;
        f.depth_mm(int(box[1] + v), int(box[0] + u)) = static_cast<uint16_t>(whole);
      }
  }

  std::string src_;
  render::CameraIntrinsics camera_;
  std::vector<Folder> folders_;
  bool has_joints_ = false;
  uint64_t count_ = 0;
  size_t folder_ = 0, in_folder_ = 0;
  std::ifstream joints_;
  uint64_t line_ = 0;
};

}  // namespace

std::unique_ptr<LayoutWriter> make_msra_writer(const std::string& dir, const render::CameraIntrinsics& camera,
                                               bool with_joints) {
  return std::make_unique<MsraWriter>(dir, camera, with_joints);
}

std::unique_ptr<LayoutReader> make_msra_reader(const std::string& src, const render::CameraIntrinsics& camera) {
  return std::make_unique<MsraReader>(src, camera);
}

}  // namespace handforge::generator
