// The public-format scorer against a brute-force computation (util.py pixel2world + Euclidean
// errors + compute_error.py's `err <= th` fractions) on small made-up files, and its bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "estimator/eval/public_prediction_writer.h"
#include "estimator/eval/public_scorer.h"
#include "estimator/eval/uvd_file_reader.h"
#include "render/hand/joint_sets.h"
#include "tests/support/cli.h"
#include "tests/support/error_of.h"

namespace handforge::estimator {
namespace {

using handforge::testing::error_of;
using handforge::testing::TempDir;

using Frame = std::vector<std::array<double, 3>>;

void write_lines(const std::string& path, const std::vector<Frame>& frames, bool names = false) {
  std::ofstream out(path);
  out.precision(17);  // round-trips doubles exactly: the brute force sees the values the scorer reads
  for (size_t i = 0; i < frames.size(); ++i) {
    if (names) out << "test/seq/image_" << i << ".png ";
    for (size_t j = 0; j < frames[i].size(); ++j)
      out << (j ? " " : "") << frames[i][j][0] << " " << frames[i][j][1] << " " << frames[i][j][2];
    out << "\n";
  }
}

// Made-up ground truth and predictions: hands around 300-500 mm, predictions off by up to ~40 mm.
void make_frames(int joints, int count, std::vector<Frame>& truth, std::vector<Frame>& pred) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(100, 220), v(60, 180), d(300, 500), off(-12, 12);
  for (int f = 0; f < count; ++f) {
    Frame t, p;
    for (int j = 0; j < joints; ++j) {
      t.push_back({u(rng), v(rng), d(rng)});
      p.push_back({t.back()[0] + off(rng), t.back()[1] + off(rng), t.back()[2] + 3 * off(rng)});
    }
    truth.push_back(t);
    pred.push_back(p);
  }
}

TEST(EvalPublicFormat, ScorerMatchesBruteForceForEveryFormat) {
  for (const char* name : {"icvl", "nyu", "msra"}) {
    const PublicFormat& fmt = public_format(name);
    std::vector<Frame> truth, pred;
    make_frames(fmt.joints, 25, truth, pred);
    TempDir dir;
    write_lines(dir / "gt.txt", truth, /*names=*/true);
    write_lines(dir / "pred.txt", pred);
    PublicScoreOptions o;
    o.format = name;
    const PublicScore s = score_public_files(dir / "gt.txt", dir / "pred.txt", o);

    // Brute force, written out independently of the implementation.
    const auto xyz = [&](const std::array<double, 3>& p) {
      return std::array<double, 3>{(p[0] - fmt.cx) * p[2] / fmt.fx, (p[1] - fmt.cy) * p[2] / fmt.fy, p[2]};
    };
    double sum = 0, sum_max = 0;
    std::vector<double> frame_max, joint_sum(fmt.joints, 0.0);
    for (size_t f = 0; f < truth.size(); ++f) {
      double m = 0;
      for (int j = 0; j < fmt.joints; ++j) {
        const auto a = xyz(truth[f][j]), b = xyz(pred[f][j]);
        const double e = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
        sum += e;
        joint_sum[j] += e;
        m = std::max(m, e);
      }
      frame_max.push_back(m);
      sum_max += m;
    }
    EXPECT_EQ(s.errors.frames(), 25u) << name;
    EXPECT_NEAR(s.errors.mean_error_mm(), sum / (25.0 * fmt.joints), 1e-9) << name;
    EXPECT_NEAR(s.errors.mean_max_error_mm(), sum_max / 25.0, 1e-9) << name;
    const auto joint_mean = s.errors.joint_mean_mm();
    for (int j = 0; j < fmt.joints; ++j) EXPECT_NEAR(joint_mean[j], joint_sum[j] / 25.0, 1e-9) << name << " joint " << j;
    const auto fractions = s.errors.within_max().fractions();
    ASSERT_EQ(fractions.size(), 81u);
    for (int th = 0; th <= 80; ++th) {
      int n = 0;
      for (double m : frame_max) n += m <= th;
      EXPECT_DOUBLE_EQ(fractions[th], n / 25.0) << name << " threshold " << th;
    }
    EXPECT_GT(fractions[80], 0.0) << name;  // the made-up errors span the curve
    EXPECT_LT(fractions[10], 1.0) << name;
  }
}

TEST(EvalPublicFormat, ExportedPredictionsConvertBackToTheSameJoints) {
  // A camera-frame hand exported with the format's intrinsics and read back through pixel2world
  // gives back its coordinates in mm (NYU: y mirrored by the negative fy), so errors are unchanged.
  std::array<Eigen::Vector3d, render::kJointCount> joints;
  for (int j = 0; j < render::kJointCount; ++j) joints[j] = {0.01 * j - 0.1, 0.02 - 0.003 * j, 0.4 + 0.002 * j};
  for (const char* name : {"icvl", "nyu", "msra"}) {
    const PublicFormat& fmt = public_format(name);
    TempDir dir;
    PublicPredictionWriter w(dir / "p.txt", fmt);
    w.write(joints, "frame0");
    w.write(std::nullopt);
    w.finish();
    UvdFileReader r(dir / "p.txt", fmt.joints);
    UvdLine line;
    ASSERT_TRUE(r.next(line));
    EXPECT_EQ(line.name.value_or(""), "frame0");
    const auto expected = render::map_joints(render::joint_set(fmt.joint_set), joints);
    for (int j = 0; j < fmt.joints; ++j) {
      Eigen::Vector3d back = public_uvd_to_xyz_mm(fmt, line.uvd[j]);
      if (fmt.fy < 0) back.y() = -back.y();
      EXPECT_NEAR((back - expected[j] * 1000.0).norm(), 0.0, 0.01) << name << " joint " << j;  // 3 decimals
    }
    ASSERT_TRUE(r.next(line));  // the frame without an estimate: all zeros
    EXPECT_FALSE(line.name);
    for (const auto& p : line.uvd) EXPECT_EQ(p, Eigen::Vector3d::Zero());
    EXPECT_FALSE(r.next(line));
  }
}

TEST(EvalPublicFormat, BadFilesAreRefusedWithFileAndLine) {
  TempDir dir;
  std::vector<Frame> truth, pred;
  make_frames(16, 3, truth, pred);
  write_lines(dir / "gt.txt", truth);
  PublicScoreOptions o;

  write_lines(dir / "short.txt", {pred[0], pred[1]});
  EXPECT_EQ(error_of([&] { score_public_files(dir / "gt.txt", dir / "short.txt", o); }),
            dir / "gt.txt" + ":3: frame 3 has no line in " + dir / "short.txt" +
                " (2 frames): expected the same number of frames");
  write_lines(dir / "long.txt", {pred[0], pred[1], pred[2], pred[0]});
  EXPECT_NE(error_of([&] { score_public_files(dir / "gt.txt", dir / "long.txt", o); }).find("long.txt:4: frame 4 has no line"),
            std::string::npos);

  Frame missing = pred[1];
  missing.pop_back();
  write_lines(dir / "count.txt", {pred[0], missing, pred[2]});
  EXPECT_EQ(error_of([&] { score_public_files(dir / "gt.txt", dir / "count.txt", o); }),
            dir / "count.txt" + ":2: 45 values, expected 48 (16 joints x u v d)");

  {
    std::ofstream out(dir / "nan.txt");
    for (int l = 0; l < 3; ++l) {
      for (int k = 0; k < 48; ++k) out << (k ? " " : "") << (l == 2 && k == 4 ? "nan" : "1.5");
      out << "\n";
    }
  }
  EXPECT_EQ(error_of([&] { score_public_files(dir / "gt.txt", dir / "nan.txt", o); }),
            dir / "nan.txt" + ":3: value 5 'nan' is not a finite number");

  write_lines(dir / "blank2.txt", {pred[0]});
  {
    std::ofstream out(dir / "blank2.txt", std::ios::app);
    out << "\n";
    for (int k = 0; k < 48; ++k) out << (k ? " " : "") << "2";
    out << "\n";
  }
  EXPECT_NE(error_of([&] { score_public_files(dir / "gt.txt", dir / "blank2.txt", o); }).find("blank2.txt:2: blank line"),
            std::string::npos);

  write_lines(dir / "named_gt.txt", truth, true);
  write_lines(dir / "named_pred.txt", {pred[0], pred[2], pred[1]}, false);
  EXPECT_EQ(error_of([&] { score_public_files(dir / "named_gt.txt", dir / "named_pred.txt", o); }), "");
  {
    std::ofstream out(dir / "other_names.txt");
    for (int l = 0; l < 3; ++l) {
      out << "other_" << l << ".png";
      for (int k = 0; k < 48; ++k) out << " 2";
      out << "\n";
    }
  }
  EXPECT_NE(error_of([&] { score_public_files(dir / "named_gt.txt", dir / "other_names.txt", o); })
                .find("expected the frames in the same order"),
            std::string::npos);
  EXPECT_NE(error_of([&] { score_public_files(dir / "gt.txt", dir / "absent.txt", o); }).find("absent.txt: cannot open"),
            std::string::npos);
  o.format = "mpii";
  EXPECT_NE(error_of([&] { score_public_files(dir / "gt.txt", dir / "gt.txt", o); }).find("expected one of icvl, nyu, msra"),
            std::string::npos);
}

}  // namespace
}  // namespace handforge::estimator
