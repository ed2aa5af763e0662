#include "estimator/eval/evaluation_comparison.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/checked_file.h"
#include "core/error.h"
#include "core/number_text.h"
#include "generator/report/plot.h"
#include "generator/report/text_file.h"

namespace handforge::estimator {

namespace {

// What write_comparison() reads of an evaluation (docs/evaluation.md, `handforge eval --json`):
// checked up front, so that a file of another shape gets one line naming the field.
void require_metrics(const nlohmann::json& m, const std::string& path) {
  const auto expect = [&](bool ok, const std::string& field, const char* what) {
    if (!ok) fail(path, field, "expected " + std::string(what) + " (the output of handforge eval --json)");
  };
  expect(m.is_object(), "document", "a JSON object");
  for (const char* key : {"mean_error_mm", "max_error_mm", "fraction_within", "joints"})
    if (!m.contains(key) || m[key].is_null())
      throw Error(path + ": no \"" + key + "\", expected the output of handforge eval --json");
  expect(m["mean_error_mm"].is_number(), "mean_error_mm", "a number");
  expect(m["max_error_mm"].is_number(), "max_error_mm", "a number");
  expect(m["fraction_within"].is_object(), "fraction_within", "an object {\"D mm\": fraction}");
  for (const auto& [key, value] : m["fraction_within"].items()) {
    double mm = 0.0;
    const auto r = std::from_chars(key.data(), key.data() + key.size(), mm);
    expect(r.ec == std::errc() && r.ptr == key.data() + key.size(), "fraction_within." + key, "a key of millimetres");
    expect(value.is_number(), "fraction_within." + key, "a number");
  }
  expect(m["joints"].is_array(), "joints", "an array of {name, mean_error_mm}");
  for (size_t k = 0; k < m["joints"].size(); ++k) {
    const nlohmann::json& j = m["joints"][k];
    const std::string field = "joints[" + std::to_string(k) + "]";
    expect(j.is_object() && j.contains("name") && j["name"].is_string(), field + ".name", "a string");
    expect(j.contains("mean_error_mm") && j["mean_error_mm"].is_number(), field + ".mean_error_mm", "a number");
  }
}

}  // namespace

ComparedRun read_compared_run(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
    throw Error("--run '" + spec + "': expected NAME=FILE (a handforge eval --json output or a report's metrics.json)");
  ComparedRun run{spec.substr(0, eq), spec.substr(eq + 1), {}};
  const std::string text = read_checked_file(run.path, "an evaluation", kMaxDocumentFileBytes);
  try {
    run.metrics = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    throw Error(run.path + ": not JSON (" + std::string(e.what()) + ")");
  }
  require_metrics(run.metrics, run.path);
  return run;
}

namespace {

double within(const nlohmann::json& m, int mm) {
  const auto& f = m["fraction_within"];
  const std::string key = std::to_string(mm);
  return f.contains(key) ? f[key].get<double>() : std::nan("");
}

}  // namespace

std::string write_comparison(const std::vector<ComparedRun>& runs, const std::string& title, const std::string& out_dir) {
  if (runs.empty()) throw Error("compare: no runs");
  const auto& joints0 = runs[0].metrics["joints"];
  for (const auto& r : runs) {
    const auto& j = r.metrics["joints"];
    bool same = j.size() == joints0.size();
    for (size_t k = 0; same && k < j.size(); ++k) same = j[k]["name"] == joints0[k]["name"];
    if (!same) throw Error(r.path + ": scores other joints than " + runs[0].path + " (evaluate both with the same --joints)");
  }
  std::filesystem::create_directories(out_dir);
  std::ostringstream md;
  md << "# " << title << "\n\n| run | mean error (mm, eq. 4.2) | mean max error (mm, eq. 4.3) | within 20 mm | within 40 mm | within 60 mm | within 80 mm |\n|---|---|---|---|---|---|---|\n";
  nlohmann::ordered_json summary = nlohmann::ordered_json::array();
  for (const auto& r : runs) {
    const auto& m = r.metrics;
    md << "| " << r.name << " | " << fixed_text(m["mean_error_mm"].get<double>(), 1) << " | "
       << fixed_text(m["max_error_mm"].get<double>(), 1);
    for (int t : {20, 40, 60, 80}) md << " | " << fixed_text(100 * within(m, t), 1) << " %";
    md << " |\n";
    summary.push_back({{"name", r.name}, {"file", r.path}, {"mean_error_mm", m["mean_error_mm"]}, {"max_error_mm", m["max_error_mm"]},
                       {"fraction_within_40mm", within(m, 40)}});
  }
  md << "\n![fraction of frames with every joint within D](fraction_within.png)\n\n![mean error per joint](joint_errors.png)\n";

  generator::Chart curves;
  curves.title = "Fraction of frames with every joint within D (eq. 4.5)";
  curves.x = generator::Axis("D (mm)", 0.0);
  curves.y = generator::Axis("fraction of frames", 0.0, 1.0);
  curves.legend = generator::LegendPosition::kTopLeft;
  for (const auto& r : runs) {
    // Keys are thresholds in mm; a parsed JSON object orders them as text ("10" before "2").
    std::vector<std::pair<double, double>> points;
    for (const auto& [key, value] : r.metrics["fraction_within"].items()) points.emplace_back(std::strtod(key.c_str(), nullptr), value.get<double>());
    std::sort(points.begin(), points.end());
    generator::LineSeries s;
    s.name = r.name;
    for (const auto& [x, y] : points) {
      s.x.push_back(x);
      s.y.push_back(y);
    }
    curves.lines.push_back(std::move(s));
  }
  generator::render_png(curves, out_dir + "/fraction_within.png");
  generator::write_svg(curves, out_dir + "/fraction_within.svg");

  generator::Chart bars;
  bars.title = "Mean error per joint";
  bars.y = generator::Axis("mean error (mm)", 0.0);
  bars.width_px = std::max(640, 40 * static_cast<int>(joints0.size()) * std::max<int>(1, static_cast<int>(runs.size()) / 2));
  for (const auto& j : joints0) bars.categories.push_back(j["name"].get<std::string>());
  for (const auto& r : runs) {
    generator::BarSeries s;
    s.name = r.name;
    for (const auto& j : r.metrics["joints"]) s.values.push_back(j["mean_error_mm"].get<double>());
    bars.bars.push_back(std::move(s));
  }
  generator::render_png(bars, out_dir + "/joint_errors.png");
  generator::write_svg(bars, out_dir + "/joint_errors.svg");

  generator::write_text_file(out_dir + "/compare.json", summary.dump(2) + "\n");
  generator::write_text_file(out_dir + "/compare.md", md.str());
  return md.str();
}

}  // namespace handforge::estimator
