#include "estimator/str/str_training_set.h"

#include <string>

#include "core/error.h"
#include "estimator/str/viewpoint.h"

namespace handforge::estimator {

void StrTrainingSet::validate() const {
  set.validate();
  const size_t n = set.samples.size();
  const auto sized = [&](size_t got, size_t want, const char* field) {
    if (got != want)
      throw Error(std::string("STR training set: ") + field + " has " + std::to_string(got) + " entries, expected " +
                  std::to_string(want));
  };
  sized(domain.size(), n, "domain");
  sized(viewpoint.size(), n, "viewpoint");
  sized(partner.size(), n, "partner");
  sized(appearance.size(), n * kAppearanceDims, "appearance");
  for (size_t s = 0; s < n; ++s) {
    if (viewpoint[s] >= kViewpoints)
      throw Error("STR training set: sample " + std::to_string(s) + " viewpoint " + std::to_string(viewpoint[s]) +
                  ", expected < " + std::to_string(kViewpoints));
    const int32_t p = partner[s];
    if (p == kNoPartner) continue;
    if (p < 0 || static_cast<size_t>(p) >= n || partner[p] != static_cast<int32_t>(s) ||
        real(static_cast<uint32_t>(s)) == real(static_cast<uint32_t>(p)) || !labelled(static_cast<uint32_t>(s)))
      throw Error("STR training set: sample " + std::to_string(s) + " partner " + std::to_string(p) +
                  ", expected a mutual real-synthetic pair of labelled patches");
  }
}

}  // namespace handforge::estimator
