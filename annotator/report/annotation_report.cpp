#include "annotator/report/annotation_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "annotator/track/annotation_record.h"
#include "core/error.h"
#include "generator/dataset/dataset_index.h"
#include "generator/dataset/dataset_reader.h"
#include "generator/report/plot.h"
#include "generator/report/text_file.h"
#include "render/hand/kinematics.h"
#include "render/hand/pose_io.h"
#include "render/image/image_io.h"
#include "render/image/preview.h"
#include "render/raycast/hand_renderer.h"

namespace handforge::annotator {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct FrameRow {
  const AnnotationRecord* record = nullptr;
  const generator::DatasetFrame* frame = nullptr;
  std::optional<double> error_mm, occluded_error_mm;
  std::vector<double> joint_error_mm;  // per joint in render's joint order; empty without truth
  int occluded = 0;
};

std::string fmt(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string fmt(const std::optional<double>& v, int digits = 2, const std::string& unit = "") {
  return v ? fmt(*v, digits) + unit : "n/a";
}

json opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

// A record beside its dataset frame, with its errors against the frame's joints where it has them.
FrameRow frame_row(const AnnotationRecord& record, const generator::DatasetFrame& frame) {
  FrameRow row;
  row.record = &record;
  row.frame = &frame;
  if (!frame.joints) return row;
  double sum = 0.0, occ = 0.0;
  for (int j = 0; j < render::kJointCount; ++j) {
    const double e = (record.xyz_m[j] - frame.joints->xyz_m[j]).norm() * 1000.0;
    row.joint_error_mm.push_back(e);
    sum += e;
    if (frame.joints->visible && !(*frame.joints->visible)[j]) occ += e, ++row.occluded;
  }
  row.error_mm = sum / render::kJointCount;
  if (row.occluded) row.occluded_error_mm = occ / row.occluded;
  return row;
}

ReportSummary summarize(const std::vector<FrameRow>& rows, const std::string& out_dir, const ReportOptions& o) {
  ReportSummary s;
  s.out = out_dir;
  s.frames = rows.size();
  double energy = 0.0, err = 0.0, occ = 0.0;
  uint64_t occ_joints = 0, within = 0, bad_flagged = 0;
  for (const auto& r : rows) {
    energy += r.record->energy.total;
    s.flagged += r.record->flagged();
    if (!r.error_mm) continue;
    ++s.with_truth;
    err += *r.error_mm;
    if (r.occluded_error_mm) occ += *r.occluded_error_mm * r.occluded, occ_joints += r.occluded;
    if (*r.error_mm <= o.bad_error_mm) ++within;
    else ++s.bad, bad_flagged += r.record->flagged();
  }
  s.mean_energy = energy / rows.size();
  if (s.with_truth) {
    s.mean_error_mm = err / s.with_truth;
    s.fraction_within_bad = static_cast<double>(within) / s.with_truth;
    if (occ_joints) s.mean_occluded_error_mm = occ / occ_joints;
    if (s.bad) s.flag_recall = static_cast<double>(bad_flagged) / s.bad;
    if (s.flagged) s.flag_precision = static_cast<double>(bad_flagged) / s.flagged;
  }
  return s;
}

// energy.png, click_residual.png and, with ground truth, error.png.
void write_charts(const std::vector<FrameRow>& rows, const ReportSummary& s, const ReportOptions& o) {
  std::vector<double> x, e_all, e_flag, click, error;
  for (const auto& r : rows) {
    x.push_back(static_cast<double>(r.record->index));
    e_all.push_back(r.record->energy.total);
    e_flag.push_back(r.record->flagged() ? r.record->energy.total : NAN);
    click.push_back(r.record->residual3d_mm ? *r.record->residual3d_mm : NAN);
    error.push_back(r.error_mm ? *r.error_mm : NAN);
  }
  {
    generator::Chart c;
    c.title = "Fit energy per frame";
    c.x = {"frame index"};
    c.y = {"energy E", 0.0};
    c.lines.push_back({"energy", x, e_all});
    generator::LineSeries flagged("flagged", x, e_flag);
    flagged.markers = true;
    flagged.width_px = 1.0;
    c.lines.push_back(flagged);
    generator::render_png(c, s.out + "/energy.png");
  }
  {
    generator::Chart c;
    c.title = "Distance of the fit to the visible clicks";
    c.x = {"frame index"};
    c.y = {"mean 3D click residual (mm)", 0.0};
    generator::LineSeries l("visible clicks", x, click);
    l.markers = true;
    c.lines.push_back(l);
    generator::render_png(c, s.out + "/click_residual.png");
  }
  if (s.with_truth) {
    generator::Chart c;
    c.title = "Mean joint error against the dataset's joints";
    c.x = {"frame index"};
    c.y = {"mean error over 21 joints (mm)", 0.0};
    c.lines.push_back({"error", x, error});
    c.lines.push_back({std::to_string(static_cast<int>(o.bad_error_mm)) + " mm", {x.front(), x.back()},
                       {o.bad_error_mm, o.bad_error_mm}});
    c.lines.back().dashed = true;
    generator::render_png(c, s.out + "/error.png");
  }
}

// overlays/<id>.png of the highest-energy frames; returns their names relative to the report folder.
std::vector<std::string> write_overlays(const std::vector<FrameRow>& rows, const generator::DatasetReader& reader,
                                        const std::string& annotations, const std::string& out_dir,
                                        const ReportOptions& o) {
  std::vector<size_t> order(rows.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return rows[a].record->energy.total > rows[b].record->energy.total; });
  order.resize(std::min<size_t>(order.size(), static_cast<size_t>(o.overlays)));
  std::vector<std::string> overlay_files;
  if (!order.empty()) fs::create_directories(out_dir + "/overlays");
  const std::string annotations_dir = fs::path(annotations).parent_path().string();
  for (size_t i : order) {
    const FrameRow& r = rows[i];
    const auto& f = *r.frame;
    const cv::Mat1f depth =
        render::read_depth_png(reader.path(o.noisy && f.files.depth_noisy ? *f.files.depth_noisy : f.files.depth));
    cv::Mat1b labels(depth.size(), uint8_t{0});
    if (r.record->labels) {
      const std::string p = (fs::path(annotations_dir) / *r.record->labels).string();
      if (fs::exists(p)) labels = render::read_label_png(p);
    }
    std::array<Eigen::Vector2d, render::kJointCount> uv;
    for (int j = 0; j < render::kJointCount; ++j) uv[j] = r.record->uvd[j].head<2>();
    const auto radius = render::make_rest_skeleton(r.record->shape).radius;
    const auto visible = render::joint_visibility(depth, reader.info().camera, r.record->xyz_m, radius, 0.010);
    const std::string name = "overlays/" + f.id + ".png";
    render::write_preview_png(out_dir + "/" + name, depth, labels, uv, visible);
    overlay_files.push_back(name);
  }
  return overlay_files;
}

void write_metrics(const std::vector<FrameRow>& rows, const ReportSummary& s, const ReportOptions& o) {
  json per_frame = json::array();
  for (const auto& r : rows)
    per_frame.push_back({{"frame", r.record->frame},
                         {"source", r.record->source},
                         {"energy", r.record->energy.total},
                         {"depth_energy", r.record->energy.depth},
                         {"residual3d_mm", opt(r.record->residual3d_mm)},
                         {"residual2d_px", opt(r.record->residual2d_px)},
                         {"flags", r.record->flags},
                         {"error_mm", opt(r.error_mm)},
                         {"occluded_error_mm", opt(r.occluded_error_mm)},
                         {"joint_errors_mm", r.joint_error_mm.empty() ? json(nullptr) : json(r.joint_error_mm)}});
  json metrics = {{"frames", s.frames},
                  {"flagged", s.flagged},
                  {"with_truth", s.with_truth},
                  {"mean_energy", s.mean_energy},
                  {"mean_error_mm", opt(s.mean_error_mm)},
                  {"mean_occluded_error_mm", opt(s.mean_occluded_error_mm)},
                  {"bad_error_mm", o.bad_error_mm},
                  {"bad_frames", s.bad},
                  {"fraction_within_bad_error", opt(s.fraction_within_bad)},
                  {"flag_recall", opt(s.flag_recall)},
                  {"flag_precision", opt(s.flag_precision)},
                  {"per_frame", per_frame}};
  render::write_json_file(metrics, s.out + "/metrics.json");
}

// report.md: the counts and errors, the charts, the flagged frames, the overlays.
void write_markdown(const std::vector<FrameRow>& rows, const ReportSummary& s, const ReportOptions& o,
                    const std::string& data_dir, const std::string& annotations,
                    const std::vector<std::string>& overlay_files) {
  std::ostringstream md;
  md << "# Annotation report\n\nDataset `" << data_dir << "`, annotations `" << annotations << "`.\n\n";
  md << "| quantity | value |\n|---|---|\n";
  md << "| annotated frames | " << s.frames << " |\n";
  uint64_t tracked = 0, clicked = 0, joints = 0;
  for (const auto& r : rows) tracked += r.record->source == "tracked", clicked += r.record->source == "clicks",
                                      joints += r.record->source == "joints";
  md << "| fitted from their clicks / tracked / from joints | " << clicked << " / " << tracked << " / " << joints << " |\n";
  md << "| flagged for review | " << s.flagged << " |\n";
  md << "| mean energy | " << fmt(s.mean_energy) << " |\n";
  if (s.with_truth) {
    md << "| frames with ground truth | " << s.with_truth << " |\n";
    md << "| mean error, 21 joints | " << fmt(s.mean_error_mm, 2, " mm") << " |\n";
    md << "| mean error, occluded joints | " << fmt(s.mean_occluded_error_mm, 2, " mm") << " |\n";
    md << "| frames within " << fmt(o.bad_error_mm, 0) << " mm | " << fmt(s.fraction_within_bad, 3) << " |\n";
    md << "| frames above " << fmt(o.bad_error_mm, 0) << " mm | " << s.bad << " |\n";
    md << "| flag recall (flagged among those) | " << fmt(s.flag_recall, 3) << " |\n";
    md << "| flag precision (bad among flagged) | " << fmt(s.flag_precision, 3) << " |\n";
  }
  md << "\n![energy](energy.png)\n\n![click residual](click_residual.png)\n";
  if (s.with_truth) md << "\n![error](error.png)\n";
  md << "\n## Flagged frames\n\n";
  if (!s.flagged) md << "None.\n";
  for (const auto& r : rows)
    if (r.record->flagged()) {
      md << "- " << r.record->frame << ": ";
      for (size_t k = 0; k < r.record->flags.size(); ++k) md << (k ? ", " : "") << r.record->flags[k];
      md << " (E " << fmt(r.record->energy.total) << (r.error_mm ? ", error " + fmt(*r.error_mm, 1) + " mm" : "") << ")\n";
    }
  md << "\n## Highest-energy fits\n\n";
  for (const auto& f : overlay_files) md << "![" << f << "](" << f << ")\n";
  generator::write_text_file(s.out + "/report.md", md.str());
}

}  // namespace

void ReportOptions::validate() const {
  if (overlays < 0 || overlays > 1000) throw Error("--overlays " + std::to_string(overlays) + ": expected 0..1000");
  if (!(bad_error_mm > 0.0)) throw Error("--bad-error-mm " + std::to_string(bad_error_mm) + ": expected > 0 mm");
}

std::string ReportSummary::brief_report() const {
  std::ostringstream s;
  s << frames << " annotated frames, " << flagged << " flagged, mean energy " << fmt(mean_energy);
  if (with_truth)
    s << "; against the dataset's joints (" << with_truth << " frames): mean error " << fmt(mean_error_mm, 2, " mm")
      << ", occluded joints " << fmt(mean_occluded_error_mm, 2, " mm") << ", " << bad << " frames > 15 mm, flag recall "
      << fmt(flag_recall, 3);
  s << "\n  " << out << "/report.md";
  return s.str();
}

ReportSummary write_annotation_report(const std::string& data_dir, const std::string& annotations,
                                      const std::string& out_dir, const ReportOptions& o) {
  o.validate();
  generator::DatasetReader reader(data_dir);
  const generator::DatasetIndex index(reader);
  const std::vector<AnnotationRecord> records = read_annotations(annotations);
  if (records.empty()) throw Error(annotations + ": no annotation records");
  std::vector<FrameRow> rows;
  for (const auto& r : records) rows.push_back(frame_row(r, index.frame(r.frame, annotations)));
  const ReportSummary s = summarize(rows, out_dir, o);
  fs::create_directories(out_dir);
  write_charts(rows, s, o);
  const std::vector<std::string> overlay_files = write_overlays(rows, reader, annotations, out_dir, o);
  write_metrics(rows, s, o);
  write_markdown(rows, s, o, data_dir, annotations, overlay_files);
  return s;
}

}  // namespace handforge::annotator
