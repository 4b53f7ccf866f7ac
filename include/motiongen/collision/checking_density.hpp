// The one rule for checking density along a straight joint-space segment, shared by the planner
// (checks_for_segment, sphere_robot.hpp) and the exact validator (trajectory_validation.hpp).
//
// Thesis ch. 4.5: collisions between two checks are excluded by bounding how far any sphere can
// travel between them. With a per-joint motion bound b_j (metres of sphere-centre travel per
// radian, or metre, of joint j: PlanningRobot::motion_bound()), a segment q_a -> q_b moves no
// centre more than sum_j b_j |dq_j|; cutting it into n = max(1, ceil(sum_j b_j |dq_j| / delta))
// equal pieces keeps every centre within delta of its position at the previous check.
//
// Needs Eigen only.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "motiongen/core/error.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::collision {

namespace detail {

/// Pieces of the segment with joint motion dq (the rule above), unchecked: the bound and delta
/// were validated by the caller (check_motion_bound). Returns +inf-safe doubles so the caller can
/// reject absurd counts before casting.
template <class DB, class DQ>
double segment_pieces_unchecked(const Eigen::MatrixBase<DB>& motion_bound, const Eigen::MatrixBase<DQ>& dq,
                                double delta) {
  double travel = 0;
  // A plain loop: Eigen's AVX-512 reductions trip a GCC 12 maybe-uninitialized warning here.
  for (Index j = 0; j < dq.size(); ++j) travel += static_cast<double>(motion_bound(j)) * std::abs(static_cast<double>(dq(j)));
  return std::max(1.0, std::ceil(travel / delta));
}

/// The bound has one finite entry >= 0 per joint and delta is positive: `what` names the caller.
template <class DB>
void check_motion_bound(const Eigen::MatrixBase<DB>& motion_bound, Index dof, double delta, const char* what) {
  check_size(motion_bound.size(), dof, what, ": motion_bound (one entry per joint)");
  for (Index j = 0; j < motion_bound.size(); ++j)
    check(std::isfinite(static_cast<double>(motion_bound(j))) && motion_bound(j) >= 0, what,
          ": motion_bound entry ", j, " must be finite and >= 0, got ", motion_bound(j));
  check(std::isfinite(delta) && delta > 0, what, ": delta (the largest sphere travel between checks) must be positive "
        "and finite, got ", delta);
}

}  // namespace detail

}  // namespace motiongen::collision
