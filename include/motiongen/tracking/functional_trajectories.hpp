// Functional (pick-and-place) reference trajectories, thesis ch. 2.5: a start and a goal tool
// point drawn uniformly from a box in front of and beside the robot, 1-2 extra waypoints in a
// stated share of them (0.6 in the thesis), every waypoint at least a stated distance (0.15 m)
// from the others; each waypoint is solved by IK (tool pointing down, random yaw, seeded from the
// previous waypoint's solution so consecutive configurations stay on one branch), the joint path
// is the polyline through them, timed by core's time_parameterize to a maximum joint speed (the
// thesis: 0.6, 0.8 and 1.0 rad/s in equal parts) and the acceleration limits, and sampled at the
// control period. A candidate is rejected and redrawn when IK fails, waypoints are too close, the
// sampled trajectory leaves the joint, velocity or acceleration limits, or the caller's
// configuration check (self-collision; tracking/ does not see collision/) fails on any sample;
// every rejection is counted by reason.
//
// The arm stops at every waypoint (time_parameterize's synchronized trapezoids); the thesis does
// not say how its trajectories were timed.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "motiongen/core/error.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/core/trajectory.hpp"
#include "motiongen/kinematics/ik.hpp"

namespace motiongen::tracking {

struct FunctionalTrajectoryOptions {
  std::string base = "base";           // IK chain from this link ...
  std::string tip = "left_gripper";    // ... to this frame (the tool point)
  Eigen::Vector3d region_min = Eigen::Vector3d(0.35, -0.2, -0.35);  // tool points, model root frame, m
  Eigen::Vector3d region_max = Eigen::Vector3d(1.05, 1.2, 0.65);
  double waypoint_share = 0.6;   // share of trajectories with 1-2 extra waypoints
  double min_separation = 0.15;  // m between any two waypoints of a trajectory
  double dt = 0.05;              // sampling period of the result, s
  double max_yaw = M_PI / 2;     // tool yaw about the vertical drawn from [-max_yaw, max_yaw]
  int max_draws = 10000;         // candidates per trajectory before giving up (an Error)

  void validate() const {
    check((region_max - region_min).minCoeff() > 0 && region_min.allFinite() && region_max.allFinite(),
          "FunctionalTrajectoryOptions: region_min must be below region_max in every axis");
    check(waypoint_share >= 0 && waypoint_share <= 1, "FunctionalTrajectoryOptions: waypoint_share = ",
          waypoint_share, " must be in [0, 1]");
    check(min_separation >= 0 && std::isfinite(min_separation), "FunctionalTrajectoryOptions: min_separation = ",
          min_separation, " must be non-negative");
    check(dt > 0 && std::isfinite(dt), "FunctionalTrajectoryOptions: dt = ", dt, " must be positive");
    check(max_draws >= 1, "FunctionalTrajectoryOptions: max_draws must be at least 1");
  }
};

/// Why candidates were rejected (cumulative over a generator's life).
struct RejectionCounts {
  long too_close = 0, ik_failed = 0, joint_limits = 0, velocity = 0, acceleration = 0, configuration = 0;
  long accepted = 0;
  long total_rejected() const { return too_close + ik_failed + joint_limits + velocity + acceleration + configuration; }
};

struct FunctionalTrajectory {
  JointTrajectory reference;            // sampled every dt: q, qd, qdd
  double max_speed = 0.0;               // rad/s it was timed to
  std::vector<Eigen::Vector3d> points;  // the tool waypoints, start and goal included
};

class FunctionalTrajectoryGenerator {
 public:
  FunctionalTrajectoryGenerator(const kinematics::Model<double>& model, FunctionalTrajectoryOptions options)
      : model_(model),
        options_(std::move(options)),
        chain_(kinematics::make_chain(model_, options_.base, options_.tip)),
        data_(model_),
        ws_(model_),
        result_(model_) {
    options_.validate();
    const Eigen::VectorXd a = model_.acceleration_limits();
    for (Index i = 0; i < a.size(); ++i)
      check(std::isfinite(a(i)) && a(i) > 0, "FunctionalTrajectoryGenerator: joint '",
            model_.joint_name(static_cast<int>(i)), "' has no acceleration limit (load the limits file)");
    ik_.restarts = 20;
    ik_.max_iterations = 2000;
    ik_.tolerance = 1e-4;
  }

  const RejectionCounts& rejections() const { return rejections_; }
  const FunctionalTrajectoryOptions& options() const { return options_; }

  /// One accepted trajectory timed to max_speed (rad/s, every joint); `valid(q)` is the caller's
  /// per-configuration check (e.g. self-collision), called on every sample.
  template <class Valid>
  FunctionalTrajectory sample(Rng& rng, double max_speed, Valid&& valid) {
    check_speed(max_speed, "sample");
    for (int draw = 0; draw < options_.max_draws; ++draw) {
      FunctionalTrajectory out;
      out.max_speed = max_speed;
      const int extra = rng.uniform() < options_.waypoint_share ? 1 + static_cast<int>(rng.uniform_index(2)) : 0;
      bool close = false;
      for (int k = 0; k < extra + 2; ++k) {
        Eigen::Vector3d p;
        for (int d = 0; d < 3; ++d) p(d) = rng.uniform(options_.region_min(d), options_.region_max(d));
        for (const auto& o : out.points) close = close || (o - p).norm() < options_.min_separation;
        out.points.push_back(p);
      }
      if (close) {
        ++rejections_.too_close;
        continue;
      }
      const Built b = build(out, max_speed, valid, [&](std::size_t) {
        const double yaw = rng.uniform(-options_.max_yaw, options_.max_yaw);
        return std::pair{yaw, rng.next_u64()};
      });
      switch (b.outcome) {
        case Outcome::kOk:
          ++rejections_.accepted;
          return out;
        case Outcome::kIkFailed: ++rejections_.ik_failed; break;
        case Outcome::kJointLimits: ++rejections_.joint_limits; break;
        case Outcome::kVelocity: ++rejections_.velocity; break;
        case Outcome::kAcceleration: ++rejections_.acceleration; break;
        case Outcome::kConfiguration: ++rejections_.configuration; break;
      }
    }
    throw Error("FunctionalTrajectoryGenerator::sample: no valid trajectory in " + std::to_string(options_.max_draws) +
                " draws (region unreachable, or the configuration check rejects everything)");
  }

  /// A trajectory through the caller's tool points (start, waypoints, goal; e.g. the corners of
  /// a square, thesis fig. 2.8c), the tool pointing down at `yaw` about the vertical, each point
  /// solved by IK seeded from the previous solution (`ik_seed` seeds the restarts), timed to
  /// max_speed like sample(). Not counted in rejections(); a point IK cannot reach, or a
  /// trajectory that leaves the limits or fails `valid`, is an Error naming which and where.
  template <class Valid>
  FunctionalTrajectory through(const std::vector<Eigen::Vector3d>& points, double max_speed, Valid&& valid,
                               double yaw = 0.0, std::uint64_t ik_seed = 1) {
    check(points.size() >= 2, "FunctionalTrajectoryGenerator::through: need at least 2 points, got ", points.size());
    for (std::size_t k = 0; k < points.size(); ++k)
      check(points[k].allFinite(), "FunctionalTrajectoryGenerator::through: point ", k, " is not finite");
    check(std::isfinite(yaw), "FunctionalTrajectoryGenerator::through: yaw is not finite");
    check_speed(max_speed, "through");
    FunctionalTrajectory out;
    out.max_speed = max_speed;
    out.points = points;
    Rng seeds(ik_seed);
    const Built b = build(out, max_speed, valid, [&](std::size_t) { return std::pair{yaw, seeds.next_u64()}; });
    const auto where = [&] { return motiongen::detail::concat(" at sample ", b.sample, " (t = ", b.sample * options_.dt, " s)"); };
    switch (b.outcome) {
      case Outcome::kOk: return out;
      case Outcome::kIkFailed:
        fail("FunctionalTrajectoryGenerator::through: IK did not reach point ", b.point, " (", points[b.point].x(), ", ",
             points[b.point].y(), ", ", points[b.point].z(), ") with the tool pointing down");
      case Outcome::kJointLimits: fail("FunctionalTrajectoryGenerator::through: the trajectory leaves the joint limits", where());
      case Outcome::kVelocity: fail("FunctionalTrajectoryGenerator::through: the trajectory exceeds a velocity limit", where());
      case Outcome::kAcceleration:
        fail("FunctionalTrajectoryGenerator::through: the trajectory exceeds an acceleration limit", where());
      case Outcome::kConfiguration: fail("FunctionalTrajectoryGenerator::through: the caller's check rejects the configuration", where());
    }
    return out;
  }

 private:
  enum class Outcome { kOk, kIkFailed, kJointLimits, kVelocity, kAcceleration, kConfiguration };
  struct Built {
    Outcome outcome = Outcome::kOk;
    std::size_t point = 0;  // the waypoint IK failed on
    Index sample = 0;       // the sample a check failed on
  };

  void check_speed(double max_speed, const char* who) const {
    check(max_speed > 0 && std::isfinite(max_speed), "FunctionalTrajectoryGenerator::", who, ": max_speed = ",
          max_speed, " must be positive");
    const Eigen::VectorXd vel = model_.velocity_limits();
    for (Index i = 0; i < vel.size(); ++i)
      check(max_speed <= vel(i), "FunctionalTrajectoryGenerator::", who, ": max_speed ", max_speed,
            " exceeds the velocity limit of joint '", model_.joint_name(static_cast<int>(i)), "' (", vel(i), ")");
  }

  // IK through out.points (next(k) gives waypoint k's yaw and IK seed, called in order and not
  // after a failure), the timed and sampled joint path into out.reference, and its checks.
  template <class Valid, class Next>
  Built build(FunctionalTrajectory& out, double max_speed, Valid& valid, Next&& next) {
    const Eigen::VectorXd vel = model_.velocity_limits(), acc = model_.acceleration_limits();
    const Eigen::VectorXd lo = model_.lower_limits(), hi = model_.upper_limits();
    Eigen::MatrixXd path(model_.nq(), static_cast<Index>(out.points.size()));
    Eigen::VectorXd seed = model_.neutral_configuration();
    for (std::size_t k = 0; k < out.points.size(); ++k) {
      kinematics::IkTarget<double> target;
      target.p = out.points[k];
      const auto [yaw, ik_seed] = next(k);
      // Tool z axis pointing down, x axis at `yaw` in the horizontal plane.
      target.R << std::cos(yaw), std::sin(yaw), 0, std::sin(yaw), -std::cos(yaw), 0, 0, 0, -1;
      ik_.seed = ik_seed;
      kinematics::solve_ik(model_, data_, chain_, target, seed, ik_, ws_, result_);
      if (!result_.converged) return {Outcome::kIkFailed, k, 0};
      path.col(static_cast<Index>(k)) = result_.q;
      seed = result_.q;
    }
    JointTrajectory timed = time_parameterize(path, Eigen::VectorXd::Constant(model_.nq(), max_speed), acc, options_.dt);
    out.reference = timed.resample(options_.dt, Interpolation::kCubic);
    const auto& q = out.reference.q();
    const auto& qd = out.reference.qd();
    const auto& qdd = out.reference.qdd();
    for (Index t = 0; t < q.cols(); ++t) {
      if (((q.col(t) - lo).array() < -1e-9).any() || ((q.col(t) - hi).array() > 1e-9).any())
        return {Outcome::kJointLimits, 0, t};
      if ((qd.col(t).cwiseAbs() - vel).maxCoeff() > 1e-9) return {Outcome::kVelocity, 0, t};
      if (qdd.cols() > 0 && (qdd.col(t).cwiseAbs() - acc).maxCoeff() > 1e-6) return {Outcome::kAcceleration, 0, t};
      if (!valid(Eigen::VectorXd(q.col(t)))) return {Outcome::kConfiguration, 0, t};
    }
    return {};
  }

  kinematics::Model<double> model_;
  FunctionalTrajectoryOptions options_;
  kinematics::Chain chain_;
  kinematics::Data<double> data_;
  kinematics::IkWorkspace<double> ws_;
  kinematics::IkResult<double> result_;
  kinematics::IkOptions<double> ik_;
  RejectionCounts rejections_;
};

}  // namespace motiongen::tracking
