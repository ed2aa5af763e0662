#include "generator/posedb/similarity_alignment.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace handforge::generator {
namespace {

// Horn's key matrix of H = sum x~ y~^T (Horn 1987 eq. for N with S_ab = sum x_a y_b).
Eigen::Matrix4d key_matrix(const Eigen::Matrix3d& H) {
  const double sxx = H(0, 0), sxy = H(0, 1), sxz = H(0, 2);
  const double syx = H(1, 0), syy = H(1, 1), syz = H(1, 2);
  const double szx = H(2, 0), szy = H(2, 1), szz = H(2, 2);
  Eigen::Matrix4d k;
  k << sxx + syy + szz, syz - szy, szx - sxz, sxy - syx,
       syz - szy, sxx - syy - szz, sxy + syx, szx + sxz,
       szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy,
       sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz;
  return k;
}

// det of a 4 x 4 matrix by the Laplace expansion over the 2 x 2 minors of rows 0-1 and 2-3.
double det4(const Eigen::Matrix4d& m) {
  const double s0 = m(0, 0) * m(1, 1) - m(1, 0) * m(0, 1);
  const double s1 = m(0, 0) * m(1, 2) - m(1, 0) * m(0, 2);
  const double s2 = m(0, 0) * m(1, 3) - m(1, 0) * m(0, 3);
  const double s3 = m(0, 1) * m(1, 2) - m(1, 1) * m(0, 2);
  const double s4 = m(0, 1) * m(1, 3) - m(1, 1) * m(0, 3);
  const double s5 = m(0, 2) * m(1, 3) - m(1, 2) * m(0, 3);
  const double c5 = m(2, 2) * m(3, 3) - m(3, 2) * m(2, 3);
  const double c4 = m(2, 1) * m(3, 3) - m(3, 1) * m(2, 3);
  const double c3 = m(2, 1) * m(3, 2) - m(3, 1) * m(2, 2);
  const double c2 = m(2, 0) * m(3, 3) - m(3, 0) * m(2, 3);
  const double c1 = m(2, 0) * m(3, 2) - m(3, 0) * m(2, 2);
  const double c0 = m(2, 0) * m(3, 1) - m(3, 0) * m(2, 1);
  return s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
}

void require_points(const std::vector<Eigen::Vector3d>& observed, const std::vector<Eigen::Vector3d>& model) {
  if (observed.size() != model.size())
    throw Error("similarity alignment: " + std::to_string(observed.size()) + " observed points vs " +
                std::to_string(model.size()) + " model points, expected the same number");
  if (observed.size() < 3)
    throw Error("similarity alignment: " + std::to_string(observed.size()) + " points, expected at least 3");
}

}  // namespace

double max_rotation_trace(const Eigen::Matrix3d& H, double upper) {
  // Characteristic polynomial of the traceless key matrix K: l^4 + c2 l^2 + c1 l + c0 with
  // c2 = -2 |H|_F^2, c1 = -8 det(H), c0 = det(K) (Theobald 2005). All its roots are real, so Newton
  // from any upper bound of the largest root descends monotonically onto it.
  const Eigen::Matrix4d k = key_matrix(H);
  const double c2 = -2.0 * H.squaredNorm();
  const double c1 = -8.0 * H.determinant();
  const double c0 = det4(k);
  const double scale = std::sqrt(-c2 / 2.0);  // |H|_F
  if (!(scale > 0.0)) return 0.0;
  // Both are upper bounds: lambda <= sum of singular values <= sqrt(3) |H|_F.
  double l = std::min(upper, std::sqrt(3.0) * scale);
  for (int it = 0; it < 100; ++it) {
    const double l2 = l * l;
    const double p = (l2 + c2) * l2 + c1 * l + c0;
    const double dp = 4.0 * l2 * l + 2.0 * c2 * l + c1;
    if (!(dp > 0.0)) break;
    const double step = p / dp;
    // Monotone descent: a step that does not go down means the root is reached to rounding.
    if (!(step > 1e-14 * scale)) return step > 0.0 ? l - step : l;
    l -= step;
  }
  // Stalled (a double root at the top, e.g. colinear points): the eigen-solver is exact there.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(k, Eigen::EigenvaluesOnly);
  return solver.eigenvalues()(3);
}

double alignment_residual(double lambda, double gx, double gy, ScaleMode mode, double fixed_scale) {
  const double r = mode == ScaleMode::kFree ? (gy > 0.0 ? gx - lambda * lambda / gy : gx)
                                            : gx + fixed_scale * fixed_scale * gy - 2.0 * fixed_scale * lambda;
  return std::max(r, 0.0);
}

Alignment align_similarity(const std::vector<Eigen::Vector3d>& observed,
                           const std::vector<Eigen::Vector3d>& model, ScaleMode mode, double fixed_scale) {
  require_points(observed, model);
  if (mode == ScaleMode::kFixed && !(fixed_scale > 0.0 && std::isfinite(fixed_scale)))
    throw Error("similarity alignment: fixed scale " + std::to_string(fixed_scale) + ", expected > 0");
  const int n = static_cast<int>(observed.size());
  Eigen::Vector3d mx = Eigen::Vector3d::Zero(), my = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) mx += observed[i], my += model[i];
  mx /= n, my /= n;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  double gy = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x = observed[i] - mx, y = model[i] - my;
    H += x * y.transpose();
    gy += y.squaredNorm();
  }
  // Umeyama 1991: H = U D V^T, R = U S V^T with S = diag(1, 1, sign(det U det V)).
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d s = Eigen::Vector3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(2) = -1.0;
  Alignment a;
  a.transform.rotation = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  const double lambda = svd.singularValues().dot(s);
  a.transform.scale = mode == ScaleMode::kFree ? (gy > 0.0 ? lambda / gy : 1.0) : fixed_scale;
  a.transform.translation = mx - a.transform.scale * (a.transform.rotation * my);
  // Summed directly rather than from lambda: no cancellation for near-perfect matches.
  for (int i = 0; i < n; ++i) a.residual_m2 += (observed[i] - a.transform.apply(model[i])).squaredNorm();
  return a;
}

}  // namespace handforge::generator
