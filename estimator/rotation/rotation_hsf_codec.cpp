// The hsf-rotation model payload (layout: rotation_clustered_hsf.h).
#include "core/error.h"
#include "estimator/model_file/binary_writer.h"
#include "estimator/model_file/forest_codec.h"
#include "estimator/rotation/rotation_clustered_hsf.h"

namespace handforge::estimator {

namespace {
constexpr uint32_t kRotationHsfVersion = 1;
}  // namespace

std::vector<uint8_t> RotationClusteredHsf::encode() const {
  BinaryWriter w;
  w.u32(kRotationHsfVersion);
  w.str(training_json_);
  w.u32(static_cast<uint32_t>(clusters_.size()));
  for (const Eigen::Quaterniond& q : clusters_.centres())
    for (double v : {q.w(), q.x(), q.y(), q.z()}) w.f64(v);
  write_forest(w, classifier_.forest());
  for (const auto& f : forests_) {
    const std::vector<uint8_t> part = f->encode();
    w.bytes().insert(w.bytes().end(), part.begin(), part.end());
  }
  return std::move(w.bytes());
}

std::unique_ptr<RotationClusteredHsf> RotationClusteredHsf::decode(BinaryReader& r) {
  const uint32_t version = r.u32("hsf-rotation version");
  if (version != kRotationHsfVersion)
    r.fail("hsf-rotation model version " + std::to_string(version) + ", this build reads " +
           std::to_string(kRotationHsfVersion));
  std::string training = r.str("training record");
  const int k = static_cast<int>(r.in_range(r.u32("rotation clusters"), 2, RotationClusters::kMaxClusters, "rotation clusters"));
  std::vector<Eigen::Quaterniond> centres(static_cast<size_t>(k));
  for (Eigen::Quaterniond& q : centres) {
    const double w = r.f64("rotation centre"), x = r.f64("rotation centre"), y = r.f64("rotation centre"),
                 z = r.f64("rotation centre");
    q = Eigen::Quaterniond(w, x, y, z);
  }
  Forest classifier = read_forest(r, static_cast<size_t>(k));
  std::vector<std::unique_ptr<HierarchicalSamplingForest>> forests;
  for (int c = 0; c < k; ++c) forests.push_back(HierarchicalSamplingForest::decode_part(r));
  r.expect_end();
  try {  // centres, classifier leaves, cameras and shapes are checked by the constructors
    return std::make_unique<RotationClusteredHsf>(RotationClusters(std::move(centres)),
                                                  RotationClassifier(std::move(classifier), k), std::move(forests),
                                                  std::move(training));
  } catch (const Error& e) {
    r.fail(e.what());
  }
}

}  // namespace handforge::estimator
