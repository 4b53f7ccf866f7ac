// so3.hpp: skew, exp/log round trips (generic, near 0, near pi), RPY, and the pose error's sign,
// frame and first-order behaviour.
#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_message.hpp"

#include "motiongen/core/rng.hpp"
#include "motiongen/core/so3.hpp"

namespace motiongen {
namespace {

using ::testing::HasSubstr;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = EIGEN_PI;

using test::error_message;

Vector3d random_unit(Rng& rng) {
  Vector3d v;
  rng.fill_normal(v);
  return v.normalized();
}

Matrix3d rot(const Vector3d& axis, double angle) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

TEST(So3, SkewIsTheCrossProduct) {
  const Vector3d w(0.3, -1.2, 2.0), v(-0.7, 0.4, 1.1);
  EXPECT_TRUE((skew(w) * v).isApprox(w.cross(v), 1e-15));
  EXPECT_TRUE((skew(w) + skew(w).transpose()).isZero(0));
}

TEST(So3, ExpMatchesAngleAxis) {
  // A quarter turn about z maps x to y.
  EXPECT_TRUE((so3_exp(Vector3d(0, 0, kPi / 2)) * Vector3d::UnitX()).isApprox(Vector3d::UnitY(), 1e-15));
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    const Vector3d axis = random_unit(rng);
    const double angle = rng.uniform(0.0, 3.0);
    const Matrix3d R = so3_exp(angle * axis);
    EXPECT_TRUE(R.isApprox(rot(axis, angle), 1e-14));
    EXPECT_TRUE((R.transpose() * R).isIdentity(1e-14));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  }
}

TEST(So3, LogInvertsExpEverywhere) {
  Rng rng(2);
  const double angles[] = {0.0, 1e-12, 1e-9, 1e-7, 1e-5, 1e-3, 0.5, 1.5, 2.5, 3.0,
                           kPi - 1e-3, kPi - 1e-6, kPi - 1e-8};
  for (double angle : angles) {
    for (int i = 0; i < 20; ++i) {
      SCOPED_TRACE(testing::Message() << "angle " << angle);
      const Vector3d w = angle * random_unit(rng);
      const Vector3d w_back = so3_log(so3_exp(w));
      // Absolute accuracy near machine precision at both ends of the range.
      EXPECT_LT((w_back - w).norm(), 1e-13) << w.transpose() << " vs " << w_back.transpose();
    }
  }
  // Rotation matrices from an independent construction, incl. the smallest angles.
  for (double angle : {1e-10, 2e-8, 0.1, kPi - 1e-7}) {
    const Vector3d axis = random_unit(rng);
    EXPECT_LT((so3_log(rot(axis, angle)) - angle * axis).norm(), 1e-13);
  }
}

TEST(So3, LogAtExactlyPiIsAValidLogarithm) {
  Rng rng(3);
  for (int i = 0; i < 20; ++i) {
    const Vector3d axis = random_unit(rng);
    const Matrix3d R = rot(axis, kPi);
    const Vector3d w = so3_log(R);
    EXPECT_NEAR(w.norm(), kPi, 1e-12);
    EXPECT_NEAR(std::abs(w.normalized().dot(axis)), 1.0, 1e-12);  // +-axis: both are logarithms
    EXPECT_TRUE(so3_exp(w).isApprox(R, 1e-12));
  }
  // A half turn about x, written by hand.
  const Vector3d w = so3_log(Matrix3d(Vector3d(1, -1, -1).asDiagonal()));
  EXPECT_NEAR(std::abs(w.x()), kPi, 1e-15);
  EXPECT_NEAR(w.y(), 0.0, 1e-15);
  EXPECT_NEAR(w.z(), 0.0, 1e-15);
}

TEST(So3, LogAngleIsAtMostPi) {
  // 3 pi / 2 about z is -pi / 2 about z.
  EXPECT_TRUE(so3_log(so3_exp(Vector3d(0, 0, 1.5 * kPi))).isApprox(Vector3d(0, 0, -0.5 * kPi), 1e-14));
}

TEST(So3, FloatAndExpressions) {
  const Eigen::Vector3f wf(0.1f, -0.2f, 0.3f);
  const Eigen::Matrix3f Rf = so3_exp(wf);
  EXPECT_LT((so3_log(Rf) - wf).norm(), 1e-6f);
  // Expressions and blocks of larger objects are accepted without copies by the caller.
  Eigen::Matrix<double, 4, 4> T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = so3_exp(Vector3d(0.2, 0.1, -0.4));
  const Vector3d a(0.1, 0.1, 0.1);
  EXPECT_TRUE(so3_log(T.topLeftCorner<3, 3>()).isApprox(Vector3d(0.2, 0.1, -0.4), 1e-14));
  EXPECT_TRUE(so3_exp(2.0 * a + a).isApprox(so3_exp(Vector3d(0.3, 0.3, 0.3)), 1e-15));
}

TEST(So3, WrongSizesAndNanThrow) {
  const Eigen::VectorXd v4 = Eigen::VectorXd::Zero(4);
  const Eigen::MatrixXd m23 = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_THAT(error_message([&] { (void)so3_exp(v4); }), HasSubstr("so3_exp: w: expected 3x1, got 4x1"));
  EXPECT_THAT(error_message([&] { (void)so3_log(m23); }), HasSubstr("so3_log: R: expected 3x3, got 2x3"));
  Matrix3d bad = Matrix3d::Identity();
  bad(1, 2) = std::nan("");
  EXPECT_THAT(error_message([&] { (void)so3_log(bad); }), HasSubstr("so3_log: R: entry (1, 2) is nan"));
  EXPECT_THAT(error_message([&] { (void)matrix_to_rpy(bad); }), HasSubstr("matrix_to_rpy"));
}

TEST(So3, RpyFollowsUrdf) {
  // URDF: R = Rz(yaw) Ry(pitch) Rx(roll).
  const double r = 0.3, p = -0.7, y = 2.1;
  const Matrix3d expected = rot(Vector3d::UnitZ(), y) * rot(Vector3d::UnitY(), p) * rot(Vector3d::UnitX(), r);
  EXPECT_TRUE(rpy_to_matrix(r, p, y).isApprox(expected, 1e-15));
  EXPECT_TRUE(rpy_to_matrix(0.4, 0.0, 0.0).isApprox(rot(Vector3d::UnitX(), 0.4), 1e-15));
  EXPECT_TRUE(rpy_to_matrix(0.0, 0.0, -1.0).isApprox(rot(Vector3d::UnitZ(), -1.0), 1e-15));
}

TEST(So3, RpyRoundTrip) {
  Rng rng(4);
  for (int i = 0; i < 200; ++i) {
    const Vector3d rpy(rng.uniform(-3.1, 3.1), rng.uniform(-1.5, 1.5), rng.uniform(-3.1, 3.1));
    EXPECT_LT((matrix_to_rpy(rpy_to_matrix(rpy.x(), rpy.y(), rpy.z())) - rpy).norm(), 1e-12);
  }
  // At and near gimbal lock only the rotation is unique: compare matrices.
  for (double pitch : {kPi / 2, -kPi / 2, kPi / 2 - 1e-9, -kPi / 2 + 1e-10}) {
    const Matrix3d R = rpy_to_matrix(0.7, pitch, -0.4);
    const Vector3d rpy = matrix_to_rpy(R);
    EXPECT_LT((rpy_to_matrix(rpy.x(), rpy.y(), rpy.z()) - R).norm(), 1e-8) << "pitch " << pitch;
  }
}

TEST(PoseError, HandComputedCase) {
  // Target: p = (1, 2, 3), R = Rx(90 deg); current: p = (0.5, 2, 2), R = Rz(90 deg).
  // R_t R^T = Rx(90) Rz(-90) = [[0,1,0],[0,0,-1],[-1,0,0]]: trace 0 -> angle 2 pi / 3, axis from
  // the skew part (1, 1, -1) / sqrt(3).
  const Vector3d p_t(1, 2, 3), p(0.5, 2, 2);
  Matrix3d R_t, R;
  R_t << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  R << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Vector6<double> e = pose_error(p_t, R_t, p, R);
  Vector6<double> expected;
  expected << 0.5, 0, 1, Vector3d(1, 1, -1) * (2 * kPi / 3) / std::sqrt(3.0);
  EXPECT_LT((e - expected).norm(), 1e-14) << e.transpose();
  // Swapping target and current flips the whole error (the rotation part is then log(R R_t^T)).
  EXPECT_LT((pose_error(p, R, p_t, R_t) + expected).norm(), 1e-14);

  const auto norms = pose_error_norms(e);
  EXPECT_NEAR(norms.position_error, std::sqrt(1.25), 1e-15);
  EXPECT_NEAR(norms.rotation_error, 2 * kPi / 3, 1e-14);
}

TEST(PoseError, IsometryOverloadAgrees) {
  Eigen::Isometry3d X_t = Eigen::Isometry3d::Identity(), X = Eigen::Isometry3d::Identity();
  X_t.linear() = rpy_to_matrix(0.1, 0.2, 0.3);
  X_t.translation() << 0.4, -0.5, 0.6;
  X.linear() = rpy_to_matrix(-0.3, 0.5, 1.0);
  X.translation() << 0.0, 0.1, 0.2;
  const Vector6<double> e1 = pose_error(X_t, X);
  const Vector6<double> e2 = pose_error(X_t.translation(), X_t.linear(), X.translation(), X.linear());
  EXPECT_EQ(e1, e2);
  // Affine3d with a rotation as linear part works as well.
  const Eigen::Affine3d A_t(X_t.matrix()), A(X.matrix());
  EXPECT_LT((pose_error(A_t, A) - e1).norm(), 1e-15);
}

TEST(PoseError, ApplyingTheErrorAsAWorldMotionClosesIt) {
  // e is a world-frame twist: p += a e_p, R = exp(a e_w) R leaves exactly (1 - a) e.
  Rng rng(5);
  for (int i = 0; i < 50; ++i) {
    Vector3d p_t, p;
    rng.fill_uniform(p_t, -1, 1);
    rng.fill_uniform(p, -1, 1);
    const Matrix3d R_t = so3_exp(rng.uniform(0, 3.0) * random_unit(rng));
    const Matrix3d R = so3_exp(rng.uniform(0, 3.0) * random_unit(rng));
    const Vector6<double> e = pose_error(p_t, R_t, p, R);
    for (double a : {1e-3, 0.1, 0.5, 1.0}) {
      const Vector3d p_new = p + a * e.head<3>();
      const Matrix3d R_new = so3_exp(a * e.tail<3>()) * R;
      const Vector6<double> e_new = pose_error(p_t, R_t, p_new, R_new);
      EXPECT_LT((e_new - (1 - a) * e).norm(), 1e-12);
      EXPECT_LT(e_new.norm(), e.norm() + 1e-15);
    }
  }
}

TEST(PoseError, DerivativeAtTheTargetIsMinusIdentity) {
  // d e / d(world twist of the current pose) = -I when current == target, by central differences.
  Rng rng(6);
  const Vector3d p_t(0.2, 0.3, -0.1);
  const Matrix3d R_t = so3_exp(Vector3d(0.4, -1.0, 2.0));
  Eigen::Matrix<double, 6, 6> J;
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    Vector6<double> d = Vector6<double>::Zero();
    d(k) = h;
    auto perturbed = [&](double sign) {
      const Vector6<double> s = sign * d;
      return pose_error(p_t, R_t, Vector3d(p_t + s.head<3>()), Matrix3d(so3_exp(s.tail<3>()) * R_t));
    };
    J.col(k) = (perturbed(1) - perturbed(-1)) / (2 * h);
  }
  EXPECT_TRUE((J + Eigen::Matrix<double, 6, 6>::Identity()).isZero(1e-8)) << J;
}

TEST(PoseError, WrongSizesThrow) {
  const Eigen::VectorXd p2 = Eigen::VectorXd::Zero(2);
  EXPECT_THAT(error_message([&] { (void)pose_error(p2, Matrix3d::Identity().eval(), p2, Matrix3d::Identity().eval()); }),
              HasSubstr("pose_error: p_target: expected 3x1, got 2x1"));
  const Eigen::VectorXd e5 = Eigen::VectorXd::Zero(5);
  EXPECT_THAT(error_message([&] { (void)pose_error_norms(e5); }), HasSubstr("expected 6x1, got 5x1"));
}

}  // namespace
}  // namespace motiongen
