// Model files: a corrupt, truncated, foreign or mis-kinded file is refused with one line naming
// the file; writes are atomic; counts read from a file cannot run past its end.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "estimator/baselines/mean_pose.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/model_file/binary_writer.h"
#include "estimator/model_file/model_file.h"
#include "estimator/registry/load_estimator.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::estimator {
namespace {

using handforge::testing::error_of;
using handforge::testing::slurp;

std::string write_mean_pose(const handforge::testing::TempDir& tmp) {
  JointOffsets o;
  for (int k = 0; k < render::kJointCount; ++k) o[k] = Eigen::Vector3d(0.01 * k, -0.02, 0.005 * k);
  const std::string path = tmp / "m.model";
  MeanPoseEstimator(o, R"({"data":"test"})").save(path);
  return path;
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == std::string::npos; }

TEST(ModelFile, RoundTripsAndDispatchesOnKind) {
  handforge::testing::TempDir tmp;
  const std::string path = write_mean_pose(tmp);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const auto e = load_estimator(path);
  EXPECT_EQ(e->kind(), "mean-pose");
  cv::Mat1f d(240, 320, 0.0f);
  d(cv::Rect(150, 110, 21, 21)) = 0.5f;
  const JointEstimate j = e->estimate(d, render::CameraIntrinsics());
  ASSERT_TRUE(j.found);
  EXPECT_NEAR(j.xyz_m[3].x(), 0.03, 1e-9);
  EXPECT_NEAR(j.xyz_m[3].z(), 0.5 + 0.015, 1e-9);
}

TEST(ModelFile, CorruptByteIsRefused) {
  handforge::testing::TempDir tmp;
  const std::string path = write_mean_pose(tmp);
  std::string bytes = slurp(path);
  bytes[bytes.size() - 5] ^= 0x10;
  write_bytes(path, bytes);
  const std::string e = error_of([&] { load_estimator(path); });
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("checksum"), std::string::npos) << e;
  EXPECT_TRUE(one_line(e));
}

TEST(ModelFile, TruncatedFileIsRefusedAtEveryLength) {
  handforge::testing::TempDir tmp;
  const std::string path = write_mean_pose(tmp);
  const std::string bytes = slurp(path);
  for (size_t n = 0; n < bytes.size(); n += 7) {
    write_bytes(path, bytes.substr(0, n));
    const std::string e = error_of([&] { load_estimator(path); });
    ASSERT_FALSE(e.empty()) << "a " << n << "-byte prefix was accepted";
    EXPECT_TRUE(one_line(e)) << e;
    EXPECT_EQ(e.rfind(path, 0), 0u) << e;
  }
}

TEST(ModelFile, ForeignFileAndUnknownKindAreRefused) {
  handforge::testing::TempDir tmp;
  write_bytes(tmp / "x.model", "P5\n320 240\n");
  EXPECT_NE(error_of([&] { load_estimator(tmp / "x.model"); }).find("not a handforge model"), std::string::npos);
  write_model_file(tmp / "k.model", "lrf-v9", {1, 2, 3});
  const std::string e = error_of([&] { load_estimator(tmp / "k.model"); });
  EXPECT_NE(e.find("lrf-v9"), std::string::npos) << e;
  EXPECT_NE(e.find("holistic"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { load_estimator(tmp / "missing.model"); }).find("cannot open"), std::string::npos);
}

TEST(ModelFile, ReaderRefusesCountsBeyondTheBytes) {
  BinaryWriter w;
  w.u64(1ull << 40);  // a float array "of a trillion floats"
  BinaryReader r(w.bytes(), "f.model");
  const std::string e = error_of([&] { r.f32s("payload data"); });
  EXPECT_NE(e.find("exceeds"), std::string::npos) << e;
}

TEST(ModelFile, PayloadValuesAreChecked) {
  // A well-formed container whose mean-pose payload holds a NaN offset.
  BinaryWriter w;
  w.u32(1);
  w.str("{}");
  w.u32(render::kJointCount);
  for (int i = 0; i < 3 * render::kJointCount; ++i) w.f64(i == 7 ? std::nan("") : 0.0);
  handforge::testing::TempDir tmp;
  write_model_file(tmp / "n.model", "mean-pose", w.bytes());
  EXPECT_NE(error_of([&] { load_estimator(tmp / "n.model"); }).find("non-finite"), std::string::npos);
}

}  // namespace
}  // namespace handforge::estimator
