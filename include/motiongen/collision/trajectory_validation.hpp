// Trajectory validation: every configuration of a piecewise-linear joint path, densely enough
// that no sphere centre moves more than delta between two checks, checked by any exact checker
// (thesis ch. 4.5: the planned trajectory is validated with the unpadded sphere model against
// the exact scene). Generic over the ExactChecker concept, so the planner can run it with FCL
// (FclSphereSet, fcl_scene.hpp), with a field, or with a user's checker. Needs Eigen only.
//
// Density: the one rule of checking_density.hpp (the planner's checks_for_segment uses it too):
// segment k is cut into max(1, ceil(sum_j b_j |dq_j| / delta)) pieces with b the robot's
// per-joint motion bound.
#pragma once

#include <concepts>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "motiongen/collision/checking_density.hpp"
#include "motiongen/core/error.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::collision {

/// What an exact checker says about one configuration's sphere centres. `object` is a view of a
/// name the checker owns (valid while it lives).
struct ExactCheck {
  bool in_collision = false;
  int colliding_spheres = 0;  // spheres in collision (a lower bound when first_only)
  int sphere = -1;            // the lowest colliding sphere ...
  int object_index = -1;      // ... and the lowest object it collides with
  std::string_view object;
  int solver_failures = 0;  // checks the checker could not complete (counted as colliding)
};

/// An exact collision checker of a fixed set of spheres. `check_exact(P, first_only, out)`
/// checks the centres P (3 x size(), world frame, finite: the validator checked them) and
/// overwrites `out`; with first_only it may stop at the first collision found (the verdict and a
/// lower-bound count only), without it the lowest (sphere, object) pair must be reported.
template <class C>
concept ExactChecker = requires(C& checker, const C& c, const Eigen::Ref<const Eigen::MatrixXd>& P, bool first_only,
                                ExactCheck& out) {
  { c.size() } -> std::convertible_to<int>;
  checker.check_exact(P, first_only, out);
};

/// The answer of validate_trajectory. `segment` k runs from waypoint k to k + 1 and `t` in [0, 1]
/// along it; a colliding waypoint k reads (k, 0), the last one (N - 2, 1) and a lone waypoint
/// (0, 0).
struct TrajectoryCheck {
  bool valid = true;
  Index segment = -1;
  double t = 0;
  Eigen::VectorXd q;  // the first colliding configuration (empty when valid)
  int sphere = -1;    // its lowest colliding sphere and that sphere's lowest colliding object
  int object_index = -1;
  std::string object;
  int colliding_spheres = 0;
  int solver_failures = 0;
  Index configurations_checked = 0;
};

/// Checks the configurations of the piecewise-linear joint path through the columns of Q
/// (dof x N, N >= 1) with `checker`, in order, stopping at the first collision. Each segment is
/// cut by the checking-density rule (motion_bound: per joint, metres of sphere travel per radian;
/// delta: the largest sphere travel allowed between checks). `centres_at(q, P)` writes the
/// sphere centres (3 x checker.size(), world) of configuration q into P. The path, the bound and
/// delta are validated once; each configuration's centres are checked for size and finiteness
/// (they come from the caller's code).
template <ExactChecker C, class CentresAt>
TrajectoryCheck validate_trajectory(C& checker, CentresAt&& centres_at, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                    const Eigen::Ref<const Eigen::VectorXd>& motion_bound, double delta) {
  check(Q.rows() > 0 && Q.cols() > 0, "validate_trajectory: Q (dof x N waypoints) must not be empty, got ", Q.rows(),
        "x", Q.cols());
  check_finite(Q, "validate_trajectory: Q");
  detail::check_motion_bound(motion_bound, Q.rows(), delta, "validate_trajectory");
  constexpr double kMaxStepsPerSegment = 1e8;  // beyond this delta is a mistake, not a choice
  TrajectoryCheck out;
  Eigen::VectorXd q(Q.rows()), dq(Q.rows());
  Eigen::Matrix3Xd P(3, checker.size());
  ExactCheck r;
  // One configuration; true when it collides.
  auto collides = [&](Index segment, double t) {
    centres_at(static_cast<const Eigen::VectorXd&>(q), P);
    check_shape(P.rows(), P.cols(), 3, checker.size(), "validate_trajectory: centres_at(q, P) output P");
    if (!P.allFinite()) check_finite(P, "validate_trajectory: centres_at(q, P) at segment ", segment, ", t = ", t, ": P");
    checker.check_exact(P, true, r);
    ++out.configurations_checked;
    out.solver_failures += r.solver_failures;
    if (!r.in_collision) return false;
    // Report the deterministic (lowest-index) pair, which the early-stopping scan does not give.
    checker.check_exact(P, false, r);
    out.valid = false;
    out.segment = segment;
    out.t = t;
    out.q = q;
    out.sphere = r.sphere;
    out.object_index = r.object_index;
    out.object = std::string(r.object);
    out.colliding_spheres = r.colliding_spheres;
    return true;
  };
  q = Q.col(0);
  if (collides(0, 0.0)) return out;
  for (Index k = 0; k + 1 < Q.cols(); ++k) {
    dq = Q.col(k + 1) - Q.col(k);
    const double steps = detail::segment_pieces_unchecked(motion_bound, dq, delta);
    check(steps <= kMaxStepsPerSegment, "validate_trajectory: segment ", k, " needs ", steps,
          " checks at this delta (more than ", kMaxStepsPerSegment, "); is delta in metres and the bound per radian?");
    const auto n = static_cast<Index>(steps);
    for (Index i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / static_cast<double>(n);
      if (i == n)
        q = Q.col(k + 1);  // land exactly on the waypoint
      else
        q = Q.col(k) + t * dq;
      if (collides(k, t)) return out;
    }
  }
  return out;
}

/// The same for a PlanningRobot (sphere_robot.hpp; found by the calls it makes, so this header
/// needs no kinematics): its sphere_centers and its motion_bound, the bound the planner's
/// checks_for_segment uses, so both sides check with one density.
template <ExactChecker C, class R>
  requires requires(const R& robot) {
    robot.motion_bound();
    robot.make_data();
  }
TrajectoryCheck validate_trajectory(C& checker, const R& robot, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                    double delta) {
  auto data = robot.make_data();
  return validate_trajectory(
      checker, [&](const Eigen::VectorXd& q, Eigen::Matrix3Xd& P) { sphere_centers(robot, data, q, P); }, Q,
      robot.motion_bound(), delta);
}

}  // namespace motiongen::collision
