#include "estimator/registry/load_estimator.h"

#include "core/error.h"
#include "estimator/baselines/holistic_forest.h"
#include "estimator/baselines/mean_pose.h"
#include "estimator/baselines/patch_forest.h"
#include "estimator/hsf/hierarchical_sampling_forest.h"
#include "estimator/lrf/latent_regression_forest.h"
#include "estimator/model_file/binary_reader.h"
#include "estimator/model_file/model_file.h"
#include "estimator/model_file/model_shard.h"
#include "estimator/rotation/rotation_clustered_hsf.h"
#include "estimator/str/str_forest.h"

namespace handforge::estimator {

namespace {

using Decoder = std::unique_ptr<Estimator> (*)(BinaryReader&);

struct KindEntry {
  const char* kind;
  Decoder decode;
};

// Explicit table (not self-registration): static libraries drop unreferenced registrars.
const KindEntry kKinds[] = {
    {"holistic", [](BinaryReader& r) -> std::unique_ptr<Estimator> { return HolisticForest::decode(r); }},
    {"patch", [](BinaryReader& r) -> std::unique_ptr<Estimator> { return PatchForest::decode(r); }},
    {"lrf", [](BinaryReader& r) -> std::unique_ptr<Estimator> { return LatentRegressionForest::decode(r); }},
    {"mean-pose", [](BinaryReader& r) -> std::unique_ptr<Estimator> { return MeanPoseEstimator::decode(r); }},
    {"hsf", [](BinaryReader& r) -> std::unique_ptr<Estimator> { return HierarchicalSamplingForest::decode(r); }},
    {"str", [](BinaryReader& r) -> std::unique_ptr<Estimator> { return StrForest::decode(r); }},
    {"hsf-rotation", [](BinaryReader& r) -> std::unique_ptr<Estimator> { return RotationClusteredHsf::decode(r); }},
};

}  // namespace

std::vector<std::string> estimator_kinds() {
  std::vector<std::string> k;
  for (const KindEntry& e : kKinds) k.push_back(e.kind);
  return k;
}

std::unique_ptr<Estimator> load_estimator(const std::string& path) {
  const ModelFile file = read_model_file(path);
  for (const KindEntry& e : kKinds)
    if (file.kind == e.kind) {
      BinaryReader r(file.payload, path);
      return e.decode(r);
    }
  refuse_model_shard(path, file.kind);
  if (file.kind == "segmentation")
    throw Error(path + ": a segmentation model, not a pose estimator (load it with load_segmenter)");
  std::string known;
  for (const KindEntry& e : kKinds) known += (known.empty() ? "" : ", ") + std::string(e.kind);
  throw Error(path + ": model kind \"" + file.kind + "\", expected one of " + known);
}

}  // namespace handforge::estimator
