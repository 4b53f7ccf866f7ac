// The robot trajectory problem of STOMP-New and the thesis (ch. 4.3.2, 4.4): a StompProblem over
// a PlanningRobot's joints plus one shared scalar, the duration T, whose cost is the sum over the
// N + 1 transitions of a compile-time pack of cost components (costs.hpp).
//
// Per candidate (allocation-free once the workspace has seen the largest batch):
//   1. one batched collision report over the N + 2 keyframes (tip-frame poses from the same pass);
//   2.–3. the checking density per transition, by bisection: a piece of a transition is done
//      when the clearances at its ends certify it (its sphere-travel bound, Σ_j b_j |Δq_j| times
//      its length, is at most the sum of the two clearances above the margins, halved for parts
//      where two bodies move, such as self-collision), or when no sphere can move more than
//      `check_delta` along it (the one density rule, checking_density.hpp); otherwise its
//      midpoint is checked. Each level's midpoints, over all transitions, are one batched
//      collision report. Free space costs a few checks; near obstacles the checks are at most
//      check_delta of sphere travel apart;
//   4. each component of the current phase scores each transition; a transition's cost is
//      shared out to its keyframes (half to each end; the fixed start's and goal's halves go to
//      their neighbours).
// The projection keeps keyframes inside the joint limits and T inside [T_min, T_max].
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "motiongen/collision/checking_density.hpp"
#include "motiongen/collision/collision_report.hpp"
#include "motiongen/collision/sphere_robot.hpp"
#include "motiongen/core/error.hpp"
#include "motiongen/planning/costs.hpp"
#include "motiongen/planning/stomp.hpp"

namespace motiongen::planning {

struct TrajectorySettings {
  Eigen::VectorXd start, goal;
  double check_delta = 0.02;  // m: largest sphere travel between checks where clearance does not certify the gap
  bool certify_by_clearance = true;
  double duration_min = 0.5, duration_max = 20.0;  // s: the projection's bounds on T
};

/// How far the clearance to a part can shrink per metre of sphere travel: 1 for a static field,
/// 2 where the other body moves too (self-collision, a held object).
template <class Part>
inline constexpr double kClearanceShrink = 1.0;
template <class S>
inline constexpr double kClearanceShrink<collision::SelfCollisionPart<S>> = 2.0;
template <class F>
inline constexpr double kClearanceShrink<collision::AttachedFieldPart<F>> = 2.0;

/// Counts of the last evaluate() call of a workspace.
struct EvaluationStats {
  Index keyframe_checks = 0, intermediate_checks = 0, certified_pieces = 0;
};

template <collision::PlanningRobot R, class Parts, CostComponent... Costs>
class TrajectoryProblem;

template <collision::PlanningRobot R, class... Ps, CostComponent... Costs>
class TrajectoryProblem<R, collision::CollisionParts<Ps...>, Costs...> {
 public:
  using Parts = collision::CollisionParts<Ps...>;
  static constexpr std::size_t kNumCosts = sizeof...(Costs);

  struct Workspace {
    collision::CollisionScratch<R> key_scratch, inter_scratch;
    std::vector<collision::CollisionResult<double>> key_results, inter_results;
    std::vector<Pose<double>> key_frames, inter_frames;
    Eigen::MatrixXd Q_keys, velocity, acceleration, Q_inter;
    Eigen::VectorXd clearance, transition, inter_clearance, travel;
    std::vector<Index> inter_begin, inter_count, order;
    struct Piece {
      Index transition;
      double t0, t1, c0, c1;
    };
    std::vector<Piece> pending, next;
    std::vector<std::pair<double, Index>> placed;  // (transition + t, intermediate index)
    std::tuple<typename Costs::Workspace...> costs;
    std::array<double, kNumCosts> component_totals{};
    EvaluationStats stats;
  };

  /// The robot, parts and costs are referenced or copied as given: the robot and the fields the
  /// parts point at must outlive the problem.
  TrajectoryProblem(const R& robot, Parts parts, collision::CollisionOptions<double> options,
                    TrajectorySettings settings, Costs... costs)
      : robot_(&robot),
        parts_(std::move(parts)),
        options_(options),
        settings_(std::move(settings)),
        costs_(std::move(costs)...) {
    const Index n = robot.dof();
    check_size(settings_.start.size(), n, "TrajectoryProblem: settings.start");
    check_size(settings_.goal.size(), n, "TrajectoryProblem: settings.goal");
    check_finite(settings_.start, "TrajectoryProblem: settings.start");
    check_finite(settings_.goal, "TrajectoryProblem: settings.goal");
    for (Index j = 0; j < n; ++j) {
      check(settings_.start(j) >= robot.lower_limits()(j) && settings_.start(j) <= robot.upper_limits()(j),
            "TrajectoryProblem: settings.start joint ", j, " (", settings_.start(j), ") is outside its limits [",
            robot.lower_limits()(j), ", ", robot.upper_limits()(j), "]");
      check(settings_.goal(j) >= robot.lower_limits()(j) && settings_.goal(j) <= robot.upper_limits()(j),
            "TrajectoryProblem: settings.goal joint ", j, " (", settings_.goal(j), ") is outside its limits [",
            robot.lower_limits()(j), ", ", robot.upper_limits()(j), "]");
    }
    check(std::isfinite(settings_.check_delta) && settings_.check_delta > 0,
          "TrajectoryProblem: settings.check_delta must be positive, got ", settings_.check_delta);
    check(settings_.duration_min > 0 && settings_.duration_max > settings_.duration_min,
          "TrajectoryProblem: need 0 < settings.duration_min < settings.duration_max, got ", settings_.duration_min,
          " and ", settings_.duration_max);
    collision::detail::check_motion_bound(robot.motion_bound(), n, settings_.check_delta, "TrajectoryProblem");
    std::apply([&](const auto&... c) { (validate_component(c), ...); }, costs_);
    phases_ = 1;
    std::apply([&](const auto&... c) { ((phases_ = c.phase() == CostPhase::kDynamic ? 2 : phases_), ...); }, costs_);
    // One call validates the parts against this robot and options (a bad part fails here, once).
    Workspace ws = make_workspace();
    collision::collision_report(robot, parts_, options_, settings_.start, ws.key_scratch,
                                std::span<collision::CollisionResult<double>>(ws.key_results.data(), 1));
  }

  [[nodiscard]] Index dims() const { return robot_->dof(); }
  [[nodiscard]] Index extra_dims() const { return 1; }
  [[nodiscard]] Eigen::VectorXd start() const { return settings_.start; }
  [[nodiscard]] Eigen::VectorXd goal() const { return settings_.goal; }
  [[nodiscard]] int phases() const { return phases_; }
  [[nodiscard]] const R& robot() const { return *robot_; }
  [[nodiscard]] const Parts& parts() const { return parts_; }
  [[nodiscard]] const collision::CollisionOptions<double>& collision_options() const { return options_; }
  [[nodiscard]] const TrajectorySettings& settings() const { return settings_; }
  [[nodiscard]] const std::tuple<Costs...>& costs() const { return costs_; }
  [[nodiscard]] std::array<std::string, kNumCosts> cost_names() const {
    return std::apply([](const auto&... c) { return std::array<std::string, kNumCosts>{c.name()...}; }, costs_);
  }

  [[nodiscard]] Workspace make_workspace() const {
    return Workspace{collision::CollisionScratch<R>(*robot_, 12),
                     collision::CollisionScratch<R>(*robot_, 64),
                     collision::make_collision_results(*robot_, parts_, 12),
                     collision::make_collision_results(*robot_, parts_, 64),
                     std::vector<Pose<double>>(),
                     std::vector<Pose<double>>(),
                     Eigen::MatrixXd(),
                     Eigen::MatrixXd(),
                     Eigen::MatrixXd(),
                     Eigen::MatrixXd(),
                     Eigen::VectorXd(),
                     Eigen::VectorXd(),
                     Eigen::VectorXd(),
                     Eigen::VectorXd(),
                     std::vector<Index>(),
                     std::vector<Index>(),
                     std::vector<Index>(),
                     {},
                     {},
                     {},
                     std::apply([](const auto&... c) { return std::tuple<typename Costs::Workspace...>(c.make_workspace()...); },
                                costs_),
                     std::array<double, kNumCosts>{},
                     EvaluationStats{}};
  }

  /// Keyframes inside the joint limits, T inside [duration_min, duration_max].
  Index project(Eigen::Ref<Eigen::MatrixXd> Q, Eigen::Ref<Eigen::VectorXd> extra) const {
    Index changed = 0;
    const auto& lo = robot_->lower_limits();
    const auto& hi = robot_->upper_limits();
    for (Index c = 0; c < Q.cols(); ++c)
      for (Index j = 0; j < Q.rows(); ++j) {
        const double v = std::clamp(Q(j, c), static_cast<double>(lo(j)), static_cast<double>(hi(j)));
        changed += v != Q(j, c);
        Q(j, c) = v;
      }
    const double T = std::clamp(extra(0), settings_.duration_min, settings_.duration_max);
    changed += T != extra(0);
    extra(0) = T;
    return changed;
  }

  StompEvaluation evaluate(const Eigen::Ref<const Eigen::MatrixXd>& Q, const Eigen::Ref<const Eigen::VectorXd>& extra,
                           int phase, Workspace& ws, Eigen::Ref<Eigen::VectorXd> keyframe_costs) const {
    const Index dof = Q.rows(), cols = Q.cols(), n = cols - 2;
    check(dof == robot_->dof() && cols >= 3 && keyframe_costs.size() == n && extra.size() == 1,
          "TrajectoryProblem::evaluate: expected Q dof x (N + 2), extra of size 1 and N costs, got Q ", dof, " x ", cols,
          ", extra ", extra.size(), ", costs ", keyframe_costs.size());
    const double T = extra(0), dt = T / static_cast<double>(n + 1);
    const int F = robot_->num_frames();
    // Finite-difference velocities and accelerations, at rest before the start and after the goal.
    ws.velocity.resize(dof, cols);
    ws.acceleration.resize(dof, cols);
    for (Index c = 0; c < cols; ++c) {
      const auto prev = Q.col(std::max<Index>(c - 1, 0));
      const auto next = Q.col(std::min<Index>(c + 1, cols - 1));
      if (c == 0 || c == cols - 1)
        ws.velocity.col(c).setZero();
      else
        ws.velocity.col(c) = (next - prev) / (2 * dt);
      ws.acceleration.col(c) = (prev - 2 * Q.col(c) + next) / (dt * dt);
    }
    // 1. keyframes.
    grow(ws.key_results, cols);
    collision::collision_report(*robot_, parts_, options_, Q, ws.key_scratch,
                                std::span<collision::CollisionResult<double>>(ws.key_results.data(),
                                                                              static_cast<std::size_t>(cols)));
    ws.key_frames.assign(ws.key_scratch.frames.begin(),
                         ws.key_scratch.frames.begin() + static_cast<std::ptrdiff_t>(cols * F));
    ws.clearance.resize(cols);
    for (Index c = 0; c < cols; ++c) ws.clearance(c) = certified_clearance(ws.key_results[static_cast<std::size_t>(c)]);
    // 2.–3. density per transition by bisection, one batched report per level.
    const auto& bound = robot_->motion_bound();
    ws.travel.resize(n + 1);
    ws.pending.clear();
    for (Index t = 0; t <= n; ++t) {
      double travel = 0;
      for (Index j = 0; j < dof; ++j) travel += static_cast<double>(bound(j)) * std::abs(Q(j, t + 1) - Q(j, t));
      ws.travel(t) = travel;
      ws.pending.push_back({t, 0.0, 1.0, ws.clearance(t), ws.clearance(t + 1)});
    }
    ws.placed.clear();
    Index total = 0, certified_pieces = 0;
    while (!ws.pending.empty()) {
      ws.next.clear();
      const Index begin = total;
      for (const auto& piece : ws.pending) {
        const double travel = ws.travel(piece.transition) * (piece.t1 - piece.t0);
        if (settings_.certify_by_clearance && piece.c0 > 0 && piece.c1 > 0 && travel <= piece.c0 + piece.c1) {
          ++certified_pieces;
          continue;
        }
        if (travel <= settings_.check_delta) continue;
        const double tm = 0.5 * (piece.t0 + piece.t1);
        if (ws.Q_inter.rows() != dof) ws.Q_inter.resize(dof, 256);
        if (ws.Q_inter.cols() <= total) ws.Q_inter.conservativeResize(dof, 2 * ws.Q_inter.cols());
        const Index t = piece.transition;
        ws.Q_inter.col(total) = Q.col(t) + (Q.col(t + 1) - Q.col(t)) * tm;
        ws.placed.emplace_back(static_cast<double>(t) + tm, total);
        ws.next.push_back({t, piece.t0, tm, piece.c0, static_cast<double>(total)});  // c1: index until scored
        ws.next.push_back({t, tm, piece.t1, static_cast<double>(total), piece.c1});  // c0: index until scored
        ++total;
      }
      const Index m = total - begin;
      if (m > 0) {
        grow(ws.inter_results, total);
        collision::collision_report(*robot_, parts_, options_, ws.Q_inter.middleCols(begin, m), ws.inter_scratch,
                                    std::span<collision::CollisionResult<double>>(ws.inter_results.data() + begin,
                                                                                  static_cast<std::size_t>(m)));
        ws.inter_frames.resize(static_cast<std::size_t>(total * F));
        std::copy(ws.inter_scratch.frames.begin(), ws.inter_scratch.frames.begin() + static_cast<std::ptrdiff_t>(m * F),
                  ws.inter_frames.begin() + static_cast<std::ptrdiff_t>(begin * F));
        if (ws.inter_clearance.size() < total) ws.inter_clearance.conservativeResize(std::max<Index>(2 * total, 256));
        for (Index k = begin; k < total; ++k)
          ws.inter_clearance(k) = certified_clearance(ws.inter_results[static_cast<std::size_t>(k)]);
      }
      // The children's new end: the midpoint's clearance (each child has one end at its midpoint).
      for (std::size_t c = 0; c < ws.next.size(); c += 2) {
        auto& left = ws.next[c];
        auto& right = ws.next[c + 1];
        const auto k = static_cast<Index>(left.c1);
        left.c1 = right.c0 = ws.inter_clearance(k);
      }
      std::swap(ws.pending, ws.next);
    }
    // Each transition's intermediates in order along it.
    std::sort(ws.placed.begin(), ws.placed.end());
    ws.order.resize(static_cast<std::size_t>(total));
    ws.inter_begin.assign(static_cast<std::size_t>(n + 1), 0);
    ws.inter_count.assign(static_cast<std::size_t>(n + 1), 0);
    for (std::size_t i = 0; i < ws.placed.size(); ++i) {
      ws.order[i] = ws.placed[i].second;
      ++ws.inter_count[static_cast<std::size_t>(std::floor(ws.placed[i].first))];
    }
    for (Index t = 1; t <= n; ++t)
      ws.inter_begin[static_cast<std::size_t>(t)] =
          ws.inter_begin[static_cast<std::size_t>(t - 1)] + ws.inter_count[static_cast<std::size_t>(t - 1)];
    ws.stats = {cols, total, certified_pieces};
    // 4. components.
    ws.transition.resize(n + 1);
    ws.component_totals.fill(0.0);
    bool feasible = true;
    TransitionContext ctx;
    ctx.transitions = n + 1;
    ctx.duration = T;
    ctx.dt = dt;
    // The context reads plain matrices (Q may be a Ref to a block).
    ws.Q_keys = Q;
    ctx.Q = &ws.Q_keys;
    ctx.velocity = &ws.velocity;
    ctx.acceleration = &ws.acceleration;
    ctx.Q_inter = &ws.Q_inter;
    ctx.key_results = std::span<const collision::CollisionResult<double>>(ws.key_results.data(), static_cast<std::size_t>(cols));
    ctx.inter_results =
        std::span<const collision::CollisionResult<double>>(ws.inter_results.data(), static_cast<std::size_t>(total));
    ctx.inter_frames = std::span<const Pose<double>>(ws.inter_frames.data(), static_cast<std::size_t>(total * F));
    ctx.key_frames = std::span<const Pose<double>>(ws.key_frames);
    ctx.num_frames = F;
    for (Index t = 0; t <= n; ++t) {
      ctx.index = t;
      ctx.order = std::span<const Index>(ws.order.data() + ws.inter_begin[static_cast<std::size_t>(t)],
                                         static_cast<std::size_t>(ws.inter_count[static_cast<std::size_t>(t)]));
      double sum = 0;
      [&]<std::size_t... I>(std::index_sequence<I...>) {
        (score_component<I>(ctx, phase, ws, sum, feasible), ...);
      }(std::index_sequence_for<Costs...>{});
      ws.transition(t) = sum;
    }
    for (Index i = 0; i < n; ++i)
      keyframe_costs(i) = (i == 0 ? ws.transition(0) : 0.5 * ws.transition(i)) +
                          (i == n - 1 ? ws.transition(n) : 0.5 * ws.transition(i + 1));
    return {feasible, ws.transition.sum()};
  }

  /// The components' totals over the transitions of the last evaluate() of `ws`, in pack order.
  [[nodiscard]] static const std::array<double, kNumCosts>& component_totals(const Workspace& ws) {
    return ws.component_totals;
  }

 private:
  // Results for at least n configurations (allocates only when a batch is larger than any before).
  void grow(std::vector<collision::CollisionResult<double>>& v, Index n) const {
    if (static_cast<Index>(v.size()) >= n) return;
    auto more = collision::make_collision_results(*robot_, parts_, n - static_cast<Index>(v.size()));
    v.insert(v.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
  }

  template <class C>
  void validate_component(const C& c) const {
    if constexpr (requires { c.validate(); }) {
      c.validate();
    } else if constexpr (requires { c.validate(robot_->num_frames()); } && std::is_same_v<C, OrientationCost>) {
      c.validate(robot_->num_frames());
    } else if constexpr (requires { c.validate(robot_->dof()); }) {
      c.validate(robot_->dof());
    }
  }

  template <std::size_t I>
  void score_component(const TransitionContext& ctx, int phase, Workspace& ws, double& sum, bool& feasible) const {
    const auto& c = std::get<I>(costs_);
    if (phase == 0 && c.phase() == CostPhase::kDynamic) return;
    const ComponentCost r = c.evaluate(ctx, std::get<I>(ws.costs));
    sum += r.value;
    ws.component_totals[I] += r.value;
    feasible = feasible && r.feasible;
  }

  // The smallest clearance above the margin over the parts, each divided by how fast it can
  // shrink per metre of sphere travel (≤ 0: a part's margin is violated).
  [[nodiscard]] double certified_clearance(const collision::CollisionResult<double>& r) const {
    double c = std::numeric_limits<double>::infinity();
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      ((c = std::min(c, (r.parts[I].outside_count > 0 ? -1.0 : static_cast<double>(r.parts[I].min_clearance - r.parts[I].margin)) /
                            kClearanceShrink<std::tuple_element_t<I, std::tuple<Ps...>>>)),
       ...);
    }(std::index_sequence_for<Ps...>{});
    return c;
  }

  const R* robot_;
  Parts parts_;
  collision::CollisionOptions<double> options_;
  TrajectorySettings settings_;
  std::tuple<Costs...> costs_;
  int phases_ = 1;
};

template <collision::PlanningRobot R, class... Ps, CostComponent... Costs>
TrajectoryProblem(const R&, collision::CollisionParts<Ps...>, collision::CollisionOptions<double>, TrajectorySettings,
                  Costs...) -> TrajectoryProblem<R, collision::CollisionParts<Ps...>, Costs...>;

}  // namespace motiongen::planning
