// The nearest-neighbour fit of thesis §4.1.1 steps 3-5 (annotator/nn/nn_fit.h).
#include <gtest/gtest.h>

#include "annotator/click/centre_offset.h"
#include "annotator/nn/nn_fit.h"
#include "annotator/track/frame_annotator.h"
#include "generator/posedb/pose_database_build.h"
#include "render/hand/kinematics.h"
#include "render/hand/postures.h"
#include "tests/annotator/rendered_hand_fixture.h"
#include "tests/support/error_of.h"

namespace handforge::annotator {
namespace {

generator::PoseEntry entry_of(const render::HandPose& articulation) {
  generator::PoseEntry e;
  e.articulation = articulation;
  const auto joints = render::forward_kinematics(render::make_rest_skeleton(e.shape), articulation).joints;
  e.model_to_canonical = generator::canonical_transform(joints);
  for (int j = 0; j < render::kJointCount; ++j) e.joints[j] = e.model_to_canonical * joints[j];
  return e;
}

const generator::PoseDatabase& small_database() {
  static const generator::PoseDatabase db = [] {
    generator::PoseDatabaseOptions o;
    o.count = 2048;
    o.seed = 3;
    return generator::build_pose_database(o);
  }();
  return db;
}

// Clicks on a rendered frame: every joint at its true pixel, visible as the renderer says.
FrameClicks clicks_of(const render::HandRenderResult& r) {
  FrameClicks c;
  c.frame = "00000000";
  c.where = "test:1";
  for (int j = 0; j < render::kJointCount; ++j) c.joints[j] = Click{r.uvd[j].x(), r.uvd[j].y(), r.visible[j]};
  return c;
}

TEST(TrackNnFit, FindsTheDatabasePoseAFrameWasRenderedFrom) {
  const auto& db = small_database();
  auto& renderer = testing::right_hand_renderer();
  for (int index : {17, 911, 2000}) {
    const render::HandPose pose = render::place_hand(db.articulation(index), render::make_rest_skeleton(db.shape(index)),
                                                     {10, 25, -35}, 0.42);
    const auto r = renderer.render(pose, db.shape(index), testing::icvl_camera());
    ClickObservationOptions co;
    co.centre_offset_m = measure_centre_offsets(renderer.model());
    const ClickObservations obs = observe_clicks(clicks_of(r), r.image.depth, testing::icvl_camera(), co);
    ASSERT_GE(obs.count(JointClick::kVisible), 8);
    NnFitOptions o;
    const NnFitResult nn = nn_fit(db, obs, testing::icvl_camera(), o, "test:1");
    ASSERT_FALSE(nn.candidates.empty());
    // The frame's own pose, or one the visible joints cannot tell from it (the clicks' depth is
    // read off the surface, so a few mm of noise): its joints within a few mm of the truth's.
    const int found = nn.candidates.front().match.index;
    double apart = 0.0;
    for (int j = 0; j < render::kJointCount; ++j) apart += (db.joints(found)[j] - db.joints(index)[j]).norm() / 21;
    EXPECT_TRUE(found == index || apart < 0.004) << found << " vs " << index << ": " << apart * 1000 << " mm apart";
    EXPECT_NEAR(nn.candidates.front().match.transform.scale, 1.0, 0.03);
    // Step 5: occluded joints from the match are where the truth is.
    for (int j = 0; j < render::kJointCount; ++j)
      if (obs.joints[j].kind != JointClick::kVisible) { EXPECT_LT((nn.joints[j] - r.joints[j]).norm(), 0.008) << j; }
    // The placed candidate's pose puts the hand where the frame has it.
    const auto placed = render::forward_kinematics(render::make_rest_skeleton(nn.candidates.front().shape),
                                                   nn.candidates.front().pose).joints;
    EXPECT_LT((placed[render::kMiddleMcp] - r.joints[render::kMiddleMcp]).norm(), 0.008);
  }
}

TEST(TrackNnFit, TiesOnTheVisibleJointsAreBrokenByTheOccludedClicks) {
  // Two poses equal everywhere but the index finger's PIP / DIP: with the index PIP, DIP, tip
  // unclicked or occluded, both match the visible joints exactly.
  render::HandPose a = render::posture("open");
  render::HandPose b = a;
  b.angles[render::kIndexPipFlex] = 1.2;
  b.angles[render::kIndexDipFlex] = 0.8;
  const generator::PoseDatabase db(generator::parametric_skeleton_identity(), {entry_of(a), entry_of(b)});
  const render::HandPose placed_b =
      render::place_hand(b, render::make_rest_skeleton({}), {0, 0, 0}, 0.4);
  const auto truth = render::forward_kinematics(render::make_rest_skeleton({}), placed_b).joints;
  const render::CameraIntrinsics cam = testing::icvl_camera();
  ClickObservations obs;
  for (int j = 0; j < render::kJointCount; ++j) {
    if (j == render::kIndexPip || j == render::kIndexDip || j == render::kIndexTip) continue;
    obs.joints[j].kind = JointClick::kVisible;
    obs.joints[j].xyz = truth[j];
    obs.joints[j].uv = cam.project(truth[j]);
  }
  NnFitOptions o;
  o.k = 2;
  EXPECT_EQ(nn_fit(db, obs, cam, o, "t").candidates.front().match.index, 0);  // exact tie: lower index
  obs.joints[render::kIndexTip].kind = JointClick::kOccluded;
  obs.joints[render::kIndexTip].uv = cam.project(truth[render::kIndexTip]);
  const NnFitResult nn = nn_fit(db, obs, cam, o, "t");
  EXPECT_EQ(nn.candidates.front().match.index, 1);
  EXPECT_TRUE(nn.candidates[1].tie);
  EXPECT_LT(nn.candidates.front().occluded_px, 0.5);
  EXPECT_GT(nn.candidates[1].occluded_px, 5.0);
  EXPECT_LT((nn.joints[render::kIndexTip] - truth[render::kIndexTip]).norm(), 1e-4);
  // Without a tie margin the RMS order stands (the occluded click is then only a tie-breaker).
  o.tie_margin_m = 0.0;
  obs.joints[render::kMiddleTip].xyz += Eigen::Vector3d(0, 0, 1e-6);
  EXPECT_EQ(nn_fit(db, obs, cam, o, "t").candidates.size(), 2u);
}

TEST(TrackNnFit, NnPlusPsoOnAFrameRenderedFromADatabasePoseRecoversThatPose) {
  const auto& db = small_database();
  auto& renderer = testing::right_hand_renderer();
  const int index = 1234;
  const render::HandPose pose = render::place_hand(db.articulation(index), render::make_rest_skeleton(db.shape(index)),
                                                   {-10, 20, 30}, 0.40);
  render::HandRenderOptions ro;
  ro.forearm = render::ForearmParams{0.2, 5, 0};
  ro.background_depth_m = 0.6;
  const auto r = renderer.render(pose, db.shape(index), testing::icvl_camera(), ro);
  FrameClicks clicks = clicks_of(r);
  AnnotateOptions o;
  o.clicks.centre_offset_m = measure_centre_offsets(renderer.model());
  o.fit.swarm.particles = 24;
  o.fit.swarm.generations = 12;
  FrameAnnotator annotator(renderer.model(), renderer.model(), db.shape(index), &db, testing::icvl_camera(), o);
  FrameInput in;
  in.frame = "00000000";
  in.depth = r.image.depth;
  in.clicks = &clicks;
  const auto fit = annotator.fit(in);
  ASSERT_TRUE(fit);
  double error = 0.0;
  for (int j = 0; j < render::kJointCount; ++j) error += (fit->record.xyz_m[j] - r.joints[j]).norm() / render::kJointCount;
  EXPECT_LT(error, 0.005) << error * 1000 << " mm";
  EXPECT_FALSE(fit->record.flagged()) << fit->record.energy.total;
  // The transferred labels are the frame's own where both have the hand.
  int same = 0, both = 0;
  for (int y = 0; y < r.image.labels.rows; ++y)
    for (int x = 0; x < r.image.labels.cols; ++x)
      if (fit->labels(y, x) && r.image.labels(y, x) >= 1 && r.image.labels(y, x) <= 16)
        ++both, same += fit->labels(y, x) == r.image.labels(y, x);
  EXPECT_GT(both, 1000);
  EXPECT_GT(same, 0.85 * both);
}

TEST(TrackNnFit, TrackedFramesUseTheirOwnSwarmAndEvaluateScoresAGivenPose) {
  const auto& db = small_database();
  auto& renderer = testing::right_hand_renderer();
  const int index = 321;
  const render::HandPose pose = render::place_hand(db.articulation(index), render::make_rest_skeleton(db.shape(index)),
                                                   {0, 10, -20}, 0.40);
  const auto r = renderer.render(pose, db.shape(index), testing::icvl_camera(), {});
  AnnotateOptions o;
  o.fit.swarm.particles = 16;
  o.fit.swarm.generations = 6;
  o.tracked_particles = 8;
  o.tracked_generations = 3;
  FrameAnnotator annotator(renderer.model(), renderer.model(), db.shape(index), &db, testing::icvl_camera(), o);
  FrameInput in;
  in.frame = "00000001";
  in.depth = r.image.depth;
  render::HandPose previous = pose;
  previous.translation.x() += 0.005;
  in.previous = previous;
  const auto tracked = annotator.fit(in);  // no clicks: a tracked frame
  ASSERT_TRUE(tracked);
  EXPECT_EQ(tracked->record.source, "tracked");
  EXPECT_EQ(tracked->fit.generations, 3);
  EXPECT_LE(tracked->fit.evaluations, 8 * 4 + 2);  // the swarm, the seed and the final pose

  // evaluate: the record of a given pose without a search; the truth scores better than a pose 2 cm off.
  in.previous.reset();
  const FrameFit at_truth = annotator.evaluate(in, pose);
  render::HandPose off = pose;
  off.translation.y() += 0.02;
  const FrameFit at_off = annotator.evaluate(in, off);
  EXPECT_TRUE(at_truth.record.pose == pose);
  for (int j = 0; j < render::kJointCount; ++j) EXPECT_LT((at_truth.record.xyz_m[j] - r.joints[j]).norm(), 1e-9);
  EXPECT_LT(at_truth.record.energy.depth, 2.0);
  EXPECT_GT(at_off.record.energy.depth, 3.0 * at_truth.record.energy.depth + 1.0);
  EXPECT_FALSE(at_truth.record.flagged());
  EXPECT_GT(cv::countNonZero(at_truth.labels), 1000);
}

TEST(TrackNnFit, TooFewVisibleClicksAreAClearError) {
  ClickObservations obs;
  obs.joints[0].kind = JointClick::kVisible;
  obs.joints[0].xyz = {0, 0, 0.4};
  obs.joints[5].kind = JointClick::kVisible;
  obs.joints[5].xyz = {0, -0.05, 0.4};
  EXPECT_EQ(handforge::testing::error_of([&] { nn_fit(small_database(), obs, testing::icvl_camera(), {}, "clicks.jsonl:3"); }),
            "clicks.jsonl:3: 2 visible clicks with depth, the pose database match needs at least 3");
}

}  // namespace
}  // namespace handforge::annotator
