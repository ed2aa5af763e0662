// Pose database files and building (generator/posedb): the same bytes at any thread count, a
// lossless round trip, and one-line refusals of corrupt, truncated, foreign-skeleton files; the CLI.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "generator/posedb/pose_database_build.h"
#include "generator/posedb/pose_database_file.h"
#include "render/hand/joint_limits.h"
#include "render/hand/kinematics.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::generator {
namespace {

using namespace handforge::render;
using handforge::testing::error_of;
using handforge::testing::slurp;
using handforge::testing::TempDir;

PoseDatabase build(int threads, const std::string& sampler = "bending", bool vary = false) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
  PoseDatabaseOptions o;
  o.count = 300;
  o.seed = 5;
  o.pose.sampler = sampler;
  o.vary_shape = vary;
  return build_pose_database(o);
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TEST(PosedbFile, SameBytesAtAnyThreadCountAndLosslessRoundTrip) {
  TempDir dir;
  write_pose_database(build(1, "uniform", true), dir / "one.db");
  write_pose_database(build(2, "uniform", true), dir / "two.db");
  EXPECT_EQ(slurp(dir / "one.db"), slurp(dir / "two.db"));
  EXPECT_FALSE(std::filesystem::exists(dir / "one.db.tmp"));

  const PoseDatabase a = build(2, "uniform", true);
  const PoseDatabase b = read_pose_database(dir / "two.db");
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.identity(), b.identity());
  EXPECT_FALSE(b.shared_shape());
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.articulation(i), b.articulation(i));
    EXPECT_EQ(a.shape(i), b.shape(i));
    const JointArray ja = a.joints(i), jb = b.joints(i);
    for (int j = 0; j < kJointCount; ++j) EXPECT_EQ(ja[j], jb[j]);
  }
}

TEST(PosedbFile, StoredPosesAreValidAndTheirJointsAreCanonical) {
  const PoseDatabase db = build(2);
  EXPECT_TRUE(db.shared_shape());
  for (int i = 0; i < db.size(); i += 7) {
    std::string why;
    EXPECT_TRUE(within_limits(db.articulation(i), {}, &why)) << why;
    // Forward kinematics of the stored angles, moved by the stored frame, gives the stored joints.
    const JointArray fk = forward_kinematics(make_rest_skeleton(db.shape(i)), db.articulation(i)).joints;
    const JointArray stored = db.joints(i);
    for (int j = 0; j < kJointCount; ++j)
      EXPECT_LT((db.model_to_canonical(i) * fk[j] - stored[j]).norm(), 1e-6) << i << " " << j;
    EXPECT_LT(stored[kWrist].norm(), 1e-7);
    EXPECT_NEAR(stored[kMiddleMcp].x(), 0.0, 1e-7);
    EXPECT_NEAR(stored[kMiddleMcp].z(), 0.0, 1e-7);
  }
}

TEST(PosedbFile, RefusesCorruptTruncatedAndForeignFiles) {
  TempDir dir;
  write_pose_database(build(2), dir / "db");
  const std::string bytes = slurp(dir / "db");

  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x40;
  write_bytes(dir / "flipped", flipped);
  EXPECT_NE(error_of([&] { read_pose_database(dir / "flipped"); }).find("checksum mismatch"), std::string::npos);

  write_bytes(dir / "short", bytes.substr(0, bytes.size() - 100));
  EXPECT_NE(error_of([&] { read_pose_database(dir / "short"); }).find("truncated file"), std::string::npos);
  write_bytes(dir / "header", bytes.substr(0, 12));
  EXPECT_NE(error_of([&] { read_pose_database(dir / "header"); }).find("truncated"), std::string::npos);
  write_bytes(dir / "junk", "not a database at all");
  EXPECT_NE(error_of([&] { read_pose_database(dir / "junk"); }).find("magic"), std::string::npos);
  EXPECT_NE(error_of([&] { read_pose_database(dir / "missing"); }).find("cannot open"), std::string::npos);

  std::string version = bytes;
  version[8] = 9;
  write_bytes(dir / "version", version);
  EXPECT_NE(error_of([&] { read_pose_database(dir / "version"); }).find("version 9"), std::string::npos);

  // A database whose skeleton is another one: refused where a fit checks it.
  PoseDatabase::Storage s = build(1).storage();
  s.identity.kind = "rig";
  s.identity.fingerprint ^= 1;
  write_pose_database(PoseDatabase::from_storage(s), dir / "rig.db");
  const PoseDatabase rig = read_pose_database(dir / "rig.db");
  const std::string e = error_of([&] { rig.require_skeleton(parametric_skeleton_identity(), "rig.db", "the default model"); });
  EXPECT_NE(e.find("rig.db: pose database built for skeleton rig/canonical21"), std::string::npos) << e;
  EXPECT_NE(e.find("the default model poses with parametric/canonical21"), std::string::npos) << e;
  EXPECT_EQ(error_of([&] { build(1).require_skeleton(parametric_skeleton_identity(), "x", "y"); }), "");
}

TEST(PosedbFile, RefusesAnotherJointSetOrParentTable) {
  TempDir dir;
  write_pose_database(build(1), dir / "db");
  std::string bytes = slurp(dir / "db");
  // Patch the parent table (payload offset 28 + 4 + 11 + 4 = joint 0's parent) and re-checksum, so
  // that the structure check, not the checksum, refuses it.
  const size_t parent0 = 28 + 4 + 11 + 4 + 4;  // joint 1's parent (the wrist, 0)
  bytes[parent0] = 3;
  uint64_t h = 0xcbf29ce484222325ULL;
  for (size_t i = 28; i < bytes.size(); ++i) h = (h ^ static_cast<uint8_t>(bytes[i])) * 0x100000001b3ULL;
  std::memcpy(bytes.data() + 20, &h, 8);
  write_bytes(dir / "parents", bytes);
  const std::string e = error_of([&] { read_pose_database(dir / "parents"); });
  EXPECT_NE(e.find("parent of joint 1 is 3"), std::string::npos) << e;
}

TEST(PosedbCli, BuildAndQuery) {
  TempDir dir;
  const auto built = handforge::testing::run_cli("posedb build --count 500 --sampler postures --seed 3 --quiet --out " + (dir / "db"));
  ASSERT_EQ(built.exit_code, 0) << built.err;
  EXPECT_NE(built.out.find("500 poses (postures, seed 3"), std::string::npos) << built.out;
  // Query with joints of stored pose 17 moved and scaled: it comes back first, rms ~ 0.
  const PoseDatabase db = read_pose_database(dir / "db");
  const JointArray j = db.joints(17);
  nlohmann::json joints = nlohmann::json::object();
  for (int k : {0, 1, 2, 3, 4, 5, 8, 9, 12, 13, 16, 17, 20})
    joints[std::string(joint_name(k))] = {1.1 * j[k].x() + 0.02, 1.1 * j[k].z(), -1.1 * j[k].y() + 0.5};
  std::ofstream(dir / "joints.json") << nlohmann::json{{"joints_m", joints}}.dump();
  const auto q = handforge::testing::run_cli("posedb query " + (dir / "db") + " --joints " + (dir / "joints.json") + " -k 3");
  ASSERT_EQ(q.exit_code, 0) << q.err;
  EXPECT_NE(q.out.find("   1       17     0.000  1.1000"), std::string::npos) << q.out;
  const auto js = handforge::testing::run_cli("posedb query " + (dir / "db") + " --joints " + (dir / "joints.json") + " --json");
  ASSERT_EQ(js.exit_code, 0) << js.err;
  EXPECT_EQ(nlohmann::json::parse(js.out)[0]["index"], 17);

  std::ofstream(dir / "bad.json") << R"({"joints_m": {"wrist": [0, 0, 0.5], "indx_tip": [0, 0, 0.5]}})";
  const auto bad = handforge::testing::run_cli("posedb query " + (dir / "db") + " --joints " + (dir / "bad.json"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_TRUE(bad.error_is_one_line()) << bad.err;
  EXPECT_NE(bad.err.find("joints_m.indx_tip: unknown joint 'indx_tip'"), std::string::npos) << bad.err;
  const auto few = handforge::testing::run_cli("posedb query " + (dir / "db") + " --joints " + (dir / "joints.json") + " -k 0");
  EXPECT_EQ(few.exit_code, 1);
  EXPECT_TRUE(few.error_is_one_line()) << few.err;
}

}  // namespace
}  // namespace handforge::generator
