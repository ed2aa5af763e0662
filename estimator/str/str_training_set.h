#pragma once
// The STR forest's training data D = {R_l, R_u, S} (thesis eq. 5.1, §5.4.1): patches sampled at
// random hand pixels of synthetic frames S (labelled), of labelled real frames R_l and of
// unlabelled real frames R_u, with the real-synthetic association Psi (eq. 5.2) between a patch of
// a labelled real frame and the patch at the same pixel of that frame's synthetic re-render.
//
// The generic TrainingSet holds the images, the sample points, the part labels (0..15) and the
// joint targets of every labelled patch; an unlabelled patch has weight 0 there, so the leaf models
// (part histogram, offset votes) count L = {R_l, S} only, as eq. 3.2 / 3.5 do in the thesis. Next
// to it, per patch: its domain, its viewpoint label (viewpoint.h; L only), its partner in Psi and
// its appearance for Q_u (eq. 5.4).
#include <cstdint>
#include <vector>

#include "estimator/forest/training_set.h"

namespace handforge::estimator {

enum class StrDomain : uint8_t { kSynthetic = 0, kRealLabelled = 1, kRealUnlabelled = 2 };

// A patch's appearance (eq. 5.4 compares "vectorised local patches"): the depth at a 4 x 4 grid
// spanning +-kAppearanceRadiusM around the pixel (m at the pixel's depth, as the features), minus
// the pixel's depth, clamped to +-kAppearanceClampM so that background probes do not dominate.
inline constexpr int kAppearanceGrid = 4;
inline constexpr int kAppearanceDims = kAppearanceGrid * kAppearanceGrid;
inline constexpr float kAppearanceRadiusM = 0.04f;  // an 8 cm patch, the thesis' 64 x 64 px at ~0.3 m
inline constexpr float kAppearanceClampM = 0.1f;
inline constexpr int32_t kNoPartner = -1;

// out: kAppearanceDims floats.
template <class Image>
void patch_appearance(const Image& image, const FeaturePoint& p, float depth_m, float* out) {
  for (int i = 0; i < kAppearanceGrid; ++i)
    for (int j = 0; j < kAppearanceGrid; ++j) {
      const float du = kAppearanceRadiusM * (2.0f * (j + 0.5f) / kAppearanceGrid - 1.0f);
      const float dv = kAppearanceRadiusM * (2.0f * (i + 0.5f) / kAppearanceGrid - 1.0f);
      const float z = image.at(probe_pixel(p.u, du, p.px_per_m_u), probe_pixel(p.v, dv, p.px_per_m_v));
      const float d = z - depth_m;
      out[i * kAppearanceGrid + j] = d > kAppearanceClampM ? kAppearanceClampM : (d < -kAppearanceClampM ? -kAppearanceClampM : d);
    }
}

struct StrTrainingSet {
  TrainingSet set;
  std::vector<StrDomain> domain;    // per sample
  std::vector<uint16_t> viewpoint;  // per sample, 0..kViewpoints-1 (0 on R_u, never read)
  std::vector<int32_t> partner;     // per sample: the other patch of its pair in Psi, or kNoPartner
  std::vector<float> appearance;    // per sample kAppearanceDims floats

  bool labelled(uint32_t s) const { return domain[s] != StrDomain::kRealUnlabelled; }
  bool real(uint32_t s) const { return domain[s] != StrDomain::kSynthetic; }
  // Throws Error naming the field when sizes disagree, a partner is not mutual or a pair does not
  // join a real and a synthetic patch.
  void validate() const;
};

}  // namespace handforge::estimator
