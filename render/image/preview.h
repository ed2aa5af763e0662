#pragma once
// A preview of one rendered frame for people: three W x H panels side by side, left to right
// colour-mapped depth (near = warm), part labels in kPartPalette colours, and the 21-joint skeleton
// drawn over the grey depth (filled dots = visible joints, rings = occluded).
#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <string>

#include "render/hand/skeleton.h"

namespace handforge::render {

// depth: H x W, m (0 = missing); labels: H x W; joints_uv: pixel positions (NaN = not drawn).
// Returns H x 3W RGB (R, G, B channel order).
cv::Mat3b make_preview(const cv::Mat1f& depth, const cv::Mat1b& labels,
                       const std::array<Eigen::Vector2d, kJointCount>& joints_uv,
                       const std::array<bool, kJointCount>& visible);

// make_preview written as an RGB PNG (atomic).
void write_preview_png(const std::string& path, const cv::Mat1f& depth, const cv::Mat1b& labels,
                       const std::array<Eigen::Vector2d, kJointCount>& joints_uv,
                       const std::array<bool, kJointCount>& visible);

}  // namespace handforge::render
