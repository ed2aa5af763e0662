// The generator's PNG writers side by side on the same default-config frames (docs/PERFORMANCE.md
// "Generation"): OpenImageIO's PNG plugin at zlib level 1 without a row filter (the generator's
// writer before render/image/png_encoder.h, kept here as the baseline) against the libdeflate
// encoder, each encoding one image and writing it as a file (temporary name, then rename), and the
// encoder alone in memory with each row filter. Counter `bytes`: the file size.
//   build/<dir>/bench/bench_png [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "generator/batch/frame_renderer.h"
#include "generator/batch/generator_config.h"
#include "render/hand/default_model.h"
#include "render/image/image_io.h"
#include "render/image/png_encoder.h"

namespace {

using namespace handforge;
using namespace handforge::render;

// A frame's three PNG images as the generator writes them.
struct FramePngs {
  cv::Mat_<uint16_t> depth, noisy;
  cv::Mat1b labels;
};

constexpr int kFrames = 32;

// The first frames of assets/configs/default.json (the config of the generation goal).
const std::vector<FramePngs>& frames() {
  static const std::vector<FramePngs> out = [] {
    const generator::GeneratorConfig config =
        generator::read_generator_config(HANDFORGE_SOURCE_DIR "/assets/configs/default.json");
    const CameraIntrinsics camera = config.intrinsics_used();
    const HandModel right = load_model_or_default("", Side::kRight);
    const HandModel left = mirrored(right);
    const generator::FrameSampler sampler(config.sampling, camera);
    generator::FrameRenderer renderer(right, left, camera, config.noise_model());
    std::vector<FramePngs> frames;
    for (uint64_t i = 0; i < kFrames; ++i) {
      generator::FrameImages images;
      generator::DatasetFrame record;
      renderer.render(sampler.frame(config.seed, i), i, images, record);
      frames.push_back({depth_to_millimetres(images.depth, "depth"),
                        depth_to_millimetres(images.noisy_depth, "noisy depth"), images.labels.clone()});
    }
    return frames;
  }();
  return out;
}

const cv::Mat& image_of(const FramePngs& f, int64_t image) {
  return image == 0 ? static_cast<const cv::Mat&>(f.depth)
         : image == 1 ? static_cast<const cv::Mat&>(f.noisy)
                      : static_cast<const cv::Mat&>(f.labels);
}

std::string output_path() {
  return (std::filesystem::temp_directory_path() / "handforge_bench_png.png").string();
}

// The generator's writer before the libdeflate encoder: OpenImageIO, zlib level 1, no filter.
void write_openimageio(const std::string& path, const cv::Mat& image) {
  const OIIO::TypeDesc type = image.depth() == CV_16U ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8;
  OIIO::ImageSpec spec(image.cols, image.rows, 1, type);
  spec.attribute("png:compressionLevel", 1);
  spec.attribute("png:filter", 8);  // PNG_FILTER_NONE
  const std::string tmp = temporary_path(path);
  auto out = OIIO::ImageOutput::create("png");
  if (!out || !out->open(tmp, spec) ||
      !out->write_image(type, image.ptr(), OIIO::AutoStride, static_cast<OIIO::stride_t>(image.step[0])) ||
      !out->close())
    throw Error(path + ": OpenImageIO PNG write failed");
  out.reset();
  commit_temporary(tmp, path);
}

// Args: writer (0 OpenImageIO, else the libdeflate encoder at that level), image (0 clean depth,
// 1 noisy depth, 2 labels).
void BM_WritePng(benchmark::State& state) {
  frames();  // rendered once, before the first timed iteration
  const std::string path = output_path();
  size_t i = 0;
  for (auto _ : state) {
    const cv::Mat& image = image_of(frames()[i++ % kFrames], state.range(1));
    if (state.range(0) == 0)
      write_openimageio(path, image);
    else
      write_file_atomic(path, encode_grey_png(image, path, {PngFilter::kNone, static_cast<int>(state.range(0))}));
  }
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}
BENCHMARK(BM_WritePng)
    ->ArgNames({"writer", "image"})
    ->ArgsProduct({{0, 1, 2}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond);

// Args: row filter (0 none, 2 up, 4 Paeth), libdeflate level, image as above. Counter bytes: the
// mean PNG size.
void BM_EncodePng(benchmark::State& state) {
  frames();
  const PngEncoding encoding{static_cast<PngFilter>(state.range(0)), static_cast<int>(state.range(1))};
  size_t i = 0, bytes = 0;
  for (auto _ : state) {
    const std::string png = encode_grey_png(image_of(frames()[i++ % kFrames], state.range(2)), "bench", encoding);
    bytes += png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes) / static_cast<double>(i);
}
BENCHMARK(BM_EncodePng)
    ->ArgNames({"filter", "level", "image"})
    ->ArgsProduct({{0, 2, 4}, {1, 2}, {0, 1, 2}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
