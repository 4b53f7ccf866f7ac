// trajectory.hpp (validation, interpolation, finite differences, resampling, time
// parameterization) and filters.hpp (Savitzky-Golay, Butterworth low-pass).
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_message.hpp"

#include "alloc_counter.hpp"
#include "motiongen/core/filters.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/core/trajectory.hpp"

namespace motiongen {
namespace {

using ::testing::HasSubstr;
using Eigen::MatrixXd;
using Eigen::VectorXd;


using test::error_message;

// Strictly increasing, visibly non-uniform times: steps h * (1 +- 0.3).
VectorXd jittered_times(Rng& rng, Index n, double h) {
  VectorXd t(n);
  t(0) = 0.0;
  for (Index k = 1; k < n; ++k) t(k) = t(k - 1) + h * (1.0 + rng.uniform(-0.3, 0.3));
  return t;
}

MatrixXd random_matrix(Rng& rng, Index rows, Index cols) {
  MatrixXd m(rows, cols);
  rng.fill_uniform(m, -1.0, 1.0);
  return m;
}

// ---- JointTrajectory: construction ---------------------------------------------------------

TEST(JointTrajectory, ValidatesItsInput) {
  const VectorXd t3 = VectorXd::LinSpaced(3, 0.0, 1.0), t4 = VectorXd::LinSpaced(4, 0.0, 1.0);
  const MatrixXd q24 = MatrixXd::Zero(2, 4);
  EXPECT_THAT(error_message([&] { JointTrajectory(t3, q24); }),
              HasSubstr("times has 3 entries but q has 4 columns"));
  MatrixXd q_nan = q24;
  q_nan(1, 2) = std::nan("");
  EXPECT_THAT(error_message([&] { JointTrajectory(t4, q_nan); }), HasSubstr("JointTrajectory: q: entry (1, 2) is nan"));
  VectorXd t_bad(4);
  t_bad << 0.0, 0.5, 0.5, 1.0;
  EXPECT_THAT(error_message([&] { JointTrajectory(t_bad, q24); }),
              HasSubstr("strictly increasing, but times(2) = 0.5 <= times(1) = 0.5"));
  VectorXd t_inf = t4;
  t_inf(3) = INFINITY;
  EXPECT_THAT(error_message([&] { JointTrajectory(t_inf, q24); }), HasSubstr("times: entry 3 is inf"));
  EXPECT_THAT(error_message([&] { JointTrajectory(t4, q24, MatrixXd::Zero(2, 3)); }),
              HasSubstr("JointTrajectory: qd: expected 2x4, got 2x3"));
  EXPECT_THAT(error_message([&] { JointTrajectory(t4, q24, MatrixXd(), MatrixXd::Zero(3, 4)); }),
              HasSubstr("JointTrajectory: qdd: expected 2x4, got 3x4"));
  EXPECT_THAT(error_message([&] { JointTrajectory(t4, MatrixXd::Zero(0, 4)); }), HasSubstr("dof must be at least 1"));
  JointTrajectory ok(t4, q24);
  EXPECT_THAT(error_message([&] { ok.set_velocities(MatrixXd::Ones(1, 4)); }), HasSubstr("qd: expected 2x4, got 1x4"));
  const JointTrajectory empty;
  EXPECT_THAT(error_message([&] { (void)empty.position(0.0); }), HasSubstr("the trajectory is empty"));
  EXPECT_THAT(error_message([&] { (void)empty.duration(); }), HasSubstr("empty"));
}

// ---- interpolation --------------------------------------------------------------------------

TEST(JointTrajectory, LinearInterpolationIsExactOnLinearMotion) {
  Rng rng(1);
  const VectorXd t = jittered_times(rng, 12, 0.2);
  const Eigen::Vector3d a(0.1, -0.4, 1.0), b(0.5, 2.0, -1.5);
  MatrixXd q(3, t.size());
  for (Index k = 0; k < t.size(); ++k) q.col(k) = a + b * t(k);
  const JointTrajectory traj(t, q);
  VectorXd qi(3), qdi(3), qddi(3);
  for (int i = 0; i < 200; ++i) {
    const double ti = rng.uniform(t(0), t(t.size() - 1));
    traj.evaluate(ti, Interpolation::kLinear, qi, qdi, qddi);
    EXPECT_LT((qi - (a + b * ti)).norm(), 1e-13);
    EXPECT_LT((qdi - b).norm(), 1e-12);
    EXPECT_TRUE(qddi.isZero(0));
  }
  // Ends are inside the domain.
  EXPECT_LT((traj.position(t(11), Interpolation::kLinear) - q.col(11)).norm(), 1e-15);
  EXPECT_LT((traj.position(0.0, Interpolation::kLinear) - q.col(0)).norm(), 1e-15);
}

TEST(JointTrajectory, CubicHermiteIsExactOnCubicMotionWithVelocities) {
  Rng rng(2);
  const VectorXd t = jittered_times(rng, 9, 0.3);
  const Eigen::Vector2d c0(0.2, -1.0), c1(1.0, 0.3), c2(-0.7, 0.5), c3(0.25, -0.1);
  MatrixXd q(2, t.size()), qd(2, t.size());
  for (Index k = 0; k < t.size(); ++k) {
    const double s = t(k);
    q.col(k) = c0 + c1 * s + c2 * s * s + c3 * s * s * s;
    qd.col(k) = c1 + 2 * c2 * s + 3 * c3 * s * s;
  }
  const JointTrajectory traj(t, q, qd);
  EXPECT_TRUE(traj.has_velocities());
  VectorXd qi(2), qdi(2), qddi(2);
  for (int i = 0; i < 200; ++i) {
    const double s = rng.uniform(t(0), t(t.size() - 1));
    traj.evaluate(s, Interpolation::kCubic, qi, qdi, qddi);
    EXPECT_LT((qi - (c0 + c1 * s + c2 * s * s + c3 * s * s * s)).norm(), 1e-12);
    EXPECT_LT((qdi - (c1 + 2 * c2 * s + 3 * c3 * s * s)).norm(), 1e-11);
    EXPECT_LT((qddi - (2 * c2 + 6 * c3 * s)).norm(), 1e-10);
  }
}

TEST(JointTrajectory, CubicWithoutVelocitiesIsExactOnQuadratics) {
  Rng rng(3);
  const VectorXd t = jittered_times(rng, 10, 0.1);
  MatrixXd q(1, t.size());
  for (Index k = 0; k < t.size(); ++k) q(0, k) = 0.3 - 2.0 * t(k) + 4.0 * t(k) * t(k);
  const JointTrajectory traj(t, q);
  EXPECT_FALSE(traj.has_velocities());
  for (int i = 0; i < 100; ++i) {
    const double s = rng.uniform(t(0), t(t.size() - 1));
    EXPECT_NEAR(traj.position(s)(0), 0.3 - 2.0 * s + 4.0 * s * s, 1e-12);
    EXPECT_NEAR(traj.velocity(s)(0), -2.0 + 8.0 * s, 1e-10);
  }
}

TEST(JointTrajectory, EvaluationOutsideTheTimeRangeIsAnError) {
  const JointTrajectory traj(VectorXd::LinSpaced(3, 0.0, 2.0), MatrixXd::Zero(2, 3));
  EXPECT_THAT(error_message([&] { (void)traj.position(2.5); }), HasSubstr("t = 2.5 is outside [0, 2]"));
  EXPECT_THAT(error_message([&] { (void)traj.position(-1e-9, Interpolation::kLinear); }), HasSubstr("is outside"));
  EXPECT_THAT(error_message([&] { (void)traj.position(std::nan("")); }), HasSubstr("t = nan is outside"));
  VectorXd wrong(3);
  EXPECT_THAT(error_message([&] { traj.evaluate(1.0, Interpolation::kCubic, wrong); }),
              HasSubstr("q_out: expected size 2, got 3"));
}

TEST(JointTrajectory, EvaluateDoesNotAllocate) {
  Rng rng(4);
  const JointTrajectory traj(jittered_times(rng, 50, 0.05), random_matrix(rng, 7, 50));
  VectorXd q(7), qd(7), qdd(7);
  MatrixXd out(7, 3);
  test::AllocationCounter guard;
  for (int i = 0; i < 1000; ++i) {
    const double t = traj.start_time() + traj.duration() * (i / 999.0);
    traj.evaluate(t, Interpolation::kCubic, q, qd, qdd);
    traj.evaluate(t, Interpolation::kLinear, out.col(i % 3));
  }
  EXPECT_EQ(guard.count(), 0u);
}

// ---- finite differences ---------------------------------------------------------------------

TEST(JointTrajectory, FiniteDifferencesMatchASine) {
  // q = sin(w t + phi): |q'''| <= w^3. The three-point parabola gives velocity errors of order
  // h^2 w^3 everywhere and acceleration errors of order h w^3 at worst (non-uniform steps, ends);
  // a first-order velocity estimate would be off by ~ h w^2 / 2, 10x more than the bound.
  Rng rng(5);
  const double w = 2.0, h = 0.01;
  const VectorXd t = jittered_times(rng, 300, h);
  // A plain loop: GCC 12's AVX-512 maxCoeff() reduction trips a false -Werror=uninitialized.
  double h_max = 0;
  for (Index k = 1; k < t.size(); ++k) h_max = std::max(h_max, t(k) - t(k - 1));
  const Eigen::Vector2d phi(0.3, -1.1);
  MatrixXd q(2, t.size());
  for (Index k = 0; k < t.size(); ++k)
    for (Index j = 0; j < 2; ++j) q(j, k) = std::sin(w * t(k) + phi(j));
  JointTrajectory traj(t, q);
  traj.finite_difference_derivatives();
  ASSERT_TRUE(traj.has_velocities() && traj.has_accelerations());
  double max_qd_err = 0, max_qdd_err = 0;
  for (Index k = 0; k < t.size(); ++k)
    for (Index j = 0; j < 2; ++j) {
      max_qd_err = std::max(max_qd_err, std::abs(traj.qd()(j, k) - w * std::cos(w * t(k) + phi(j))));
      max_qdd_err = std::max(max_qdd_err, std::abs(traj.qdd()(j, k) + w * w * std::sin(w * t(k) + phi(j))));
    }
  EXPECT_LT(max_qd_err, w * w * w * h_max * h_max);
  EXPECT_LT(max_qdd_err, w * w * w * h_max);
}

TEST(JointTrajectory, FiniteDifferencesConvergeAtSecondOrder) {
  // On a smoothly graded grid the velocity error, ends included, falls 4x when h halves.
  auto max_error = [](Index n) {
    VectorXd t(n), q(n);
    for (Index k = 0; k < n; ++k) {
      const double x = static_cast<double>(k) / static_cast<double>(n - 1);
      t(k) = x + 0.1 * std::sin(std::numbers::pi * x);
      q(k) = std::exp(t(k));
    }
    JointTrajectory traj(t, q.transpose());
    traj.finite_difference_derivatives();
    return (traj.qd().row(0).transpose() - q).cwiseAbs().maxCoeff();
  };
  const double ratio = max_error(41) / max_error(81);
  EXPECT_GT(ratio, 3.5);
  EXPECT_LT(ratio, 4.5);
  EXPECT_THAT(error_message([] {
                JointTrajectory(VectorXd::LinSpaced(2, 0, 1), MatrixXd::Zero(1, 2)).finite_difference_derivatives();
              }),
              HasSubstr("needs at least 3 samples, got 2"));
}

TEST(JointTrajectory, SplineDerivativesAreExactForCubicsOnAnyGrid) {
  // Not-a-knot splines reproduce cubics, so qd and qdd are exact at every sample, ends included.
  Rng rng(4);
  for (Index n : {4, 5, 9, 40}) {
    const VectorXd t = jittered_times(rng, n, 0.05);
    MatrixXd q(2, n);
    for (Index k = 0; k < n; ++k) {
      const double x = t(k);
      q(0, k) = 0.3 - 1.2 * x + 0.7 * x * x - 2.1 * x * x * x;
      q(1, k) = 1.5 * x * x * x + 0.2 * x;
    }
    JointTrajectory traj(t, q);
    traj.spline_derivatives();
    for (Index k = 0; k < n; ++k) {
      const double x = t(k);
      EXPECT_NEAR(traj.qd()(0, k), -1.2 + 1.4 * x - 6.3 * x * x, 1e-9) << "n " << n << " k " << k;
      EXPECT_NEAR(traj.qdd()(0, k), 1.4 - 12.6 * x, 1e-8) << "n " << n << " k " << k;
      EXPECT_NEAR(traj.qd()(1, k), 4.5 * x * x + 0.2, 1e-9) << "n " << n << " k " << k;
      EXPECT_NEAR(traj.qdd()(1, k), 9.0 * x, 1e-8) << "n " << n << " k " << k;
    }
  }
}

TEST(JointTrajectory, SplineDerivativesConvergeAtFourthOrderInVelocity) {
  auto max_error = [](Index n) {
    VectorXd t = VectorXd::LinSpaced(n, 0.0, 2.0), q(n);
    for (Index k = 0; k < n; ++k) q(k) = std::sin(3.0 * t(k));
    JointTrajectory traj(t, q.transpose());
    traj.spline_derivatives();
    double e = 0;
    for (Index k = 0; k < n; ++k) e = std::max(e, std::abs(traj.qd()(0, k) - 3.0 * std::cos(3.0 * t(k))));
    return e;
  };
  // Not-a-knot cubic splines differentiate at O(h^3) to O(h^4) depending on the sample; halving
  // h must cut the worst velocity error by at least 7x.
  EXPECT_GT(max_error(41) / max_error(81), 7.0);
  EXPECT_THAT(error_message([] {
                JointTrajectory(VectorXd::LinSpaced(3, 0, 1), MatrixXd::Zero(1, 3)).spline_derivatives();
              }),
              HasSubstr("needs at least 4 samples, got 3"));
}

// ---- resampling and path length -------------------------------------------------------------

TEST(JointTrajectory, ResampleOnAUniformGrid) {
  Rng rng(6);
  const JointTrajectory traj((jittered_times(rng, 20, 0.1).array() + 1.0).matrix(), random_matrix(rng, 3, 20));
  const double dt = 0.05;
  const JointTrajectory r = traj.resample(dt, Interpolation::kCubic);
  EXPECT_TRUE(r.has_velocities());
  EXPECT_TRUE(r.has_accelerations());
  EXPECT_EQ(r.start_time(), traj.start_time());
  EXPECT_LE(r.end_time(), traj.end_time());
  EXPECT_GT(r.end_time(), traj.end_time() - dt);
  for (Index k = 0; k < r.size(); ++k) {
    EXPECT_NEAR(r.times()(k), traj.start_time() + static_cast<double>(k) * dt, 1e-12);
    EXPECT_LT((r.q().col(k) - traj.position(r.times()(k))).norm(), 1e-15);
    EXPECT_LT((r.qd().col(k) - traj.velocity(r.times()(k))).norm(), 1e-15);
  }
  // A duration that is a multiple of dt keeps the end sample.
  const JointTrajectory exact(VectorXd::LinSpaced(3, 0.0, 1.0), random_matrix(rng, 2, 3));
  const JointTrajectory r2 = exact.resample(0.1, Interpolation::kLinear);
  EXPECT_EQ(r2.size(), 11);
  EXPECT_EQ(r2.end_time(), 1.0);
  EXPECT_LT((r2.q().col(10) - exact.q().col(2)).norm(), 1e-15);
  EXPECT_FALSE(r2.has_accelerations());
  EXPECT_THAT(error_message([&] { (void)exact.resample(0.0); }), HasSubstr("dt must be positive"));
}

TEST(JointTrajectory, PathLength) {
  MatrixXd q(2, 3);
  q << 0, 3, 3,
       0, 4, 6;
  EXPECT_DOUBLE_EQ(JointTrajectory(VectorXd::LinSpaced(3, 0, 1), q).path_length(), 7.0);
}

// ---- time parameterization ------------------------------------------------------------------

struct LimitReport {
  double v_ratio = 0, a_ratio = 0;  // max over samples and joints of |qd| / v_max, |qdd| / a_max
};

LimitReport check_dense(const JointTrajectory& traj, const VectorXd& v_max, const VectorXd& a_max, double dt) {
  const JointTrajectory dense = traj.resample(dt, Interpolation::kCubic);
  LimitReport r;
  for (Index k = 0; k < dense.size(); ++k) {
    r.v_ratio = std::max(r.v_ratio, (dense.qd().col(k).cwiseAbs().cwiseQuotient(v_max)).maxCoeff());
    r.a_ratio = std::max(r.a_ratio, (dense.qdd().col(k).cwiseAbs().cwiseQuotient(a_max)).maxCoeff());
    // Finite differences of the sampled positions, independent of the interpolant's derivative.
    if (k > 0) {
      const VectorXd v = (dense.q().col(k) - dense.q().col(k - 1)) / (dense.times()(k) - dense.times()(k - 1));
      EXPECT_LE((v.cwiseAbs().cwiseQuotient(v_max)).maxCoeff(), 1.0 + 1e-9) << "sample " << k;
    }
  }
  return r;
}

// Knot indices at which the arm is at rest (the waypoints).
std::vector<Index> rest_knots(const JointTrajectory& traj) {
  std::vector<Index> rest;
  for (Index k = 0; k < traj.size(); ++k)
    if (traj.qd().col(k).isZero(0)) rest.push_back(k);
  return rest;
}

TEST(TimeParameterize, RespectsLimitsAndHitsEveryWaypoint) {
  // Baxter-like: 7 joints, the thesis's 1.0 rad/s speed limit, mixed acceleration limits.
  Rng rng(7);
  const Index dof = 7, n = 5;
  MatrixXd path(dof, n);
  rng.fill_uniform(path, -1.5, 1.5);
  const VectorXd v_max = VectorXd::Constant(dof, 1.0);
  VectorXd a_max(dof);
  rng.fill_uniform(a_max, 0.5, 3.0);
  const JointTrajectory traj = time_parameterize(path, v_max, a_max);

  const LimitReport r = check_dense(traj, v_max, a_max, 1e-3);
  EXPECT_LE(r.v_ratio, 1.0 + 1e-9);
  EXPECT_LE(r.a_ratio, 1.0 + 1e-9);
  // Time-optimal per segment: some joint is at a limit.
  EXPECT_GT(std::max(r.v_ratio, r.a_ratio), 1.0 - 1e-9);

  const auto rest = rest_knots(traj);
  ASSERT_EQ(rest.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(rest.front(), 0);
  EXPECT_EQ(rest.back(), traj.size() - 1);
  EXPECT_EQ(traj.start_time(), 0.0);
  for (Index i = 0; i < n; ++i) {
    EXPECT_EQ(traj.q().col(rest[static_cast<std::size_t>(i)]), path.col(i)) << "waypoint " << i;
    // Every sample between two waypoints lies on the straight segment joining them.
    if (i + 1 < n) {
      const VectorXd d = (path.col(i + 1) - path.col(i)).normalized();
      const double t0 = traj.times()(rest[static_cast<std::size_t>(i)]);
      const double t1 = traj.times()(rest[static_cast<std::size_t>(i + 1)]);
      for (int s = 0; s <= 50; ++s) {
        const VectorXd rel = traj.position(t0 + (t1 - t0) * s / 50.0) - path.col(i);
        EXPECT_LT((rel - rel.dot(d) * d).norm(), 1e-12);
        EXPECT_GE(rel.dot(d), -1e-12);
      }
    }
  }
}

TEST(TimeParameterize, ShortSegmentsUseATriangularProfile) {
  // 0.01 rad at 1 rad/s^2 cannot reach 1 rad/s: duration 2 sqrt(0.01 / 1) = 0.2 s.
  MatrixXd path(1, 2);
  path << 0.0, 0.01;
  const VectorXd v = VectorXd::Constant(1, 1.0), a = VectorXd::Constant(1, 1.0);
  const JointTrajectory traj = time_parameterize(path, v, a, 0.0, 2.0);
  EXPECT_EQ(traj.size(), 3);
  EXPECT_DOUBLE_EQ(traj.start_time(), 2.0);
  EXPECT_NEAR(traj.duration(), 0.2, 1e-12);
  EXPECT_NEAR(traj.qd()(0, 1), 0.1, 1e-12);  // peak speed sqrt(a d)
  const LimitReport r = check_dense(traj, v, a, 1e-4);
  EXPECT_LE(r.a_ratio, 1.0 + 1e-9);
  // A long one cruises: 2 rad at 1 rad/s, 1 rad/s^2 takes 2 / 1 + 1 / 1 = 3 s.
  path << 0.0, 2.0;
  EXPECT_NEAR(time_parameterize(path, v, a).duration(), 3.0, 1e-12);
}

TEST(TimeParameterize, TimeStepPutsWaypointsOnTheGrid) {
  Rng rng(8);
  const Index dof = 7, n = 4;
  MatrixXd path(dof, n);
  rng.fill_uniform(path, -1.0, 1.0);
  const VectorXd v_max = VectorXd::Constant(dof, 1.0), a_max = VectorXd::Constant(dof, 2.0);
  const double dt = 0.05;  // the thesis's 20 Hz
  const JointTrajectory traj = time_parameterize(path, v_max, a_max, dt);
  const JointTrajectory fastest = time_parameterize(path, v_max, a_max);
  EXPECT_GE(traj.duration(), fastest.duration());
  EXPECT_LT(traj.duration(), fastest.duration() + (n - 1) * dt + 1e-9);

  const JointTrajectory grid = traj.resample(dt);
  EXPECT_NEAR(grid.end_time(), traj.end_time(), 1e-9);
  const auto rest = rest_knots(traj);
  ASSERT_EQ(rest.size(), static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) {
    const double t_i = traj.times()(rest[static_cast<std::size_t>(i)]);
    const double steps = t_i / dt;
    EXPECT_NEAR(steps, std::round(steps), 1e-9);
    const auto k = static_cast<Index>(std::round(steps));
    EXPECT_LT((grid.q().col(k) - path.col(i)).norm(), 1e-9) << "waypoint " << i;
  }
  const LimitReport r = check_dense(traj, v_max, a_max, 1e-3);
  EXPECT_LE(r.v_ratio, 1.0 + 1e-9);
  EXPECT_LE(r.a_ratio, 1.0 + 1e-9);
}

TEST(TimeParameterize, RepeatedWaypointsAndSinglePoints) {
  MatrixXd path(2, 4);
  path << 0, 1, 1, 2,
          0, 0, 0, 1;
  const VectorXd lim = VectorXd::Constant(2, 1.0);
  const JointTrajectory traj = time_parameterize(path, lim, lim);
  EXPECT_EQ(rest_knots(traj).size(), 3u);  // the zero-length segment adds nothing
  EXPECT_EQ(traj.q().col(traj.size() - 1), path.col(3));
  const JointTrajectory single = time_parameterize(path.leftCols(1), lim, lim);
  EXPECT_EQ(single.size(), 1);
  EXPECT_EQ(single.position(0.0), path.col(0));
}

TEST(TimeParameterize, BadInputThrows) {
  MatrixXd path = MatrixXd::Zero(3, 2);
  const VectorXd ok = VectorXd::Ones(3);
  VectorXd neg = ok;
  neg(2) = -1.0;
  EXPECT_THAT(error_message([&] { (void)time_parameterize(path, neg, ok); }),
              HasSubstr("v_max entry 2 must be positive and finite, got -1"));
  EXPECT_THAT(error_message([&] { (void)time_parameterize(path, ok, VectorXd::Ones(2)); }),
              HasSubstr("a_max: expected size 3, got 2"));
  path(0, 1) = std::nan("");
  EXPECT_THAT(error_message([&] { (void)time_parameterize(path, ok, ok); }),
              HasSubstr("path: entry (0, 1) is nan"));
  EXPECT_THAT(error_message([&] { (void)time_parameterize(MatrixXd::Zero(3, 2), ok, ok, -0.1); }),
              HasSubstr("time_step must be >= 0"));
  EXPECT_THAT(error_message([&] { (void)time_parameterize(MatrixXd::Zero(0, 2), ok, ok); }),
              HasSubstr("dof, N >= 1, got 0x2"));
}

// ---- Savitzky-Golay -------------------------------------------------------------------------

TEST(SavitzkyGolay, HandComputedWindow5Order2) {
  // Classic 5-point quadratic weights (Savitzky & Golay 1964): centre (-3, 12, 17, 12, -3) / 35;
  // fitted value at the first window position (31, 9, -3, -5, 3) / 35, at the second
  // (9, 13, 12, 6, -5) / 35; the last two positions mirror them.
  const SavitzkyGolay sg(5, 2);
  VectorXd centre(5), first(5);
  centre << -3, 12, 17, 12, -3;
  first << 31, 9, -3, -5, 3;
  EXPECT_LT((sg.coefficients() - centre / 35).norm(), 1e-14);
  EXPECT_LT((sg.fit_matrix().row(0).transpose() - first / 35).norm(), 1e-14);

  MatrixXd x(1, 7);
  x << 2, -1, 3, 0, 5, 4, 1;
  // Ends use the first window (2, -1, 3, 0, 5) and the last (3, 0, 5, 4, 1):
  // y0 = (31*2 - 9 - 3*3 - 0 + 3*5) / 35 = 59/35,   y1 = (9*2 - 13 + 12*3 + 0 - 5*5) / 35 = 16/35,
  // y2 = (-3*2 - 12 + 17*3 + 0 - 3*5) / 35 = 18/35, y3 = (3 + 36 + 0 + 60 - 12) / 35 = 87/35,
  // y4 = (-9 + 0 + 85 + 48 - 3) / 35 = 121/35,      y5 = (-5*3 + 0 + 12*5 + 13*4 + 9) / 35 = 106/35,
  // y6 = (3*3 - 0 - 3*5 + 9*4 + 31) / 35 = 61/35.
  VectorXd expected(7);
  expected << 59, 16, 18, 87, 121, 106, 61;
  expected /= 35;
  EXPECT_LT((sg.apply(x).row(0).transpose() - expected).norm(), 1e-14);
}

TEST(SavitzkyGolay, PreservesPolynomialsUpToItsOrderIncludingTheEnds) {
  Rng rng(9);
  struct Case {
    Index window, order, n;
  };
  for (const Case c : {Case{21, 2, 60}, Case{21, 2, 21}, Case{7, 3, 30}, Case{5, 0, 12}, Case{9, 4, 40}}) {
    SCOPED_TRACE(testing::Message() << "window " << c.window << " order " << c.order << " n " << c.n);
    MatrixXd x(3, c.n);  // 3 joints over time
    for (Index j = 0; j < 3; ++j) {
      VectorXd coef(c.order + 1);
      rng.fill_uniform(coef, -1, 1);
      for (Index k = 0; k < c.n; ++k) {
        const double u = static_cast<double>(k) / static_cast<double>(c.n);
        double p = 0, power = 1;
        for (Index d = 0; d <= c.order; ++d, power *= u) p += coef(d) * power;
        x(j, k) = p;
      }
    }
    const MatrixXd y = savitzky_golay(x, c.window, c.order);
    EXPECT_LT((y - x).cwiseAbs().maxCoeff(), 1e-12);
    // The same signals laid out as columns.
    EXPECT_LT((savitzky_golay(x.transpose(), c.window, c.order, SignalLayout::kColumnsAreSignals) - y.transpose())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-14);
  }
  // One degree more is not preserved: the filter really smooths.
  MatrixXd cubic(1, 30);
  for (Index k = 0; k < 30; ++k) cubic(0, k) = std::pow(k / 30.0 - 0.5, 3);
  EXPECT_GT((savitzky_golay(cubic, 7, 2) - cubic).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(SavitzkyGolay, BadParametersThrow) {
  EXPECT_THAT(error_message([] { SavitzkyGolay(20, 2); }), HasSubstr("window must be odd and positive, got 20"));
  EXPECT_THAT(error_message([] { SavitzkyGolay(5, 5); }), HasSubstr("order must be in [0, window) = [0, 5), got 5"));
  EXPECT_THAT(error_message([] { SavitzkyGolay(5, -1); }), HasSubstr("order must be in"));
  EXPECT_THAT(error_message([] { (void)savitzky_golay(MatrixXd::Zero(7, 15), 21, 2); }),
              HasSubstr("window 21 is longer than the signal (15 samples)"));
  MatrixXd x = MatrixXd::Zero(2, 30);
  x(1, 3) = INFINITY;
  EXPECT_THAT(error_message([&] { (void)savitzky_golay(x, 21, 2); }), HasSubstr("x: entry (1, 3) is inf"));
}

// ---- Butterworth low-pass -------------------------------------------------------------------

// Amplitude of a sinusoid at frequency f fitted by least squares to y[first..].
double fitted_amplitude(const std::vector<double>& y, std::size_t first, double f, double fs) {
  Eigen::MatrixXd A(static_cast<Index>(y.size() - first), 2);
  VectorXd b(A.rows());
  for (Index i = 0; i < A.rows(); ++i) {
    const double t = static_cast<double>(first + static_cast<std::size_t>(i)) / fs;
    A(i, 0) = std::sin(2 * std::numbers::pi * f * t);
    A(i, 1) = std::cos(2 * std::numbers::pi * f * t);
    b(i) = y[first + static_cast<std::size_t>(i)];
  }
  const Eigen::Vector2d c = A.colPivHouseholderQr().solve(b);
  return c.norm();
}

TEST(ButterworthLowPass, UnitDcGain) {
  ButterworthLowPass lp(2, 4.0, 20.0);
  const auto& c = lp.coefficients();
  EXPECT_NEAR((c.b0 + c.b1 + c.b2) / (1 + c.a1 + c.a2), 1.0, 1e-14);
  const VectorXd step = Eigen::Vector2d(1.0, -3.0);
  VectorXd y(2);
  for (int i = 0; i < 300; ++i) lp.filter(step, y);
  EXPECT_LT((y - step).norm(), 1e-12);
}

TEST(ButterworthLowPass, GainMatchesTheDesignIncludingMinus3dBAtCutoff) {
  // The thesis's setting: actions at 20 Hz low-passed at 4 Hz. With pre-warping the digital
  // response is |H(f)|^2 = 1 / (1 + (tan(pi f / fs) / tan(pi fc / fs))^4), exactly 1/2 at fc.
  const double fs = 20.0, fc = 4.0;
  for (double f : {1.0, 2.0, 4.0, 7.0}) {
    SCOPED_TRACE(testing::Message() << "f = " << f);
    ButterworthLowPass lp(1, fc, fs);
    std::vector<double> y;
    VectorXd x(1);
    for (int i = 0; i < 4000; ++i) {
      x(0) = std::sin(2 * std::numbers::pi * f * i / fs);
      y.push_back(lp.filter(x)(0));
    }
    const double ratio = std::tan(std::numbers::pi * f / fs) / std::tan(std::numbers::pi * fc / fs);
    const double expected = 1.0 / std::sqrt(1.0 + std::pow(ratio, 4));
    EXPECT_NEAR(fitted_amplitude(y, 1000, f, fs), expected, 1e-9);
    if (f == fc) {
      EXPECT_NEAR(fitted_amplitude(y, 1000, f, fs), 1.0 / std::sqrt(2.0), 1e-9);
    }
  }
}

TEST(ButterworthLowPass, SteadyStateResetHasNoTransient) {
  ButterworthLowPass lp(3, 4.0, 20.0);
  const VectorXd x0 = Eigen::Vector3d(0.5, -1.25, 2.0);
  lp.reset(x0);
  for (int i = 0; i < 50; ++i) EXPECT_LT((lp.filter(x0) - x0).norm(), 1e-15) << "step " << i;
  // From the zero state the same input does have a transient.
  lp.reset();
  EXPECT_GT((lp.filter(x0) - x0).norm(), 0.1);
}

TEST(ButterworthLowPass, ChannelsAreIndependent) {
  ButterworthLowPass lp(2, 4.0, 20.0);
  VectorXd x(2), y(2);
  for (int i = 0; i < 20; ++i) {
    x << (i % 3 == 0 ? 1.0 : -0.5), 0.0;
    lp.filter(x, y);
    EXPECT_EQ(y(1), 0.0);
  }
  EXPECT_EQ(lp.output(), y);
}

TEST(ButterworthLowPass, FilterDoesNotAllocate) {
  ButterworthLowPass lp(7, 4.0, 20.0);
  VectorXd x = VectorXd::Ones(7), y(7);
  test::AllocationCounter guard;
  double sum = 0;
  for (int i = 0; i < 1000; ++i) {
    x(i % 7) = std::sin(i * 0.1);
    lp.filter(x, y);
    sum += lp.filter(x)(3);
    lp.filter(y, y);  // in place
  }
  lp.reset(x);
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(ButterworthLowPass, BadParametersThrow) {
  EXPECT_THAT(error_message([] { ButterworthLowPass(1, 10.0, 20.0); }),
              HasSubstr("cutoff_hz 10 must be below the Nyquist frequency 10 (sample_hz / 2)"));
  EXPECT_THAT(error_message([] { ButterworthLowPass(1, 4.0, -20.0); }),
              HasSubstr("sample_hz must be positive and finite, got -20"));
  EXPECT_THAT(error_message([] { ButterworthLowPass(1, 0.0, 20.0); }), HasSubstr("cutoff_hz must be positive"));
  EXPECT_THAT(error_message([] { ButterworthLowPass(0, 4.0, 20.0); }), HasSubstr("channels must be at least 1, got 0"));
  ButterworthLowPass lp(3, 4.0, 20.0);
  VectorXd two(2), three(3);
  EXPECT_THAT(error_message([&] { lp.filter(two, three); }), HasSubstr("ButterworthLowPass::filter: x: expected size 3, got 2"));
  EXPECT_THAT(error_message([&] { lp.reset(two); }), HasSubstr("reset: x0: expected size 3, got 2"));
}

}  // namespace
}  // namespace motiongen
