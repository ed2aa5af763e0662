#include "annotator/click/click_file.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_lines.h"
#include "generator/dataset/dataset_frame.h"

namespace handforge::annotator {

using nlohmann::json;

namespace {


std::string frame_of(const json& j, const std::string& where) {
  auto it = j.find("frame");
  if (it == j.end()) fail(where, "frame: missing (expected the frame id, e.g. \"00000042\", or its index)");
  if (it->is_number_unsigned()) return generator::frame_id(it->get<uint64_t>());
  if (it->is_string() && !it->get<std::string>().empty()) return it->get<std::string>();
  fail(where, "frame " + it->dump() + ": expected a frame id string or a non-negative integer index");
}

int joint_of(const json& j, const std::string& field, const std::string& where) {
  if (j.is_number_integer()) {
    const int64_t k = j.get<int64_t>();
    if (k >= 0 && k < render::kJointCount) return static_cast<int>(k);
  } else if (j.is_string()) {
    const int k = render::joint_from_name(j.get<std::string>());
    if (k >= 0) return k;
  }
  const std::string shown = j.is_string() ? "'" + j.get<std::string>() + "'" : j.dump();
  fail(where, field + " " + shown + ": expected a joint name (wrist, thumb_cmc, ..., little_tip) or an index 0..20");
}

double coordinate(const json& click, const char* key, const std::string& field, const std::string& where) {
  auto it = click.find(key);
  if (it == click.end()) fail(where, field + "." + key + ": missing (pixels)");
  if (!it->is_number() || !std::isfinite(it->get<double>()))
    fail(where, field + "." + key + " " + it->dump() + ": expected a finite number (pixels)");
  return it->get<double>();
}

FrameClicks clicks_from_json(const json& j, const std::string& where) {
  if (!j.is_object()) fail(where, "expected a JSON object {\"frame\": ..., \"clicks\": [...]}");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "frame" && it.key() != "clicks") fail(where, "unknown key '" + it.key() + "' (expected frame, clicks)");
  FrameClicks out;
  out.where = where;
  out.frame = frame_of(j, where);
  auto clicks = j.find("clicks");
  if (clicks == j.end()) fail(where, "clicks: missing (expected an array of {joint, u, v, visible})");
  if (!clicks->is_array()) fail(where, "clicks: expected an array of {joint, u, v, visible}, got " + clicks->dump());
  for (size_t i = 0; i < clicks->size(); ++i) {
    const json& c = (*clicks)[i];
    const std::string field = "clicks[" + std::to_string(i) + "]";
    if (!c.is_object()) fail(where, field + ": expected an object {joint, u, v, visible}, got " + c.dump());
    for (auto it = c.begin(); it != c.end(); ++it)
      if (it.key() != "joint" && it.key() != "u" && it.key() != "v" && it.key() != "visible")
        fail(where, field + ": unknown key '" + it.key() + "' (expected joint, u, v, visible)");
    auto jt = c.find("joint");
    if (jt == c.end()) fail(where, field + ".joint: missing");
    const int joint = joint_of(*jt, field + ".joint", where);
    if (out.joints[joint])
      fail(where, field + ".joint " + std::string(render::joint_name(joint)) + ": clicked twice on this frame");
    Click click;
    click.u = coordinate(c, "u", field, where);
    click.v = coordinate(c, "v", field, where);
    auto vis = c.find("visible");
    if (vis == c.end()) fail(where, field + ".visible: missing (true = visible, false = occluded)");
    if (!vis->is_boolean()) fail(where, field + ".visible " + vis->dump() + ": expected true or false");
    click.visible = vis->get<bool>();
    out.joints[joint] = click;
  }
  return out;
}

}  // namespace

int FrameClicks::count() const {
  int n = 0;
  for (const auto& c : joints) n += c.has_value();
  return n;
}

int FrameClicks::visible_count() const {
  int n = 0;
  for (const auto& c : joints) n += c && c->visible;
  return n;
}

FrameClicks parse_clicks_line(const std::string& line, const std::string& where) {
  return clicks_from_json(parse_json_line(line, where), where);
}

std::string clicks_line(const FrameClicks& clicks) {
  json a = json::array();
  for (int j = 0; j < render::kJointCount; ++j)
    if (const auto& c = clicks.joints[j])
      a.push_back({{"joint", std::string(render::joint_name(j))}, {"u", c->u}, {"v", c->v}, {"visible", c->visible}});
  json line = {{"frame", clicks.frame}, {"clicks", a}};
  return line.dump();
}

std::vector<FrameClicks> read_clicks_file(const std::string& path) {
  std::vector<FrameClicks> frames;
  std::set<std::string> seen;
  for (JsonLinesReader in(path, "the clicks file", BlankLines::kSkip); in.next();) {
    FrameClicks f = clicks_from_json(in.value(), in.where());
    if (!seen.insert(f.frame).second) fail(in.where(), "frame " + f.frame + ": appears on an earlier line too");
    frames.push_back(std::move(f));
  }
  return frames;
}

void write_clicks_file(const std::string& path, const std::vector<FrameClicks>& frames) {
  const std::string tmp = temporary_path(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write the clicks file");
    for (const auto& f : frames) out << clicks_line(f) << "\n";
    if (!out) throw Error(path + ": write error");
  }
  commit_temporary(tmp, path);
}

}  // namespace handforge::annotator
