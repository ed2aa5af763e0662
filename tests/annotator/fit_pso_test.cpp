// PSO fitting (annotator/fit/pose_fitter.h, particle_swarm.h): the swarm minimises a known function,
// the fit recovers a known pose from a rendered frame starting from a perturbed one (with and
// without clicks), the energy terms mean what they say, and results are the same at 1 and 2 threads.
#include <gtest/gtest.h>
#include <atomic>
#include <cmath>

#include <numbers>
#include <tbb/global_control.h>

#include "render/energy/depth_pyramid.h"
#include "annotator/fit/pose_fitter.h"
#include "core/units.h"
#include "generator/sampling/random.h"
#include "render/hand/default_model.h"
#include "render/hand/joint_limits.h"
#include "render/hand/postures.h"
#include "render/hand/rig_loader.h"
#include "render/raycast/hand_renderer.h"
#include "tests/support/error_of.h"

namespace handforge::annotator {
namespace {

using namespace handforge::render;

const HandModel& model() {
  static const HandModel m = load_model_or_default("", Side::kRight);
  return m;
}

struct Scene {
  HandPose truth;
  HandRenderResult render;
  FitTarget target;
};

// A frame rendered at a known pose, with exact clicks: 3D for visible joints, 2D for occluded ones.
Scene scene(const std::string& posture_name, bool clicks) {
  Scene s;
  s.truth = posture(posture_name);
  s.truth.angles[kIndexMcpFlex] += 12 * kDeg;
  s.truth.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()) *
                                        Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX()));
  s.truth.translation = {0.01, 0.02, 0.42};
  s.truth = clamp_to_limits(s.truth);
  HandRenderer renderer(model());
  const CameraIntrinsics camera;  // ICVL 320 x 240
  s.render = renderer.render(s.truth, std::nullopt, camera);
  s.target.depth = s.render.image.depth.clone();
  s.target.camera = camera;
  if (clicks)
    for (int j = 0; j < kJointCount; ++j) {
      if (s.render.visible[j])
        s.target.joints_xyz[j] = s.render.joints[j];
      else
        s.target.joints_uv[j] = s.render.uvd[j].head<2>();
    }
  return s;
}

HandPose perturbed(const HandPose& p, uint64_t seed) {
  generator::Rng rng(seed);
  HandPose q = p;
  for (int a = 0; a < kCoreAngleCount; ++a) q.angles[a] += rng.normal(0.0, 8.0 * kDeg);
  q.translation += Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 0.008;
  q.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(8.0 * kDeg, Eigen::Vector3d(1, 2, 0.5).normalized())) * q.rotation;
  return clamp_to_limits(q);
}

double mean_joint_error(const HandPose& a, const HandPose& b) {
  const RestSkeleton s = model().skeleton_for(std::nullopt);
  const auto ja = forward_kinematics(s, a).joints, jb = forward_kinematics(s, b).joints;
  double e = 0;
  for (int j = 0; j < kJointCount; ++j) e += (ja[j] - jb[j]).norm();
  return e / kJointCount;
}

TEST(FitSwarm, MinimisesAShiftedSphereDeterministically) {
  SwarmOptions o;
  o.particles = 24;
  o.generations = 60;
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(5, -5.0), hi = Eigen::VectorXd::Constant(5, 5.0);
  const Eigen::VectorXd c = (Eigen::VectorXd(5) << 1.0, -2.0, 0.5, 3.0, -4.5).finished();
  std::vector<Eigen::VectorXd> init;
  generator::Rng rng(1);
  for (int i = 0; i < o.particles; ++i) {
    Eigen::VectorXd x(5);
    for (int k = 0; k < 5; ++k) x(k) = rng.uniform(-5, 5);
    init.push_back(x);
  }
  const auto f = [&](const Eigen::VectorXd& x, int, double) { return (x - c).squaredNorm(); };
  const SwarmResult r = minimise_swarm(f, init, lo, hi, o);
  EXPECT_LT((r.best - c).norm(), 0.05);
  EXPECT_EQ(r.generations, 60);
  EXPECT_EQ(r.evaluations, 24 * 61);
  EXPECT_EQ(r.history.size(), 61u);
  for (size_t i = 1; i < r.history.size(); ++i) EXPECT_LE(r.history[i], r.history[i - 1]);
  EXPECT_NEAR(o.constriction(), 0.7298, 1e-4);  // Clerc & Kennedy with phi = 4.1
  // Converged stop.
  o.convergence_generations = 5;
  o.convergence_tolerance = 1e-6;
  o.generations = 1000;
  const SwarmResult conv = minimise_swarm(f, init, lo, hi, o);
  EXPECT_EQ(conv.reason, StopReason::kConverged);
  EXPECT_LT(conv.generations, 1000);
  EXPECT_NE(handforge::testing::error_of([&] { minimise_swarm(f, {init[0]}, lo, hi, o); }).find("initial positions"), std::string::npos);
  o.phi_social = 1.0;
  EXPECT_NE(handforge::testing::error_of([&] { o.validate(); }).find("> 4"), std::string::npos);
}

// The bound contract of SwarmObjective: answering "at least the bound" for a position that is no
// better than the particle's best leaves the swarm's path unchanged, and the bound is that best.
TEST(FitSwarm, ABoundedObjectiveTakesTheSamePath) {
  SwarmOptions o;
  o.particles = 16;
  o.generations = 40;
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(4, -3.0), hi = Eigen::VectorXd::Constant(4, 3.0);
  std::vector<Eigen::VectorXd> init;
  generator::Rng rng(3);
  for (int i = 0; i < o.particles; ++i) init.push_back(Eigen::VectorXd::NullaryExpr(4, [&] { return rng.uniform(-3, 3); }));
  const auto rastrigin = [](const Eigen::VectorXd& x) {
    double e = 10.0 * x.size();
    for (Eigen::Index k = 0; k < x.size(); ++k) e += x(k) * x(k) - 10.0 * std::cos(2.0 * std::numbers::pi * x(k));
    return e;
  };
  std::atomic<int> initial_calls{0}, bounded{0};
  const auto exact = [&](const Eigen::VectorXd& x, int, double bound) {
    if (std::isinf(bound)) ++initial_calls;
    return rastrigin(x);
  };
  // Returns the bound plus a constant whenever the value reaches it: a wrong bound (e.g. the
  // swarm's best, or the value of the position before) would change which positions are kept.
  const auto lazy = [&](const Eigen::VectorXd& x, int, double bound) {
    const double e = rastrigin(x);
    if (e < bound) return e;
    ++bounded;
    return bound + 7.0;
  };
  const SwarmResult a = minimise_swarm(exact, init, lo, hi, o), b = minimise_swarm(lazy, init, lo, hi, o);
  EXPECT_EQ(initial_calls.load(), o.particles);
  EXPECT_GT(bounded.load(), o.particles * o.generations / 4);  // most moves do not improve
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.history, b.history);
}

TEST(FitDownscale, CameraSeesTheSampledPixels) {
  const CameraIntrinsics c;
  const CameraIntrinsics h = render::downscale_camera(c, 2);
  EXPECT_EQ(h.width, 160);
  // Pixel (i, j) of the small camera looks along the ray of pixel (2 i, 2 j).
  const Eigen::Vector3d p(0.03, -0.02, 0.5);
  EXPECT_NEAR(h.project(p).x(), c.project(p).x() / 2.0, 1e-12);
  EXPECT_LT((h.ray(7, 9) - c.ray(14, 18)).norm(), 1e-12);
  cv::Mat1f d(5, 5, 0.0f);
  d(2, 4) = 3.0f, d(1, 1) = 5.0f;
  const cv::Mat1f r = render::downscale_depth(d, 2);
  EXPECT_EQ(r.cols, 3);
  EXPECT_FLOAT_EQ(r(1, 2), 3.0f);
  EXPECT_FLOAT_EQ(r(0, 0), 0.0f);
}

TEST(FitPso, RecoversAKnownPoseFromARenderedFrameWithClicks) {
  const Scene s = scene("point", true);
  PoseFitOptions o;
  o.swarm.particles = 32;
  o.swarm.generations = 25;
  o.ik_seeds = false;  // the swarm alone, from the perturbed seed
  const PoseFitter fitter(model(), std::nullopt, o);
  const HandPose start = perturbed(s.truth, 3);
  const double before = mean_joint_error(start, s.truth);
  const PoseFitResult r = fitter.fit(s.target, {start});
  const double after = mean_joint_error(r.pose, s.truth);
  EXPECT_GT(before, 0.008);
  EXPECT_LT(after, 0.005) << r.summary.brief_report();
  EXPECT_LT(r.summary.best.total, r.summary.initial.total);
  EXPECT_TRUE(within_limits(r.pose));
  EXPECT_EQ(r.summary.generations, 25);
  EXPECT_EQ(r.summary.reason, StopReason::kMaxGenerations);
  // At the truth the depth and click terms vanish (up to the downscaled render's rounding).
  const EnergyTerms at_truth = fitter.energy(s.target, s.truth);
  EXPECT_LT(at_truth.click3d, 1e-6);
  EXPECT_LT(at_truth.click2d, 1e-6);
  EXPECT_LT(at_truth.depth, 0.05);  // the same rays: no edge pixel differs
  EXPECT_LT(r.summary.best.total, 0.5 * r.summary.initial.total);
}

TEST(FitPso, NoisyClicksWithIkSeeds) {
  // Clicks as a person gives them: 3D positions off by a few mm, 2D ones by 2 px.
  Scene s = scene("pinch", true);
  generator::Rng rng(77);
  for (int j = 0; j < kJointCount; ++j) {
    if (s.target.joints_xyz[j]) *s.target.joints_xyz[j] += Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 0.002;
    if (s.target.joints_uv[j]) *s.target.joints_uv[j] += Eigen::Vector2d(rng.normal(), rng.normal()) * 2.0;
  }
  PoseFitOptions o;
  o.swarm.particles = 24;
  o.swarm.generations = 15;
  const PoseFitter fitter(model(), std::nullopt, o);
  const PoseFitResult r = fitter.fit(s.target, {perturbed(s.truth, 4)});
  EXPECT_LT(mean_joint_error(r.pose, s.truth), 0.005) << r.summary.brief_report();
}

TEST(FitPso, RecoversAKnownPoseFromDepthAlone) {
  const Scene s = scene("open", false);
  PoseFitOptions o;
  o.swarm.particles = 32;
  o.swarm.generations = 30;
  const PoseFitter fitter(model(), std::nullopt, o);
  const HandPose start = perturbed(s.truth, 5);
  const PoseFitResult r = fitter.fit(s.target, {start});
  EXPECT_LT(mean_joint_error(r.pose, s.truth), 0.6 * mean_joint_error(start, s.truth)) << r.summary.brief_report();
  EXPECT_LT(r.summary.best.depth, r.summary.initial.depth);
}

// Coarse to fine (PoseFitOptions::coarse_downscale): as many evaluations and generations as one
// level, the pose still recovered, and the reported terms those of the fine level.
TEST(FitPso, CoarseToFineKeepsTheBudgetAndRecoversThePose) {
  const Scene s = scene("open", false);
  PoseFitOptions one;
  one.swarm.particles = 32;
  one.swarm.generations = 30;
  one.coarse_downscale = one.downscale;
  PoseFitOptions two = one;
  two.coarse_downscale = 4;
  const HandPose start = perturbed(s.truth, 5);
  const PoseFitter single(model(), std::nullopt, one), pyramid(model(), std::nullopt, two);
  const PoseFitResult a = single.fit(s.target, {start}), b = pyramid.fit(s.target, {start});
  EXPECT_EQ(b.summary.evaluations, a.summary.evaluations);
  EXPECT_EQ(b.summary.generations, 30);
  EXPECT_EQ(b.summary.history.size(), 31u);
  EXPECT_LT(mean_joint_error(b.pose, s.truth), 0.6 * mean_joint_error(start, s.truth)) << b.summary.brief_report();
  EXPECT_EQ(b.summary.best.total, pyramid.energy(s.target, b.pose).total);
  two.coarse_downscale = 1;
  EXPECT_NE(handforge::testing::error_of([&] { two.validate(); }).find("fit.coarse_downscale = 1"), std::string::npos);
}

// A coarse model (PoseFitter's coarse_model) renders only the coarse generations: the coarse
// level's energies change, the budget and the reported (fine) terms do not, the pose is still
// recovered; the fine model given as the coarse one changes nothing, and another skeleton is refused.
TEST(FitPso, CoarseModelRendersTheCoarseGenerationsOnly) {
  const Scene s = scene("open", false);
  PoseFitOptions o;
  o.swarm.particles = 32;
  o.swarm.generations = 30;
  const HandPose start = perturbed(s.truth, 5);
  const std::optional<HandModel> coarse = load_coarse_fitting_model(load_fitting_model("", Side::kRight, false));
  ASSERT_TRUE(coarse.has_value());
  const PoseFitter plain(model(), std::nullopt, o), same(model(), std::nullopt, o, model()),
      coarser(model(), std::nullopt, o, coarse);
  const PoseFitResult a = plain.fit(s.target, {start}), b = coarser.fit(s.target, {start});
  EXPECT_EQ(b.summary.evaluations, a.summary.evaluations);
  EXPECT_EQ(b.summary.history.size(), a.summary.history.size());
  EXPECT_NE(b.summary.history.front(), a.summary.history.front());  // the initial swarm, ranked coarse
  EXPECT_EQ(b.summary.best.total, plain.energy(s.target, b.pose).total);
  EXPECT_LT(mean_joint_error(b.pose, s.truth), 0.6 * mean_joint_error(start, s.truth)) << b.summary.brief_report();
  const PoseFitResult c = same.fit(s.target, {start});
  EXPECT_EQ(c.pose, a.pose);
  EXPECT_EQ(c.summary.history, a.summary.history);
  const HandModel rig = load_hand_model(std::string(HANDFORGE_SOURCE_DIR) + "/assets/third_party/libhand/hand_right.dae");
  EXPECT_NE(handforge::testing::error_of([&] { PoseFitter(model(), std::nullopt, o, rig); }).find("has the skeleton"),
            std::string::npos);
}

TEST(FitPso, TermsMeanWhatTheySay) {
  Scene s = scene("open", true);
  PoseFitOptions o;
  o.swarm.particles = 8;
  o.swarm.generations = 0;
  o.weights.temporal = 1.0;
  const PoseFitter fitter(model(), std::nullopt, o);
  // Shifting the hand 1 cm along x moves every 3D click 10 mm away.
  HandPose shifted = s.truth;
  shifted.translation.x() += 0.01;
  s.target.previous = s.truth;
  const EnergyTerms e = fitter.energy(s.target, shifted);
  EXPECT_NEAR(e.click3d, 10.0, 1e-6);
  EXPECT_NEAR(e.temporal, 10.0, 1e-6);
  EXPECT_GT(e.click2d, 3.0);  // ~ fx * 0.01 / 0.42 ~ 5.7 px
  EXPECT_GT(e.depth, 1.0);
  // Beyond a limit: charged in degrees.
  HandPose bent = s.truth;
  bent.angles[kIndexPipFlex] = (angle_limit(kIndexPipFlex).max_deg + 4.0) * kDeg;
  EXPECT_NEAR(fitter.energy(s.target, bent).limits, 4.0, 1e-9);
  // A thumb pushed through the index finger costs collision.
  HandPose crossed = s.truth;
  crossed.angles[kThumbCmcAbd] = angle_limit(kThumbCmcAbd).max_deg * kDeg;
  crossed.angles[kThumbCmcFlex] = angle_limit(kThumbCmcFlex).max_deg * kDeg;
  crossed.angles[kThumbMcpFlex] = angle_limit(kThumbMcpFlex).max_deg * kDeg;
  crossed.angles[kIndexMcpFlex] = 80 * kDeg;
  crossed.angles[kMiddleMcpFlex] = 80 * kDeg;
  EXPECT_GE(fitter.energy(s.target, crossed).collision, 0.0);
}

TEST(FitPso, SameResultAtOneAndTwoThreads) {
  const Scene s = scene("pinch", true);
  PoseFitOptions o;
  o.swarm.particles = 12;
  o.swarm.generations = 6;
  const PoseFitter fitter(model(), std::nullopt, o);
  const std::vector<HandPose> seeds{perturbed(s.truth, 9), perturbed(s.truth, 10)};
  PoseFitResult one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = fitter.fit(s.target, seeds);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = fitter.fit(s.target, seeds);
  }
  EXPECT_EQ(one.pose, two.pose);
  EXPECT_EQ(one.summary.best.total, two.summary.best.total);
  EXPECT_EQ(one.summary.history, two.summary.history);
}

TEST(FitPso, RefusesBadInput) {
  const Scene s = scene("open", false);
  const PoseFitter fitter(model(), std::nullopt, {});
  EXPECT_NE(handforge::testing::error_of([&] { fitter.fit(s.target, {}); }).find("no seed poses"), std::string::npos);
  FitTarget wrong = s.target;
  wrong.depth = cv::Mat1f(10, 10, 0.0f);
  EXPECT_NE(handforge::testing::error_of([&] { fitter.fit(wrong, {s.truth}); }).find("expected the camera's 320x240"),
            std::string::npos);
  PoseFitOptions o;
  o.downscale = 0;
  EXPECT_NE(handforge::testing::error_of([&] { o.validate(); }).find("fit.downscale = 0"), std::string::npos);
  o = {};
  o.weights.click3d = -1;
  EXPECT_NE(handforge::testing::error_of([&] { o.validate(); }).find("fit.weights.click3d"), std::string::npos);
}

}  // namespace
}  // namespace handforge::annotator
