// HANDS 2017 challenge / BigHand2.2M layout (Yuan et al. 2017; docs/formats.md "HANDS 2017"), the
// training folder as the challenge distributes it:
//   images/image_D%08d.png     640x480 16-bit greyscale PNG, depth z in mm, 0 = none; numbered from 1
//   Training_Annotation.txt    one line per frame: "<name> x1 y1 z1 ... x21 y21 z21", the joints in mm
//                              in the camera frame (x right, y down, z forward), hands21 order:
//                              wrist, the five MCPs, then PIP, DIP, TIP of each finger
// <name> is the file name below images/. Fields are separated by whitespace (handforge writes a tab).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "generator/formats/layout.h"
#include "generator/formats/layout_io.h"
#include "generator/formats/text_numbers.h"

namespace handforge::generator {

namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace {

constexpr int kHandsJoints = 21;
constexpr const char* kAnnotation = "Training_Annotation.txt";

std::string hands_image_name(uint64_t position) {
  char name[32];
  std::snprintf(name, sizeof name, "image_D%08llu.png", static_cast<unsigned long long>(position + 1));
  return name;
}

class Hands2017Writer : public LayoutWriter {
 public:
  Hands2017Writer(std::string dir, bool with_joints) : dir_(std::move(dir)) {
    if (with_joints) annotation_ = std::make_unique<AtomicTextFile>(dir_ + "/" + kAnnotation);
  }

  void add(const ExportFrame& f) override {
    std::string name = hands_image_name(f.position);
    if (f.source && f.source->file.rfind("images/", 0) == 0) name = f.source->file.substr(7);
    const std::string path = dir_ + "/images/" + name;
    make_parent_dirs(path);
    write_depth_png_mm(path, f.depth_mm);
    if (!annotation_) return;
    std::vector<Vector3d> xyz_mm;
    if (f.source && f.source->xyz.size() == kHandsJoints) {
      xyz_mm = f.source->xyz;  // exactly what the imported annotation said
    } else {
      for (const Vector3d& p : format_joints(PublicFormat::kHands2017, *f.xyz_m)) xyz_mm.push_back(1000.0 * p);
    }
    std::ofstream& out = annotation_->out();
    out << name;
    for (const Vector3d& p : xyz_mm) out << '\t' << float_text(p.x()) << '\t' << float_text(p.y()) << '\t' << float_text(p.z());
    out << '\n';
  }

  std::vector<std::string> finish() override {
    if (!annotation_) return {};
    annotation_->commit();
    return {kAnnotation};
  }

 private:
  std::string dir_;
  std::unique_ptr<AtomicTextFile> annotation_;
};

// A file name below images/ from an annotation line: relative, no '..', a .png.
std::string checked_image_name(std::string_view field, const std::string& where) {
  const std::string name(field);
  const fs::path rel(name);
  if (rel.is_absolute() || std::find(rel.begin(), rel.end(), "..") != rel.end() || rel.extension() != ".png")
    throw Error(where + ": file name '" + name + "', expected a .png path below images/ without '..'");
  return name;
}

class Hands2017Reader : public LayoutReader {
 public:
  Hands2017Reader(std::string src, const render::CameraIntrinsics& camera) : src_(std::move(src)), camera_(camera) {
    std::error_code ec;
    if (!fs::is_directory(src_ + "/images", ec))
      throw Error(src_ + "/images: no such folder (a HANDS 2017 layout has images/image_D%08d.png and " +
                  kAnnotation + ")");
    annotation_path_ = src_ + "/" + kAnnotation;
    if (fs::exists(annotation_path_, ec)) count_annotation_lines();
    else list_images();
  }

  uint64_t count() const override { return count_; }
  bool has_joints() const override { return annotation_.is_open(); }
  nlohmann::json description() const override {
    return {{"labels", has_joints() ? nlohmann::json(kAnnotation) : nlohmann::json(nullptr)}, {"frames", count_}};
  }

  bool next(ImportedFrame& f, bool decode) override {
    f = ImportedFrame{};
    std::string name, where;
    if (annotation_.is_open()) {
      if (!next_annotation(f, name, where)) return false;
    } else {
      if (position_ >= files_.size()) return false;
      name = files_[position_];
    }
    f.source.format = "hands2017";
    f.source.file = "images/" + name;
    const std::string path = src_ + "/" + f.source.file;
    std::error_code ec;
    if (!where.empty() && !fs::is_regular_file(path, ec))
      throw Error(where + ": " + path + ": no such file (the annotation names a missing image)");
    if (decode) f.depth_mm = read_depth_png_mm(path, camera_);
    ++position_;
    return true;
  }

 private:
  void count_annotation_lines() {
    std::ifstream in(annotation_path_, std::ios::binary);
    if (!in) throw Error(annotation_path_ + ": cannot open file");
    std::string line;
    while (std::getline(in, line))
      if (!split_fields(line).empty()) ++count_;
    annotation_.open(annotation_path_, std::ios::binary);
  }

  // A capture without annotation: every PNG in images/, in name order.
  void list_images() {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(src_ + "/images", ec))
      if (e.is_regular_file() && e.path().extension() == ".png") files_.push_back(e.path().filename().string());
    if (ec) throw Error(src_ + "/images: cannot list the folder (" + ec.message() + ")");
    std::sort(files_.begin(), files_.end());
    count_ = files_.size();
  }

  // The next non-empty annotation line: its image name and joints into `f`; false at the end.
  bool next_annotation(ImportedFrame& f, std::string& name, std::string& where) {
    std::string line;
    std::vector<std::string_view> fields;
    while (fields.empty()) {
      if (!std::getline(annotation_, line)) return false;
      ++line_;
      fields = split_fields(line);
    }
    where = annotation_path_ + ":" + std::to_string(line_);
    if (fields.size() != 1 + 3 * kHandsJoints)
      throw Error(where + ": " + std::to_string(fields.size() - 1) + " values after the file name, expected " +
                  std::to_string(3 * kHandsJoints) + " (21 joints x y z)");
    name = checked_image_name(fields[0], where);
    std::vector<Vector3d> xyz_m;
    for (int j = 0; j < kHandsJoints; ++j) {
      Vector3d q;
      for (int k = 0; k < 3; ++k)
        q[k] = parse_number(fields[1 + 3 * j + k], where + ": joint " + std::to_string(j + 1) + " " + std::string(1, "xyz"[k]));
      f.source.xyz.push_back(q);
      xyz_m.push_back(q / 1000.0);
    }
    f.source.joint_set = "hands21";
    f.xyz_m = canonical_joints(PublicFormat::kHands2017, xyz_m);
    return true;
  }

  std::string src_;
  render::CameraIntrinsics camera_;
  std::string annotation_path_;
  std::ifstream annotation_;
  std::vector<std::string> files_;
  uint64_t count_ = 0, line_ = 0, position_ = 0;
};

}  // namespace

std::unique_ptr<LayoutWriter> make_hands2017_writer(const std::string& dir, const render::CameraIntrinsics&,
                                                    bool with_joints) {
  return std::make_unique<Hands2017Writer>(dir, with_joints);
}

std::unique_ptr<LayoutReader> make_hands2017_reader(const std::string& src, const render::CameraIntrinsics& camera) {
  return std::make_unique<Hands2017Reader>(src, camera);
}

}  // namespace handforge::generator
