#pragma once
// Measuring the subject's hand from clicked frames (thesis §4.1.1 step 2, over several frames:
// fit_shape_to_frames, ik_fit.h).
#include <opencv2/core.hpp>
#include <string>

#include "annotator/click/click_file.h"
#include "annotator/click/click_observation.h"
#include "annotator/fit/ik_fit.h"
#include "annotator/nn/nn_fit.h"
#include "generator/posedb/pose_database.h"

namespace handforge::annotator {

// Clicked frames the shape is fitted to by default (`annotate fit --shape-frames`, the browser UI).
inline constexpr int kDefaultShapeFrames = 5;

// The 3D joints one frame's visible clicks give for the shape fit: the clicks observed on `depth`
// (m), minus those the pose-database match calls outliers (nn_fit.h; needs >= 3 visible clicks and
// a database, else all are kept): a click whose depth came off another surface would stretch the
// bones. `where` names the frame in messages.
IkTarget shape_target_of_clicks(const FrameClicks& clicks, const cv::Mat1f& depth,
                                const render::CameraIntrinsics& camera, const ClickObservationOptions& click_options,
                                const generator::PoseDatabase* db, NnFitOptions nn, render::Side side,
                                const std::string& where);

// Joints a target holds.
int target_joint_count(const IkTarget& target);

// The subject's shape from a file: a shape JSON (render/hand/pose_io.h form, as `render --shape`
// takes) or annotations (.jsonl, `annotate fit`), whose frames share the one shape the fit measured
// for the capture. Throws Error naming the file (and line) when it is neither, holds no frame or its
// frames disagree.
render::HandShape read_subject_shape(const std::string& path);

}  // namespace handforge::annotator
