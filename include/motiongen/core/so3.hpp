// Rotations and THE pose error of motiongen: skew, so3_exp, so3_log, roll-pitch-yaw, pose_error.
//
// One pose error serves IK (SDLS, thesis sec. 4.5.3; Buss & Kim 2005), the closed-chain cost
// (sec. 4.4.2), trajectory validation and the end-effector tracking metrics (sec. 2.6.1, 3.5), so
// that all of them agree on sign, frame and units:
//
//   e = pose_error(p_target, R_target, p, R) = [ p_target - p ; log(R_target * R^T) ]   (6 x 1)
//
//   - frame: both halves are expressed in the common base (world) frame in which the two poses are
//     given; the rotation part is the rotation vector of the world-frame rotation that takes R to
//     R_target (R_target = exp([w]x) R), i.e. the angular-velocity direction that closes the error.
//   - sign: target minus current, so a step q += J^+ e (J with rows [v; w] in world-aligned axes)
//     moves towards the target.
//   - units: metres for e.head<3>() (if positions are in metres), radians for e.tail<3>(), whose
//     norm is the rotation angle in [0, pi].
//   - identical to KDL::diff(F_current, F_target) (note KDL's argument order: current first).
//
// Rotation vectors follow Rodrigues' formula; so3_log goes through the unit quaternion (Eigen's
// Shepperd-style conversion) and 2 atan2(|v|, w), which stays accurate both near angle 0 and near
// pi, where the textbook acos((tr R - 1) / 2) formula loses half of the digits.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>

#include "motiongen/core/error.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen {

namespace detail {

// A compile-time 3-vector passes for free; a dynamic one is checked at run time.
template <class D>
void check_vector3(const Eigen::MatrixBase<D>& v, const char* what) {
  static_assert(D::RowsAtCompileTime == 3 || D::RowsAtCompileTime == Eigen::Dynamic,
                "expected a 3-vector");
  static_assert(D::ColsAtCompileTime == 1 || D::ColsAtCompileTime == Eigen::Dynamic,
                "expected a 3-vector");
  if constexpr (D::RowsAtCompileTime == Eigen::Dynamic || D::ColsAtCompileTime == Eigen::Dynamic)
    check_shape(v.rows(), v.cols(), 3, 1, what);
}

template <class D>
void check_matrix3(const Eigen::MatrixBase<D>& m, const char* what) {
  static_assert(D::RowsAtCompileTime == 3 || D::RowsAtCompileTime == Eigen::Dynamic,
                "expected a 3x3 matrix");
  static_assert(D::ColsAtCompileTime == 3 || D::ColsAtCompileTime == Eigen::Dynamic,
                "expected a 3x3 matrix");
  if constexpr (D::RowsAtCompileTime == Eigen::Dynamic || D::ColsAtCompileTime == Eigen::Dynamic)
    check_shape(m.rows(), m.cols(), 3, 3, what);
}

}  // namespace detail

/// [w]x, the matrix with skew(w) * v == w.cross(v).
template <class D>
[[nodiscard]] Matrix3<typename D::Scalar> skew(const Eigen::MatrixBase<D>& w) {
  detail::check_vector3(w, "skew: w");
  using S = typename D::Scalar;
  Matrix3<S> m;
  m << S(0), -w(2), w(1),
       w(2), S(0), -w(0),
       -w(1), w(0), S(0);
  return m;
}

/// Rotation matrix exp([w]x) of the rotation vector w (axis * angle, radians), by Rodrigues.
template <class D>
[[nodiscard]] Matrix3<typename D::Scalar> so3_exp(const Eigen::MatrixBase<D>& w) {
  detail::check_vector3(w, "so3_exp: w");
  using S = typename D::Scalar;
  using std::sin;
  using std::sqrt;
  const Vector3<S> v = w;
  const S theta2 = v.squaredNorm();
  // R = I + a [w]x + b [w]x^2 with a = sin(t)/t, b = (1 - cos t)/t^2 = 2 sin^2(t/2)/t^2 (the
  // half-angle form does not cancel); for tiny t the two-term series is exact to rounding.
  S a, b;
  if (theta2 < S(1e-4) * sqrt(std::numeric_limits<S>::epsilon())) {
    a = S(1) - theta2 / S(6);
    b = S(0.5) - theta2 / S(24);
  } else {
    const S theta = sqrt(theta2);
    const S half = sin(theta / S(2)) / theta;
    a = sin(theta) / theta;
    b = S(2) * half * half;
  }
  const Matrix3<S> k = skew(v);
  return Matrix3<S>::Identity() + a * k + b * (k * k);
}

/// Rotation vector w (axis * angle, angle in [0, pi]) with so3_exp(w) == R.
///
/// R must be a rotation matrix (orthonormal, det +1); it is not re-orthonormalized beyond the
/// normalization of the intermediate quaternion. At exactly pi the axis sign is arbitrary (both
/// are valid logarithms). A non-finite entry is an Error.
template <class D>
[[nodiscard]] Vector3<typename D::Scalar> so3_log(const Eigen::MatrixBase<D>& R) {
  detail::check_matrix3(R, "so3_log: R");
  using S = typename D::Scalar;
  using std::atan2;
  using std::sqrt;
  const Matrix3<S> m = R;
  check_finite(m, "so3_log: R");
  Eigen::Quaternion<S> q(m);
  q.normalize();
  // q and -q are the same rotation; w >= 0 picks the angle in [0, pi].
  S w = q.w();
  Vector3<S> v = q.vec();
  if (w < S(0)) {
    w = -w;
    v = -v;
  }
  const S n2 = v.squaredNorm();
  const S n = sqrt(n2);
  // angle = 2 atan2(n, w); w ~ 1 near identity, so the ratio angle / n has a safe series there.
  S scale;
  if (n < sqrt(std::numeric_limits<S>::epsilon()))
    scale = S(2) / w * (S(1) - n2 / (S(3) * w * w));
  else
    scale = S(2) * atan2(n, w) / n;
  return scale * v;
}

/// URDF's <origin rpy>: R = Rz(yaw) * Ry(pitch) * Rx(roll) (fixed axes X, then Y, then Z).
template <class S>
[[nodiscard]] Matrix3<S> rpy_to_matrix(S roll, S pitch, S yaw) {
  using std::cos;
  using std::sin;
  const S cr = cos(roll), sr = sin(roll);
  const S cp = cos(pitch), sp = sin(pitch);
  const S cy = cos(yaw), sy = sin(yaw);
  Matrix3<S> m;
  m << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
       sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
       -sp, cp * sr, cp * cr;
  return m;
}

/// (roll, pitch, yaw) with rpy_to_matrix(roll, pitch, yaw) == R; pitch in [-pi/2, pi/2], roll and
/// yaw in (-pi, pi]. At gimbal lock (|pitch| = pi/2) only roll -/+ yaw is defined: yaw = 0 is
/// returned then.
template <class D>
[[nodiscard]] Vector3<typename D::Scalar> matrix_to_rpy(const Eigen::MatrixBase<D>& R) {
  detail::check_matrix3(R, "matrix_to_rpy: R");
  using S = typename D::Scalar;
  using std::atan2;
  using std::hypot;
  using std::sqrt;
  check_finite(R, "matrix_to_rpy: R");
  const S cp = hypot(R(0, 0), R(1, 0));
  const S pitch = atan2(-R(2, 0), cp);
  // Below ~sqrt(eps) the regular formulas divide noise by cos(pitch); the locked formula's own
  // error is O(cos(pitch)), so the switch balances the two.
  if (cp < sqrt(std::numeric_limits<S>::epsilon())) {
    const S sp = -R(2, 0) > S(0) ? S(1) : S(-1);
    return Vector3<S>(atan2(sp * R(0, 1), R(1, 1)), pitch, S(0));
  }
  return Vector3<S>(atan2(R(2, 1), R(2, 2)), pitch, atan2(R(1, 0), R(0, 0)));
}

/// The pose error [p_target - p ; log(R_target R^T)] in the base frame (see the top of the file);
/// equal to KDL::diff(F_current, F_target).
template <class DPt, class DRt, class DP, class DR>
[[nodiscard]] Vector6<typename DPt::Scalar> pose_error(const Eigen::MatrixBase<DPt>& p_target,
                                                       const Eigen::MatrixBase<DRt>& R_target,
                                                       const Eigen::MatrixBase<DP>& p,
                                                       const Eigen::MatrixBase<DR>& R) {
  using S = typename DPt::Scalar;
  static_assert(std::is_same_v<S, typename DRt::Scalar> && std::is_same_v<S, typename DP::Scalar> &&
                    std::is_same_v<S, typename DR::Scalar>,
                "pose_error: all arguments must have the same scalar type");
  detail::check_vector3(p_target, "pose_error: p_target");
  detail::check_vector3(p, "pose_error: p");
  detail::check_matrix3(R_target, "pose_error: R_target");
  detail::check_matrix3(R, "pose_error: R");
  Vector6<S> e;
  e.template head<3>() = p_target - p;
  e.template tail<3>() = so3_log(R_target * R.transpose());
  return e;
}

/// pose_error of two transforms (Isometry3 or Affine3 with a rotation as linear part).
template <class S, int ModeT, int OptionsT, int Mode, int Options>
[[nodiscard]] Vector6<S> pose_error(const Eigen::Transform<S, 3, ModeT, OptionsT>& X_target,
                                    const Eigen::Transform<S, 3, Mode, Options>& X) {
  return pose_error(X_target.translation(), X_target.linear(), X.translation(), X.linear());
}

/// Norms of the two halves of a pose error: metres and radians, not squared.
template <class S>
struct PoseErrorNorms {
  S position_error;  // |p_target - p|
  S rotation_error;  // rotation angle in [0, pi]
};

template <class D>
[[nodiscard]] PoseErrorNorms<typename D::Scalar> pose_error_norms(const Eigen::MatrixBase<D>& e) {
  static_assert(D::RowsAtCompileTime == 6 || D::RowsAtCompileTime == Eigen::Dynamic,
                "pose_error_norms: expected a 6-vector");
  if constexpr (D::RowsAtCompileTime == Eigen::Dynamic || D::ColsAtCompileTime == Eigen::Dynamic)
    check_shape(e.rows(), e.cols(), 6, 1, "pose_error_norms: e");
  return {e.template head<3>().norm(), e.template tail<3>().norm()};
}

}  // namespace motiongen
