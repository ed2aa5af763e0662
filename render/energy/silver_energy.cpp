#include "render/energy/silver_energy.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace handforge::render {

namespace {

void require_positive(const char* field, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw Error(std::string("silver energy: ") + field + " = " + std::to_string(value) + ", expected a finite value > 0");
}

}  // namespace

void SilverEnergyOptions::validate() const {
  require_positive("truncation_px", truncation_px);
  require_positive("front_wrist_m", front_wrist_m);
  require_positive("front_joint_m", front_joint_m);
  require_positive("behind_m", behind_m);
  require_positive("softness_m", softness_m);
}

SilverEnergy::SilverEnergy(const cv::Mat1f& depth, const CameraIntrinsics& camera, SilverEnergyOptions options)
    : depth_(depth), camera_(camera), options_(options) {
  options_.validate();
  if (depth.cols != camera.width || depth.rows != camera.height)
    throw Error("silver energy: depth is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                ", expected the camera's " + std::to_string(camera.width) + "x" + std::to_string(camera.height));
  const cv::Mat1b hand = depth > 0.0f;
  const cv::Rect silhouette = cv::boundingRect(hand);
  if (silhouette.empty()) return;
  const int grow = static_cast<int>(std::ceil(options_.truncation_px)) + 1;
  box_ = cv::Rect(silhouette.x - grow, silhouette.y - grow, silhouette.width + 2 * grow, silhouette.height + 2 * grow) &
         cv::Rect(0, 0, depth.cols, depth.rows);
  // distanceTransform measures to the nearest zero pixel: zeros on the hand. The silhouette lies
  // inside the box, so every nearest hand pixel is inside it and the exact transform is exact.
  const cv::Mat1b background = hand(box_) == 0;
  cv::distanceTransform(background, distance_, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
}

bool SilverEnergy::pixel(const Eigen::Vector3d& x, int& u, int& v) const {
  if (!(x.z() > 1e-6)) return false;
  const Eigen::Vector2d p = camera_.project(x);
  if (!p.allFinite()) return false;
  u = static_cast<int>(std::floor(p.x() + 0.5));
  v = static_cast<int>(std::floor(p.y() + 0.5));
  return u >= 0 && v >= 0 && u < depth_.cols && v < depth_.rows;
}

double SilverEnergy::silhouette_term(const Eigen::Vector3d& x) const {
  int u, v;
  if (!pixel(x, u, v) || !box_.contains(cv::Point(u, v))) return 1.0;
  const double d = distance_(v - box_.y, u - box_.x);
  return std::min(d, options_.truncation_px) / options_.truncation_px;
}

double SilverEnergy::depth_term(const Eigen::Vector3d& x, double front_m) const {
  int u, v;
  if (!pixel(x, u, v)) return 0.0;  // outside the image: B = 1 carries the penalty
  const double observed = depth_(v, u);
  if (!(observed > 0.0)) return 0.0;  // outside the silhouette: B > 0
  const double in_front = observed - x.z() - front_m;
  const double behind = x.z() - observed - options_.behind_m;
  if (in_front > 0.0) return std::min(1.0, in_front / options_.softness_m);
  if (behind > 0.0) return std::min(1.0, behind / options_.softness_m);
  return 0.0;
}

double SilverEnergy::energy(std::span<const Eigen::Vector3d> points, double front_m) const {
  double e = 0.0;
  for (const Eigen::Vector3d& x : points) e += silhouette_term(x) + depth_term(x, front_m);
  return e;
}

}  // namespace handforge::render
