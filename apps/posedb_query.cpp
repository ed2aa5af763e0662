// handforge posedb query: the k nearest database poses to observed 3D joints.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "apps/verb.h"
#include "generator/posedb/joints_file.h"
#include "generator/posedb/pose_database_file.h"

namespace handforge::apps {
namespace {

using namespace handforge::generator;

struct QueryArgs {
  std::string db, joints;
  PoseQueryOptions options;
  double fixed_scale = 0.0;
  bool json = false;
};

const Verb posedb_query_verb("posedb query", [](CLI::App& posedb) {
  auto a = std::make_shared<QueryArgs>();
  auto* query = posedb.add_subcommand(
      "query",
      "The K database poses nearest to the observed joints in FILE over the joints it lists (any subset, at "
      "least 3), each aligned by its best similarity transform (rotation, translation and scale; Umeyama "
      "1991); distance = RMS residual after alignment. Exact: the same answer as aligning every pose.");
  query->add_option("DB", a->db, "Pose database file (handforge posedb build)")->required();
  query->add_option("--joints", a->joints,
                    "JSON file {\"side\": \"right\", \"joints_m\": {\"wrist\": [x, y, z], ...}} (metres, camera frame; "
                    "joints not listed are unobserved)")
      ->required();
  query->add_option("-k", a->options.k, "Neighbours to return")->default_val(a->options.k);
  query->add_option("--fixed-scale", a->fixed_scale,
                    "Do not fit the scale: observed size / database size is this factor (e.g. from a starting-pose "
                    "frame); default: fitted");
  query->add_flag("--json", a->json, "Print the matches as JSON (with angles, shape and the placed pose)");
  query->callback([a] {
    const PoseDatabase db = read_pose_database(a->db);
    const ObservedJoints obs = read_observed_joints(a->joints);
    a->options.side = obs.side;
    if (a->fixed_scale != 0.0) {
      a->options.scale = ScaleMode::kFixed;
      a->options.fixed_scale = a->fixed_scale;
    }
    PoseQueryStats stats;
    const auto start = std::chrono::steady_clock::now();
    const std::vector<PoseMatch> matches = db.nearest(obs.xyz, obs.mask, a->options, &stats);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (a->json) {
      std::cout << pose_matches_to_json(db, matches, obs.side).dump(2) << "\n";
      return;
    }
    std::printf("%d poses, %d observed joints: %lld aligned exactly, %.2f ms\n", db.size(), mask_count(obs.mask),
                static_cast<long long>(stats.verified), ms);
    std::printf("%4s %8s %9s %7s\n", "rank", "index", "rms_mm", "scale");
    for (size_t r = 0; r < matches.size(); ++r)
      std::printf("%4zu %8d %9.3f %7.4f\n", r + 1, matches[r].index, matches[r].rms_m * 1000.0,
                  matches[r].transform.scale);
  });
});

}  // namespace
}  // namespace handforge::apps
