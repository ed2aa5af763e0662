#include "generator/sampling/sampling_config.h"

#include <cmath>
#include <initializer_list>
#include <set>

#include "core/error.h"

namespace handforge::generator {
namespace {

using nlohmann::json;

// Reads one JSON object section, naming `prefix.key` in every error and rejecting unknown keys.
class Section {
 public:
  Section(const json& j, std::string prefix, std::string source, std::initializer_list<const char*> keys)
      : j_(j), prefix_(std::move(prefix)), source_(std::move(source)) {
    if (!j.is_object()) fail(prefix_.empty() ? "config" : prefix_, "expected a JSON object");
    std::set<std::string> known(keys.begin(), keys.end());
    for (const auto& [key, value] : j.items()) {
      if (known.count(key)) continue;
      std::string list;
      for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
      fail(name(key), "unknown key, expected one of " + list);
    }
  }
  std::string name(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw Error(source_ + ": " + field + ": " + what);
  }
  bool has(const char* key) const { return j_.contains(key); }
  const json& at(const char* key) const { return j_.at(key); }
  const std::string& source() const { return source_; }

  void get(const char* key, double& v) const {
    if (!has(key)) return;
    const json& x = at(key);
    if (!x.is_number()) fail(name(key), "expected a number, got " + x.dump());
    v = x.get<double>();
  }
  void get(const char* key, int& v) const {
    if (!has(key)) return;
    const json& x = at(key);
    if (!x.is_number_integer()) fail(name(key), "expected an integer, got " + x.dump());
    const auto value = x.get<int64_t>();
    if (value < -2000000000LL || value > 2000000000LL) fail(name(key), "integer out of range: " + x.dump());
    v = static_cast<int>(value);
  }
  void get(const char* key, bool& v) const {
    if (!has(key)) return;
    const json& x = at(key);
    if (!x.is_boolean()) fail(name(key), "expected true or false, got " + x.dump());
    v = x.get<bool>();
  }
  void get(const char* key, std::string& v) const {
    if (!has(key)) return;
    const json& x = at(key);
    if (!x.is_string()) fail(name(key), "expected a string, got " + x.dump());
    v = x.get<std::string>();
  }
  void get(const char* key, std::vector<std::string>& v) const {
    if (!has(key)) return;
    const json& x = at(key);
    if (!x.is_array()) fail(name(key), "expected an array of strings, got " + x.dump());
    v.clear();
    for (const json& e : x) {
      if (!e.is_string()) fail(name(key), "expected an array of strings, got " + x.dump());
      v.push_back(e.get<std::string>());
    }
  }
  void get(const char* key, Range& r) const {
    if (!has(key)) return;
    const json& x = at(key);
    if (!x.is_array() || x.size() != 2 || !x[0].is_number() || !x[1].is_number())
      fail(name(key), "expected [min, max], got " + x.dump());
    r = {x[0].get<double>(), x[1].get<double>()};
  }
  // A nested section (an empty object when absent).
  const json& sub(const char* key) const {
    static const json kEmpty = json::object();
    return has(key) ? at(key) : kEmpty;
  }

 private:
  const json& j_;
  std::string prefix_, source_;
};

json range_json(const Range& r) { return json::array({r.min, r.max}); }

const char* mode_name(ViewMode m) { return m == ViewMode::kGrid ? "grid" : "uniform"; }

}  // namespace

void SamplingConfig::validate() const {
  pose.validate();
  view.validate();
  placement.validate();
  shape.validate();
  forearm.validate();
  background.validate();
  clutter.validate();
  sequence.validate();
}

SamplingConfig sampling_config_from_json(const json& j, const std::string& source) {
  SamplingConfig c;
  const Section root(j, "", source,
                     {"pose", "view", "placement", "shape", "forearm", "background", "clutter", "sequence"});
  {
    const Section s(root.sub("pose"), "pose", source,
                    {"sampler", "extra_thumb_dof", "dip_coupling", "bending_jitter_deg",
                     "posture_sigma_deg", "postures", "reject_collisions", "max_attempts",
                     "collision"});
    auto& o = c.pose;
    s.get("sampler", o.sampler);
    s.get("extra_thumb_dof", o.extra_thumb_dof);
    s.get("dip_coupling", o.dip_coupling);
    s.get("bending_jitter_deg", o.bending_jitter_deg);
    s.get("posture_sigma_deg", o.posture_sigma_deg);
    s.get("postures", o.postures);
    s.get("reject_collisions", o.reject_collisions);
    s.get("max_attempts", o.max_attempts);
    const Section col(s.sub("collision"), "pose.collision", source,
                      {"tolerance_m", "thumb_tolerance_m", "radius_scale",
                       "palm_half_thickness_m", "check_palm"});
    col.get("tolerance_m", o.collision.tolerance_m);
    col.get("thumb_tolerance_m", o.collision.thumb_tolerance_m);
    col.get("radius_scale", o.collision.radius_scale);
    col.get("palm_half_thickness_m", o.collision.palm_half_thickness_m);
    col.get("check_palm", o.collision.check_palm);
  }
  {
    const Section s(root.sub("view"), "view", source,
                    {"mode", "roll_deg", "pitch_deg", "yaw_deg", "inplane_deg"});
    std::string mode = mode_name(c.view.mode);
    s.get("mode", mode);
    if (mode == "grid") c.view.mode = ViewMode::kGrid;
    else if (mode == "uniform") c.view.mode = ViewMode::kUniform;
    else s.fail("view.mode", "'" + mode + "', expected grid or uniform");
    s.get("roll_deg", c.view.roll_deg);
    s.get("pitch_deg", c.view.pitch_deg);
    s.get("yaw_deg", c.view.yaw_deg);
    s.get("inplane_deg", c.view.inplane_deg);
  }
  {
    const Section s(root.sub("placement"), "placement", source,
                    {"distance_m", "u_fraction", "v_fraction", "margin_px", "max_attempts"});
    s.get("distance_m", c.placement.distance_m);
    s.get("u_fraction", c.placement.u_fraction);
    s.get("v_fraction", c.placement.v_fraction);
    s.get("margin_px", c.placement.margin_px);
    s.get("max_attempts", c.placement.max_attempts);
  }
  {
    const Section s(root.sub("shape"), "shape", source,
                    {"vary", "hand_length_m", "hand_width_m", "finger_length_delta_m",
                     "palm_delta_m", "left_fraction"});
    s.get("vary", c.shape.vary);
    s.get("hand_length_m", c.shape.hand_length_m);
    s.get("hand_width_m", c.shape.hand_width_m);
    s.get("finger_length_delta_m", c.shape.finger_length_delta_m);
    s.get("palm_delta_m", c.shape.palm_delta_m);
    s.get("left_fraction", c.shape.left_fraction);
  }
  {
    const Section s(root.sub("forearm"), "forearm", source,
                    {"probability", "length_m", "flexion_deg", "deviation_deg"});
    s.get("probability", c.forearm.probability);
    s.get("length_m", c.forearm.length_m);
    s.get("flexion_deg", c.forearm.flexion_deg);
    s.get("deviation_deg", c.forearm.deviation_deg);
  }
  {
    const Section s(root.sub("background"), "background", source, {"probability", "gap_m"});
    s.get("probability", c.background.probability);
    s.get("gap_m", c.background.gap_m);
  }
  {
    const Section s(root.sub("clutter"), "clutter", source,
                    {"probability", "count", "size_m", "shapes", "depth_offset_m", "clearance_m",
                     "max_attempts"});
    auto& o = c.clutter;
    s.get("probability", o.probability);
    s.get("count", o.count);
    s.get("size_m", o.size_m);
    s.get("shapes", o.shapes);
    s.get("depth_offset_m", o.depth_offset_m);
    s.get("clearance_m", o.clearance_m);
    s.get("max_attempts", o.max_attempts);
  }
  {
    const Section s(root.sub("sequence"), "sequence", source,
                    {"enabled", "frames", "fps", "keyframe_interval_s", "pose_keyframe_interval_s",
                     "max_wrist_speed_m_s", "max_angular_speed_deg_s", "max_joint_speed_deg_s"});
    auto& o = c.sequence;
    s.get("enabled", o.enabled);
    s.get("frames", o.frames);
    s.get("fps", o.fps);
    s.get("keyframe_interval_s", o.keyframe_interval_s);
    s.get("pose_keyframe_interval_s", o.pose_keyframe_interval_s);
    s.get("max_wrist_speed_m_s", o.max_wrist_speed_m_s);
    s.get("max_angular_speed_deg_s", o.max_angular_speed_deg_s);
    s.get("max_joint_speed_deg_s", o.max_joint_speed_deg_s);
  }
  try {
    c.validate();
  } catch (const Error& e) {
    throw Error(source + ": " + e.what());
  }
  return c;
}

json sampling_config_to_json(const SamplingConfig& c) {
  json j;
  const auto& p = c.pose;
  j["pose"] = {{"sampler", p.sampler},
               {"extra_thumb_dof", p.extra_thumb_dof},
               {"dip_coupling", p.dip_coupling},
               {"bending_jitter_deg", p.bending_jitter_deg},
               {"posture_sigma_deg", p.posture_sigma_deg},
               {"postures", p.postures},
               {"reject_collisions", p.reject_collisions},
               {"max_attempts", p.max_attempts},
               {"collision",
                {{"tolerance_m", p.collision.tolerance_m},
                 {"thumb_tolerance_m", p.collision.thumb_tolerance_m},
                 {"radius_scale", p.collision.radius_scale},
                 {"palm_half_thickness_m", p.collision.palm_half_thickness_m},
                 {"check_palm", p.collision.check_palm}}}};
  j["view"] = {{"mode", mode_name(c.view.mode)},
               {"roll_deg", range_json(c.view.roll_deg)},
               {"pitch_deg", range_json(c.view.pitch_deg)},
               {"yaw_deg", range_json(c.view.yaw_deg)},
               {"inplane_deg", range_json(c.view.inplane_deg)}};
  j["placement"] = {{"distance_m", range_json(c.placement.distance_m)},
                    {"u_fraction", range_json(c.placement.u_fraction)},
                    {"v_fraction", range_json(c.placement.v_fraction)},
                    {"margin_px", c.placement.margin_px},
                    {"max_attempts", c.placement.max_attempts}};
  j["shape"] = {{"vary", c.shape.vary},
                {"hand_length_m", range_json(c.shape.hand_length_m)},
                {"hand_width_m", range_json(c.shape.hand_width_m)},
                {"finger_length_delta_m", range_json(c.shape.finger_length_delta_m)},
                {"palm_delta_m", range_json(c.shape.palm_delta_m)},
                {"left_fraction", c.shape.left_fraction}};
  j["forearm"] = {{"probability", c.forearm.probability},
                  {"length_m", range_json(c.forearm.length_m)},
                  {"flexion_deg", range_json(c.forearm.flexion_deg)},
                  {"deviation_deg", range_json(c.forearm.deviation_deg)}};
  j["background"] = {{"probability", c.background.probability},
                     {"gap_m", range_json(c.background.gap_m)}};
  if (c.clutter.probability > 0.0) {
    const auto& o = c.clutter;
    j["clutter"] = {{"probability", o.probability},
                    {"count", json::array({static_cast<int>(o.count.min), static_cast<int>(o.count.max)})},
                    {"size_m", range_json(o.size_m)},
                    {"shapes", o.shapes},
                    {"depth_offset_m", range_json(o.depth_offset_m)},
                    {"clearance_m", o.clearance_m},
                    {"max_attempts", o.max_attempts}};
  }
  const auto& s = c.sequence;
  j["sequence"] = {{"enabled", s.enabled},
                   {"frames", s.frames},
                   {"fps", s.fps},
                   {"keyframe_interval_s", s.keyframe_interval_s},
                   {"pose_keyframe_interval_s", s.pose_keyframe_interval_s},
                   {"max_wrist_speed_m_s", s.max_wrist_speed_m_s},
                   {"max_angular_speed_deg_s", s.max_angular_speed_deg_s},
                   {"max_joint_speed_deg_s", s.max_joint_speed_deg_s}};
  return j;
}

}  // namespace handforge::generator
