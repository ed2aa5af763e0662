#include "render/image/image_io.h"
#include "core/atomic_file.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <system_error>
#include <vector>

#include "core/checked_file.h"
#include "core/error.h"
#include "core/stage_profile.h"
#include "render/image/png_encoder.h"

namespace handforge::render {

namespace OIIO = OIIO_NAMESPACE;

namespace {

// OpenImageIO messages may span lines; errors here are one line (docs/design.md §3).
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? "unknown error" : s;
}

// Writes an image with `format_name` to path.tmp and renames it over `path`, so that a crash or an
// error leaves either the old file or the new one (docs/design.md §3).
void write_atomic(const std::string& path, const char* format_name, const OIIO::ImageSpec& spec,
                  OIIO::TypeDesc data_type, const void* data, OIIO::stride_t ystride) {
  const std::string tmp = path + ".tmp";
  auto out = OIIO::ImageOutput::create(format_name);
  if (!out) throw Error(path + ": cannot create a " + format_name + " writer (" + one_line(OIIO::geterror()) + ")");
  auto fail = [&](const std::string& what) {
    const std::string message = one_line(out->geterror());
    out.reset();
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw Error(path + ": " + what + " (" + message + ")");
  };
  if (!out->open(tmp, spec)) fail("cannot write");
  if (!out->write_image(data_type, data, OIIO::AutoStride, ystride)) fail("write failed");
  if (!out->close()) fail("write failed");
  out.reset();
  commit_temporary(tmp, path);
}

OIIO::ImageSpec png_spec(int width, int height, int channels, OIIO::TypeDesc type) {
  OIIO::ImageSpec spec(width, height, channels, type);
  spec.attribute("png:compressionLevel", 1);
  spec.attribute("png:filter", 8);  // PNG_FILTER_NONE (OpenImageIO PNG plugin documentation)
  return spec;
}

std::string size_text(int64_t width, int64_t height) { return std::to_string(width) + "x" + std::to_string(height); }

// Only the header is read here; pixels are decoded by the caller once the size is known to be sane.
std::unique_ptr<OIIO::ImageInput> open_input(const std::string& path, const char* expected_format, cv::Size expected) {
  checked_file_size(path, "an image file", kMaxImageFileBytes);
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error(path + ": cannot read, corrupt or not an image (" + one_line(OIIO::geterror()) + ")");
  if (std::string(in->format_name()) != expected_format)
    throw Error(path + ": " + in->format_name() + " file, expected " + expected_format);
  const OIIO::ImageSpec& spec = in->spec();
  const int64_t w = spec.width, h = spec.height;
  if (!expected.empty() && (w != expected.width || h != expected.height))
    throw Error(path + ": " + size_text(w, h) + " image, expected the camera size " +
                size_text(expected.width, expected.height));
  if (w < 1 || h < 1 || w * h > kMaxImagePixels || spec.nchannels < 1 || spec.nchannels > 4)
    throw Error(path + ": header says " + size_text(w, h) + " pixels of " + std::to_string(spec.nchannels) +
                " channels, expected at most " + std::to_string(kMaxImagePixels) + " pixels of 1..4 channels");
  return in;
}

std::string bits(const OIIO::ImageSpec& spec) {
  return std::to_string(8 * spec.format.size()) + "-bit" +
         (spec.format.is_floating_point() ? " float" : "");
}

void require_png(const OIIO::ImageSpec& spec, const std::string& path, OIIO::TypeDesc type,
                 const char* expected) {
  if (spec.format != type)
    throw Error(path + ": " + bits(spec) + " image, expected " + expected);
  if (spec.nchannels != 1)
    throw Error(path + ": " + std::to_string(spec.nchannels) + " channels, expected 1 (" + expected + ")");
}

void read_pixels(OIIO::ImageInput& in, const std::string& path, int chbegin, int chend,
                 OIIO::TypeDesc type, void* data) {
  // All of a scanline image's channels in its one format: straight into `data`. read_image()
  // reads through two buffers of 64 MB a call (OpenImageIO 2.4; strace: two mmaps an image),
  // which only the pages touched make cheap, and which ASan's shadow poisoning makes ~40 ms.
  const OIIO::ImageSpec& spec = in.spec();
  const bool native = type == spec.format && spec.channelformats.empty() && chbegin == 0 && chend == spec.nchannels &&
                      spec.tile_width == 0;
  const bool ok = native ? in.read_native_scanlines(0, 0, spec.y, spec.y + spec.height, spec.z, data)
                         : in.read_image(0, 0, chbegin, chend, type, data);
  if (!ok)
    throw Error(path + ": truncated or corrupt image data (" + one_line(in.geterror()) + ")");
}

void require_size(const cv::Mat& m, const CameraIntrinsics& camera, const char* what,
                  const std::string& path) {
  if (m.cols != camera.width || m.rows != camera.height)
    throw Error(path + ": " + what + " is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                ", expected the camera size " + std::to_string(camera.width) + "x" +
                std::to_string(camera.height));
}

void require_image(const cv::Mat& m, const std::string& path, const char* what) {
  if (m.empty()) throw Error(path + ": empty " + std::string(what) + " image, expected W x H pixels");
}

}  // namespace

cv::Mat_<uint16_t> depth_to_millimetres(const cv::Mat1f& depth_m, const std::string& what) {
  cv::Mat_<uint16_t> mm(depth_m.rows, depth_m.cols);
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* d = depth_m.ptr<float>(v);
    uint16_t* o = mm.ptr<uint16_t>(v);
    // Two branch-free passes, so both vectorise (every generated frame writes two depth images);
    // rows without depth (most rows of a hand alone) skip the second.
    bool bad = false, any = false;
    for (int u = 0; u < depth_m.cols; ++u) {
      bad |= !(d[u] >= 0.0f && d[u] < INFINITY);
      any |= d[u] != 0.0f;
    }
    if (!any) {
      std::fill(o, o + depth_m.cols, uint16_t{0});
      continue;
    }
    if (bad)
      for (int u = 0; u < depth_m.cols; ++u)
        if (!(d[u] >= 0.0f && d[u] < INFINITY))
          throw Error(what + ": depth " + std::to_string(d[u]) + " at pixel (" + std::to_string(u) + ", " +
                      std::to_string(v) + "), expected finite >= 0 m (0 = missing)");
    for (int u = 0; u < depth_m.cols; ++u) {
      // round(z * 1000) clamped to 1..65535, 0 kept for missing: for x = z * 1000 >= 1, x + 0.5 is
      // exact, so truncating it is std::round; below 1 both give 0 or 1 and the clamp makes it 1.
      const double x = std::min(static_cast<double>(d[u]) * 1000.0 + 0.5, 65535.0);
      const uint16_t r = static_cast<uint16_t>(std::max(static_cast<int>(x), 1));
      o[u] = d[u] == 0.0f ? uint16_t{0} : r;
    }
  }
  return mm;
}

void write_depth_png(const std::string& path, const cv::Mat1f& depth_m) {
  require_image(depth_m, path, "depth");
  std::string png;
  {
    const StageScope stage(Stage::kEncoding);
    png = encode_grey_png(depth_to_millimetres(depth_m, path), path);
  }
  write_file_atomic(path, png);
}

cv::Mat1f read_depth_png(const std::string& path, cv::Size expected) {
  auto in = open_input(path, "png", expected);
  const OIIO::ImageSpec& spec = in->spec();
  require_png(spec, path, OIIO::TypeDesc::UINT16, "16-bit millimetres");
  cv::Mat_<uint16_t> mm(spec.height, spec.width);
  read_pixels(*in, path, 0, 1, OIIO::TypeDesc::UINT16, mm.ptr());
  cv::Mat1f depth;
  mm.convertTo(depth, CV_32F, 0.001);
  return depth;
}

void write_label_png(const std::string& path, const cv::Mat1b& labels) {
  require_image(labels, path, "label");
  std::string png;
  {
    const StageScope stage(Stage::kEncoding);
    png = encode_grey_png(labels, path);
  }
  write_file_atomic(path, png);
}

cv::Mat1b read_label_png(const std::string& path, cv::Size expected) {
  auto in = open_input(path, "png", expected);
  const OIIO::ImageSpec& spec = in->spec();
  require_png(spec, path, OIIO::TypeDesc::UINT8, "8-bit labels");
  cv::Mat1b labels(spec.height, spec.width);
  read_pixels(*in, path, 0, 1, OIIO::TypeDesc::UINT8, labels.ptr());
  return labels;
}

void write_amodal_png(const std::string& path, const cv::Mat_<uint16_t>& amodal) {
  require_image(amodal, path, "amodal mask");
  write_atomic(path, "png", png_spec(amodal.cols, amodal.rows, 1, OIIO::TypeDesc::UINT16),
               OIIO::TypeDesc::UINT16, amodal.ptr(), static_cast<OIIO::stride_t>(amodal.step[0]));
}

cv::Mat_<uint16_t> read_amodal_png(const std::string& path, cv::Size expected) {
  auto in = open_input(path, "png", expected);
  const OIIO::ImageSpec& spec = in->spec();
  require_png(spec, path, OIIO::TypeDesc::UINT16, "a 16-bit amodal part mask");
  cv::Mat_<uint16_t> amodal(spec.height, spec.width);
  read_pixels(*in, path, 0, 1, OIIO::TypeDesc::UINT16, amodal.ptr());
  return amodal;
}

void write_rgb_png(const std::string& path, const cv::Mat3b& rgb) {
  require_image(rgb, path, "RGB");
  write_atomic(path, "png", png_spec(rgb.cols, rgb.rows, 3, OIIO::TypeDesc::UINT8),
               OIIO::TypeDesc::UINT8, rgb.ptr(), static_cast<OIIO::stride_t>(rgb.step[0]));
}

void write_exr(const std::string& path, const ExrFrame& frame) {
  require_image(frame.depth, path, "depth");
  frame.camera.validate();
  require_size(frame.depth, frame.camera, "depth", path);
  require_size(frame.labels, frame.camera, "labels", path);
  require_size(frame.mask, frame.camera, "mask", path);
  const int w = frame.camera.width, h = frame.camera.height;
  depth_to_millimetres(frame.depth, path);  // the same finite, non-negative check as the PNG
  std::vector<float> pixels(3 * static_cast<size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      float* p = &pixels[3 * (static_cast<size_t>(v) * w + u)];
      p[0] = frame.depth(v, u);
      p[1] = frame.labels(v, u);
      p[2] = frame.mask(v, u);
    }
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"Z", "label", "mask"};
  // Half floats hold the integers 0..2048 exactly; OpenImageIO converts float -> half without
  // scaling (integer channel types would be treated as normalised [0, 1] values).
  spec.channelformats = {OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::HALF, OIIO::TypeDesc::HALF};
  spec.z_channel = 0;
  spec.attribute("compression", "zip");
  for (const auto& [name, value] : {std::pair{"handforge:fx", frame.camera.fx},
                                    std::pair{"handforge:fy", frame.camera.fy},
                                    std::pair{"handforge:cx", frame.camera.cx},
                                    std::pair{"handforge:cy", frame.camera.cy}})
    spec.attribute(name, OIIO::TypeDesc::DOUBLE, &value);
  spec.attribute("handforge:width", frame.camera.width);
  spec.attribute("handforge:height", frame.camera.height);
  spec.attribute("handforge:frame", frame.frame_json);
  write_atomic(path, "openexr", spec, OIIO::TypeDesc::FLOAT, pixels.data(),
               static_cast<OIIO::stride_t>(3 * sizeof(float) * w));
}

namespace {

double number_attribute(const OIIO::ImageSpec& spec, const char* name, const std::string& path) {
  const OIIO::ParamValue* p = spec.find_attribute(name);
  if (!p) throw Error(path + ": no " + name + " attribute, expected handforge EXR intrinsics");
  if (p->type() == OIIO::TypeDesc::DOUBLE) return p->get<double>();
  if (p->type() == OIIO::TypeDesc::FLOAT) return p->get<float>();
  if (p->type() == OIIO::TypeDesc::INT) return p->get<int>();
  throw Error(path + ": attribute " + name + " has type " + p->type().c_str() + ", expected a number");
}

int channel_index(const OIIO::ImageSpec& spec, const char* name, const std::string& path) {
  for (int c = 0; c < spec.nchannels; ++c)
    if (spec.channel_name(c) == name) {
      const OIIO::TypeDesc t = spec.channelformat(c);
      if (!t.is_floating_point())
        throw Error(path + ": channel " + name + " is " + t.c_str() + ", expected half or float");
      return c;
    }
  throw Error(path + ": no channel '" + name + "', expected channels Z, label, mask");
}

}  // namespace

ExrFrame read_exr(const std::string& path, cv::Size expected) {
  auto in = open_input(path, "openexr", expected);
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.nchannels != 3)
    throw Error(path + ": " + std::to_string(spec.nchannels) + " channels, expected 3 (Z, label, mask)");
  const int cz = channel_index(spec, "Z", path);
  const int cl = channel_index(spec, "label", path);
  const int cm = channel_index(spec, "mask", path);
  ExrFrame frame;
  frame.camera.fx = number_attribute(spec, "handforge:fx", path);
  frame.camera.fy = number_attribute(spec, "handforge:fy", path);
  frame.camera.cx = number_attribute(spec, "handforge:cx", path);
  frame.camera.cy = number_attribute(spec, "handforge:cy", path);
  frame.camera.width = static_cast<int>(number_attribute(spec, "handforge:width", path));
  frame.camera.height = static_cast<int>(number_attribute(spec, "handforge:height", path));
  if (frame.camera.width != spec.width || frame.camera.height != spec.height)
    throw Error(path + ": intrinsics for " + std::to_string(frame.camera.width) + "x" +
                std::to_string(frame.camera.height) + " but a " + std::to_string(spec.width) + "x" +
                std::to_string(spec.height) + " image, expected equal sizes");
  try {
    frame.camera.validate();
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  frame.frame_json = spec.get_string_attribute("handforge:frame");
  std::vector<float> pixels(3 * static_cast<size_t>(spec.width) * spec.height);
  read_pixels(*in, path, 0, 3, OIIO::TypeDesc::FLOAT, pixels.data());
  frame.depth.create(spec.height, spec.width);
  frame.labels.create(spec.height, spec.width);
  frame.mask.create(spec.height, spec.width);
  for (int v = 0; v < spec.height; ++v)
    for (int u = 0; u < spec.width; ++u) {
      const float* p = &pixels[3 * (static_cast<size_t>(v) * spec.width + u)];
      const float z = p[cz];
      if (!std::isfinite(z) || z < 0.0f)
        throw Error(path + ": depth " + std::to_string(z) + " at pixel (" + std::to_string(u) + ", " +
                    std::to_string(v) + "), expected finite >= 0 m");
      frame.depth(v, u) = z;
      frame.labels(v, u) = cv::saturate_cast<uint8_t>(p[cl]);
      frame.mask(v, u) = cv::saturate_cast<uint8_t>(p[cm]);
    }
  return frame;
}

}  // namespace handforge::render
