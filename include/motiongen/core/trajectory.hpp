// JointTrajectory: sampled joint-space trajectories, their interpolation, derivatives and timing.
//
// The tracking chapters (thesis ch. 2 and 3) work on trajectories of N keyframes equally spaced in
// time (0.05 s, 20 Hz; sec. 2.4, 3.4.1) with positions, velocities and accelerations per joint,
// generated from random waypoints and limited to a maximum joint speed of 1.0 rad/s (sec. 2.5,
// 2.6.1, 3.5.2); the planning chapter (ch. 4) times its keyframes before execution.
//
// Layout: times is N x 1, strictly increasing (seconds); q, qd, qdd are dof x N (radians, rad/s,
// rad/s^2), column k = sample k, the layout every later module uses. qd and qdd may be empty
// (0 x 0) when unknown. Interpolation never extrapolates: t outside [t0, tN] is an Error.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "motiongen/core/error.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen {

enum class Interpolation {
  kLinear,  // piecewise linear in q; velocity = segment slope, acceleration = 0
  kCubic,   // cubic Hermite: C1, through every sample with slope qd (see JointTrajectory)
};

class JointTrajectory {
 public:
  /// An empty trajectory (0 samples); every query on it is an Error.
  JointTrajectory() = default;

  /// Validates sizes (qd, qdd empty or dof x N), finiteness and strictly increasing times.
  JointTrajectory(Eigen::VectorXd times, Eigen::MatrixXd q, Eigen::MatrixXd qd = {},
                  Eigen::MatrixXd qdd = {})
      : times_(std::move(times)), q_(std::move(q)), qd_(std::move(qd)), qdd_(std::move(qdd)) {
    validate();
  }

  [[nodiscard]] Index dof() const { return q_.rows(); }
  [[nodiscard]] Index size() const { return q_.cols(); }  // number of samples N
  [[nodiscard]] bool empty() const { return q_.cols() == 0; }
  [[nodiscard]] const Eigen::VectorXd& times() const { return times_; }
  [[nodiscard]] const Eigen::MatrixXd& q() const { return q_; }
  [[nodiscard]] const Eigen::MatrixXd& qd() const { return qd_; }
  [[nodiscard]] const Eigen::MatrixXd& qdd() const { return qdd_; }
  [[nodiscard]] bool has_velocities() const { return qd_.cols() > 0; }
  [[nodiscard]] bool has_accelerations() const { return qdd_.cols() > 0; }
  [[nodiscard]] double start_time() const { return non_empty("start_time").times_(0); }
  [[nodiscard]] double end_time() const { return non_empty("end_time").times_(size() - 1); }
  [[nodiscard]] double duration() const { return end_time() - start_time(); }

  /// Replaces the velocities (dof x N, or empty to drop them); validated like the constructor.
  void set_velocities(Eigen::MatrixXd qd) {
    qd_ = std::move(qd);
    validate();
  }
  void set_accelerations(Eigen::MatrixXd qdd) {
    qdd_ = std::move(qdd);
    validate();
  }

  /// Interpolated position at t in [t0, tN], written into q_out (size dof); allocation-free.
  ///
  /// kCubic is the cubic Hermite spline through (t_k, q_k) with slopes qd_k when velocities are
  /// present (exact for cubic motions with exact qd); without them the slopes are those of the
  /// parabola through each sample and its neighbours (as in finite_difference_derivatives), so
  /// quadratics are reproduced exactly. Hermite rather than a global C2 spline: it is local,
  /// honours the stored velocities and never overshoots a segment's samples by more than its
  /// slopes imply.
  void evaluate(double t, Interpolation method, Eigen::Ref<Eigen::VectorXd> q_out) const {
    check_size(q_out.size(), dof(), "JointTrajectory::evaluate: q_out");
    evaluate_impl(t, method, q_out.data(), nullptr, nullptr);
  }
  /// Also the interpolant's time derivative (at a sample: the slope of the segment to its right,
  /// for the last sample the one to its left).
  void evaluate(double t, Interpolation method, Eigen::Ref<Eigen::VectorXd> q_out,
                Eigen::Ref<Eigen::VectorXd> qd_out) const {
    check_size(q_out.size(), dof(), "JointTrajectory::evaluate: q_out");
    check_size(qd_out.size(), dof(), "JointTrajectory::evaluate: qd_out");
    evaluate_impl(t, method, q_out.data(), qd_out.data(), nullptr);
  }
  /// Also the interpolant's second derivative (zero for kLinear).
  void evaluate(double t, Interpolation method, Eigen::Ref<Eigen::VectorXd> q_out,
                Eigen::Ref<Eigen::VectorXd> qd_out, Eigen::Ref<Eigen::VectorXd> qdd_out) const {
    check_size(q_out.size(), dof(), "JointTrajectory::evaluate: q_out");
    check_size(qd_out.size(), dof(), "JointTrajectory::evaluate: qd_out");
    check_size(qdd_out.size(), dof(), "JointTrajectory::evaluate: qdd_out");
    evaluate_impl(t, method, q_out.data(), qd_out.data(), qdd_out.data());
  }

  [[nodiscard]] Eigen::VectorXd position(double t, Interpolation method = Interpolation::kCubic) const {
    Eigen::VectorXd q(dof());
    evaluate(t, method, q);
    return q;
  }
  [[nodiscard]] Eigen::VectorXd velocity(double t, Interpolation method = Interpolation::kCubic) const {
    Eigen::VectorXd q(dof()), qd(dof());
    evaluate(t, method, q, qd);
    return qd;
  }

  /// Samples at t0, t0 + dt, ... up to tN: q and qd (and qdd for kCubic) of the interpolant.
  /// tN is the last sample only when the duration is a multiple of dt (to 1e-9 steps); otherwise
  /// the grid stops at the last point before tN (time_parameterize(..., time_step) makes every
  /// segment a multiple of the step, so its waypoints land on the grid).
  [[nodiscard]] JointTrajectory resample(double dt, Interpolation method = Interpolation::kCubic) const {
    check_positive(dt, "JointTrajectory::resample: dt");
    non_empty("resample");
    const double t0 = start_time(), tn = end_time();
    const auto steps = static_cast<Index>(std::floor((tn - t0) / dt + 1e-9));
    const Index n = steps + 1;
    Eigen::VectorXd t(n);
    Eigen::MatrixXd q(dof(), n), qd(dof(), n), qdd;
    const bool cubic = method == Interpolation::kCubic;
    if (cubic) qdd.resize(dof(), n);
    for (Index k = 0; k < n; ++k) {
      // The grid's own rounding may step past tN by < 1e-9 dt; that point is tN.
      t(k) = std::min(t0 + static_cast<double>(k) * dt, tn);
      evaluate_impl(t(k), method, q.col(k).data(), qd.col(k).data(),
                    cubic ? qdd.col(k).data() : nullptr);
    }
    return JointTrajectory(std::move(t), std::move(q), std::move(qd), std::move(qdd));
  }

  /// Fills qd and qdd from q by the interpolating cubic spline through the samples with
  /// not-a-knot ends (the default of scipy.interpolate.CubicSpline): qd and qdd are the spline's
  /// first and second derivatives at the samples, so any cubic in t is differentiated exactly.
  /// This is how the thesis estimates the acceleration its robot cannot measure (ch. 2.5).
  /// O(N) per joint (the not-a-knot rows are eliminated into a tridiagonal system). Needs N >= 4.
  void spline_derivatives() {
    const Index n = size();
    check(n >= 4, "JointTrajectory::spline_derivatives: needs at least 4 samples, got ", n);
    const Index m = n - 2;  // unknowns M_1 .. M_{n-2}; M_0 and M_{n-1} follow from the end rows
    Eigen::VectorXd h = times_.tail(n - 1) - times_.head(n - 1);
    Eigen::MatrixXd delta(dof(), n - 1);
    for (Index i = 0; i < n - 1; ++i) delta.col(i) = (q_.col(i + 1) - q_.col(i)) / h(i);
    Eigen::VectorXd lower(m), diag(m), upper(m);
    Eigen::MatrixXd rhs(dof(), m);
    for (Index k = 0; k < m; ++k) {
      const Index i = k + 1;
      lower(k) = h(i - 1);
      diag(k) = 2 * (h(i - 1) + h(i));
      upper(k) = h(i);
      rhs.col(k) = 6 * (delta.col(i) - delta.col(i - 1));
    }
    // Not-a-knot: M_0 = ((h0 + h1) M_1 − h0 M_2) / h1 folded into the first row, and the mirror
    // image into the last one.
    diag(0) += h(0) * (h(0) + h(1)) / h(1);
    upper(0) -= h(0) * h(0) / h(1);
    const Index e = n - 2;  // last segment index
    diag(m - 1) += h(e) * (h(e - 1) + h(e)) / h(e - 1);
    lower(m - 1) -= h(e) * h(e) / h(e - 1);
    // Thomas algorithm, all joints at once.
    for (Index k = 1; k < m; ++k) {
      const double w = lower(k) / diag(k - 1);
      diag(k) -= w * upper(k - 1);
      rhs.col(k) -= w * rhs.col(k - 1);
    }
    Eigen::MatrixXd M(dof(), n);
    M.col(m) = rhs.col(m - 1) / diag(m - 1);
    for (Index k = m - 2; k >= 0; --k) M.col(k + 1) = (rhs.col(k) - upper(k) * M.col(k + 2)) / diag(k);
    M.col(0) = ((h(0) + h(1)) * M.col(1) - h(0) * M.col(2)) / h(1);
    M.col(n - 1) = ((h(e - 1) + h(e)) * M.col(n - 2) - h(e) * M.col(n - 3)) / h(e - 1);
    qd_.resize(dof(), n);
    for (Index i = 0; i < n - 1; ++i) qd_.col(i) = delta.col(i) - h(i) * (2 * M.col(i) + M.col(i + 1)) / 6;
    qd_.col(n - 1) = delta.col(e) + h(e) * (M.col(e) + 2 * M.col(n - 1)) / 6;
    qdd_ = std::move(M);
  }

  /// Fills qd and qdd from q by finite differences on the (possibly non-uniform) times: interior
  /// samples use the parabola through the sample and its two neighbours (second-order accurate
  /// velocity); the first and last samples use the parabola through the first / last three
  /// samples (one-sided; velocity second order, acceleration first order). Needs N >= 3.
  void finite_difference_derivatives() {
    const Index n = size();
    check(n >= 3, "JointTrajectory::finite_difference_derivatives: needs at least 3 samples, got ", n);
    qd_.resize(dof(), n);
    qdd_.resize(dof(), n);
    for (Index k = 0; k < n; ++k) {
      // Parabola through samples c-1, c, c+1, evaluated at sample k (k = c except at the ends).
      const Index c = std::clamp<Index>(k, 1, n - 2);
      const double h1 = times_(c) - times_(c - 1), h2 = times_(c + 1) - times_(c);
      const auto qm = q_.col(c - 1), q0 = q_.col(c), qp = q_.col(c + 1);
      qdd_.col(k) = 2.0 * (qm / (h1 * (h1 + h2)) - q0 / (h1 * h2) + qp / (h2 * (h1 + h2)));
      if (k == c) {
        qd_.col(k) = -h2 / (h1 * (h1 + h2)) * qm + (h2 - h1) / (h1 * h2) * q0 + h1 / (h2 * (h1 + h2)) * qp;
      } else if (k == 0) {
        qd_.col(k) = -(2 * h1 + h2) / (h1 * (h1 + h2)) * qm + (h1 + h2) / (h1 * h2) * q0 -
                     h1 / (h2 * (h1 + h2)) * qp;
      } else {
        qd_.col(k) = h2 / (h1 * (h1 + h2)) * qm - (h1 + h2) / (h1 * h2) * q0 +
                     (h1 + 2 * h2) / (h2 * (h1 + h2)) * qp;
      }
    }
  }

  /// Sum over segments of |q_{k+1} - q_k| (Euclidean norm in joint space, radians).
  [[nodiscard]] double path_length() const {
    double length = 0.0;
    for (Index k = 0; k + 1 < size(); ++k) length += (q_.col(k + 1) - q_.col(k)).norm();
    return length;
  }

 private:
  const JointTrajectory& non_empty(const char* what) const {
    check(!empty(), "JointTrajectory::", what, ": the trajectory is empty");
    return *this;
  }

  void validate() const {
    const Index n = times_.size();
    check(q_.cols() == n, "JointTrajectory: times has ", n, " entries but q has ", q_.cols(),
          " columns (one per sample)");
    if (n == 0) return;
    check(q_.rows() > 0, "JointTrajectory: q has 0 rows (dof must be at least 1)");
    // 0 x 0 means "not known"; anything else must be dof x N.
    if (qd_.rows() != 0 || qd_.cols() != 0) check_shape(qd_.rows(), qd_.cols(), dof(), n, "JointTrajectory: qd");
    if (qdd_.rows() != 0 || qdd_.cols() != 0)
      check_shape(qdd_.rows(), qdd_.cols(), dof(), n, "JointTrajectory: qdd");
    check_finite(times_, "JointTrajectory: times");
    check_finite(q_, "JointTrajectory: q");
    check_finite(qd_, "JointTrajectory: qd");
    check_finite(qdd_, "JointTrajectory: qdd");
    for (Index k = 1; k < n; ++k)
      check(times_(k) > times_(k - 1), "JointTrajectory: times must be strictly increasing, but times(", k,
            ") = ", times_(k), " <= times(", k - 1, ") = ", times_(k - 1));
  }

  // Slope of sample i of joint j for Hermite interpolation without stored velocities.
  [[nodiscard]] double tangent(Index i, Index j) const {
    const Index n = size();
    if (n == 2) return (q_(j, 1) - q_(j, 0)) / (times_(1) - times_(0));
    const Index c = std::clamp<Index>(i, 1, n - 2);
    const double h1 = times_(c) - times_(c - 1), h2 = times_(c + 1) - times_(c);
    const double qm = q_(j, c - 1), q0 = q_(j, c), qp = q_(j, c + 1);
    if (i == c) return -h2 / (h1 * (h1 + h2)) * qm + (h2 - h1) / (h1 * h2) * q0 + h1 / (h2 * (h1 + h2)) * qp;
    if (i == 0)
      return -(2 * h1 + h2) / (h1 * (h1 + h2)) * qm + (h1 + h2) / (h1 * h2) * q0 - h1 / (h2 * (h1 + h2)) * qp;
    return h2 / (h1 * (h1 + h2)) * qm - (h1 + h2) / (h1 * h2) * q0 + (h1 + 2 * h2) / (h2 * (h1 + h2)) * qp;
  }

  void evaluate_impl(double t, Interpolation method, double* q, double* qd, double* qdd) const {
    non_empty("evaluate");
    const Index n = size(), m = dof();
    check(t >= times_(0) && t <= times_(n - 1), "JointTrajectory::evaluate: t = ", t, " is outside [",
          times_(0), ", ", times_(n - 1), "]");
    if (n == 1) {
      for (Index j = 0; j < m; ++j) {
        q[j] = q_(j, 0);
        if (qd) qd[j] = 0.0;
        if (qdd) qdd[j] = 0.0;
      }
      return;
    }
    // Segment k with t_k <= t < t_{k+1}; t = tN belongs to the last segment.
    const double* begin = times_.data();
    Index k = static_cast<Index>(std::upper_bound(begin, begin + n, t) - begin) - 1;
    k = std::min(k, n - 2);
    const double h = times_(k + 1) - times_(k);
    const double s = (t - times_(k)) / h;
    if (method == Interpolation::kLinear) {
      for (Index j = 0; j < m; ++j) {
        const double p0 = q_(j, k), p1 = q_(j, k + 1);
        q[j] = p0 + s * (p1 - p0);
        if (qd) qd[j] = (p1 - p0) / h;
        if (qdd) qdd[j] = 0.0;
      }
      return;
    }
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -d00, d11 = 3 * s2 - 2 * s;
    const double e00 = 12 * s - 6, e10 = 6 * s - 4, e01 = -e00, e11 = 6 * s - 2;
    const bool stored = has_velocities();
    for (Index j = 0; j < m; ++j) {
      const double p0 = q_(j, k), p1 = q_(j, k + 1);
      const double m0 = h * (stored ? qd_(j, k) : tangent(k, j));
      const double m1 = h * (stored ? qd_(j, k + 1) : tangent(k + 1, j));
      q[j] = h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1;
      if (qd) qd[j] = (d00 * p0 + d10 * m0 + d01 * p1 + d11 * m1) / h;
      if (qdd) qdd[j] = (e00 * p0 + e10 * m0 + e01 * p1 + e11 * m1) / (h * h);
    }
  }

  Eigen::VectorXd times_;
  Eigen::MatrixXd q_;
  Eigen::MatrixXd qd_;
  Eigen::MatrixXd qdd_;
};

/// Time-optimal straight-line timing of a joint-space path with rest at every waypoint.
///
/// path is dof x N waypoints, v_max and a_max per joint (> 0). Each segment q_i -> q_{i+1} is a
/// straight line in joint space traversed with one synchronized trapezoidal (or, if too short to
/// reach the cruise speed, triangular) profile s(t) in [0, 1], chosen as the fastest for which
/// every joint j stays within |qd_j| <= v_max_j and |qdd_j| <= a_max_j; the arm stops at every
/// waypoint, so the path of the trajectory is exactly the polyline. If time_step > 0, every
/// segment's duration is rounded up to a multiple of it (by lowering the cruise speed), so that
/// resample(time_step) lands on every waypoint. Consecutive identical waypoints (zero-length
/// segments) add no time and no sample.
///
/// The result holds the knots of the profiles (segment ends and phase switches) with exact q and
/// qd; cubic Hermite interpolation (resample(dt, kCubic)) reproduces the piecewise-quadratic
/// profile exactly, including its piecewise-constant acceleration. qdd is left empty because the
/// acceleration jumps at the knots.
[[nodiscard]] inline JointTrajectory time_parameterize(const Eigen::Ref<const Eigen::MatrixXd>& path,
                                                       const Eigen::Ref<const Eigen::VectorXd>& v_max,
                                                       const Eigen::Ref<const Eigen::VectorXd>& a_max,
                                                       double time_step = 0.0, double start_time = 0.0) {
  const Index dof = path.rows(), n = path.cols();
  check(dof > 0 && n > 0, "time_parameterize: path must be dof x N with dof, N >= 1, got ", dof, "x", n);
  check_size(v_max.size(), dof, "time_parameterize: v_max");
  check_size(a_max.size(), dof, "time_parameterize: a_max");
  check_finite(path, "time_parameterize: path");
  for (Index j = 0; j < dof; ++j) {
    check(v_max(j) > 0 && std::isfinite(v_max(j)), "time_parameterize: v_max entry ", j,
          " must be positive and finite, got ", v_max(j));
    check(a_max(j) > 0 && std::isfinite(a_max(j)), "time_parameterize: a_max entry ", j,
          " must be positive and finite, got ", a_max(j));
  }
  check(time_step >= 0 && std::isfinite(time_step), "time_parameterize: time_step must be >= 0 and finite, got ",
        time_step);
  check(std::isfinite(start_time), "time_parameterize: start_time must be finite, got ", start_time);

  // At most 4 knots per segment (start, end of acceleration, start of deceleration, end).
  Eigen::VectorXd t(3 * (n - 1) + 1);
  Eigen::MatrixXd q(dof, t.size()), qd(dof, t.size());
  Index knots = 0;
  auto push = [&](double time, const Eigen::VectorXd& position, const Eigen::VectorXd& velocity) {
    t(knots) = time;
    q.col(knots) = position;
    qd.col(knots) = velocity;
    ++knots;
  };
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dof);
  double now = start_time;
  push(now, path.col(0), zero);
  for (Index i = 0; i + 1 < n; ++i) {
    const Eigen::VectorXd d = path.col(i + 1) - path.col(i);
    if ((d.array() == 0.0).all()) continue;
    // Limits on the path parameter s: |d_j| s' <= v_j and |d_j| s'' <= a_j for every joint.
    double v = std::numeric_limits<double>::infinity(), a = v;
    for (Index j = 0; j < dof; ++j) {
      if (d(j) == 0.0) continue;
      v = std::min(v, v_max(j) / std::abs(d(j)));
      a = std::min(a, a_max(j) / std::abs(d(j)));
    }
    // Fastest profile for distance 1: trapezoid if the cruise speed v is reached, else triangle.
    const bool trapezoid = v * v / a <= 1.0;
    const double t_min = trapezoid ? 1.0 / v + v / a : 2.0 / std::sqrt(a);
    double duration = t_min, t_acc = trapezoid ? v / a : 1.0 / std::sqrt(a);
    double cruise = trapezoid ? v : std::sqrt(a), accel = a;
    if (time_step > 0) {
      auto steps = std::ceil(t_min / time_step);
      if (steps * time_step < t_min) steps += 1;  // k * dt may round below t_min
      if (steps * time_step > t_min) {
        // Stretched: keep the acceleration phase at a, lower the cruise speed. t_acc is the
        // smaller root of a t (T - t) = 1, from the larger one (no cancellation); near the
        // triangle the root is ill-conditioned, so speed and acceleration are then re-derived
        // from t_acc to cover exactly distance 1 (a(t) = 1 / (t (T - t)) is flat there).
        duration = steps * time_step;
        const double disc = std::sqrt(std::max(0.0, duration * duration - 4.0 / a));
        t_acc = std::min(2.0 / (a * (duration + disc)), 0.5 * duration);
        cruise = 1.0 / (duration - t_acc);
        accel = cruise / t_acc;
      }
    }
    const double t_cruise = duration - 2.0 * t_acc;
    const Eigen::VectorXd q_i = path.col(i);
    const double s_acc = 0.5 * accel * t_acc * t_acc;
    push(now + t_acc, q_i + s_acc * d, cruise * d);
    if (t_cruise > 1e-12 * duration) push(now + t_acc + t_cruise, q_i + (1.0 - s_acc) * d, cruise * d);
    now += duration;
    push(now, path.col(i + 1), zero);  // the waypoint itself, exactly
  }
  return JointTrajectory(t.head(knots), q.leftCols(knots), qd.leftCols(knots));
}

}  // namespace motiongen
