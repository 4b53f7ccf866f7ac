// plan(): STOMP on a trajectory problem, then the time parameterization and the exact validation,
// with the time of each phase (thesis ch. 4.5: the runtime is initialization + optimization, and
// the environment field's build, which the caller owns and adds).
//
// Time parameterization: the keyframe path is piecewise linear in joint space, and that exact
// geometry is what the validator checks; it is timed by time_parameterize (core/trajectory.hpp),
// the fastest trapezoidal profile per segment within the velocity and acceleration limits,
// at rest at each keyframe. The optimized duration T (STOMP-New's shared duration dimension) is
// reported beside it: it is what the costs saw, with the keyframes equally spaced in time.
#pragma once

#include <chrono>
#include <string>

#include <Eigen/Core>

#include "motiongen/collision/trajectory_validation.hpp"
#include "motiongen/core/trajectory.hpp"
#include "motiongen/planning/stomp.hpp"
#include "motiongen/planning/validation.hpp"

namespace motiongen::planning {

struct JointLimitVectors {
  Eigen::VectorXd lower, upper, velocity, acceleration;

  template <class Model>
  static JointLimitVectors of(const Model& model) {
    return {model.lower_limits(), model.upper_limits(), model.velocity_limits(), model.acceleration_limits()};
  }
};

/// A duration for the straight line from a to b over `transitions` equal steps: 1.5 × the
/// largest of the slowest joint's fastest rest-to-rest profile and what the keyframes' finite
/// differences need (a step Δ from rest is an acceleration Δ/dt², so T ≥ √(n·|b − a|/a_max)),
/// clamped to [t_min, t_max].
inline double initial_duration(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const JointLimitVectors& limits,
                               Index transitions, double t_min, double t_max) {
  double t = 0;
  for (Index j = 0; j < a.size(); ++j) {
    const double d = std::abs(b(j) - a(j)), v = limits.velocity(j), acc = limits.acceleration(j);
    const double tj = d * acc <= v * v ? 2 * std::sqrt(d / acc) : d / v + v / acc;
    t = std::max({t, tj, std::sqrt(static_cast<double>(transitions) * d / acc)});
  }
  return std::clamp(1.5 * t, t_min, t_max);
}

struct PlanTimings {
  double initialization_s = 0, optimization_s = 0, validation_s = 0;
  [[nodiscard]] double total_s() const { return initialization_s + optimization_s + validation_s; }
};

struct PlanResult {
  bool success = false;
  std::string failure;      // why not, when !success
  StompResult stomp;
  Eigen::MatrixXd path;     // dof × (N + 2): start, keyframes, goal
  double duration = 0;      // the optimized T (s)
  JointTrajectory trajectory;  // the path timed within the limits (see the file comment)
  ValidationReport validation;
  PlanTimings timings;
};

struct PlanOptions {
  StompOptions stomp;
  ValidationOptions validation;
  double initial_duration_s = 0;  // 0: initial_duration() from the limits
};

/// Runs STOMP on `problem` (a TrajectoryProblem, or any StompProblem whose one extra dimension
/// is the duration) from `initial` (dims × (N + 2)), then times and validates the result with
/// `checker` (exact scene + self-collision: WithSelfCollision over FclSphereSet).
template <StompProblem P, collision::ExactChecker C, class R>
PlanResult plan(const P& problem, const R& robot, const Eigen::MatrixXd& initial, C& checker,
                const JointLimitVectors& limits, const PlanOptions& options, double duration_min = 0.5,
                double duration_max = 20.0) {
  using clock = std::chrono::steady_clock;
  auto since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
  PlanResult out;
  auto t0 = clock::now();
  check(problem.extra_dims() == 1, "plan: the problem's one extra dimension must be the duration, it has ",
        problem.extra_dims());
  Eigen::VectorXd extra(1);
  extra(0) = options.initial_duration_s > 0
                 ? options.initial_duration_s
                 : initial_duration(problem.start(), problem.goal(), limits, initial.cols() - 1, duration_min, duration_max);
  out.timings.initialization_s = since(t0);
  t0 = clock::now();
  out.stomp = stomp(problem, initial, extra, options.stomp);
  out.timings.optimization_s = since(t0);
  out.path = out.stomp.Q;
  out.duration = out.stomp.extra(0);
  if (!out.stomp.feasible) {
    out.failure = motiongen::detail::concat("no feasible trajectory (", to_string(out.stomp.status), " after ",
                                 out.stomp.iterations, " iterations)");
    return out;
  }
  t0 = clock::now();
  out.trajectory = time_parameterize(out.path, limits.velocity, limits.acceleration);
  out.validation = validate_plan(checker, robot, out.path, out.trajectory, limits.lower, limits.upper,
                                 limits.velocity, limits.acceleration, options.validation);
  out.timings.validation_s = since(t0);
  if (!out.validation.valid) {
    out.failure = "exact validation failed: " + out.validation.reason;
    return out;
  }
  out.success = true;
  return out;
}

}  // namespace motiongen::planning
