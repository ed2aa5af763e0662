// handforge model refine: fits the kinematic refinement of a trained STR model to a pose database
// (estimator/str/kinematic_refinement.h, eq. 5.10-5.15) and writes the model with it; the trees are
// kept, so another database or other refinement options cost seconds, not a training run.
#include <cstdio>

#include "apps/refinement_options.h"
#include "apps/verb.h"
#include "core/error.h"
#include "estimator/registry/load_estimator.h"
#include "estimator/str/str_forest.h"
#include "generator/posedb/pose_database_file.h"

namespace handforge::apps {
namespace {

struct ModelRefineArgs {
  std::string model, posedb, out;
  estimator::RefinementOptions refinement;
};

const Verb model_refine_verb("model refine", [](CLI::App& model) {
  auto a = std::make_shared<ModelRefineArgs>();
  auto* refine = model.add_subcommand(
      "refine",
      "Fit the kinematic refinement of an STR model (train --kind str) to a pose database (handforge posedb build; "
      "e.g. one in the subject's proportions, posedb build --shape) and write the model with it to OUT. The trees "
      "are kept: the result is the bytes train --kind str --posedb POSEDB with the same refinement options writes.");
  refine->add_option("MODEL", a->model, "STR model file")->required();
  refine->add_option("--posedb", a->posedb, "Pose database whose per-viewpoint GMMs refine the joints (eq. 5.10-5.15)")
      ->required();
  add_refinement_options(*refine, a->refinement, "");
  refine->add_option("--out", a->out, "Model file to write (atomically; may be MODEL)")->required();
  refine->callback([a] {
    a->refinement.validate();
    const generator::PoseDatabase db = generator::read_pose_database(a->posedb);
    std::unique_ptr<estimator::Estimator> loaded = estimator::load_estimator(a->model);
    auto* str = dynamic_cast<estimator::StrForest*>(loaded.get());
    if (!str) throw Error(a->model + ": a " + loaded->kind() + " model, expected an str model (train --kind str)");
    str->set_refinement(estimator::KinematicModel::fit(db, a->refinement), a->posedb);
    str->save(a->out);
    std::printf("wrote %s: kinematic refinement, %d-component GMMs of %d poses (%s)\n", a->out.c_str(),
                a->refinement.components, db.size(), a->posedb.c_str());
  });
});

}  // namespace
}  // namespace handforge::apps
