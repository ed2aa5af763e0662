#pragma once
// How far behind the visible surface a joint's centre lies, per joint, measured on the hand model
// the fit uses (click_observation.h adds it to the depth read under a visible click). The flesh
// radius of the skeleton is a first guess, but the mesh bulges beyond it at the palm and knuckles and
// a fingertip joint sits near the end of its finger, so the seen surface is 5-10 mm off the guess;
// systematic errors of that size matter when the goal is joint errors of a few mm.
//
// Measurement: the model rendered (clean depth, the ICVL camera) in every named posture from 9 views
// (palm and back, tilted +-30 deg about each axis) at 0.4 m; for each joint the renderer calls
// visible, (joint z) - click_depth at its exact pixel; the per-joint median over all renders,
// clamped to [0, 0.05] m. Deterministic; ~0.1 s.
#include <array>

#include "annotator/click/click_depth.h"
#include "render/hand/hand_mesh.h"
#include "render/hand/skeleton.h"

namespace handforge::annotator {

// model: the fitted hand (its bind shape is used); depth: the options the clicks will be read with.
std::array<double, render::kJointCount> measure_centre_offsets(const render::HandModel& model,
                                                               const ClickDepthOptions& depth = {});

}  // namespace handforge::annotator
