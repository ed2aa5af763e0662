// handforge posedb build: samples N poses and writes them as a pose database file.
#include <iostream>

#include "annotator/track/subject_shape.h"
#include "apps/verb.h"
#include "generator/posedb/pose_database_build.h"
#include "generator/posedb/pose_database_file.h"

namespace handforge::apps {
namespace {

using namespace handforge::generator;

struct PosedbBuildArgs {
  PoseDatabaseOptions options;
  std::string shape_file;
  std::string out;
  bool quiet = false;
};

const Verb posedb_build_verb("posedb build", [](CLI::App& posedb) {
  auto a = std::make_shared<PosedbBuildArgs>();
  auto* build = posedb.add_subcommand(
      "build",
      "Sample COUNT collision-free poses within the joint limits (pose i depends on the seed and i only, so "
      "the file is the same at any thread count), pose them with the reference hand (or sampled shapes) and "
      "store the 21 joints in the canonical wrist frame with the angles and shape (docs/annotator.md).");
  build->add_option("--count", a->options.count, "Number of poses (the thesis used 65K)")
      ->default_val(a->options.count);
  build->add_option("--sampler", a->options.pose.sampler,
                    "bending (one bending parameter per finger, §5.6.1) | uniform (each angle within its limits) | "
                    "postures (named postures perturbed) | FILE.jsonl (one pose JSON per line)")
      ->default_val(a->options.pose.sampler);
  build->add_option("--seed", a->options.seed, "Run seed")->default_val(a->options.seed);
  auto* vary = build->add_flag("--vary-shape", a->options.vary_shape,
                               "Each pose draws its own hand shape (Lee et al. 2009 ranges) instead of the reference hand");
  build->add_option("--shape", a->shape_file,
                    "Pose every entry with the subject's hand instead of the reference hand: a shape JSON (as render "
                    "--shape takes) or annotate fit's annotations (.jsonl), whose frames share the shape the fit "
                    "measured; a database in the subject's proportions refines STR's joints better "
                    "(docs/reproduction/str.md)")
      ->excludes(vary);
  build->add_option("--model", a->options.model,
                    "Hand model whose skeleton poses the joints (default: the parametric skeleton); a rig makes a "
                    "database that only fits with that rig accept");
  build->add_flag("--no-collision-check", [a](int64_t) { a->options.pose.reject_collisions = false; },
                  "Keep self-intersecting poses (default: re-draw them)");
  build->add_option("--out", a->out, "Output file (written atomically)")->required();
  build->add_flag("--quiet", a->quiet, "No progress bar");
  build->callback([a] {
    a->options.progress = !a->quiet;
    if (!a->shape_file.empty()) a->options.fixed_shape = annotator::read_subject_shape(a->shape_file);
    PoseDatabaseSummary summary;
    const PoseDatabase db = build_pose_database(a->options, &summary);
    write_pose_database(db, a->out);
    std::cout << a->out << ": " << summary.brief_report() << "\n";
  });
});

}  // namespace
}  // namespace handforge::apps
