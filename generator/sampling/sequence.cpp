#include "generator/sampling/sequence.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "core/units.h"
#include "render/hand/joint_limits.h"

namespace handforge::generator {
namespace {

using namespace handforge::render;
using Eigen::Vector3d;


// Widest joint range of the articulation (deg), which bounds any keyframe-to-keyframe change.
double widest_joint_range_deg() {
  double w = 0.0;
  for (int a = 0; a < kAngleCount; ++a)
    w = std::max(w, angle_limit(a).max_deg - angle_limit(a).min_deg);
  return w;
}

// Fritsch-Carlson limited Catmull-Rom tangent at a knot between secants da (over ha) and db (ha).
double limited_tangent(double da, double db, double ha, double hb) {
  if (da * db <= 0.0) return 0.0;
  const double m = (ha * da + hb * db) / (ha + hb);
  const double cap = 3.0 * std::min(std::abs(da), std::abs(db));
  return std::copysign(std::min(std::abs(m), cap), m);
}

// Monotone cubic Hermite through (t[k], p[k]), evaluated at x in [t[1], t[2]].
double hermite(const std::array<double, 4>& p, const std::array<double, 4>& t, double x) {
  const double h0 = t[1] - t[0], h1 = t[2] - t[1], h2 = t[3] - t[2];
  const double d0 = (p[1] - p[0]) / h0, d1 = (p[2] - p[1]) / h1, d2 = (p[3] - p[2]) / h2;
  const double m1 = limited_tangent(d0, d1, h0, h1), m2 = limited_tangent(d1, d2, h1, h2);
  const double s = std::clamp((x - t[1]) / h1, 0.0, 1.0), s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p[1] + (s3 - 2 * s2 + s) * h1 * m1 + (-2 * s3 + 3 * s2) * p[2] +
         (s3 - s2) * h1 * m2;
}

double wrap180(double a) {
  a = std::fmod(a + 180.0, 360.0);
  if (a <= 0.0) a += 360.0;
  return a - 180.0;
}

}  // namespace

void SequenceOptions::validate() const {
  if (frames < 2 || frames > 1000000)
    throw Error("sequence.frames = " + std::to_string(frames) + ": expected 2 .. 1000000");
  check_value("sequence.fps", fps, 1e-3, 1000.0, "Hz");
  check_value("sequence.keyframe_interval_s", keyframe_interval_s, 1.0 / fps, 60.0, "s");
  check_value("sequence.pose_keyframe_interval_s", pose_keyframe_interval_s, 1.0 / fps, 60.0, "s");
  check_value("sequence.max_wrist_speed_m_s", max_wrist_speed_m_s, 1e-3, 5.0, "m/s");
  check_value("sequence.max_angular_speed_deg_s", max_angular_speed_deg_s, 1e-3, 300.0, "deg/s");
  check_value("sequence.max_joint_speed_deg_s", max_joint_speed_deg_s, 1e-3, 5000.0, "deg/s");
}

double SequenceOptions::effective_pose_interval_s() const {
  return std::max(pose_keyframe_interval_s, 3.0 * widest_joint_range_deg() / max_joint_speed_deg_s);
}

PositionBox sequence_position_box(const PlacementOptions& o, const CameraIntrinsics& cam,
                                  const RestSkeleton& skeleton) {
  // R: every hand sphere of every articulation lies within R of the (rigid) palm centre: the
  // palm's spheres at rest, and each finger's root distance plus its chain length plus its widest
  // radius.
  const PosedSkeleton rest = forward_kinematics(skeleton, HandPose{});
  const Vector3d pc = palm_centre(rest);
  double radius = 0.0;
  for (const Sphere& s : hand_spheres(skeleton, rest))
    radius = std::max(radius, (s.centre - pc).norm() + s.radius);
  for (int f = 0; f < kFingerCount; ++f) {
    const int root = finger_root_joint(f);
    double reach = (rest.joints[root] - pc).norm(), widest = skeleton.radius[root];
    for (int k = 1; k < 4; ++k) {
      reach += skeleton.offset[root + k].norm();
      widest = std::max(widest, skeleton.radius[root + k]);
    }
    radius = std::max(radius, reach + widest);
  }
  const double r = radius, m = o.margin_px;
  // A sphere at (x, z) with z >= z0 is inside horizontally when x lies in
  // [(m - cx)(z - r)/fx + r, (W - 1 - m - cx)(z - r)/fx - r] (its bounding cube's corners); the
  // interval grows with z, so the one at z0 holds for the whole box. Same vertically.
  const double wu = cam.width - 1.0 - 2.0 * m, wv = cam.height - 1.0 - 2.0 * m;
  double z0 = o.distance_m.min;
  if (wu > 0.0) z0 = std::max(z0, r + 2.0 * r * cam.fx / wu);
  if (wv > 0.0) z0 = std::max(z0, r + 2.0 * r * cam.fy / wv);
  z0 = std::max(z0, r + 0.011);
  if (wu <= 0.0 || wv <= 0.0 || z0 > o.distance_m.max) {
    std::ostringstream s;
    s << "sequence: a hand of radius " << r << " m around its palm centre needs a distance of at "
      << "least " << z0 << " m to stay inside the " << cam.width << "x" << cam.height
      << " image at any pose; raise placement.distance_m.max (now " << o.distance_m.max << " m)";
    throw Error(s.str());
  }
  PositionBox box;
  box.hand_radius_m = r;
  const double x_lo = (m - cam.cx) * (z0 - r) / cam.fx + r;
  const double x_hi = (cam.width - 1.0 - m - cam.cx) * (z0 - r) / cam.fx - r;
  const double y_lo = (m - cam.cy) * (z0 - r) / cam.fy + r;
  const double y_hi = (cam.height - 1.0 - m - cam.cy) * (z0 - r) / cam.fy - r;
  // The requested image-position window at depth z0, where it overlaps the safe one.
  auto narrow = [](double lo, double hi, double want_lo, double want_hi, double& out_lo,
                   double& out_hi) {
    out_lo = std::max(lo, want_lo);
    out_hi = std::min(hi, want_hi);
    if (out_lo > out_hi) {
      out_lo = lo;
      out_hi = hi;
    }
  };
  narrow(x_lo, x_hi, (o.u_fraction.min * cam.width - cam.cx) * z0 / cam.fx,
         (o.u_fraction.max * cam.width - cam.cx) * z0 / cam.fx, box.lo.x(), box.hi.x());
  narrow(y_lo, y_hi, (o.v_fraction.min * cam.height - cam.cy) * z0 / cam.fy,
         (o.v_fraction.max * cam.height - cam.cy) * z0 / cam.fy, box.lo.y(), box.hi.y());
  box.lo.z() = z0;
  box.hi.z() = o.distance_m.max;
  return box;
}

struct SequenceSampler::Context {
  HandShape shape;
  RestSkeleton skeleton;
  PositionBox box;
  Vector3d palm_centre_model;  // m, model frame
  double omega_cap = 0.0;      // rad/s
  double palm_speed_cap = 0.0; // m/s
};

SequenceSampler::SequenceSampler(const SequenceOptions& sequence, const ViewOptions& view,
                                 const PlacementOptions& placement, const ShapeSamplerOptions& shape,
                                 const PoseSamplerOptions& pose_options,
                                 const PoseSampler& pose_sampler, const CameraIntrinsics& camera)
    : sequence_(sequence),
      view_(view),
      placement_(placement),
      shape_(shape),
      pose_options_(pose_options),
      pose_sampler_(pose_sampler),
      camera_(camera) {
  sequence_.validate();
  view_.validate();
  placement_.validate();
  shape_.validate();
  pose_options_.validate();
  camera_.validate();
}

HandShape SequenceSampler::shape(uint64_t run_seed, uint64_t s) const {
  return sample_shape(shape_, run_seed, s, kStreamSequence);
}

SequenceSampler::Context SequenceSampler::context(uint64_t run_seed, uint64_t s) const {
  Context c;
  c.shape = shape(run_seed, s);
  c.skeleton = make_rest_skeleton(c.shape);
  c.box = sequence_position_box(placement_, camera_, c.skeleton);
  c.palm_centre_model = palm_centre(forward_kinematics(c.skeleton, HandPose{}));
  const double d = c.palm_centre_model.norm();
  const double v = sequence_.max_wrist_speed_m_s;
  c.omega_cap = std::min(sequence_.max_angular_speed_deg_s * kDeg, d > 0.0 ? 0.5 * v / d : 1e9);
  c.palm_speed_cap = v - c.omega_cap * d;
  return c;
}

SequenceSampler::ViewKey SequenceSampler::draw_view_key(const Context& c, uint64_t run_seed,
                                                         uint64_t s, uint64_t k) const {
  Rng rng(frame_seed(frame_seed(run_seed, s, kStreamSequenceView), k));
  ViewKey key;
  if (view_.mode == ViewMode::kGrid) {
    key.roll = rng.uniform(view_.roll_deg.min, view_.roll_deg.max);
    key.pitch = rng.uniform(view_.pitch_deg.min, view_.pitch_deg.max);
    key.yaw = rng.uniform(view_.yaw_deg.min, view_.yaw_deg.max);
    key.inplane = rng.uniform(view_.inplane_deg.min, view_.inplane_deg.max);
  } else {
    const Viewpoint v = draw_viewpoint(view_, -1, rng);
    key.roll = v.roll_deg;
    key.pitch = v.pitch_deg;
    key.yaw = v.yaw_deg;
    key.inplane = v.inplane_deg;
  }
  for (int a = 0; a < 3; ++a) key.position[a] = rng.uniform(c.box.lo[a], c.box.hi[a]);
  return key;
}

SequenceSampler::ViewKey SequenceSampler::next_view_key(const Context& c, uint64_t run_seed,
                                                         uint64_t s, uint64_t k,
                                                         const ViewKey& prev) const {
  ViewKey next = draw_view_key(c, run_seed, s, k);
  if (view_.mode == ViewMode::kUniform) {  // the shortest way round from the previous keyframe
    next.roll = prev.roll + wrap180(next.roll - prev.roll);
    next.yaw = prev.yaw + wrap180(next.yaw - prev.yaw);
  }
  return next;
}

double SequenceSampler::segment_duration(const Context& c, const ViewKey& a,
                                         const ViewKey& b) const {
  const double turn = (std::abs(b.roll - a.roll) + std::abs(b.pitch - a.pitch) +
                       std::abs(b.yaw - a.yaw) + std::abs(b.inplane - a.inplane)) * kDeg;
  const double move = (b.position - a.position).norm();
  // A hair above the bound, so that rounding never lets a frame exceed a cap.
  return std::max({sequence_.keyframe_interval_s, 3.0 * move / c.palm_speed_cap * (1.0 + 1e-9),
                   3.0 * turn / c.omega_cap * (1.0 + 1e-9)});
}

SequenceSampler::ViewKey SequenceSampler::view_keyframe(uint64_t run_seed, uint64_t s,
                                                         uint64_t k) const {
  const Context c = context(run_seed, s);
  ViewKey prev = draw_view_key(c, run_seed, s, 0);
  for (uint64_t j = 1; j <= k; ++j) {
    prev = next_view_key(c, run_seed, s, j, prev);
  }
  return prev;
}

double SequenceSampler::view_keyframe_time(uint64_t run_seed, uint64_t s, uint64_t k) const {
  const Context c = context(run_seed, s);
  ViewKey prev = draw_view_key(c, run_seed, s, 0);
  ViewKey next = next_view_key(c, run_seed, s, 1, prev);
  if (k == 0) return -segment_duration(c, prev, next);
  double t = 0.0;  // keyframe 1 is the start
  for (uint64_t j = 2; j <= k; ++j) {
    const ViewKey after = next_view_key(c, run_seed, s, j, next);
    t += segment_duration(c, next, after);
    next = after;
  }
  return t;
}

HandPose SequenceSampler::pose_keyframe(uint64_t run_seed, uint64_t s, uint64_t k) const {
  const Context c = context(run_seed, s);
  const double duration = (sequence_.frames - 1) / sequence_.fps;
  const uint64_t per_sequence =
      static_cast<uint64_t>(std::floor(duration / sequence_.effective_pose_interval_s())) + 4;
  return sample_pose(pose_sampler_, pose_options_, c.skeleton, run_seed, s * per_sequence + k,
                     kStreamSequencePose);
}

SequenceFrame SequenceSampler::frame(uint64_t run_seed, uint64_t index) const {
  const uint64_t frames = static_cast<uint64_t>(sequence_.frames);
  const uint64_t s = index / frames, f = index % frames;
  const Context c = context(run_seed, s);
  const double t = static_cast<double>(f) / sequence_.fps;

  // View / position: walk the keyframes from the start to the segment containing t.
  std::array<ViewKey, 4> key;
  std::array<double, 4> time;
  auto draw = [&](uint64_t k, const ViewKey& prev) { return next_view_key(c, run_seed, s, k, prev); };
  key[0] = draw_view_key(c, run_seed, s, 0);
  key[1] = draw(1, key[0]);
  key[2] = draw(2, key[1]);
  time[1] = 0.0;
  time[0] = -segment_duration(c, key[0], key[1]);
  time[2] = segment_duration(c, key[1], key[2]);
  uint64_t k = 1;  // key[1] is keyframe k
  while (time[2] <= t) {
    key[0] = key[1];
    key[1] = key[2];
    time[0] = time[1];
    time[1] = time[2];
    key[2] = draw(k + 2, key[1]);
    time[2] = time[1] + segment_duration(c, key[1], key[2]);
    ++k;
  }
  key[3] = draw(k + 2, key[2]);
  time[3] = time[2] + segment_duration(c, key[2], key[3]);

  auto channel = [&](auto get) {
    std::array<double, 4> p;
    for (int j = 0; j < 4; ++j) p[j] = get(key[j]);
    return hermite(p, time, t);
  };
  SequenceFrame out;
  out.sequence_id = static_cast<int64_t>(s);
  out.frame_in_sequence = static_cast<int64_t>(f);
  out.shape = c.shape;
  Viewpoint& v = out.view;
  v.roll_deg = channel([](const ViewKey& q) { return q.roll; });
  v.pitch_deg = channel([](const ViewKey& q) { return q.pitch; });
  v.yaw_deg = channel([](const ViewKey& q) { return q.yaw; });
  v.inplane_deg = channel([](const ViewKey& q) { return q.inplane; });
  Vector3d position;
  for (int a = 0; a < 3; ++a) position[a] = channel([a](const ViewKey& q) { return q.position[a]; });
  if (view_.mode == ViewMode::kUniform) {
    v.roll_deg = wrap180(v.roll_deg);
    v.yaw_deg = wrap180(v.yaw_deg);
  }
  v.view_class = view_class(view_, v.roll_deg, v.pitch_deg, v.yaw_deg);
  v.rotation = view_rotation(v.roll_deg, v.pitch_deg, v.yaw_deg, v.inplane_deg);

  // Articulation: keyframe j at (j - 1) * interval; the segment [k1, k1 + 1] contains t.
  const double interval = sequence_.effective_pose_interval_s();
  const uint64_t k1 = static_cast<uint64_t>(std::floor(t / interval)) + 1;
  const double duration = (sequence_.frames - 1) / sequence_.fps;
  const uint64_t per_sequence = static_cast<uint64_t>(std::floor(duration / interval)) + 4;
  std::array<HandPose, 4> pk;
  std::array<double, 4> pt;
  for (int j = 0; j < 4; ++j) {
    pk[j] = sample_pose(pose_sampler_, pose_options_, c.skeleton, run_seed,
                        s * per_sequence + k1 - 1 + j, kStreamSequencePose);
    pt[j] = (static_cast<double>(k1 + j) - 2.0) * interval;
  }
  for (int a = 0; a < kAngleCount; ++a) {
    const std::array<double, 4> p{pk[0].angles[a], pk[1].angles[a], pk[2].angles[a], pk[3].angles[a]};
    out.pose.angles[a] = hermite(p, pt, t);
  }
  out.pose.rotation = v.rotation;
  out.pose.translation = position - v.rotation * c.palm_centre_model;
  return out;
}

}  // namespace handforge::generator
