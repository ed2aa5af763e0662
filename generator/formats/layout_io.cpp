#include "generator/formats/layout_io.h"

#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "core/checked_file.h"
#include "core/error.h"
#include "generator/dataset/dataset_verify.h"
#include "render/image/image_io.h"

namespace handforge::generator {

namespace fs = std::filesystem;

std::string read_file_bytes(const std::string& path) {
  return read_checked_file(path, "an image file", kMaxImageFileBytes);
}

cv::Mat_<uint16_t> read_depth_png_mm(const std::string& path, const render::CameraIntrinsics& camera) {
  check_png_structure(read_file_bytes(path), path, camera.width, camera.height, 16, 0);
  return metres_to_millimetres(render::read_depth_png(path, render::image_size(camera)), path);
}

void write_depth_png_mm(const std::string& path, const cv::Mat_<uint16_t>& depth_mm) {
  render::write_depth_png(path, millimetres_to_metres(depth_mm));
}

// mm / 1000 as float and back rounds to the same integer for every uint16 value (float's relative
// error 6e-8 is 0.004 mm at 65535 mm), so depth survives the metre-based image API exactly.
cv::Mat1f millimetres_to_metres(const cv::Mat_<uint16_t>& depth_mm) {
  cv::Mat1f m;
  depth_mm.convertTo(m, CV_32F, 0.001);
  return m;
}

cv::Mat_<uint16_t> metres_to_millimetres(const cv::Mat1f& depth_m, const std::string& what) {
  return render::depth_to_millimetres(depth_m, what);
}

void make_parent_dirs(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw Error(parent.string() + ": cannot create the folder (" + ec.message() + ")");
}

AtomicTextFile::AtomicTextFile(std::string path) : path_(std::move(path)), tmp_(temporary_path(path_)) {
  make_parent_dirs(path_);
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw Error(path_ + ": cannot write file");
}

AtomicTextFile::~AtomicTextFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  fs::remove(tmp_, ec);
}

void AtomicTextFile::commit() {
  out_.flush();
  if (!out_) throw Error(path_ + ": write failed (disk full?)");
  out_.close();
  commit_temporary(tmp_, path_);
  committed_ = true;
}

}  // namespace handforge::generator
