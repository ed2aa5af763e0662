#include "annotator/track/annotation_record.h"

#include <cmath>

#include "core/error.h"
#include "core/json_lines.h"
#include "render/hand/pose_io.h"

namespace handforge::annotator {

using nlohmann::json;

namespace {


json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json points(const std::array<Eigen::Vector3d, render::kJointCount>& p) {
  json a = json::array();
  for (const auto& x : p) a.push_back({number_or_null(x.x()), number_or_null(x.y()), number_or_null(x.z())});
  return a;
}

const json& at(const json& j, const char* key, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end()) fail(where, std::string(key) + ": missing");
  return *it;
}

double num(const json& j, const std::string& field, const std::string& where) {
  if (j.is_null()) return NAN;
  if (!j.is_number()) fail(where, field + " " + j.dump() + ": expected a number");
  return j.get<double>();
}

void read_points(const json& j, const char* key, const std::string& where,
                 std::array<Eigen::Vector3d, render::kJointCount>& out) {
  const json& a = at(j, key, where);
  if (!a.is_array() || a.size() != render::kJointCount) fail(where, std::string(key) + ": expected 21 [x, y, z] triples");
  for (int i = 0; i < render::kJointCount; ++i) {
    if (!a[i].is_array() || a[i].size() != 3) fail(where, std::string(key) + ": expected 21 [x, y, z] triples");
    for (int k = 0; k < 3; ++k) out[i][k] = num(a[i][k], key, where);
  }
}

std::vector<std::string> strings(const json& j, const char* key, const std::string& where) {
  const json& a = at(j, key, where);
  if (!a.is_array()) fail(where, std::string(key) + ": expected an array of strings");
  std::vector<std::string> out;
  for (const auto& s : a) {
    if (!s.is_string()) fail(where, std::string(key) + ": expected an array of strings");
    out.push_back(s.get<std::string>());
  }
  return out;
}

}  // namespace

bool AnnotationRecord::flagged() const {
  for (const auto& f : flags)
    if (f == kFlagHighEnergy || f == kFlagHighClickResidual || f == kFlagSmallHand || f == kFlagTracksDisagree)
      return true;
  return false;
}

json record_to_json(const AnnotationRecord& r) {
  const EnergyTerms& e = r.energy;
  json j;
  j["frame"] = r.frame;
  j["index"] = r.index;
  j["source"] = r.source;
  j["track"] = r.track.empty() ? json(nullptr) : json(r.track);
  j["tracks_disagree_mm"] = r.tracks_disagree_mm ? json(*r.tracks_disagree_mm) : json(nullptr);
  j["xyz_m"] = points(r.xyz_m);
  j["uvd"] = points(r.uvd);
  j["pose"] = render::pose_to_json(r.pose);
  j["shape"] = render::shape_to_json(r.shape);
  j["energy"] = {{"total", e.total},     {"depth", e.depth},         {"click3d", e.click3d}, {"click2d", e.click2d},
                 {"limits", e.limits},   {"collision", e.collision}, {"temporal", e.temporal}};
  j["clicks"] = {{"visible", r.visible_clicks},
                 {"occluded", r.occluded_clicks},
                 {"residual3d_mm", r.residual3d_mm ? json(*r.residual3d_mm) : json(nullptr)},
                 {"residual2d_px", r.residual2d_px ? json(*r.residual2d_px) : json(nullptr)}};
  j["nn"] = r.nn ? json{{"index", r.nn->index}, {"rms_mm", r.nn->rms_mm}, {"candidates", r.nn->candidates}}
                 : json(nullptr);
  j["flags"] = r.flags;
  j["warnings"] = r.warnings;
  j["labels"] = r.labels ? json(*r.labels) : json(nullptr);
  return j;
}

AnnotationRecord record_from_json(const json& j, const std::string& where) {
  if (!j.is_object()) fail(where, "expected a JSON object (an annotation record)");
  AnnotationRecord r;
  const json& frame = at(j, "frame", where);
  if (!frame.is_string()) fail(where, "frame: expected a frame id string");
  r.frame = frame.get<std::string>();
  const json& index = at(j, "index", where);
  if (!index.is_number_unsigned()) fail(where, "index: expected a non-negative integer");
  r.index = index.get<uint64_t>();
  const json& source = at(j, "source", where);
  if (!source.is_string() || (source != "clicks" && source != "tracked" && source != "joints"))
    fail(where, "source " + source.dump() + ": expected clicks, tracked or joints");
  r.source = source.get<std::string>();
  // Optional (files written before two-way tracking have neither).
  if (j.contains("track") && !j["track"].is_null()) {
    if (j["track"] != "forward" && j["track"] != "backward" && j["track"] != "blend")
      fail(where, "track " + j["track"].dump() + ": expected forward, backward, blend or null");
    r.track = j["track"].get<std::string>();
  }
  if (j.contains("tracks_disagree_mm") && !j["tracks_disagree_mm"].is_null())
    r.tracks_disagree_mm = num(j["tracks_disagree_mm"], "tracks_disagree_mm", where);
  read_points(j, "xyz_m", where, r.xyz_m);
  read_points(j, "uvd", where, r.uvd);
  r.pose = render::pose_from_json(at(j, "pose", where), where + ": pose");
  r.shape = render::shape_from_json(at(j, "shape", where), where + ": shape");
  const json& e = at(j, "energy", where);
  if (!e.is_object()) fail(where, "energy: expected an object");
  r.energy.total = num(at(e, "total", where), "energy.total", where);
  r.energy.depth = num(at(e, "depth", where), "energy.depth", where);
  r.energy.click3d = num(at(e, "click3d", where), "energy.click3d", where);
  r.energy.click2d = num(at(e, "click2d", where), "energy.click2d", where);
  r.energy.limits = num(at(e, "limits", where), "energy.limits", where);
  r.energy.collision = num(at(e, "collision", where), "energy.collision", where);
  r.energy.temporal = num(at(e, "temporal", where), "energy.temporal", where);
  const json& c = at(j, "clicks", where);
  if (!c.is_object()) fail(where, "clicks: expected an object");
  r.visible_clicks = static_cast<int>(num(at(c, "visible", where), "clicks.visible", where));
  r.occluded_clicks = static_cast<int>(num(at(c, "occluded", where), "clicks.occluded", where));
  if (const json& v = at(c, "residual3d_mm", where); !v.is_null()) r.residual3d_mm = num(v, "clicks.residual3d_mm", where);
  if (const json& v = at(c, "residual2d_px", where); !v.is_null()) r.residual2d_px = num(v, "clicks.residual2d_px", where);
  if (const json& nn = at(j, "nn", where); !nn.is_null()) {
    if (!nn.is_object()) fail(where, "nn: expected an object or null");
    r.nn = NnSummary{static_cast<int>(num(at(nn, "index", where), "nn.index", where)),
                     num(at(nn, "rms_mm", where), "nn.rms_mm", where),
                     static_cast<int>(num(at(nn, "candidates", where), "nn.candidates", where))};
  }
  r.flags = strings(j, "flags", where);
  r.warnings = strings(j, "warnings", where);
  if (const json& l = at(j, "labels", where); !l.is_null()) {
    if (!l.is_string()) fail(where, "labels: expected a path string or null");
    r.labels = l.get<std::string>();
  }
  return r;
}

std::vector<AnnotationRecord> read_annotations(const std::string& path) {
  std::vector<AnnotationRecord> out;
  for (JsonLinesReader in(path, "the annotations file", BlankLines::kSkip); in.next();)
    out.push_back(record_from_json(in.value(), in.where()));
  return out;
}

}  // namespace handforge::annotator
