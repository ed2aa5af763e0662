#pragma once
// Best similarity transform between two corresponding point sets (Umeyama 1991, "Least-squares
// estimation of transformation parameters between two point patterns", with and without scale),
// and the rotation-invariant quantity the pose database ranks by: the largest eigenvalue of Horn's
// 4x4 key matrix (Horn 1987), found as the largest root of its characteristic quartic by Newton's
// method (Theobald 2005, "QCP"; Liu, Agrafiotis & Theobald 2010).
//
// For centred points x~_i (observed) and y~_i (model), H = sum_i x~_i y~_i^T (3 x 3) and
//   lambda = max over proper rotations R of trace(R^T H) = sum of H's singular values, the smallest
//            taken with the sign of det(H) (Umeyama's S matrix),
// the residuals of the three alignments are (Gx = sum |x~|^2, Gy = sum |y~|^2):
//   free scale:      min_{s,R,t} sum |x_i - (s R y_i + t)|^2 = Gx - lambda^2 / Gy   (s = lambda / Gy)
//   fixed scale s0:  min_{R,t}   sum |x_i - (s0 R y_i + t)|^2 = Gx + s0^2 Gy - 2 s0 lambda
// so a database scan needs only H, Gx and Gy per pose, never an SVD.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace handforge::generator {

enum class ScaleMode {
  kFree,   // the scale is fitted (Umeyama with scaling)
  kFixed,  // the scale is given (e.g. measured on a starting-pose frame, thesis §4.1.1 step 2)
};

// observed ~= scale * rotation * model + translation. `rotation` is proper (det +1) unless the
// caller composed it with a mirror (pose database queries for a left hand, see pose_database.h).
struct SimilarityTransform {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // m

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (rotation * p) + translation; }
};

struct Alignment {
  SimilarityTransform transform;
  double residual_m2 = 0.0;  // sum of squared distances after alignment, m^2
};

// Aligns `model` onto `observed` (same length n >= 3, corresponding points, metres).
// kFixed uses `fixed_scale` (> 0). Throws Error on mismatched or too short inputs.
Alignment align_similarity(const std::vector<Eigen::Vector3d>& observed,
                           const std::vector<Eigen::Vector3d>& model, ScaleMode mode,
                           double fixed_scale = 1.0);

// lambda of the header comment for a 3 x 3 cross-covariance H (any units): the largest eigenvalue
// of Horn's key matrix, by Newton's method from the upper bound `upper` (>= lambda, e.g.
// sqrt(Gx Gy)) on the characteristic quartic; falls back to an eigen-solver when Newton stalls.
// Exact to double rounding.
double max_rotation_trace(const Eigen::Matrix3d& H, double upper);

// The optimal residual (m^2) from lambda, Gx, Gy (see the header comment); clamped at 0.
double alignment_residual(double lambda, double gx, double gy, ScaleMode mode, double fixed_scale);

}  // namespace handforge::generator
