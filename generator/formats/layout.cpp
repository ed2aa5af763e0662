#include "generator/formats/layout.h"

namespace handforge::generator {

// Defined in icvl_layout.cpp, nyu_layout.cpp, msra_layout.cpp, hands2017_layout.cpp.
std::unique_ptr<LayoutWriter> make_icvl_writer(const std::string&, const render::CameraIntrinsics&, bool);
std::unique_ptr<LayoutWriter> make_nyu_writer(const std::string&, const render::CameraIntrinsics&, bool);
std::unique_ptr<LayoutWriter> make_msra_writer(const std::string&, const render::CameraIntrinsics&, bool);
std::unique_ptr<LayoutReader> make_icvl_reader(const std::string&, const render::CameraIntrinsics&, render::Side);
std::unique_ptr<LayoutReader> make_nyu_reader(const std::string&, const render::CameraIntrinsics&, int);
std::unique_ptr<LayoutReader> make_msra_reader(const std::string&, const render::CameraIntrinsics&);
std::unique_ptr<LayoutWriter> make_hands2017_writer(const std::string&, const render::CameraIntrinsics&, bool);
std::unique_ptr<LayoutReader> make_hands2017_reader(const std::string&, const render::CameraIntrinsics&);

std::unique_ptr<LayoutWriter> make_layout_writer(PublicFormat format, const std::string& dir,
                                                 const render::CameraIntrinsics& camera, bool with_joints) {
  switch (format) {
    case PublicFormat::kIcvl: return make_icvl_writer(dir, camera, with_joints);
    case PublicFormat::kNyu: return make_nyu_writer(dir, camera, with_joints);
    case PublicFormat::kMsra: return make_msra_writer(dir, camera, with_joints);
    case PublicFormat::kHands2017: return make_hands2017_writer(dir, camera, with_joints);
  }
  return nullptr;
}

std::unique_ptr<LayoutReader> make_layout_reader(PublicFormat format, const std::string& src,
                                                 const render::CameraIntrinsics& camera,
                                                 const LayoutReaderOptions& options) {
  switch (format) {
    case PublicFormat::kIcvl: return make_icvl_reader(src, camera, options.side);
    case PublicFormat::kNyu: return make_nyu_reader(src, camera, options.nyu_camera);
    case PublicFormat::kMsra: return make_msra_reader(src, camera);
    case PublicFormat::kHands2017: return make_hands2017_reader(src, camera);
  }
  return nullptr;
}

}  // namespace handforge::generator
