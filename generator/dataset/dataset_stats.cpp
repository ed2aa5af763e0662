#include "generator/dataset/dataset_stats.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.h"
#include "core/number_text.h"
#include "core/progress.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/sampling/sampling_config.h"
#include "render/hand/joint_limits.h"
#include "render/image/image_io.h"

namespace handforge::generator {

using nlohmann::json;

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

// The generator's viewpoint grid, when the dataset was generated (imported ones have no grid).
std::optional<ViewOptions> view_grid_of(const DatasetInfo& info) {
  if (info.imported() || !info.generator.is_object() || !info.generator.contains("sampling")) return std::nullopt;
  return sampling_config_from_json(info.generator["sampling"], "dataset.json: generator.sampling").view;
}

void init(DatasetStats& s) {
  s.roll_deg.histogram = Histogram(-180.0, 180.0, 36);
  s.pitch_deg.histogram = Histogram(-90.0, 90.0, 18);
  s.yaw_deg.histogram = Histogram(-180.0, 180.0, 36);
  s.inplane_deg.histogram = Histogram(-180.0, 180.0, 36);
  for (int a = 0; a < render::kAngleCount; ++a) {
    const render::AngleLimit& l = render::angle_limit(a);
    s.angles[a].limit_min_deg = l.min_deg;
    s.angles[a].limit_max_deg = l.max_deg;
    s.angles[a].histogram = Histogram(l.min_deg, l.max_deg, kAngleHistogramBins);
  }
  s.palm_depth_m.histogram = Histogram(0.0, 2.0, 100);
  s.clean_depth_histogram = Histogram(0.0, 2.0, 100);
  s.hand_depth_histogram = Histogram(0.0, 2.0, 100);
}

void add(Distribution& d, double v) {
  d.stats.add(v);
  d.histogram.add(v);
}

// Everything frames.jsonl says about a frame.
void add_record(DatasetStats& s, const DatasetFrame& f) {
  ++s.frames;
  if (f.shape) (f.shape->side == render::Side::kLeft ? s.left : s.right) += 1;
  else ++s.without_shape;
  if (f.forearm) ++s.with_forearm;
  if (f.background_depth_m) ++s.with_background;
  if (f.files.label) ++s.with_labels;
  if (f.sequence >= 0) ++s.in_sequences;
  if (f.view) {
    ++s.with_view;
    if (f.view->view_class >= 0 && f.view->view_class < kViewClassCount) ++s.view_classes[f.view->view_class];
    else ++s.outside_grid;
    add(s.roll_deg, f.view->roll_deg);
    add(s.pitch_deg, f.view->pitch_deg);
    add(s.yaw_deg, f.view->yaw_deg);
    add(s.inplane_deg, f.view->inplane_deg);
  }
  if (f.pose) {
    ++s.with_pose;
    for (int a = 0; a < render::kAngleCount; ++a) {
      const double deg = f.pose->angles[a] * kRadToDeg;
      s.angles[a].deg.add(deg);
      s.angles[a].histogram.add(deg);
    }
  }
  if (f.shape) {
    s.hand_length_mm.add(f.shape->hand_length * 1000.0);
    s.hand_width_mm.add(f.shape->hand_width * 1000.0);
    s.palm_width_delta_mm.add(f.shape->palm_width_delta * 1000.0);
    s.palm_height_delta_mm.add(f.shape->palm_height_delta * 1000.0);
    for (int k = 0; k < render::kFingerCount; ++k) s.finger_length_delta_mm[k].add(f.shape->finger_length_delta[k] * 1000.0);
  }
  if (f.palm) add(s.palm_depth_m, f.palm->depth_m);
  if (f.joints) {
    ++s.with_joints;
    if (f.joints->visible) {
      ++s.with_visibility;
      for (int j = 0; j < render::kJointCount; ++j) s.joint_visible[j] += (*f.joints->visible)[j] ? 1 : 0;
    }
  }
}

bool is_hand_label(uint8_t label) { return label >= 1 && label <= render::kPartCount - 1; }  // 1..16

// The images of a sampled frame.
void add_images(DatasetStats& s, const DatasetReader& reader, const DatasetFrame& f) {
  ++s.image_frames;
  // Every image has the camera's size, checked in its header before it is decoded.
  const cv::Size size = render::image_size(reader.info().camera);
  const cv::Mat1f clean = render::read_depth_png(reader.path(f.files.depth), size);
  cv::Mat1f noisy;
  if (f.files.depth_noisy) {
    noisy = render::read_depth_png(reader.path(*f.files.depth_noisy), size);
    ++s.noisy_frames;
  }
  cv::Mat1b labels;
  if (f.files.label) {
    labels = render::read_label_png(reader.path(*f.files.label), size);
    ++s.label_frames;
  }
  uint64_t hand = 0;
  for (int v = 0; v < clean.rows; ++v)
    for (int u = 0; u < clean.cols; ++u) {
      const float z = clean(v, u);
      if (z > 0.0f) {
        s.clean_depth_m.add(z);
        s.clean_depth_histogram.add(z);
      }
      if (!noisy.empty()) {
        const float zn = noisy(v, u);
        if (zn > 0.0f) s.noisy_depth_m.add(zn);
        if (z > 0.0f) {
          ++s.clean_valid_pixels;
          if (zn <= 0.0f) ++s.noisy_missing_of_valid;
        }
      }
      if (!labels.empty() && is_hand_label(labels(v, u))) {
        ++hand;
        if (z > 0.0f) s.hand_depth_histogram.add(z);
        if (!noisy.empty()) {
          ++s.hand_pixels;
          if (noisy(v, u) <= 0.0f) ++s.noisy_missing_on_hand;
        }
      }
    }
  if (!labels.empty()) s.hand_pixels_per_frame.add(static_cast<double>(hand));
}

json angle_json(const AngleCoverage& a) {
  return {{"limit_deg", {a.limit_min_deg, a.limit_max_deg}}, {"deg", to_json(a.deg)},
          {"range_coverage", a.range_coverage()}, {"histogram", to_json(a.histogram)}};
}

json distribution_json(const Distribution& d) { return {{"stats", to_json(d.stats)}, {"histogram", to_json(d.histogram)}}; }

std::string pad(std::string s, size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

std::string range_text(const RunningStats& r, int decimals, const std::string& unit) {
  if (r.count == 0) return "-";
  return fixed_text(r.min, decimals) + " .. " + fixed_text(r.max, decimals) + " " + unit + " (mean " + fixed_text(r.mean, decimals) +
         ", std " + fixed_text(r.stddev(), decimals) + ")";
}

}  // namespace

void DatasetStatsOptions::validate() const {}

double AngleCoverage::range_coverage() const {
  if (deg.count == 0) return 0.0;
  const double span = limit_max_deg - limit_min_deg;
  const double lo = std::max(deg.min, limit_min_deg), hi = std::min(deg.max, limit_max_deg);
  return span > 0.0 && hi > lo ? (hi - lo) / span : 0.0;
}

double DatasetStats::noisy_missing_fraction() const {
  return clean_valid_pixels ? static_cast<double>(noisy_missing_of_valid) / static_cast<double>(clean_valid_pixels) : 0.0;
}

double DatasetStats::noisy_missing_hand_fraction() const {
  return hand_pixels ? static_cast<double>(noisy_missing_on_hand) / static_cast<double>(hand_pixels) : 0.0;
}

DatasetStats compute_dataset_stats(const std::string& dir, const DatasetStatsOptions& options) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  DatasetReader reader(dir);
  const DatasetInfo& info = reader.info();
  DatasetStats s;
  init(s);
  s.dir = dir;
  s.source = info.source;
  s.camera = info.camera_name;
  s.width = info.camera.width;
  s.height = info.camera.height;
  s.noise = std::string(render::noise_kind_name(info.noise.kind));
  s.view_grid = view_grid_of(info);

  // Frames of this folder, and which of them have their images read: positions floor(j n / m).
  const uint64_t n = info.end() - info.first();
  const uint64_t m = options.image_frames == 0 ? n : std::min(options.image_frames, n);
  s.image_stride_hint = m == 0 ? 1 : std::max<uint64_t>(1, n / m);
  uint64_t next_sample = 0, samples = 0;

  Progress progress("stats", n, 0, options.progress);
  DatasetFrame frame;
  for (uint64_t position = 0; reader.next(frame); ++position) {
    add_record(s, frame);
    if (samples < m && position == next_sample) {
      add_images(s, reader, frame);
      ++samples;
      // floor(samples n / m) without overflowing: samples (n div m) + samples (n mod m) / m.
      next_sample = samples * (n / m) + samples * (n % m) / m;
    }
    progress.add();
  }
  progress.finish();
  if (s.frames != n)
    throw Error(reader.frames_path() + ": " + std::to_string(s.frames) + " frames, dataset.json says " +
                std::to_string(n) + " (run 'handforge dataset verify')");
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

json dataset_stats_to_json(const DatasetStats& s) {
  json angles = json::object();
  for (int a = 0; a < render::kAngleCount; ++a) angles[std::string(render::angle_name(a))] = angle_json(s.angles[a]);
  json fingers = json::object();
  for (int k = 0; k < render::kFingerCount; ++k) fingers[std::string(render::finger_name(k))] = to_json(s.finger_length_delta_mm[k]);
  json visibility = json::object();
  for (int j = 0; j < render::kJointCount; ++j)
    visibility[std::string(render::joint_name(j))] =
        s.with_visibility ? json(static_cast<double>(s.joint_visible[j]) / static_cast<double>(s.with_visibility)) : json(nullptr);
  json grid = nullptr;
  if (s.view_grid)
    grid = {{"roll_deg", {s.view_grid->roll_deg.min, s.view_grid->roll_deg.max}},
            {"pitch_deg", {s.view_grid->pitch_deg.min, s.view_grid->pitch_deg.max}},
            {"yaw_deg", {s.view_grid->yaw_deg.min, s.view_grid->yaw_deg.max}},
            {"steps", {kRollSteps, kPitchSteps, kYawSteps}}};
  uint64_t covered = 0;
  for (uint64_t c : s.view_classes) covered += c > 0;
  return {
      {"dir", s.dir},
      {"source", s.source},
      {"camera", {{"name", s.camera}, {"width", s.width}, {"height", s.height}}},
      {"noise", s.noise},
      {"frames", s.frames},
      {"counts",
       {{"right", s.right}, {"left", s.left}, {"without_shape", s.without_shape}, {"with_forearm", s.with_forearm},
        {"with_background", s.with_background}, {"with_joints", s.with_joints}, {"with_visibility", s.with_visibility},
        {"with_labels", s.with_labels}, {"with_pose", s.with_pose}, {"with_view", s.with_view},
        {"in_sequences", s.in_sequences}}},
      {"view",
       {{"grid", grid}, {"classes", s.view_classes}, {"classes_covered", covered}, {"outside_grid", s.outside_grid},
        {"roll_deg", distribution_json(s.roll_deg)}, {"pitch_deg", distribution_json(s.pitch_deg)},
        {"yaw_deg", distribution_json(s.yaw_deg)}, {"inplane_deg", distribution_json(s.inplane_deg)}}},
      {"angles", angles},
      {"shape_mm",
       {{"hand_length", to_json(s.hand_length_mm)}, {"hand_width", to_json(s.hand_width_mm)},
        {"palm_width_delta", to_json(s.palm_width_delta_mm)}, {"palm_height_delta", to_json(s.palm_height_delta_mm)},
        {"finger_length_delta", fingers}}},
      {"palm_depth_m", distribution_json(s.palm_depth_m)},
      {"joint_visibility", visibility},
      {"images",
       {{"frames_read", s.image_frames}, {"about_every", s.image_stride_hint},
        {"clean_depth_m", to_json(s.clean_depth_m)}, {"clean_depth_histogram", to_json(s.clean_depth_histogram)},
        {"hand_depth_histogram", to_json(s.hand_depth_histogram)},
        {"noisy_frames", s.noisy_frames}, {"noisy_depth_m", to_json(s.noisy_depth_m)},
        {"noisy_missing_fraction", s.noisy_missing_fraction()},
        {"noisy_missing_hand_fraction", s.noisy_missing_hand_fraction()},
        {"clean_valid_pixels", s.clean_valid_pixels}, {"noisy_missing_of_valid", s.noisy_missing_of_valid},
        {"hand_pixels", s.hand_pixels}, {"noisy_missing_on_hand", s.noisy_missing_on_hand},
        {"label_frames", s.label_frames}, {"hand_pixels_per_frame", to_json(s.hand_pixels_per_frame)}}},
  };
}

std::string format_dataset_stats(const DatasetStats& s) {
  std::ostringstream o;
  uint64_t covered = 0, fewest = UINT64_MAX, most = 0;
  for (uint64_t c : s.view_classes) {
    covered += c > 0;
    fewest = std::min(fewest, c);
    most = std::max(most, c);
  }
  o << s.dir << ": " << s.frames << " frames, " << s.source << ", camera " << s.camera << " " << s.width << "x"
    << s.height << ", noise " << s.noise << "\n";
  auto row = [&](const std::string& name, const std::string& value) { o << "  " << pad(name, 22) << value << "\n"; };
  row("hands", std::to_string(s.right) + " right, " + std::to_string(s.left) + " left" +
                   (s.without_shape ? ", " + std::to_string(s.without_shape) + " without shape" : ""));
  row("forearm / background", percent_text(s.with_forearm, s.frames) + " / " + percent_text(s.with_background, s.frames));
  row("ground truth", "joints " + percent_text(s.with_joints, s.frames) + ", labels " + percent_text(s.with_labels, s.frames) +
                          ", pose " + percent_text(s.with_pose, s.frames) + ", view " + percent_text(s.with_view, s.frames));
  if (s.in_sequences) row("sequences", std::to_string(s.in_sequences) + " frames in sequences");
  if (s.with_view) {
    row("view classes", std::to_string(covered) + " / " + std::to_string(kViewClassCount) + " covered, " +
                            std::to_string(fewest) + " .. " + std::to_string(most) + " frames per class, " +
                            std::to_string(s.outside_grid) + " outside the grid");
    row("roll", range_text(s.roll_deg.stats, 1, "deg"));
    row("pitch", range_text(s.pitch_deg.stats, 1, "deg"));
    row("yaw", range_text(s.yaw_deg.stats, 1, "deg"));
    row("in-plane", range_text(s.inplane_deg.stats, 1, "deg"));
  }
  if (s.hand_length_mm.count) {
    row("hand length", range_text(s.hand_length_mm, 1, "mm"));
    row("hand width", range_text(s.hand_width_mm, 1, "mm"));
  }
  if (s.palm_depth_m.stats.count) row("palm depth", range_text(s.palm_depth_m.stats, 3, "m"));
  if (s.with_visibility) {
    uint64_t visible = 0;
    for (uint64_t v : s.joint_visible) visible += v;
    int worst = 0;
    for (int j = 1; j < render::kJointCount; ++j)
      if (s.joint_visible[j] < s.joint_visible[worst]) worst = j;
    row("joints visible", percent_text(visible, s.with_visibility * render::kJointCount) + " overall, least " +
                              std::string(render::joint_name(worst)) + " " + percent_text(s.joint_visible[worst], s.with_visibility));
  }
  o << "  images of " << s.image_frames << " frames" << (s.image_stride_hint > 1 ? " (about every " + std::to_string(s.image_stride_hint) + ")" : " (all)")
    << ":\n";
  row("  clean depth", range_text(s.clean_depth_m, 3, "m"));
  if (s.noisy_frames) {
    row("  noisy depth", range_text(s.noisy_depth_m, 3, "m"));
    row("  noisy missing", fixed_text(100.0 * s.noisy_missing_fraction(), 2) + "% of clean-valid pixels" +
                               (s.hand_pixels ? ", " + fixed_text(100.0 * s.noisy_missing_hand_fraction(), 2) + "% of hand pixels" : ""));
  }
  if (s.hand_pixels_per_frame.count) row("  hand pixels", range_text(s.hand_pixels_per_frame, 0, "px per frame"));
  if (s.with_pose) {
    o << "  joint angles (deg)      limits           observed min .. max     mean    std  coverage  outside\n";
    for (int a = 0; a < render::kAngleCount; ++a) {
      const AngleCoverage& c = s.angles[a];
      if (a == render::kThumbMcpAbd && c.deg.count && c.deg.min == 0.0 && c.deg.max == 0.0) continue;  // DoF off
      char line[200];
      std::snprintf(line, sizeof line, "    %-20s %6.0f .. %-6.0f  %8.1f .. %-8.1f  %7.1f %6.1f  %6.1f%%  %7llu\n",
                    std::string(render::angle_name(a)).c_str(), c.limit_min_deg, c.limit_max_deg, c.deg.min, c.deg.max,
                    c.deg.mean, c.deg.stddev(), 100.0 * c.range_coverage(),
                    static_cast<unsigned long long>(c.histogram.below + c.histogram.above));
      o << line;
    }
  }
  return o.str();
}

}  // namespace handforge::generator
