#include "estimator/live/openni2_source.h"

#include "core/error.h"

#ifdef HANDFORGE_HAS_OPENNI2
#include <OpenNI.h>

#include <cmath>
#include <chrono>
#include <mutex>
#include <thread>
#endif

namespace handforge::estimator {

#ifndef HANDFORGE_HAS_OPENNI2

bool openni2_available() { return false; }

std::unique_ptr<FrameSource> open_openni2_source(const std::string&, const std::string& label,
                                                 const std::optional<render::CameraIntrinsics>&) {
  throw Error(label + ": this handforge was built without OpenNI2 (install libopenni2-dev and rebuild with "
              "-DHANDFORGE_OPENNI2=ON)");
}

#else

namespace {

// OpenNI's message, on one line (it carries tabs and newlines).
std::string openni_error() {
  std::string out;
  for (const char* c = openni::OpenNI::getExtendedError(); c && *c; ++c) {
    const bool space = *c == ' ' || *c == '\t' || *c == '\n' || *c == '\r';
    if (space && (out.empty() || out.back() == ' ')) continue;
    out += space ? ' ' : *c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out.empty() ? "no detail from OpenNI" : out;
}

// OpenNI::initialize is process-wide and reference-counted by OpenNI itself; one call suffices.
void initialize_openni() {
  static std::once_flag once;
  static openni::Status status = openni::STATUS_OK;
  std::call_once(once, [] { status = openni::OpenNI::initialize(); });
  if (status != openni::STATUS_OK) throw Error("openni2: initialisation failed (" + openni_error() + ")");
}

class OpenNi2Source : public FrameSource {
 public:
  OpenNi2Source(const std::string& uri, const std::string& label, const std::optional<render::CameraIntrinsics>& camera)
      : label_(label) {
    initialize_openni();
    const std::string& what = label_;
    if (device_.open(uri.empty() ? openni::ANY_DEVICE : uri.c_str()) != openni::STATUS_OK)
      throw Error(what + ": cannot open (" + openni_error() + ")");
    if (depth_.create(device_, openni::SENSOR_DEPTH) != openni::STATUS_OK)
      throw Error(what + ": no depth stream (" + openni_error() + ")");
    openni::VideoMode mode = depth_.getVideoMode();
    // Only ask for 1 mm units when the stream has others: some drivers (the test device among them)
    // implement no mode change at all.
    if (!device_.isFile() && mode.getPixelFormat() != openni::PIXEL_FORMAT_DEPTH_1_MM) {
      mode.setPixelFormat(openni::PIXEL_FORMAT_DEPTH_1_MM);
      if (depth_.setVideoMode(mode) != openni::STATUS_OK)
        throw Error(what + ": depth in 1 mm units not supported (" + openni_error() + ")");
    } else if (mode.getPixelFormat() != openni::PIXEL_FORMAT_DEPTH_1_MM) {
      throw Error(what + ": recording stores depth in pixel format " + std::to_string(mode.getPixelFormat()) +
                  ", expected PIXEL_FORMAT_DEPTH_1_MM");
    }
    if (openni::PlaybackControl* playback = device_.getPlaybackControl()) {
      playback->setRepeatEnabled(false);
      playback->setSpeed(1.0f);  // recorded pace, like a live camera
      frames_in_file_ = playback->getNumberOfFrames(depth_);
    }
    camera_.width = mode.getResolutionX();
    camera_.height = mode.getResolutionY();
    const double hfov = depth_.getHorizontalFieldOfView(), vfov = depth_.getVerticalFieldOfView();
    const bool fov_known = hfov > 0.0 && hfov < M_PI && vfov > 0.0 && vfov < M_PI;
    if (!fov_known && !camera)
      throw Error(what + ": the stream reports no usable field of view (" + std::to_string(hfov) + ", " +
                  std::to_string(vfov) + " rad); give its intrinsics with --camera");
    if (fov_known) {
      camera_.fx = camera_.width / 2.0 / std::tan(hfov / 2.0);
      camera_.fy = camera_.height / 2.0 / std::tan(vfov / 2.0);
    }
    camera_.cx = camera_.width / 2.0;
    camera_.cy = camera_.height / 2.0;
    if (camera) {
      if (camera->width != camera_.width || camera->height != camera_.height)
        throw Error(what + ": stream is " + std::to_string(camera_.width) + "x" + std::to_string(camera_.height) +
                    ", --camera is " + std::to_string(camera->width) + "x" + std::to_string(camera->height));
      camera_ = *camera;
    }
    camera_.validate();
    if (depth_.start() != openni::STATUS_OK) throw Error(what + ": cannot start the depth stream (" + openni_error() + ")");
  }

  ~OpenNi2Source() override {
    depth_.stop();
    // Some drivers' stop() returns before their frame thread has ended (OpenNI2's own test device
    // frees the stream under a thread still sleeping out its 33 ms frame period): let a frame
    // period pass before the stream is destroyed. Files stop synchronously.
    if (!device_.isFile()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    depth_.destroy();
    device_.close();
  }

  bool next(SourceFrame& frame, const std::atomic<bool>& stop) override {
    if (frames_in_file_ > 0 && read_ >= static_cast<uint64_t>(frames_in_file_)) return false;
    openni::VideoStream* streams[] = {&depth_};
    int idle_ms = 0;
    for (;;) {
      if (stop.load()) return false;
      int ready = -1;
      const openni::Status s = openni::OpenNI::waitForAnyStream(streams, 1, &ready, 100);
      if (s == openni::STATUS_OK) break;
      if (s != openni::STATUS_TIME_OUT) throw Error(describe() + ": wait failed (" + openni_error() + ")");
      idle_ms += 100;
      if (frames_in_file_ > 0 && idle_ms >= 2000) return false;  // a recording that delivers nothing more
    }
    openni::VideoFrameRef ref;
    if (depth_.readFrame(&ref) != openni::STATUS_OK) throw Error(describe() + ": read failed (" + openni_error() + ")");
    if (ref.getWidth() != camera_.width || ref.getHeight() != camera_.height)
      throw Error(describe() + ": frame of " + std::to_string(ref.getWidth()) + "x" + std::to_string(ref.getHeight()) +
                  ", expected " + std::to_string(camera_.width) + "x" + std::to_string(camera_.height));
    const size_t stride = static_cast<size_t>(ref.getStrideInBytes());
    if (stride < camera_.width * sizeof(openni::DepthPixel) ||
        static_cast<size_t>(ref.getDataSize()) < stride * (camera_.height - 1) + camera_.width * sizeof(openni::DepthPixel))
      throw Error(describe() + ": frame " + std::to_string(ref.getFrameIndex()) + " holds " +
                  std::to_string(ref.getDataSize()) + " bytes with a stride of " + std::to_string(stride) +
                  ", too few for " + std::to_string(camera_.width) + "x" + std::to_string(camera_.height) + " depth");
    frame.depth_m.create(camera_.height, camera_.width);
    const auto* base = static_cast<const uint8_t*>(ref.getData());
    for (int v = 0; v < camera_.height; ++v) {
      const auto* row = reinterpret_cast<const openni::DepthPixel*>(base + static_cast<size_t>(v) * stride);
      float* out = frame.depth_m[v];
      for (int u = 0; u < camera_.width; ++u) out[u] = static_cast<float>(row[u] * 0.001);  // mm -> m
    }
    frame.captured = LiveClock::now();
    frame.index = read_++;
    frame.name = "frame " + std::to_string(ref.getFrameIndex());
    return true;
  }

  render::CameraIntrinsics camera() const override { return camera_; }
  std::string describe() const override {
    return label_ + " (" + std::to_string(camera_.width) +
           "x" + std::to_string(camera_.height) +
           (frames_in_file_ > 0 ? ", " + std::to_string(frames_in_file_) + " frames" : std::string()) + ")";
  }

 private:
  std::string label_;
  openni::Device device_;
  openni::VideoStream depth_;
  render::CameraIntrinsics camera_;
  int frames_in_file_ = 0;
  uint64_t read_ = 0;
};

}  // namespace

bool openni2_available() { return true; }

std::unique_ptr<FrameSource> open_openni2_source(const std::string& uri, const std::string& label,
                                                 const std::optional<render::CameraIntrinsics>& camera) {
  return std::make_unique<OpenNi2Source>(uri, label, camera);
}

#endif

}  // namespace handforge::estimator
