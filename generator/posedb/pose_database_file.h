#pragma once
// The pose database file (little endian):
//
//   offset  size     field
//   0       8        magic "HFPOSEDB"
//   8       4        format version (u32) = 1
//   12      8        payload size P (u64)
//   20      8        FNV-1a 64 checksum of the payload
//   28      P        payload:
//     u32 joint-set name length L, L bytes ("canonical21"); u32 joint count (21);
//     21 x i32 parent table (render::joint_parent);
//     u32 kind length K, K bytes ("parametric" | "rig"); u64 skeleton fingerprint;
//     u32 angle count A (21); u32 pose count N; u32 shape rows S (1 = shared, or N);
//     N x A f64 angles (rad); S x 9 f64 shapes (m); N x 7 f64 model-to-canonical transforms
//     (quaternion w x y z, translation m); N x 21 x 3 f32 joints (m, canonical frame)
//
// Readers refuse a wrong magic, an unknown version, a size that does not match the file, a checksum
// mismatch, another joint set / joint count / parent table, and counts that do not fit the payload,
// each with one line naming the file. Writes are atomic (core/atomic_file.h).
#include <string>

#include "generator/posedb/pose_database.h"

namespace handforge::generator {

inline constexpr uint32_t kPoseDatabaseVersion = 1;

void write_pose_database(const PoseDatabase& db, const std::string& path);
PoseDatabase read_pose_database(const std::string& path);

}  // namespace handforge::generator
