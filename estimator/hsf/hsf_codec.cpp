// The hsf model payload (estimator/model_file/model_file.h container, kind "hsf"):
//   u32 version; str training record; camera (u32 width, height, f64 fx, fy, cx, cy);
//   shape (u8 side, f64 hand length, width, 5 finger deltas, palm width, palm height);
//   search (u32 M, u32 N, u64 seed, f64 t0, t1 wrist, t1 joints, t2, a);
//   u32 node count (12), then each node's forest (forest_codec.h).
#include "core/error.h"
#include "estimator/hsf/hierarchical_sampling_forest.h"
#include "estimator/model_file/binary_writer.h"
#include "estimator/model_file/forest_codec.h"

namespace handforge::estimator {

namespace {

// 2: finger nodes read probes and offsets in the parent frame (kinematic_nodes.h), so a version 1
// model would be read with the wrong probes; the golden energy has no window margin.
constexpr uint32_t kHsfVersion = 2;

void write_camera(BinaryWriter& w, const render::CameraIntrinsics& c) {
  w.u32(static_cast<uint32_t>(c.width));
  w.u32(static_cast<uint32_t>(c.height));
  for (double v : {c.fx, c.fy, c.cx, c.cy}) w.f64(v);
}

render::CameraIntrinsics read_camera(BinaryReader& r) {
  render::CameraIntrinsics c;
  c.width = static_cast<int>(r.in_range(r.u32("camera width"), 1, 16384, "camera width"));
  c.height = static_cast<int>(r.in_range(r.u32("camera height"), 1, 16384, "camera height"));
  c.fx = r.f64("camera fx"), c.fy = r.f64("camera fy"), c.cx = r.f64("camera cx"), c.cy = r.f64("camera cy");
  return c;
}

void write_shape(BinaryWriter& w, const render::HandShape& s) {
  w.u8(s.side == render::Side::kLeft ? 1 : 0);
  w.f64(s.hand_length);
  w.f64(s.hand_width);
  for (double d : s.finger_length_delta) w.f64(d);
  w.f64(s.palm_width_delta);
  w.f64(s.palm_height_delta);
}

render::HandShape read_shape(BinaryReader& r) {
  render::HandShape s;
  s.side = r.in_range(r.u8("hand side"), 0, 1, "hand side") ? render::Side::kLeft : render::Side::kRight;
  s.hand_length = r.f64("hand length");
  s.hand_width = r.f64("hand width");
  for (double& d : s.finger_length_delta) d = r.f64("finger length delta");
  s.palm_width_delta = r.f64("palm width delta");
  s.palm_height_delta = r.f64("palm height delta");
  return s;
}

void write_search(BinaryWriter& w, const HsoOptions& o) {
  w.u32(static_cast<uint32_t>(o.samples));
  w.u32(static_cast<uint32_t>(o.hypotheses));
  w.u64(o.seed);
  const render::SilverEnergyOptions& s = o.silver;
  for (double v : {s.truncation_px, s.front_wrist_m, s.front_joint_m, s.behind_m, s.softness_m}) w.f64(v);
}

HsoOptions read_search(BinaryReader& r) {
  HsoOptions o;
  o.samples = static_cast<int>(r.in_range(r.u32("hso samples"), 1, HsoOptions::kMaxSamples, "hso samples"));
  o.hypotheses = static_cast<int>(r.in_range(r.u32("hso hypotheses"), 1, HsoOptions::kMaxHypotheses, "hso hypotheses"));
  o.seed = r.u64("hso seed");
  render::SilverEnergyOptions& s = o.silver;
  for (double* v : {&s.truncation_px, &s.front_wrist_m, &s.front_joint_m, &s.behind_m, &s.softness_m})
    *v = r.f64("silver energy option");
  return o;
}

}  // namespace

std::vector<uint8_t> HierarchicalSamplingForest::encode() const {
  BinaryWriter w;
  w.u32(kHsfVersion);
  w.str(training_json_);
  write_camera(w, camera_);
  write_shape(w, shape_);
  write_search(w, search_);
  w.u32(kHsfNodeCount);
  for (const Forest& f : forests_) write_forest(w, f);
  return std::move(w.bytes());
}

std::unique_ptr<HierarchicalSamplingForest> HierarchicalSamplingForest::decode(BinaryReader& r) {
  std::unique_ptr<HierarchicalSamplingForest> model = decode_part(r);
  r.expect_end();
  return model;
}

std::unique_ptr<HierarchicalSamplingForest> HierarchicalSamplingForest::decode_part(BinaryReader& r) {
  const uint32_t version = r.u32("hsf version");
  if (version != kHsfVersion)
    r.fail("hsf model version " + std::to_string(version) + ", this build reads " + std::to_string(kHsfVersion));
  std::string training = r.str("training record");
  const render::CameraIntrinsics camera = read_camera(r);
  const render::HandShape shape = read_shape(r);
  const HsoOptions search = read_search(r);
  r.in_range(r.u32("hsf node count"), kHsfNodeCount, kHsfNodeCount, "hsf node count");
  std::array<Forest, kHsfNodeCount> forests;
  for (Forest& f : forests) f = read_forest(r);
  try {  // values, shape, camera and leaf mixtures are checked by the constructor
    return std::make_unique<HierarchicalSamplingForest>(std::move(forests), shape, camera, search, std::move(training));
  } catch (const Error& e) {
    r.fail(e.what());
  }
}

}  // namespace handforge::estimator
