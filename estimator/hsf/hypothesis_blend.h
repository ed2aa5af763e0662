#pragma once
// HSO's estimate as a weighted mean of its hypotheses (HsoOptions::blend): a soft version of
// Algorithm 9's argmin over the golden energy (eq. 7.2). Hypotheses that explain the image almost
// as well as the best carry independent errors, which their mean averages out
// (docs/reproduction/hso.md, "Blending the best hypotheses").
#include <Eigen/Core>
#include <array>
#include <span>

#include "render/hand/kinematics.h"
#include "render/hand/pose.h"

namespace handforge::estimator {

struct ScoredHypothesis {
  double energy;  // the golden energy, >= 0
  render::HandPose pose;
};

// The hypotheses' joints weighted by w_n = exp(-(E_n - E_min) / (blend E_min)), summed in their
// order (the same bytes at any thread count). Every hypothesis of energy E_min weighs 1, also when
// E_min is 0 (the others then weigh 0); one whose weight is below 1e-9 moves no joint by a
// nanometre and is skipped. `scored` is not empty, `blend` > 0.
std::array<Eigen::Vector3d, render::kJointCount> blended_joints(std::span<const ScoredHypothesis> scored, double blend,
                                                                const render::RestSkeleton& skeleton);

}  // namespace handforge::estimator
