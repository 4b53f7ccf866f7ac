// Exact validation of a planned trajectory (thesis ch. 4.5.2: an attempt whose trajectory
// "violates joint limits or collides with the environment or the robot itself" fails). Every
// trajectory plan() reports as a success has passed it:
//   - joint position limits at every keyframe (the path is piecewise linear between them, so the
//     keyframes bound it), and velocity and acceleration limits of the time-parameterized
//     trajectory at its knots;
//   - collision along a dense interpolation of the path, at most `delta` of sphere travel between
//     checks (the one density rule, checking_density.hpp), by any exact checker (FCL on the exact
//     scene geometry: FclSphereSet, fcl_scene.hpp) with the unpadded spheres, together with exact
//     self-collision of the unpadded spheres (WithSelfCollision below).
// Needs Eigen only.
#pragma once

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "motiongen/collision/self_collision.hpp"
#include "motiongen/collision/trajectory_validation.hpp"
#include "motiongen/core/error.hpp"
#include "motiongen/core/trajectory.hpp"

namespace motiongen::planning {

/// An ExactChecker that asks `inner` (the scene) and then the robot's own sphere pairs (built
/// with padding 0, so pairs touch only when the real spheres do). A self-collision reads as
/// object index −2, named "self".
template <collision::ExactChecker C>
class WithSelfCollision {
 public:
  WithSelfCollision(C& inner, const collision::SelfCollisionPairs<double>& pairs) : inner_(&inner), pairs_(&pairs) {
    check(pairs.num_spheres() == inner.size(), "WithSelfCollision: the pairs are for ", pairs.num_spheres(),
          " spheres, the checker for ", inner.size());
    pairs.reserve(self_);
  }
  [[nodiscard]] int size() const { return inner_->size(); }
  void check_exact(const Eigen::Ref<const Eigen::MatrixXd>& P, bool first_only, collision::ExactCheck& out) {
    inner_->check_exact(P, first_only, out);
    if (out.in_collision && first_only) return;
    pairs_->evaluate_unchecked(P, 0.0, self_);
    if (self_.colliding_pairs > 0) {
      if (!out.in_collision) {
        out.in_collision = true;
        out.sphere = static_cast<int>(self_.closest_i);
        out.object_index = -2;
        out.object = "self";
      }
      out.colliding_spheres += static_cast<int>(self_.colliding_pairs);
    }
  }

 private:
  C* inner_;
  const collision::SelfCollisionPairs<double>* pairs_;
  collision::SelfCollisionResult<double> self_;
};

struct ValidationOptions {
  double delta = 0.005;            // m: largest sphere travel between exact checks
  double limit_tolerance = 1e-9;   // relative slack on velocity and acceleration limits (rounding)
};

struct ValidationReport {
  bool valid = false;
  std::string reason;  // empty when valid
  collision::TrajectoryCheck collision;
  double max_velocity_ratio = 0, max_acceleration_ratio = 0;  // of the limits, over the knots
};

/// Validates `path` (dof × N keyframes) and its time parameterization `trajectory` against the
/// limits and, through `checker`, the exact geometry. `lower`/`upper`/`v_max`/`a_max` per joint.
template <collision::ExactChecker C, class R>
ValidationReport validate_plan(C& checker, const R& robot, const Eigen::MatrixXd& path, const JointTrajectory& trajectory,
                               const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                               const Eigen::VectorXd& v_max, const Eigen::VectorXd& a_max,
                               const ValidationOptions& options = {}) {
  ValidationReport out;
  const Index dof = path.rows();
  check(dof == robot.dof() && path.cols() >= 1, "validate_plan: path must be dof (", robot.dof(), ") x N, got ",
        path.rows(), " x ", path.cols());
  check_size(lower.size(), dof, "validate_plan: lower");
  check_size(upper.size(), dof, "validate_plan: upper");
  check_size(v_max.size(), dof, "validate_plan: v_max");
  check_size(a_max.size(), dof, "validate_plan: a_max");
  for (Index k = 0; k < path.cols(); ++k)
    for (Index j = 0; j < dof; ++j)
      if (!(path(j, k) >= lower(j) && path(j, k) <= upper(j))) {
        out.reason = motiongen::detail::concat("keyframe ", k, ": joint ", j, " at ", path(j, k), " is outside [", lower(j), ", ",
                                    upper(j), "]");
        return out;
      }
  if (!trajectory.empty() && trajectory.has_velocities()) {
    const auto& t = trajectory.times();
    const auto& qd = trajectory.qd();
    for (Index k = 0; k < trajectory.size(); ++k)
      for (Index j = 0; j < dof; ++j) {
        out.max_velocity_ratio = std::max(out.max_velocity_ratio, std::abs(qd(j, k)) / v_max(j));
        if (k + 1 < trajectory.size()) {
          const double a = std::abs(qd(j, k + 1) - qd(j, k)) / (t(k + 1) - t(k));
          out.max_acceleration_ratio = std::max(out.max_acceleration_ratio, a / a_max(j));
        }
      }
    if (out.max_velocity_ratio > 1 + options.limit_tolerance) {
      out.reason = motiongen::detail::concat("the trajectory exceeds a velocity limit by the factor ", out.max_velocity_ratio);
      return out;
    }
    if (out.max_acceleration_ratio > 1 + options.limit_tolerance) {
      out.reason = motiongen::detail::concat("the trajectory exceeds an acceleration limit by the factor ", out.max_acceleration_ratio);
      return out;
    }
  }
  out.collision = collision::validate_trajectory(checker, robot, path, options.delta);
  if (!out.collision.valid) {
    out.reason = motiongen::detail::concat("exact collision at segment ", out.collision.segment, ", t = ", out.collision.t,
                                ": sphere ", out.collision.sphere, " with ",
                                out.collision.object.empty() ? std::string("an object") : out.collision.object);
    return out;
  }
  out.valid = true;
  return out;
}

}  // namespace motiongen::planning
