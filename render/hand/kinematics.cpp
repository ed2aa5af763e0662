#include "render/hand/kinematics.h"

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/units.h"

namespace handforge::render {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;


// Phalanx lengths as fractions of hand length (Buchholz, Armstrong & Goldstein 1992, "Anthropometric
// data for describing the kinematics of the human hand"): thumb metacarpal/proximal/distal, long
// fingers proximal/middle/distal.
constexpr double kPhalanx[kFingerCount][3] = {
    {0.251, 0.196, 0.158}, {0.245, 0.143, 0.097}, {0.266, 0.170, 0.108},
    {0.244, 0.165, 0.107}, {0.204, 0.117, 0.093}};
// Finger root (thumb CMC, long-finger MCP) in the palm: x as a fraction of hand width, y as a
// fraction of hand length (the middle MCP sits so that its fingertip is at the hand length), z in
// metres at the reference size.
constexpr double kRootX[kFingerCount] = {0.26, 0.35, 0.115, -0.12, -0.355};
constexpr double kRootY[kFingerCount] = {-0.10, -0.440, -0.456, -0.432, -0.392};
constexpr double kRootZ[kFingerCount] = {-0.012, 0.0, 0.0, 0.0, 0.0};
// Rest fan-out of the long fingers about the palm normal (deg, > 0 towards the thumb); the thumb's
// rest frame points it up and out, tilted to the palm side and pronated so that its flexion curls it
// across the palm.
constexpr double kRestFanDeg[kFingerCount] = {0.0, 3.0, 0.0, -3.0, -8.0};
constexpr double kThumbRestDeg[3] = {38.0, 12.0, 70.0};  // Rz, Rx, Ry (twist about the bone)
// Abduction sign so that > 0 moves a finger away from the middle finger (pose.h).
constexpr double kAbductionSign[kFingerCount] = {1.0, 1.0, 1.0, -1.0, -1.0};
// Flesh radius at each joint at the reference width (m): palm depth at the wrist, then per finger
// root .. tip (finger breadths of Greiner 1991, halved).
constexpr double kRadius[kJointCount] = {
    0.0200, 0.0130, 0.0105, 0.0095, 0.0085, 0.0100, 0.0090, 0.0080, 0.0068, 0.0102, 0.0092,
    0.0082, 0.0070, 0.0096, 0.0086, 0.0077, 0.0066, 0.0085, 0.0076, 0.0068, 0.0058};

Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix(); }
Matrix3d rot_y(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix(); }
Matrix3d rot_z(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }

struct Lengths {
  std::array<Vector3d, kFingerCount> root;  // finger root in the wrist frame
  double phalanx[kFingerCount][3];          // m
  double palm_height;                       // m, wrist to middle MCP
  double palm_width;                        // m, MCP spread basis
};

Lengths lengths_of(const HandShape& s) {
  Lengths l;
  const double width = s.hand_width + s.palm_width_delta;
  for (int f = 0; f < kFingerCount; ++f) {
    const double dh = f == kThumb ? 0.0 : s.palm_height_delta;
    l.root[f] = Vector3d(kRootX[f] * width, kRootY[f] * s.hand_length - dh,
                         kRootZ[f] * s.hand_length / kReferenceHandLength);
    double total = 0.0;
    for (int k = 0; k < 3; ++k) total += kPhalanx[f][k] * s.hand_length;
    const double stretch = (total + s.finger_length_delta[f]) / total;  // delta spread by length
    for (int k = 0; k < 3; ++k) l.phalanx[f][k] = kPhalanx[f][k] * s.hand_length * stretch;
  }
  l.palm_height = -kRootY[kMiddle] * s.hand_length + s.palm_height_delta;
  l.palm_width = width;
  return l;
}

}  // namespace

RestSkeleton make_rest_skeleton(const HandShape& shape) {
  shape.validate();
  const Lengths l = lengths_of(shape);
  const Lengths ref = lengths_of(HandShape{});
  const double width_ratio = shape.hand_width / kReferenceHandWidth;

  RestSkeleton s;
  s.side = shape.side;
  s.offset[kWrist] = Vector3d::Zero();
  s.rest_rotation[kWrist] = Matrix3d::Identity();
  s.bone_scale[0] = Vector3d(l.palm_width / ref.palm_width, l.palm_height / ref.palm_height,
                             width_ratio);
  for (int f = 0; f < kFingerCount; ++f) {
    const int root = finger_root_joint(f);
    s.offset[root] = l.root[f];
    s.rest_rotation[root] = f == kThumb ? Matrix3d(rot_z(kThumbRestDeg[0] * kDeg) *
                                                   rot_x(kThumbRestDeg[1] * kDeg) *
                                                   rot_y(kThumbRestDeg[2] * kDeg))
                                        : rot_z(kRestFanDeg[f] * kDeg);
    for (int k = 0; k < 3; ++k) {
      s.offset[root + k + 1] = Vector3d(0.0, -l.phalanx[f][k], 0.0);
      s.rest_rotation[root + k + 1] = Matrix3d::Identity();
      s.bone_scale[joint_bone(root + k)] =
          Vector3d(width_ratio, l.phalanx[f][k] / ref.phalanx[f][k], width_ratio);
    }
  }
  for (int j = 0; j < kJointCount; ++j) s.radius[j] = kRadius[j] * width_ratio;
  return s;
}

RestSkeleton rest_skeleton_from_joints(const std::array<Vector3d, kJointCount>& joints_in,
                                       Side side) {
  std::array<Vector3d, kJointCount> p = joints_in;
  if (side == Side::kLeft)
    for (auto& q : p) q = mirror_x() * q;
  for (const auto& q : p)
    if (!q.allFinite()) throw Error("rest joints: non-finite joint position");

  // Palm frame: -y from the wrist to the middle MCP, x across the knuckles towards the index.
  const Vector3d y = -(p[kMiddleMcp] - p[kWrist]).normalized();
  Vector3d x = p[kIndexMcp] - p[kLittleMcp];
  x = (x - x.dot(y) * y).normalized();
  if (!y.allFinite() || !x.allFinite())
    throw Error("rest joints: degenerate palm (wrist, index, middle and little MCP coincide)");
  Matrix3d palm;
  palm << x, y, x.cross(y);

  std::array<Matrix3d, kJointCount> frame;
  RestSkeleton s;
  s.side = side;
  frame[kWrist] = palm;
  s.offset[kWrist] = p[kWrist];
  s.rest_rotation[kWrist] = palm;
  for (int f = 0; f < kFingerCount; ++f) {
    const int root = finger_root_joint(f);
    for (int k = 0; k < 4; ++k) {
      const int j = root + k;
      const int parent = joint_parent(j);
      Matrix3d r = frame[parent];
      if (k < 3) {
        const Vector3d axis = -(p[j + 1] - p[j]).normalized();
        // Flexion axis: the palm's x for long fingers; for the thumb, the palm normal mixed with x
        // as in the parametric thumb (its pronation puts its flexion axis mostly palmar).
        Vector3d fx = f == kThumb ? Vector3d(0.34 * palm.col(0) - 0.94 * palm.col(2))
                                  : Vector3d(palm.col(0));
        fx = (fx - fx.dot(axis) * axis).normalized();
        if (!axis.allFinite() || !fx.allFinite())
          throw Error("rest joints: zero-length bone at " + std::string(joint_name(j)));
        r << fx, axis, fx.cross(axis);
      }
      frame[j] = r;
      s.offset[j] = frame[parent].transpose() * (p[j] - p[parent]);
      s.rest_rotation[j] = frame[parent].transpose() * r;
    }
  }
  const double scale = (p[kMiddleTip] - p[kWrist]).norm() / kReferenceHandLength;
  for (int j = 0; j < kJointCount; ++j) s.radius[j] = kRadius[j] * scale;
  for (auto& b : s.bone_scale) b = Vector3d::Ones();
  return s;
}

namespace {

Eigen::Isometry3d wrist_local(const RestSkeleton& s) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(s.offset[kWrist]).rotate(s.rest_rotation[kWrist]);
  return t;
}

// Joint k (0 = root) of finger f in the model frame, from its parent's frame there.
Eigen::Isometry3d finger_joint_local(const RestSkeleton& s, const HandPose& pose, int f, int k,
                                     const Eigen::Isometry3d& parent) {
  const auto& a = pose.angles;
  Matrix3d articulation = Matrix3d::Identity();
  if (k == 0) {  // CMC / MCP: abduction about the palm normal, then flexion
    articulation = rot_z(kAbductionSign[f] * a[finger_angle(f, 1)]) * rot_x(a[finger_angle(f, 0)]);
  } else if (k < 3) {
    articulation = rot_x(a[finger_angle(f, k + 1)]);  // PIP / DIP, thumb MCP / IP flexion
    if (f == kThumb && k == 1) articulation = rot_z(a[kThumbMcpAbd]) * articulation;
  }
  Eigen::Isometry3d t = parent;
  t.translate(s.offset[finger_root_joint(f) + k]).rotate(Matrix3d(s.rest_rotation[finger_root_joint(f) + k] * articulation));
  return t;
}

Eigen::Isometry3d global_transform(const HandPose& pose) {
  Eigen::Isometry3d global = Eigen::Isometry3d::Identity();
  global.translate(pose.translation).rotate(pose.rotation.normalized());
  return global;
}

// A model-frame joint frame in the camera frame (mirrored first for a left hand).
Eigen::Isometry3d camera_frame(const Eigen::Isometry3d& global, Eigen::Isometry3d m, Side side) {
  if (side == Side::kLeft) {
    m.linear() = mirror_x() * m.linear() * mirror_x();
    m.translation() = mirror_x() * m.translation();
  }
  return global * m;
}

}  // namespace

PosedSkeleton forward_kinematics(const RestSkeleton& s, const HandPose& pose) {
  std::array<Eigen::Isometry3d, kJointCount> local;  // model frame, right-handed
  local[kWrist] = wrist_local(s);
  for (int f = 0; f < kFingerCount; ++f)
    for (int k = 0; k < 4; ++k) {
      const int j = finger_root_joint(f) + k;
      local[j] = finger_joint_local(s, pose, f, k, local[joint_parent(j)]);
    }

  PosedSkeleton out;
  const Eigen::Isometry3d global = global_transform(pose);
  for (int j = 0; j < kJointCount; ++j) {
    out.frames[j] = camera_frame(global, local[j], s.side);
    out.joints[j] = out.frames[j].translation();
  }
  for (int b = 0; b < kBoneCount; ++b)
    out.bones[b] = out.frames[bone_joint(b)] * Eigen::Scaling(s.bone_scale[b]);
  return out;
}

std::array<Eigen::Vector3d, 4> finger_joints(const RestSkeleton& s, const HandPose& pose, int finger) {
  const Eigen::Isometry3d global = global_transform(pose);
  std::array<Eigen::Vector3d, 4> out;
  Eigen::Isometry3d local = wrist_local(s);
  for (int k = 0; k < 4; ++k) {
    local = finger_joint_local(s, pose, finger, k, local);
    out[k] = camera_frame(global, local, s.side).translation();
  }
  return out;
}

}  // namespace handforge::render
