// ICVL hand posture dataset layout (Tang et al. 2014; thesis §4.1.2, Table 4.1; docs/formats.md):
//   Depth/<relpath>   320x240 16-bit greyscale PNG, mm, 0 = no depth
//   labels.txt        one line per labelled frame: "<relpath> u1 v1 d1 ... u16 v16 d16"
//                     (u, v pixels, d mm; joints in icvl16 order: palm, then thumb, index, middle,
//                     ring, pinky, each root / mid / tip)
// <relpath> is the path below Depth/ including ".png" (ICVL: "201406191014/image_0000.png").
#include <algorithm>
#include <filesystem>

#include "core/checked_file.h"
#include "core/error.h"
#include "generator/formats/layout.h"
#include "generator/formats/layout_io.h"
#include "generator/formats/text_numbers.h"

namespace handforge::generator {

namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace {

constexpr int kIcvlJoints = 16;

Vector3d uvd_of(const render::CameraIntrinsics& k, const Vector3d& p) {
  const Eigen::Vector2d uv = k.project(p);
  return {uv.x(), uv.y(), p.z() * 1000.0};
}

class IcvlWriter : public LayoutWriter {
 public:
  IcvlWriter(std::string dir, const render::CameraIntrinsics& camera, bool with_joints)
      : dir_(std::move(dir)), camera_(camera) {
    if (with_joints) labels_ = std::make_unique<AtomicTextFile>(dir_ + "/labels.txt");
  }

  void add(const ExportFrame& f) override {
    std::string relpath = frame_id(f.position) + ".png";
    if (f.source && f.source->file.rfind("Depth/", 0) == 0) relpath = f.source->file.substr(6);
    const std::string path = dir_ + "/Depth/" + relpath;
    make_parent_dirs(path);
    write_depth_png_mm(path, f.depth_mm);
    if (!labels_) return;
    std::vector<Vector3d> uvd;
    if (f.source && f.source->uvd.size() == kIcvlJoints) {
      uvd = f.source->uvd;  // exactly what the imported labels.txt said
    } else {
      for (const Vector3d& p : format_joints(PublicFormat::kIcvl, *f.xyz_m)) uvd.push_back(uvd_of(camera_, p));
    }
    std::ofstream& out = labels_->out();
    out << relpath;
    for (const Vector3d& p : uvd) out << ' ' << float_text(p.x()) << ' ' << float_text(p.y()) << ' ' << float_text(p.z());
    out << '\n';
  }

  std::vector<std::string> finish() override {
    if (!labels_) return {};
    labels_->commit();
    return {"labels.txt"};
  }

 private:
  std::string dir_;
  render::CameraIntrinsics camera_;
  std::unique_ptr<AtomicTextFile> labels_;
};

class IcvlReader : public LayoutReader {
 public:
  IcvlReader(std::string src, const render::CameraIntrinsics& camera, render::Side side)
      : src_(std::move(src)), camera_(camera), side_(side) {
    std::error_code ec;
    if (!fs::is_directory(src_ + "/Depth", ec))
      throw Error(src_ + "/Depth: no such folder (an ICVL layout has Depth/<relpath>.png and labels.txt)");
    labels_path_ = src_ + "/labels.txt";
    if (fs::exists(labels_path_, ec)) {
      std::ifstream in;
      open_checked_stream(in, labels_path_, "cannot open file");
      std::string line;
      while (std::getline(in, line))
        if (!split_fields(line).empty()) ++count_;
      labels_.open(labels_path_, std::ios::binary);
    } else {
      // A capture without labels: every PNG below Depth/, in path order.
      for (const auto& e : fs::recursive_directory_iterator(src_ + "/Depth", ec))
        if (e.is_regular_file() && e.path().extension() == ".png")
          files_.push_back(fs::relative(e.path(), src_ + "/Depth").generic_string());
      if (ec) throw Error(src_ + "/Depth: cannot list the folder (" + ec.message() + ")");
      std::sort(files_.begin(), files_.end());
      count_ = files_.size();
    }
  }

  uint64_t count() const override { return count_; }
  bool has_joints() const override { return labels_.is_open(); }
  nlohmann::json description() const override {
    return {{"labels", has_joints() ? nlohmann::json("labels.txt") : nlohmann::json(nullptr)},
            {"side", side_ == render::Side::kLeft ? "left" : "right"}, {"frames", count_}};
  }

  bool next(ImportedFrame& f, bool decode) override {
    f = ImportedFrame{};
    std::string relpath;
    if (labels_.is_open()) {
      std::string line;
      std::vector<std::string_view> fields;
      while (fields.empty()) {
        if (!std::getline(labels_, line)) return false;
        ++line_;
        fields = split_fields(line);
      }
      const std::string where = labels_path_ + ":" + std::to_string(line_);
      if (fields.size() != 1 + 3 * kIcvlJoints)
        throw Error(where + ": " + std::to_string(fields.size() - 1) + " values after the file name, expected " +
                    std::to_string(3 * kIcvlJoints) + " (16 joints x u v d)");
      relpath = std::string(fields[0]);
      const fs::path rel(relpath);
      if (rel.is_absolute() || std::find(rel.begin(), rel.end(), "..") != rel.end() || rel.extension() != ".png")
        throw Error(where + ": file name '" + relpath + "', expected a .png path below Depth/ without '..'");
      std::vector<Vector3d> xyz;
      for (int j = 0; j < kIcvlJoints; ++j) {
        Vector3d uvd;
        for (int k = 0; k < 3; ++k)
          uvd[k] = parse_number(fields[1 + 3 * j + k], where + ": joint " + std::to_string(j + 1) + " " + std::string(1, "uvd"[k]));
        f.source.uvd.push_back(uvd);
        xyz.push_back(camera_.unproject(uvd.x(), uvd.y(), uvd.z() / 1000.0));
      }
      f.xyz_m = canonical_joints(PublicFormat::kIcvl, xyz, side_);
      f.source.joint_set = "icvl16";
    } else {
      if (position_ >= files_.size()) return false;
      relpath = files_[position_];
    }
    f.source.format = "icvl";
    f.source.file = "Depth/" + relpath;
    if (decode) f.depth_mm = read_depth_png_mm(src_ + "/" + f.source.file, camera_);
    // One ICVL folder is one recorded sequence.
    const std::string folder = fs::path(relpath).parent_path().generic_string();
    if (position_ == 0 || folder != folder_) {
      folder_ = folder;
      ++sequence_;
      in_sequence_ = 0;
    }
    if (!folder.empty()) {
      f.sequence = sequence_;
      f.frame_in_sequence = in_sequence_;
    }
    ++in_sequence_;
    ++position_;
    return true;
  }

 private:
  std::string src_;
  render::CameraIntrinsics camera_;
  render::Side side_;
  std::string labels_path_;
  std::ifstream labels_;
  std::vector<std::string> files_;
  uint64_t count_ = 0, line_ = 0, position_ = 0;
  std::string folder_;
  int64_t sequence_ = -1, in_sequence_ = 0;
};

}  // namespace

std::unique_ptr<LayoutWriter> make_icvl_writer(const std::string& dir, const render::CameraIntrinsics& camera,
                                               bool with_joints) {
  return std::make_unique<IcvlWriter>(dir, camera, with_joints);
}

std::unique_ptr<LayoutReader> make_icvl_reader(const std::string& src, const render::CameraIntrinsics& camera,
                                               render::Side side) {
  return std::make_unique<IcvlReader>(src, camera, side);
}

}  // namespace handforge::generator
