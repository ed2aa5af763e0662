#include "generator/report/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <set>

#include "core/error.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/report/raster_canvas.h"
#include "generator/sampling/random.h"
#include "render/image/image_io.h"
#include "render/image/preview.h"

namespace handforge::generator {

namespace {

constexpr Rgb8 kSheetBackground{24, 24, 24};
constexpr Rgb8 kCaptionInk{235, 235, 235};

struct ChosenFrame {
  DatasetFrame record;
  cv::Mat1f depth;
  cv::Mat1b labels;  // empty without labels
};

// The frames at `positions` (ascending) of the dataset, with their images.
std::vector<ChosenFrame> read_chosen(DatasetReader& reader, const std::vector<uint64_t>& positions, bool noisy) {
  std::vector<ChosenFrame> out;
  DatasetFrame f;
  size_t next = 0;
  for (uint64_t position = 0; next < positions.size() && reader.next(f); ++position) {
    if (position != positions[next]) continue;
    ++next;
    ChosenFrame c;
    if (noisy && !f.files.depth_noisy)
      throw Error(reader.frames_path() + ":" + std::to_string(reader.line()) + ": frame " + f.id +
                  " has no noisy depth (dataset noise '" + std::string(render::noise_kind_name(reader.info().noise.kind)) +
                  "'); drop --noisy");
    const cv::Size size = render::image_size(reader.info().camera);
    c.depth = render::read_depth_png(reader.path(noisy ? *f.files.depth_noisy : f.files.depth), size);
    if (f.files.label) c.labels = render::read_label_png(reader.path(*f.files.label), size);
    c.record = std::move(f);
    out.push_back(std::move(c));
  }
  if (next < positions.size())
    throw Error(reader.frames_path() + ": ends after " + std::to_string(reader.line()) +
                " frames, dataset.json promises more (run 'handforge dataset verify')");
  return out;
}

// The render/image/preview.h panels of one frame (3W x H, or W x H for depth only).
cv::Mat3b frame_panels(const ChosenFrame& c, bool panels) {
  std::array<Eigen::Vector2d, render::kJointCount> uv;
  std::array<bool, render::kJointCount> visible{};
  uv.fill(Eigen::Vector2d(NAN, NAN));
  if (c.record.joints) {
    for (int j = 0; j < render::kJointCount; ++j) uv[j] = c.record.joints->uvd[j].head<2>();
    if (c.record.joints->visible) visible = *c.record.joints->visible;
    else visible.fill(true);
  }
  const cv::Mat1b labels = c.labels.empty() ? cv::Mat1b::zeros(c.depth.size()) : c.labels;
  cv::Mat3b preview = render::make_preview(c.depth, labels, uv, visible);
  if (!panels) return preview(cv::Rect(0, 0, c.depth.cols, c.depth.rows)).clone();
  return preview;
}

std::string caption(const DatasetFrame& f, bool noisy) {
  std::string s = f.id;
  if (f.view) s += "  class " + (f.view->view_class >= 0 ? std::to_string(f.view->view_class) : std::string("-"));
  if (f.shape) s += f.shape->side == render::Side::kLeft ? "  left" : "  right";
  if (!f.files.label && !f.joints) s += "  depth only";
  if (noisy) s += "  noisy";
  return s;
}

// A caption strip: the text through the chart raster canvas (same font as the reports).
cv::Mat3b caption_strip(const std::string& text, int width, int height) {
  Drawing d;
  d.width = width;
  d.height = height;
  d.background = kSheetBackground;
  const double size = std::max(7.0, height * 0.5);
  Text t{{4.0, height / 2.0}, text, size, kCaptionInk, HAlign::kLeft, VAlign::kMiddle, false};
  // Long captions on narrow (depth-only) tiles shrink to fit.
  const double w = text_extent(text, size).width;
  if (w > width - 8) t.size_px = std::max(5.0, size * (width - 8) / w);
  d.items.push_back(t);
  return rasterize(d);
}

}  // namespace

void ContactSheetOptions::validate() const {
  if (frames < 1) throw Error("--frames " + std::to_string(frames) + ": expected at least 1 frame");
  if (frames > 10000) throw Error("--frames " + std::to_string(frames) + ": expected at most 10000 tiles");
  if (columns < 1) throw Error("--columns " + std::to_string(columns) + ": expected at least 1 column");
  if (selection == FrameSelection::kEvery && every < 1) throw Error("--every 0: expected a stride of at least 1");
  if (tile_image_height != 0 && (tile_image_height < 32 || tile_image_height > 2048))
    throw Error("--tile-height " + std::to_string(tile_image_height) + ": expected 0 (camera height) or 32..2048 px");
}

std::vector<uint64_t> select_frames(uint64_t n, const ContactSheetOptions& o) {
  o.validate();
  const uint64_t want = std::min<uint64_t>(static_cast<uint64_t>(o.frames), n);
  std::vector<uint64_t> out;
  switch (o.selection) {
    case FrameSelection::kSpread:
      for (uint64_t j = 0; j < want; ++j) out.push_back(j * (n / want) + j * (n % want) / want);
      break;
    case FrameSelection::kEvery:
      for (uint64_t p = 0; p < n && out.size() < want; p += o.every) out.push_back(p);
      break;
    case FrameSelection::kRandom: {
      // Floyd's algorithm: `want` distinct values of [0, n) in O(want) memory, not O(n).
      Rng rng(o.seed);
      std::set<uint64_t> chosen;
      for (uint64_t j = n - want; j < n; ++j) {
        const uint64_t t = rng.below(j + 1);
        chosen.insert(chosen.count(t) ? j : t);
      }
      out.assign(chosen.begin(), chosen.end());
      break;
    }
  }
  return out;
}

cv::Mat3b make_contact_sheet(const std::string& dir, const ContactSheetOptions& options, ContactSheetSummary* summary) {
  options.validate();
  DatasetReader reader(dir);
  const DatasetInfo& info = reader.info();
  const uint64_t n = info.end() - info.first();
  if (n == 0) throw Error(dir + ": the dataset has no frames to preview");
  const std::vector<ChosenFrame> chosen = read_chosen(reader, select_frames(n, options), options.noisy);

  const bool panels = std::any_of(chosen.begin(), chosen.end(), [](const ChosenFrame& c) { return !c.labels.empty(); });
  const int cam_w = chosen.front().depth.cols, cam_h = chosen.front().depth.rows;
  const int image_h = options.tile_image_height ? options.tile_image_height : std::min(cam_h, 240);
  const int image_w = static_cast<int>(std::lround(static_cast<double>((panels ? 3 : 1) * cam_w) * image_h / cam_h));
  const int caption_h = std::max(14, image_h / 12);
  ContactSheetSummary s;
  s.panels = panels;
  s.columns = std::min<int>(options.columns, static_cast<int>(chosen.size()));
  s.rows = static_cast<int>((chosen.size() + s.columns - 1) / s.columns);
  s.tile_width = image_w;
  s.tile_height = image_h + caption_h;
  s.width = s.columns * s.tile_width + (s.columns + 1) * kSheetGap;
  s.height = s.rows * s.tile_height + (s.rows + 1) * kSheetGap;

  cv::Mat3b sheet(s.height, s.width, cv::Vec3b(kSheetBackground.r, kSheetBackground.g, kSheetBackground.b));
  for (size_t i = 0; i < chosen.size(); ++i) {
    const ChosenFrame& c = chosen[i];
    if (c.depth.cols != cam_w || c.depth.rows != cam_h)
      throw Error(reader.path(c.record.files.depth) + ": " + std::to_string(c.depth.cols) + "x" + std::to_string(c.depth.rows) +
                  ", expected the size of the other frames " + std::to_string(cam_w) + "x" + std::to_string(cam_h));
    cv::Mat3b tile;
    const cv::Mat3b full = frame_panels(c, panels);
    cv::resize(full, tile, cv::Size(image_w, image_h), 0, 0, image_h < cam_h ? cv::INTER_AREA : cv::INTER_LINEAR);
    const int col = static_cast<int>(i) % s.columns, row = static_cast<int>(i) / s.columns;
    const int x = kSheetGap + col * (s.tile_width + kSheetGap), y = kSheetGap + row * (s.tile_height + kSheetGap);
    tile.copyTo(sheet(cv::Rect(x, y, image_w, image_h)));
    caption_strip(caption(c.record, options.noisy), image_w, caption_h).copyTo(sheet(cv::Rect(x, y + image_h, image_w, caption_h)));
    s.frames.push_back(c.record.index);
  }
  if (summary) *summary = s;
  return sheet;
}

ContactSheetSummary write_contact_sheet(const std::string& dir, const std::string& out, const ContactSheetOptions& options) {
  ContactSheetSummary s;
  const cv::Mat3b sheet = make_contact_sheet(dir, options, &s);
  render::write_rgb_png(out, sheet);
  s.out = out;
  return s;
}

}  // namespace handforge::generator
