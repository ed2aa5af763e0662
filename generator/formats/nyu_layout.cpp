// NYU hand pose dataset layout (Tompson et al. 2014; thesis §4.2.1; docs/formats.md):
//   depth_<k>_%07d.png   640x480 8-bit RGB PNG of Kinect k (1..3), frames numbered from 0000001;
//                        depth mm = (G << 8) | B, R = 0
//   joint_data.mat       MATLAB v5: joint_names (1 x 36 cell of strings), joint_uvd and joint_xyz
//                        (double, cameras x frames x 36 x 3; uvd: u, v px, d mm; xyz: mm, x right,
//                        y up, z forward), joints in nyu36 order
//   nyu14_uvd.txt        the 14 evaluation joints (nyu36 indices 0 3 6 9 12 15 18 21 24 25 27 30 31
//                        32), one line of 14 x "u v d" per frame: the form public NYU results use
// handforge writes one camera (k = 1). joint_data.mat is written uncompressed at the end from memory
// (2 x 36 x 3 doubles per frame, 1.7 KB: 125 MB for NYU's 72757 training frames), as MATLAB would
// hold it; uncompressed files are read back in blocks of frames, so their imports stay flat.
#include <matio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <OpenImageIO/imageio.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "generator/dataset/dataset_verify.h"
#include "generator/formats/layout.h"
#include "generator/formats/layout_io.h"
#include "generator/formats/mat_file_structure.h"
#include "generator/formats/text_numbers.h"
#include "render/hand/joint_sets.h"
#include "render/image/image_io.h"

namespace handforge::generator {

namespace fs = std::filesystem;
using Eigen::Vector3d;

namespace {

constexpr int kNyuJoints = 36;
constexpr int kNyu14[14] = {0, 3, 6, 9, 12, 15, 18, 21, 24, 25, 27, 30, 31, 32};
constexpr const char* kMatHeader = "MATLAB 5.0 MAT-file, written by handforge (NYU hand pose dataset layout)";

std::string depth_name(int camera, uint64_t frame) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "depth_%d_%07llu.png", camera, static_cast<unsigned long long>(frame));
  return buffer;
}

// depth mm = (G << 8) | B, R = 0: the packing of NYU's depth PNGs.
cv::Mat3b pack_depth(const cv::Mat_<uint16_t>& mm) {
  cv::Mat3b rgb(mm.rows, mm.cols);
  for (int v = 0; v < mm.rows; ++v)
    for (int u = 0; u < mm.cols; ++u) rgb(v, u) = cv::Vec3b(0, static_cast<uint8_t>(mm(v, u) >> 8), static_cast<uint8_t>(mm(v, u) & 0xff));
  return rgb;
}

cv::Mat_<uint16_t> read_depth(const std::string& path, const render::CameraIntrinsics& camera) {
  check_png_structure(read_file_bytes(path), path, camera.width, camera.height, 8, 2);
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error(path + ": cannot read PNG (" + OIIO::geterror() + ")");
  cv::Mat3b rgb(camera.height, camera.width);
  if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, rgb.ptr()))
    throw Error(path + ": cannot decode PNG (" + in->geterror() + ")");
  cv::Mat_<uint16_t> mm(rgb.rows, rgb.cols);
  for (int v = 0; v < rgb.rows; ++v)
    for (int u = 0; u < rgb.cols; ++u) mm(v, u) = static_cast<uint16_t>(rgb(v, u)[1] << 8 | rgb(v, u)[2]);
  return mm;
}

struct MatFile {
  mat_t* mat = nullptr;
  ~MatFile() {
    if (mat) Mat_Close(mat);
  }
};
struct MatVar {
  matvar_t* var = nullptr;
  ~MatVar() {
    if (var) Mat_VarFree(var);
  }
};

// Column-major (MATLAB) index of (camera c, frame n, joint j, coordinate k) in C x N x 36 x 3.
size_t mat_index(size_t c, size_t n, size_t j, size_t k, size_t cameras, size_t frames) {
  return c + cameras * (n + frames * (j + kNyuJoints * k));
}

class NyuWriter : public LayoutWriter {
 public:
  NyuWriter(std::string dir, const render::CameraIntrinsics& camera, bool with_joints)
      : dir_(std::move(dir)), camera_(camera), with_joints_(with_joints) {
    if (with_joints_) text_ = std::make_unique<AtomicTextFile>(dir_ + "/nyu14_uvd.txt");
  }

  void add(const ExportFrame& f) override {
    render::write_rgb_png(dir_ + "/" + depth_name(1, f.position + 1), pack_depth(f.depth_mm));
    ++frames_;
    if (!with_joints_) return;
    std::vector<Vector3d> uvd, xyz;
    if (f.source && f.source->uvd.size() == kNyuJoints && f.source->xyz.size() == kNyuJoints) {
      uvd = f.source->uvd;  // exactly what the imported joint_data.mat held
      xyz = f.source->xyz;
    } else {
      for (const Vector3d& p : format_joints(PublicFormat::kNyu, *f.xyz_m)) {
        const Eigen::Vector2d uv = camera_.project(p);
        uvd.emplace_back(uv.x(), uv.y(), p.z() * 1000.0);
        xyz.push_back(nyu_xyz_from_camera(p));
      }
    }
    for (int j = 0; j < kNyuJoints; ++j)
      for (int k = 0; k < 3; ++k) {
        uvd_.push_back(uvd[j][k]);
        xyz_.push_back(xyz[j][k]);
      }
    std::ofstream& out = text_->out();
    for (int i = 0; i < 14; ++i) {
      const Vector3d& p = uvd[kNyu14[i]];
      out << (i ? " " : "") << float_text(p.x()) << ' ' << float_text(p.y()) << ' ' << float_text(p.z());
    }
    out << '\n';
  }

  std::vector<std::string> finish() override {
    if (!with_joints_) return {};
    text_->commit();
    write_mat(dir_ + "/joint_data.mat");
    return {"joint_data.mat", "nyu14_uvd.txt"};
  }

 private:
  // Frame-major rows of 108 values -> MATLAB's column-major 1 x N x 36 x 3.
  std::vector<double> column_major(const std::vector<double>& rows) const {
    std::vector<double> out(rows.size());
    for (size_t n = 0; n < frames_; ++n)
      for (size_t j = 0; j < kNyuJoints; ++j)
        for (size_t k = 0; k < 3; ++k) out[mat_index(0, n, j, k, 1, frames_)] = rows[(n * kNyuJoints + j) * 3 + k];
    return out;
  }

  void write_variable(mat_t* mat, const char* name, const std::vector<double>& rows, const std::string& path) const {
    std::vector<double> data = column_major(rows);
    size_t dims[4] = {1, frames_, kNyuJoints, 3};
    MatVar v{Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 4, dims, data.data(), MAT_F_DONT_COPY_DATA)};
    if (!v.var || Mat_VarWrite(mat, v.var, MAT_COMPRESSION_NONE) != 0)
      throw Error(path + ": cannot write variable " + name);
  }

  void write_mat(const std::string& path) const {
    const std::string tmp = temporary_path(path);
    {
      MatFile file{Mat_CreateVer(tmp.c_str(), kMatHeader, MAT_FT_MAT5)};
      if (!file.mat) throw Error(path + ": cannot create MAT file");
      const render::JointSet& set = render::joint_set("nyu36");
      size_t cell_dims[2] = {1, kNyuJoints};
      MatVar names{Mat_VarCreate("joint_names", MAT_C_CELL, MAT_T_CELL, 2, cell_dims, nullptr, 0)};
      for (int j = 0; j < kNyuJoints; ++j) {
        const std::string name(set.joints[j].name);
        size_t dims[2] = {1, name.size()};
        matvar_t* s = Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(name.data()), 0);
        Mat_VarSetCell(names.var, j, s);  // the cell owns it
      }
      if (Mat_VarWrite(file.mat, names.var, MAT_COMPRESSION_NONE) != 0) throw Error(path + ": cannot write joint_names");
      write_variable(file.mat, "joint_uvd", uvd_, path);
      write_variable(file.mat, "joint_xyz", xyz_, path);
    }
    commit_temporary(tmp, path);
  }

  std::string dir_;
  render::CameraIntrinsics camera_;
  bool with_joints_;
  std::unique_ptr<AtomicTextFile> text_;
  size_t frames_ = 0;
  std::vector<double> uvd_, xyz_;  // frame-major: frame, joint, coordinate
};

// One of joint_uvd / joint_xyz, read in blocks of frames of one camera. An uncompressed variable
// (handforge writes them so) is read block by block with linear reads (one per joint coordinate:
// the frames of a camera are evenly strided in MATLAB's column-major order), so memory stays flat; a
// zlib-compressed one cannot be seeked into and is read whole once (8 bytes x cameras x frames x 108).
class MatJoints {
 public:
  MatJoints(mat_t* mat, const char* name, const std::string& path) : mat_(mat), path_(path), name_(name) {
    var_.var = Mat_VarReadInfo(mat, name);
    if (!var_.var) throw Error(path + ": no variable " + name + " (expected cameras x frames x 36 x 3)");
    const matvar_t* v = var_.var;
    auto dims = [&] {
      std::string s;
      for (int i = 0; i < v->rank; ++i) s += (i ? "x" : "") + std::to_string(v->dims[i]);
      return s;
    };
    if (v->rank != 4 || v->dims[2] != kNyuJoints || v->dims[3] != 3 || v->isComplex ||
        (v->class_type != MAT_C_DOUBLE && v->class_type != MAT_C_SINGLE))
      throw Error(path + ": " + name + ": " + dims() + " array of MATLAB class " + std::to_string(v->class_type) +
                  ", expected real double (or single) cameras x frames x 36 x 3");
    cameras_ = v->dims[0];
    frames_ = v->dims[1];
    if (v->compression != MAT_COMPRESSION_NONE) {
      whole_.var = Mat_VarRead(mat, name);
      if (!whole_.var || !whole_.var->data) throw Error(path + ": " + name + ": cannot read (truncated or corrupt MAT file)");
    }
  }
  size_t cameras() const { return cameras_; }
  size_t frames() const { return frames_; }

  // Frames [first, first + n) of camera c (0-based): n x 36 triples, frame-major.
  std::vector<Vector3d> read(size_t c, size_t first, size_t n) {
    std::vector<Vector3d> out(n * kNyuJoints);
    std::vector<double> column(n);
    const bool single = var_.var->class_type == MAT_C_SINGLE;
    std::vector<float> column_f(single ? n : 0);
    for (size_t j = 0; j < kNyuJoints; ++j)
      for (size_t k = 0; k < 3; ++k) {
        const size_t start = mat_index(c, first, j, k, cameras_, frames_);
        if (whole_.var) {
          for (size_t i = 0; i < n; ++i)
            column[i] = single ? static_cast<const float*>(whole_.var->data)[start + i * cameras_]
                               : static_cast<const double*>(whole_.var->data)[start + i * cameras_];
        } else {
          void* into = single ? static_cast<void*>(column_f.data()) : static_cast<void*>(column.data());
          if (Mat_VarReadDataLinear(mat_, var_.var, into, static_cast<int>(start), static_cast<int>(cameras_),
                                    static_cast<int>(n)) != 0)
            throw Error(path_ + ": " + name_ + ": cannot read frames " + std::to_string(first + 1) + ".." +
                        std::to_string(first + n) + " (truncated or corrupt MAT file)");
          if (single) std::copy(column_f.begin(), column_f.end(), column.begin());
        }
        for (size_t i = 0; i < n; ++i) {
          if (!std::isfinite(column[i]))
            throw Error(path_ + ": " + name_ + ": frame " + std::to_string(first + i + 1) + " joint " +
                        std::to_string(j + 1) + ": not a finite number");
          out[i * kNyuJoints + j][k] = column[i];
        }
      }
    return out;
  }

 private:
  mat_t* mat_;
  std::string path_, name_;
  MatVar var_, whole_;
  size_t cameras_ = 0, frames_ = 0;
};

class NyuReader : public LayoutReader {
 public:
  static constexpr size_t kBlock = 1024;  // frames of joints held at a time

  NyuReader(std::string src, const render::CameraIntrinsics& camera, int nyu_camera)
      : src_(std::move(src)), camera_(camera), k_(nyu_camera) {
    std::error_code ec;
    if (!fs::is_directory(src_, ec)) throw Error(src_ + ": no such folder");
    // Frames 1..N: depth_<k>_0000001.png, ... without gaps.
    const std::string prefix = "depth_" + std::to_string(k_) + "_";
    uint64_t files = 0, last = 0;
    for (const auto& e : fs::directory_iterator(src_, ec)) {
      const std::string name = e.path().filename().string();
      if (name.size() == prefix.size() + 11 && name.rfind(prefix, 0) == 0 && name.substr(name.size() - 4) == ".png") {
        ++files;
        last = std::max<uint64_t>(last, std::strtoull(name.c_str() + prefix.size(), nullptr, 10));
      }
    }
    if (files == 0) throw Error(src_ + ": no " + prefix + "%07d.png files (an NYU layout, camera " + std::to_string(k_) + ")");
    if (last != files)
      throw Error(src_ + ": " + std::to_string(files) + " " + prefix + "*.png files but the last is frame " +
                  std::to_string(last) + ", expected frames 1.." + std::to_string(files) + " without gaps");
    count_ = files;
    mat_path_ = src_ + "/joint_data.mat";
    if (fs::exists(mat_path_, ec)) {
      check_mat_structure(mat_path_);
      mat_.mat = Mat_Open(mat_path_.c_str(), MAT_ACC_RDONLY);
      if (!mat_.mat) throw Error(mat_path_ + ": not a readable MAT file");
      uvd_ = std::make_unique<MatJoints>(mat_.mat, "joint_uvd", mat_path_);
      xyz_ = std::make_unique<MatJoints>(mat_.mat, "joint_xyz", mat_path_);
      if (uvd_->cameras() != xyz_->cameras() || uvd_->frames() != xyz_->frames())
        throw Error(mat_path_ + ": joint_uvd and joint_xyz differ in size");
      if (static_cast<size_t>(k_) > uvd_->cameras())
        throw Error(mat_path_ + ": " + std::to_string(uvd_->cameras()) + " cameras, --nyu-camera " + std::to_string(k_) + " asked");
      if (uvd_->frames() != count_)
        throw Error(mat_path_ + ": " + std::to_string(uvd_->frames()) + " frames, but " + std::to_string(count_) +
                    " " + prefix + "*.png files");
    }
  }

  uint64_t count() const override { return count_; }
  bool has_joints() const override { return uvd_ != nullptr; }
  nlohmann::json description() const override {
    return {{"labels", has_joints() ? nlohmann::json("joint_data.mat") : nlohmann::json(nullptr)},
            {"nyu_camera", k_}, {"frames", count_}};
  }

  bool next(ImportedFrame& f, bool decode) override {
    if (position_ >= count_) return false;
    f = ImportedFrame{};
    f.source.format = "nyu";
    f.source.file = depth_name(k_, position_ + 1);
    if (decode) f.depth_mm = read_depth(src_ + "/" + f.source.file, camera_);
    if (uvd_) {
      if (position_ >= block_first_ + block_uvd_.size() / kNyuJoints || block_uvd_.empty()) {
        block_first_ = position_;
        const size_t n = std::min<size_t>(kBlock, count_ - position_);
        block_uvd_ = uvd_->read(k_ - 1, block_first_, n);
        block_xyz_ = xyz_->read(k_ - 1, block_first_, n);
      }
      const size_t at = (position_ - block_first_) * kNyuJoints;
      f.source.joint_set = "nyu36";
      f.source.uvd.assign(block_uvd_.begin() + at, block_uvd_.begin() + at + kNyuJoints);
      f.source.xyz.assign(block_xyz_.begin() + at, block_xyz_.begin() + at + kNyuJoints);
      std::vector<Vector3d> xyz_m;
      for (const Vector3d& q : f.source.xyz) xyz_m.push_back(camera_from_nyu_xyz(q));
      f.xyz_m = canonical_joints(PublicFormat::kNyu, xyz_m);
    }
    ++position_;
    return true;
  }

 private:
  std::string src_;
  render::CameraIntrinsics camera_;
  int k_;
  uint64_t count_ = 0, position_ = 0;
  std::string mat_path_;
  MatFile mat_;
  std::unique_ptr<MatJoints> uvd_, xyz_;
  size_t block_first_ = 0;
  std::vector<Vector3d> block_uvd_, block_xyz_;
};

}  // namespace

std::unique_ptr<LayoutWriter> make_nyu_writer(const std::string& dir, const render::CameraIntrinsics& camera,
                                              bool with_joints) {
  return std::make_unique<NyuWriter>(dir, camera, with_joints);
}

std::unique_ptr<LayoutReader> make_nyu_reader(const std::string& src, const render::CameraIntrinsics& camera,
                                              int nyu_camera) {
  return std::make_unique<NyuReader>(src, camera, nyu_camera);
}

}  // namespace handforge::generator
