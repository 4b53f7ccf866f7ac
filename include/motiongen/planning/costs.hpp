// The cost components of the transition cost C(q_i, q_i+1) (thesis eq. 4.2–4.7): one small struct
// each, composed at compile time by TrajectoryProblem (trajectory_problem.hpp). A component sees
// one transition through a TransitionContext (its checked configurations, their collision
// reports and tip-frame poses, the keyframes' finite-difference velocities and accelerations, the
// duration) and returns a ComponentCost: a value in [0, weight] when feasible, at least its
// infeasibility constant C ≫ 1 otherwise. A user adds a cost by writing one struct that satisfies
// CostComponent (tested from a test).
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "motiongen/collision/collision_report.hpp"
#include "motiongen/core/error.hpp"
#include "motiongen/core/pose.hpp"
#include "motiongen/core/types.hpp"
#include "motiongen/kinematics/dynamics.hpp"
#include "motiongen/kinematics/model.hpp"
#include "motiongen/planning/obstacle_severity.hpp"

namespace motiongen::planning {

/// STOMP-New's two phases: kinematic costs alone until a feasible trajectory exists, then all.
enum class CostPhase { kKinematic, kDynamic };

struct ComponentCost {
  double value = 0;
  bool feasible = true;
};

/// One transition, from keyframe column `index` of Q to column index + 1 (0 ≤ index ≤ N).
/// Check j in [0, checks()) is a configuration along it, in order: j = 0 and j = checks() − 1 are
/// its ends (the keyframes), the others the intermediate configurations the checking density
/// asked for (entries `order[0 .. inter)` of the workspace's intermediate arrays).
struct TransitionContext {
  Index index = 0;
  Index transitions = 0;  // N + 1
  double duration = 0;    // T of the whole trajectory (s)
  double dt = 0;          // T / (N + 1): the time between keyframes
  const Eigen::MatrixXd* Q = nullptr;             // dof × (N + 2) keyframes
  const Eigen::MatrixXd* velocity = nullptr;      // dof × (N + 2) at the keyframes (at rest at both ends)
  const Eigen::MatrixXd* acceleration = nullptr;  // dof × (N + 2)
  const Eigen::MatrixXd* Q_inter = nullptr;       // every intermediate configuration of the candidate
  std::span<const Index> order;                   // this transition's intermediates, by position along it
  std::span<const collision::CollisionResult<double>> key_results, inter_results;
  std::span<const Pose<double>> key_frames, inter_frames;  // F per configuration
  int num_frames = 0;

  [[nodiscard]] Index inter() const { return static_cast<Index>(order.size()); }
  [[nodiscard]] Index checks() const { return inter() + 2; }
  [[nodiscard]] auto configuration(Index j) const {
    return j == 0 ? Q->col(index)
                  : (j == inter() + 1 ? Q->col(index + 1) : Q_inter->col(order[static_cast<std::size_t>(j - 1)]));
  }
  [[nodiscard]] const collision::CollisionResult<double>& result(Index j) const {
    if (j == 0) return key_results[static_cast<std::size_t>(index)];
    if (j == inter() + 1) return key_results[static_cast<std::size_t>(index + 1)];
    return inter_results[static_cast<std::size_t>(order[static_cast<std::size_t>(j - 1)])];
  }
  /// Pose of reported frame f at check j.
  [[nodiscard]] const Pose<double>& frame(Index j, int f) const {
    const auto F = static_cast<std::size_t>(num_frames);
    if (j == 0) return key_frames[static_cast<std::size_t>(index) * F + static_cast<std::size_t>(f)];
    if (j == inter() + 1) return key_frames[static_cast<std::size_t>(index + 1) * F + static_cast<std::size_t>(f)];
    return inter_frames[static_cast<std::size_t>(order[static_cast<std::size_t>(j - 1)]) * F + static_cast<std::size_t>(f)];
  }
};

template <class C>
concept CostComponent = requires(const C& c, const TransitionContext& ctx, typename C::Workspace& ws) {
  typename C::Workspace;
  { c.make_workspace() } -> std::same_as<typename C::Workspace>;
  { c.evaluate(ctx, ws) } -> std::same_as<ComponentCost>;
  { c.phase() } -> std::same_as<CostPhase>;
  { c.name() } -> std::convertible_to<std::string>;
};

namespace detail {
inline void check_weight(double weight, double infeasible, const char* what) {
  check(std::isfinite(weight) && weight >= 0 && weight <= 1, what, ": weight must be in [0, 1], got ", weight);
  check(std::isfinite(infeasible) && infeasible > 1, what, ": the infeasibility constant must be > 1, got ",
        infeasible);
}
struct NoWorkspace {};
}  // namespace detail

/// C_o (eq. 4.7) over every part of the collision report (environment, static body, self, held
/// objects). Per check: with d the part's padded clearance and d_min its margin,
///   infeasible (d ≤ d_min in some part):  C + C · severity,
///   d ≥ d_max in every part:              0,
///   otherwise:                            λ · max_part (1 − (d − d_min)/(d_max − d_min)).
/// The transition's cost when any of its n checks is infeasible is C · (1 + Σ_inf (1 + severity) / n):
/// above C by the share of its checks that collide and by how deeply, so that a rollout that
/// shrinks a collision scores below one that does not (the mean over the checks floored at C,
/// the earlier rule, was C alone unless nearly every check collided: a grazing contact and a deep
/// one cost the same, and STOMP could not free the last colliding transition of a shelf entry).
/// Otherwise it is the largest over its checks.
struct ObstacleCost {
  using Workspace = detail::NoWorkspace;
  ObstacleSeverity severity = ObstacleSeverity::kOverlapVolume;
  double weight = 1.0;
  double distance_max = 0.10;  // d_max (m), above every part's margin
  double infeasible = 1000.0;

  [[nodiscard]] Workspace make_workspace() const { return {}; }
  [[nodiscard]] CostPhase phase() const { return CostPhase::kKinematic; }
  [[nodiscard]] std::string name() const { return std::string("obstacle (") + to_string(severity) + ")"; }

  void validate() const {
    detail::check_weight(weight, infeasible, "ObstacleCost");
    check(std::isfinite(distance_max) && distance_max > 0, "ObstacleCost: distance_max must be positive, got ",
          distance_max);
  }

  /// One configuration's cost.
  [[nodiscard]] ComponentCost configuration_cost(const collision::CollisionResult<double>& r) const {
    bool colliding = false;
    double severe = 0, proximity = 0;
    for (const auto& p : r.parts) {
      const double d = p.min_clearance - p.margin;
      if (d <= 0 || p.outside_count > 0) {
        colliding = true;
        switch (severity) {
          case ObstacleSeverity::kPenetrationSum: severe += p.penetration_sum; break;
          case ObstacleSeverity::kMinimumDistance: severe = std::max(severe, std::max(0.0, -d)); break;
          case ObstacleSeverity::kOverlapVolume: severe += p.eta; break;
        }
        if (p.outside_count > 0 && severity != ObstacleSeverity::kOverlapVolume) severe += 1.0;
      } else {
        const double span = std::max(distance_max - p.margin, 1e-9);
        proximity = std::max(proximity, std::clamp(1.0 - d / span, 0.0, 1.0));
      }
    }
    if (colliding) return {infeasible * (1.0 + severe), false};
    return {weight * proximity, true};
  }

  [[nodiscard]] ComponentCost evaluate(const TransitionContext& ctx, Workspace&) const {
    double worst = 0, excess = 0;  // excess: Σ over the infeasible checks of value / C = 1 + severity
    bool feasible = true;
    for (Index j = 0; j < ctx.checks(); ++j) {
      const ComponentCost c = configuration_cost(ctx.result(j));
      if (!c.feasible) {
        feasible = false;
        excess += c.value / infeasible;
      }
      worst = std::max(worst, c.value);
    }
    if (!feasible) return {infeasible * (1.0 + excess / static_cast<double>(ctx.checks())), false};
    return {worst, true};
  }
};

/// C_l: joint position, velocity and acceleration limits. Positions are kept inside their limits
/// by the problem's projection; velocities are the transition's (Δq/dt) and accelerations the
/// larger of its two keyframes' finite differences. Infeasible above a limit (C + C · the worst
/// excess ratio); otherwise λ · the largest fraction of a limit used.
struct JointLimitsCost {
  using Workspace = detail::NoWorkspace;
  Eigen::VectorXd lower, upper, velocity, acceleration;  // per joint; +inf for none (velocity, acceleration)
  double weight = 1.0;
  double infeasible = 1000.0;

  JointLimitsCost() = default;
  template <class S>
  explicit JointLimitsCost(const kinematics::Model<S>& model)
      : lower(model.lower_limits().template cast<double>()),
        upper(model.upper_limits().template cast<double>()),
        velocity(model.velocity_limits().template cast<double>()),
        acceleration(model.acceleration_limits().template cast<double>()) {}

  [[nodiscard]] Workspace make_workspace() const { return {}; }
  [[nodiscard]] CostPhase phase() const { return CostPhase::kKinematic; }
  [[nodiscard]] std::string name() const { return "joint limits"; }

  void validate(Index dof) const {
    detail::check_weight(weight, infeasible, "JointLimitsCost");
    check_size(lower.size(), dof, "JointLimitsCost: lower");
    check_size(upper.size(), dof, "JointLimitsCost: upper");
    check_size(velocity.size(), dof, "JointLimitsCost: velocity");
    check_size(acceleration.size(), dof, "JointLimitsCost: acceleration");
    for (Index j = 0; j < dof; ++j) {
      check(lower(j) <= upper(j), "JointLimitsCost: joint ", j, ": lower limit ", lower(j), " above upper ", upper(j));
      check(velocity(j) > 0 && acceleration(j) > 0, "JointLimitsCost: joint ", j,
            ": velocity and acceleration limits must be positive, got ", velocity(j), " and ", acceleration(j));
    }
  }

  [[nodiscard]] ComponentCost evaluate(const TransitionContext& ctx, Workspace&) const {
    const Index i = ctx.index, dof = ctx.Q->rows();
    double ratio = 0, excess = 0;
    for (Index j = 0; j < dof; ++j) {
      const double qa = (*ctx.Q)(j, i), qb = (*ctx.Q)(j, i + 1);
      const double pos_excess = std::max({0.0, lower(j) - qa, qa - upper(j), lower(j) - qb, qb - upper(j)});
      if (pos_excess > 0) excess = std::max(excess, 1.0 + pos_excess);
      const double v = std::abs(qb - qa) / ctx.dt / velocity(j);
      const double a = std::max(std::abs((*ctx.acceleration)(j, i)), std::abs((*ctx.acceleration)(j, i + 1))) /
                       acceleration(j);
      ratio = std::max({ratio, v, a});
    }
    if (ratio > 1) excess = std::max(excess, ratio);
    if (excess > 0) return {infeasible * (1.0 + excess), false};
    return {weight * ratio, true};
  }
};

/// C_c for one end-effector axis (eq. 4.4 averages the end-effectors): the angle between the
/// reported frame's axis `axis_tip` (in the tip frame) and the world direction `axis_world`, at
/// every check. Infeasible above `tolerance`; otherwise λ · angle / tolerance, the worst check.
struct OrientationConstraint {
  int frame = 0;  // index into the robot's reported frames
  Eigen::Vector3d axis_tip = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d axis_world = Eigen::Vector3d::UnitZ();
  double tolerance = 0.1;  // rad
};

struct OrientationCost {
  using Workspace = detail::NoWorkspace;
  std::vector<OrientationConstraint> constraints;  // averaged (eq. 4.4: ½ per arm for two)
  double weight = 1.0;
  double infeasible = 1000.0;

  [[nodiscard]] Workspace make_workspace() const { return {}; }
  [[nodiscard]] CostPhase phase() const { return CostPhase::kKinematic; }
  [[nodiscard]] std::string name() const { return "end-effector orientation"; }

  void validate(int num_frames) const {
    detail::check_weight(weight, infeasible, "OrientationCost");
    for (std::size_t c = 0; c < constraints.size(); ++c) {
      const auto& k = constraints[c];
      check(k.frame >= 0 && k.frame < num_frames, "OrientationCost: constraints[", c, "].frame ", k.frame,
            " is not one of the robot's ", num_frames, " reported frames");
      check(std::abs(k.axis_tip.norm() - 1) < 1e-6 && std::abs(k.axis_world.norm() - 1) < 1e-6,
            "OrientationCost: constraints[", c, "]: the axes must be unit vectors");
      check(k.tolerance > 0 && k.tolerance < M_PI, "OrientationCost: constraints[", c,
            "].tolerance must be in (0, pi), got ", k.tolerance);
    }
  }

  [[nodiscard]] ComponentCost evaluate(const TransitionContext& ctx, Workspace&) const {
    if (constraints.empty()) return {0, true};
    double total = 0, excess = 0;
    for (const auto& k : constraints) {
      double worst = 0;
      for (Index j = 0; j < ctx.checks(); ++j) {
        const Eigen::Vector3d a = ctx.frame(j, k.frame).R * k.axis_tip;
        worst = std::max(worst, std::acos(std::clamp(a.dot(k.axis_world), -1.0, 1.0)));
      }
      if (worst > k.tolerance) excess = std::max(excess, worst / k.tolerance);
      total += worst / k.tolerance;
    }
    if (excess > 0) return {infeasible * (1.0 + excess), false};
    return {weight * total / static_cast<double>(constraints.size()), true};
  }
};

/// C_d: the duration, λ · (T − T_min)/(T_max − T_min) on every transition; outside [T_min, T_max]
/// infeasible (the problem's projection keeps T inside, so this guards a user's problem).
struct DurationCost {
  using Workspace = detail::NoWorkspace;
  double duration_min = 0.5, duration_max = 20.0;  // s
  double weight = 1.0;
  double infeasible = 1000.0;

  [[nodiscard]] Workspace make_workspace() const { return {}; }
  [[nodiscard]] CostPhase phase() const { return CostPhase::kDynamic; }
  [[nodiscard]] std::string name() const { return "duration"; }
  void validate() const {
    detail::check_weight(weight, infeasible, "DurationCost");
    check(duration_min > 0 && duration_max > duration_min, "DurationCost: need 0 < duration_min < duration_max, got ",
          duration_min, " and ", duration_max);
  }
  [[nodiscard]] ComponentCost evaluate(const TransitionContext& ctx, Workspace&) const {
    if (ctx.duration < duration_min || ctx.duration > duration_max) return {infeasible * 2, false};
    return {weight * (ctx.duration - duration_min) / (duration_max - duration_min), true};
  }
};

/// C_t: joint torques by RNEA (the planning model, with its armature) at the transition's two
/// keyframes, from their finite-difference velocities and accelerations, against the effort
/// limits. Infeasible above a limit; otherwise λ · the largest fraction of a limit, squared.
template <class S = double>
struct TorqueCost {
  struct Workspace {
    kinematics::Data<S> data;
    VectorX<S> q, qd, qdd, tau;
  };
  const kinematics::Model<S>* model = nullptr;
  Eigen::VectorXd effort;  // the model's effort limits
  double weight = 1.0;
  double infeasible = 1000.0;

  TorqueCost() = default;
  explicit TorqueCost(const kinematics::Model<S>& m, double w = 1.0)
      : model(&m), effort(m.effort_limits().template cast<double>()), weight(w) {}

  [[nodiscard]] Workspace make_workspace() const {
    const Index n = model->nq();
    return Workspace{kinematics::Data<S>(*model), VectorX<S>(n), VectorX<S>(n), VectorX<S>(n), VectorX<S>(n)};
  }
  [[nodiscard]] CostPhase phase() const { return CostPhase::kDynamic; }
  [[nodiscard]] std::string name() const { return "torque"; }
  void validate(Index dof) const {
    check(model != nullptr, "TorqueCost: no model");
    check_size(model->nq(), dof, "TorqueCost: the model's joints (it must be the planning model)");
    detail::check_weight(weight, infeasible, "TorqueCost");
    check_size(effort.size(), dof, "TorqueCost: effort");
    for (Index j = 0; j < dof; ++j)
      check(effort(j) > 0, "TorqueCost: joint '", model->joint_name(static_cast<int>(j)),
            "' needs a positive effort limit, got ", effort(j));
  }

  [[nodiscard]] ComponentCost evaluate(const TransitionContext& ctx, Workspace& ws) const {
    double ratio = 0;
    for (Index e = 0; e < 2; ++e) {
      const Index c = ctx.index + e;
      ws.q = ctx.Q->col(c).template cast<S>();
      ws.qd = ctx.velocity->col(c).template cast<S>();
      ws.qdd = ctx.acceleration->col(c).template cast<S>();
      kinematics::rnea_unchecked(*model, ws.data, ws.q, ws.qd, ws.qdd, ws.tau);
      for (Index j = 0; j < ws.tau.size(); ++j)
        ratio = std::max(ratio, std::abs(static_cast<double>(ws.tau(j))) / effort(j));
    }
    if (ratio > 1) return {infeasible * (1.0 + ratio), false};
    return {weight * ratio * ratio, true};
  }
};

}  // namespace motiongen::planning
