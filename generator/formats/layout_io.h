#pragma once
// File helpers shared by the public layouts: depth PNGs in millimetres, whole files, and text files
// written atomically (docs/design.md §3: name.tmp, then rename).
#include <fstream>
#include <opencv2/core.hpp>
#include <string>

#include "render/camera/camera.h"

namespace handforge::generator {

std::string read_file_bytes(const std::string& path);  // throws Error naming the file

// A 16-bit greyscale PNG of the camera's size, in mm. The file's structure is checked first, so a
// truncated or corrupt file, another size or bit depth is one Error naming the file.
cv::Mat_<uint16_t> read_depth_png_mm(const std::string& path, const render::CameraIntrinsics& camera);
void write_depth_png_mm(const std::string& path, const cv::Mat_<uint16_t>& depth_mm);

cv::Mat1f millimetres_to_metres(const cv::Mat_<uint16_t>& depth_mm);  // 0 stays 0
cv::Mat_<uint16_t> metres_to_millimetres(const cv::Mat1f& depth_m, const std::string& what);

// Creates the parent folders of `path`.
void make_parent_dirs(const std::string& path);

// A text file written to path.tmp and renamed onto path by commit(); removed if never committed.
class AtomicTextFile {
 public:
  explicit AtomicTextFile(std::string path);
  ~AtomicTextFile();
  std::ofstream& out() { return out_; }
  void commit();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace handforge::generator
