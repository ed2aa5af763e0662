#include "estimator/eval/evaluation_report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "estimator/eval/evaluation_json.h"
#include "estimator/eval/pose_overlay.h"
#include "generator/report/plot.h"
#include "generator/report/text_file.h"

namespace handforge::estimator {
namespace {

using generator::Chart;

std::string mm(double v, int decimals = 1) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string percent(double f) { return std::isfinite(f) ? mm(100.0 * f, 1) + " %" : "-"; }

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

Chart fraction_chart(const PoseErrorAccumulator& e) {
  Chart c;
  c.title = "Fraction of frames within D (eq. 4.5)";
  const auto& t = e.within_max().thresholds_mm();
  c.x.label = "D: error threshold (mm)";
  c.x.min = t.front();
  c.x.max = t.back();
  c.y.label = "fraction of frames";
  c.y.min = 0.0;
  c.y.max = 1.0;
  generator::LineSeries max_line, mean_line;
  max_line.name = "max joint error <= D";
  max_line.x = t;
  max_line.y = e.within_max().fractions();
  mean_line.name = "mean joint error <= D";
  mean_line.x = t;
  mean_line.y = e.within_mean().fractions();
  mean_line.dashed = true;
  c.lines = {max_line, mean_line};
  c.legend = generator::LegendPosition::kBottomRight;
  return c;
}

Chart joint_chart(const PoseErrorAccumulator& e) {
  Chart c;
  c.title = "Mean error per joint";
  c.y.label = "mean error (mm)";
  c.y.min = 0.0;
  c.categories = e.joint_names();
  c.categories.push_back("mean");
  generator::BarSeries bars;
  bars.name = "mean error";
  bars.values = e.joint_mean_mm();
  bars.values.push_back(e.mean_error_mm());
  for (double& v : bars.values)
    if (!std::isfinite(v)) v = 0.0;  // no scored frame: nothing to draw
  c.bars.push_back(bars);
  c.legend = generator::LegendPosition::kNone;
  c.width_px = std::max(640, 36 * static_cast<int>(c.categories.size()) + 120);
  return c;
}

Chart cma_chart(const PoseErrorAccumulator& e) {
  Chart c;
  c.title = "Cumulative moving average of the error (eq. 4.4)";
  c.x.label = "frame";
  c.y.label = "error (mm)";
  c.y.min = 0.0;
  for (const auto& [name, cma] : {std::pair{"max joint error", &e.cma_max()}, std::pair{"mean joint error", &e.cma_mean()}}) {
    generator::LineSeries s;
    s.name = name;
    for (const CurvePoint& p : cma->curve()) {
      s.x.push_back(static_cast<double>(p.frame));
      s.y.push_back(p.value);
    }
    if (s.x.size() == 1) {  // a single frame: draw it as a flat line so it is visible
      s.x.insert(s.x.begin(), 0.0);
      s.y.insert(s.y.begin(), s.y.front());
    }
    c.lines.push_back(s);
  }
  c.lines.back().dashed = true;
  c.legend = generator::LegendPosition::kTopRight;
  return c;
}

}  // namespace

std::string brief_pose_errors(const PoseErrorAccumulator& e) {
  std::ostringstream s;
  s << "mean joint error " << mm(e.mean_error_mm()) << " mm, mean largest joint error " << mm(e.mean_max_error_mm())
    << " mm, largest " << mm(e.worst_max_error_mm()) << " mm (frame " << e.worst_frame() << ")";
  if (e.failures()) s << ", " << e.failures() << " of " << e.frames() << " frames without an estimate";
  s << "\n";
  const auto f = e.within_max().fractions();
  const auto& t = e.within_max().thresholds_mm();
  std::string ds, fs;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] > 0 && static_cast<int>(t[i]) % 20 == 0 && t[i] == std::floor(t[i])) {
      ds += (ds.empty() ? "" : " / ") + mm(t[i], 0);
      fs += (fs.empty() ? "" : " / ") + percent(f[i]);
    }
  if (!ds.empty()) s << "frames with every joint within " << ds << " mm: " << fs << "\n";
  return s.str();
}

ReportFiles write_evaluation_report(const EvaluationReport& r, const std::string& out) {
  if (!r.errors) throw Error("evaluation report: no errors to report");
  const PoseErrorAccumulator& e = *r.errors;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw Error(out + ": cannot create the report folder (" + ec.message() + ")");
  ReportFiles files{out + "/report.md", out + "/report.html", out + "/metrics.json", {}};

  // Plots: PNG for the Markdown, SVG inline in the HTML.
  struct Plot {
    std::string name, caption;
    Chart chart;
  };
  std::vector<Plot> plots;
  if (e.scored() > 0) {
    if (e.within_max().thresholds_mm().size() >= 2)
      plots.push_back({"fraction_within", "Fraction of frames whose largest (solid) or mean (dashed) joint error is within D.", fraction_chart(e)});
    plots.push_back({"joint_errors", "Mean error of each joint over the scored frames.", joint_chart(e)});
    plots.push_back({"cumulative_average", "Cumulative moving average of the per-frame errors against time.", cma_chart(e)});
  }
  std::vector<std::string> svgs;
  for (const Plot& p : plots) {
    generator::render_png(p.chart, out + "/" + p.name + ".png");
    svgs.push_back(generator::to_svg(p.chart));
    generator::write_text_file(out + "/" + p.name + ".svg", svgs.back());
    files.pictures.push_back(out + "/" + p.name + ".png");
    files.pictures.push_back(out + "/" + p.name + ".svg");
  }
  std::vector<std::pair<std::string, std::string>> examples;  // (file, caption)
  if (r.examples)
    for (size_t k = 0; k < r.examples->size(); ++k) {
      const ExampleFrame& x = (*r.examples)[k];
      const std::string name = "example_" + std::to_string(k) + ".png";
      write_pose_overlay(out + "/" + name, x.depth_m, r.camera, x.estimate, x.truth_xyz_m, 3, /*crop=*/true);
      files.pictures.push_back(out + "/" + name);
      examples.push_back({name, x.what + ": frame " + x.id + ", largest joint error " +
                                    (std::isfinite(x.max_error_mm) ? mm(x.max_error_mm) + " mm" : "- (no estimate)")});
    }

  // Summary rows shared by both documents.
  std::vector<std::pair<std::string, std::string>> rows = r.facts;
  rows.push_back({"frames", std::to_string(e.frames()) + " (" + std::to_string(e.scored()) + " with an estimate, " +
                                std::to_string(e.failures()) + " without)"});
  rows.push_back({"mean joint error (eq. 4.2)", mm(e.mean_error_mm()) + " mm"});
  rows.push_back({"mean of the largest joint error (eq. 4.3)", mm(e.mean_max_error_mm()) + " mm"});
  rows.push_back({"largest joint error of any frame", mm(e.worst_max_error_mm()) + " mm (frame " +
                                                           std::to_string(e.worst_frame()) + ")"});
  const auto within = e.within_max().fractions();
  const auto& thresholds = e.within_max().thresholds_mm();
  std::vector<std::pair<std::string, std::string>> within_rows;
  for (size_t i = 0; i < thresholds.size(); ++i)
    if (static_cast<int>(thresholds[i]) % 10 == 0 && thresholds[i] > 0)
      within_rows.push_back({mm(thresholds[i], 0) + " mm", percent(within[i])});
  if (r.segmentation_accuracy) {
    rows.push_back({"segmentation: mean per-class pixel accuracy (eq. 4.1)", percent(r.segmentation_accuracy->mean_class_accuracy())});
    rows.push_back({"segmentation: hand pixels correct", percent(r.segmentation_accuracy->class_accuracy(1))});
    rows.push_back({"segmentation: non-hand pixels correct", percent(r.segmentation_accuracy->class_accuracy(0))});
  }
  if (r.part_accuracy)
    rows.push_back({"parts: mean per-class pixel accuracy (eq. 4.1)", percent(r.part_accuracy->mean_class_accuracy()) +
                                                                          " (per pixel " +
                                                                          percent(r.part_accuracy->overall_accuracy()) + ")"});
  std::vector<std::pair<std::string, std::string>> part_rows;
  if (r.part_accuracy)
    for (int c = 0; c < r.part_accuracy->classes(); ++c)
      if (r.part_accuracy->truth_pixels(c) > 0)
        part_rows.push_back({c < static_cast<int>(r.part_names.size()) ? r.part_names[c] : std::to_string(c),
                             percent(r.part_accuracy->class_accuracy(c))});
  const auto joint_mean = e.joint_mean_mm();

  std::ostringstream md;
  md << "# " << r.title << "\n\n| | |\n|---|---|\n";
  for (const auto& [k, v] : rows) md << "| " << k << " | " << v << " |\n";
  md << "\n## Fraction of frames with every joint within D (eq. 4.5)\n\n| D | frames |\n|---|---|\n";
  for (const auto& [k, v] : within_rows) md << "| " << k << " | " << v << " |\n";
  md << "\n## Per joint\n\n| joint | mean error (mm) | largest error (mm) |\n|---|---|---|\n";
  for (size_t j = 0; j < e.joint_names().size(); ++j)
    md << "| " << e.joint_names()[j] << " | " << mm(joint_mean[j]) << " | " << (e.scored() ? mm(e.joint_max_mm()[j]) : "-") << " |\n";
  if (!part_rows.empty()) {
    md << "\n## Part classification (eq. 4.1)\n\n| part | pixels correct |\n|---|---|\n";
    for (const auto& [k, v] : part_rows) md << "| " << k << " | " << v << " |\n";
  }
  for (const Plot& p : plots) md << "\n![" << p.chart.title << "](" << p.name << ".png)\n\n" << p.caption << "\n";
  if (!examples.empty()) {
    md << "\n## Examples (estimate in colour, ground truth in white)\n";
    for (const auto& [file, caption] : examples) md << "\n![" << caption << "](" << file << ")\n\n" << caption << "\n";
  }
  generator::write_text_file(files.markdown, md.str());

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << html_escape(r.title) << "</title>\n"
    << "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto}table{border-collapse:collapse}"
       "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}figure{margin:1.5em 0}</style></head><body>\n"
    << "<h1>" << html_escape(r.title) << "</h1>\n<table>\n";
  for (const auto& [k, v] : rows) h << "<tr><th>" << html_escape(k) << "</th><td>" << html_escape(v) << "</td></tr>\n";
  h << "</table>\n<h2>Fraction of frames with every joint within D (eq. 4.5)</h2>\n<table><tr><th>D</th><th>frames</th></tr>\n";
  for (const auto& [k, v] : within_rows) h << "<tr><td>" << k << "</td><td>" << v << "</td></tr>\n";
  h << "</table>\n";
  for (size_t i = 0; i < plots.size(); ++i) {
    // The SVG documents start with an XML declaration, which is not allowed inside HTML.
    std::string svg = svgs[i];
    if (svg.rfind("<?xml", 0) == 0) svg = svg.substr(svg.find("?>") + 2);
    h << "<figure>" << svg << "<figcaption>" << html_escape(plots[i].caption) << "</figcaption></figure>\n";
  }
  h << "<h2>Per joint</h2>\n<table><tr><th>joint</th><th>mean error (mm)</th><th>largest error (mm)</th></tr>\n";
  for (size_t j = 0; j < e.joint_names().size(); ++j)
    h << "<tr><td>" << html_escape(e.joint_names()[j]) << "</td><td>" << mm(joint_mean[j]) << "</td><td>"
      << (e.scored() ? mm(e.joint_max_mm()[j]) : "-") << "</td></tr>\n";
  h << "</table>\n";
  if (!part_rows.empty()) {
    h << "<h2>Part classification (eq. 4.1)</h2>\n<table><tr><th>part</th><th>pixels correct</th></tr>\n";
    for (const auto& [k, v] : part_rows) h << "<tr><td>" << html_escape(k) << "</td><td>" << v << "</td></tr>\n";
    h << "</table>\n";
  }
  if (!examples.empty()) {
    h << "<h2>Examples (estimate in colour, ground truth in white)</h2>\n";
    for (const auto& [file, caption] : examples)
      h << "<figure><img src=\"" << file << "\" alt=\"" << html_escape(caption) << "\"><figcaption>" << html_escape(caption)
        << "</figcaption></figure>\n";
  }
  h << "</body></html>\n";
  generator::write_text_file(files.html, h.str());

  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["title"] = r.title;
  for (const auto& [k, v] : r.facts) j["facts"][k] = v;
  const nlohmann::ordered_json metrics = pose_errors_json(e);
  for (auto it = metrics.begin(); it != metrics.end(); ++it) j[it.key()] = it.value();
  if (r.segmentation_accuracy) j["segmentation_accuracy"] = pixel_accuracy_json(*r.segmentation_accuracy, {"non-hand", "hand"});
  if (r.part_accuracy) j["part_accuracy"] = pixel_accuracy_json(*r.part_accuracy, r.part_names);
  generator::write_text_file(files.json, j.dump(2) + "\n");
  return files;
}

}  // namespace handforge::estimator
