// STOMP, generic: stochastic trajectory optimization over any problem that scores whole candidate
// trajectories (Kalakrishnan et al. 2011; thesis ch. 4.3.1, eq. 4.1), with the extensions of
// STOMP-New (thesis ch. 4.3.2) that are not robot-specific: costs that the problem may compute per
// transition and attribute to keyframes, optimized scalars shared by the whole trajectory (the
// duration), and phases (kinematic costs until a feasible trajectory exists, then all costs).
//
// The optimizer knows no robot and no collision: a problem (the StompProblem concept) gives the
// number of time-varying dimensions, the fixed start and goal, and a cost. Per iteration:
//   1. K noisy rollouts θ̃_k = θ + ε_k, ε_k,d ~ N(0, σ_d² R̂⁻¹) with R = AᵀA (A: second-order finite
//      differences with the robot at rest before the start and after the goal) and R̂⁻¹ = R⁻¹
//      scaled to a unit largest diagonal (so σ_d is the largest per-keyframe standard deviation).
//      A problem's projection (joint limits, say) is applied to θ̃_k before it is scored and ε_k is
//      recomputed from it, so costs and noise describe the same parameters (ros-industrial/stomp's
//      lesson);
//   2. per-keyframe costs S_k,i = q_k,i + w_c · a_k,i², the state cost plus the keyframe's share of
//      the control cost ½ θ̃ᵀRθ̃ (a_k,i: its finite-difference acceleration). The control weight is
//      fixed: it is never rescaled per iteration (ros-industrial/stomp issue #6);
//   3. probabilities P_k,i = exp(−h (S_k,i − min_k S_·,i)/(max_k S_·,i − min_k S_·,i)), normalized
//      over k (uniform where all rollouts cost the same);
//   4. δθ_d = M Σ_k P_k,i ε_k,d,i, with M = R⁻¹, each column scaled to a largest entry of 1/N
//      (optional: ros-industrial/stomp applies no smoothing unless a task asks for it);
//      shared scalars move by Σ_k P_k e_k with P_k from the rollouts' total costs;
//   5. the best `reuse_best` rollouts are kept for the next iteration (their noise re-expressed
//      around the new mean), σ decays, and the noiseless mean is scored for the history, the
//      phase switch and the convergence test.
// Rollout noise comes from Rng::split(iteration·K + k) of the seed, and rollouts are scored on a
// fixed block of threads, each with its own problem workspace, so the result is the same for any
// thread count (tested).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "motiongen/core/error.hpp"
#include "motiongen/core/parallel.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::planning {

/// What a problem says about one candidate: whether it is feasible in the phase it was scored in
/// (no cost component at or above its infeasibility constant) and its total state cost.
struct StompEvaluation {
  bool feasible = false;
  double state_cost = 0;
};

/// A STOMP problem. Q is dims() × (N + 2): the start, the N optimized keyframes and the goal;
/// `extra` the extra_dims() scalars shared by the whole trajectory (the duration). evaluate()
/// writes the N keyframes' state costs into `costs` (a cost computed per transition is shared
/// out by the problem) and must be callable from several threads at once, each with its own
/// Workspace. phases() >= 1; phase p of evaluate is in [0, phases()).
template <class P>
concept StompProblem = requires(const P& p, typename P::Workspace& ws, const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                const Eigen::Ref<const Eigen::VectorXd>& extra, int phase,
                                Eigen::Ref<Eigen::VectorXd> costs) {
  typename P::Workspace;
  { p.dims() } -> std::convertible_to<Index>;
  { p.extra_dims() } -> std::convertible_to<Index>;
  { p.start() } -> std::convertible_to<Eigen::VectorXd>;
  { p.goal() } -> std::convertible_to<Eigen::VectorXd>;
  { p.phases() } -> std::convertible_to<int>;
  { p.make_workspace() } -> std::same_as<typename P::Workspace>;
  { p.evaluate(Q, extra, phase, ws, costs) } -> std::same_as<StompEvaluation>;
};

/// A problem may also project generated parameters onto what it can execute (joint limits, a
/// positive duration): project(Q_interior, extra) edits them in place and returns how many
/// entries it changed. The optimizer calls it on every noisy rollout and on every new mean.
template <class P>
concept ProjectingStompProblem =
    StompProblem<P> && requires(const P& p, Eigen::Ref<Eigen::MatrixXd> Q, Eigen::Ref<Eigen::VectorXd> extra) {
      { p.project(Q, extra) } -> std::convertible_to<Index>;
    };

/// How the finite-difference matrix A of the noise treats the fixed start and goal.
enum class NoiseBoundary {
  // A is (N + 2) × N: also the accelerations at the start and goal with the robot at rest before
  // and after (the control cost's form). For N = 10 the first keyframe's noise has 0.28 of the
  // largest standard deviation.
  kAtRest,
  // A is N × N: accelerations at the N keyframes only, the start and goal held fixed. For N = 10
  // the first keyframe's noise has 0.34 of the largest standard deviation.
  kFixedEnds,
};

struct StompOptions {
  int keyframes = 10;          // N optimized keyframes between the fixed start and goal (STOMP-New: 10)
  int rollouts = 10;           // K new noisy rollouts per iteration
  int reuse_best = 5;          // best rollouts of the last iteration kept (0: none)
  int max_iterations = 500;
  double time_limit_s = 60;    // wall time, checked once per iteration
  // Per-dimension noise standard deviations (σ_d of the largest-variance keyframe); one value
  // applies to every dimension. The extra scalars' noise is `extra_noise_stddev` (one per scalar,
  // or one for all).
  Eigen::VectorXd noise_stddev = Eigen::VectorXd::Constant(1, 0.2);
  Eigen::VectorXd extra_noise_stddev = Eigen::VectorXd::Constant(1, 0.1);
  double noise_decay = 0.99;   // σ ← decay · σ per iteration, in (0, 1]
  double min_noise_fraction = 0.05;  // σ never decays below this fraction of its start
  double h = 10;               // sensitivity of the probabilities (Kalakrishnan: 10)
  double control_cost_weight = 1.0;  // w_c of S_k,i; fixed for the run
  bool smooth_update = true;   // apply M to the update
  NoiseBoundary noise_boundary = NoiseBoundary::kAtRest;
  // Convergence: in the last phase, with a feasible mean, stop when the best total cost has not
  // fallen by more than convergence_tolerance (relative) over convergence_window iterations.
  int convergence_window = 10;
  double convergence_tolerance = 1e-3;
  bool stop_at_first_feasible = false;  // stop once the mean is feasible in the last phase
  int threads = 1;
  std::uint64_t seed = 0;
};

enum class StompStatus { kConverged, kFeasible, kIterationLimit, kTimeLimit };

inline const char* to_string(StompStatus s) {
  switch (s) {
    case StompStatus::kConverged: return "converged";
    case StompStatus::kFeasible: return "feasible (stop_at_first_feasible)";
    case StompStatus::kIterationLimit: return "iteration limit";
    case StompStatus::kTimeLimit: return "time limit";
  }
  return "unknown";
}

struct StompResult {
  bool feasible = false;  // the returned trajectory is feasible in the last phase
  StompStatus status = StompStatus::kIterationLimit;
  Eigen::MatrixXd Q;      // dims × (N + 2): the best feasible mean of the last phase (else the last mean)
  Eigen::VectorXd extra;
  double cost = std::numeric_limits<double>::infinity();  // its state + control cost
  double state_cost = std::numeric_limits<double>::infinity();
  int iterations = 0;
  int phase = 0;                    // the phase reached
  int first_feasible_iteration = -1;  // first iteration with a feasible mean in the last phase
  Index projections = 0;            // entries the problem's projection changed
  double seconds = 0;
  // Per iteration, of the noiseless mean after the update: total cost, phase and feasibility.
  std::vector<double> cost_history;
  std::vector<int> phase_history;
  std::vector<char> feasible_history;
};

/// The fixed matrices of STOMP for N keyframes: A, R = AᵀA, the normalized noise covariance
/// R̂⁻¹ and its Cholesky factor L (R̂⁻¹ = L Lᵀ), and the smoothing matrix M.
struct StompMatrices {
  Eigen::MatrixXd A, R, R_inv, covariance, L, M;

  explicit StompMatrices(int n, NoiseBoundary boundary = NoiseBoundary::kAtRest) {
    check(n >= 1, "StompMatrices: the keyframe count must be at least 1, got ", n);
    if (boundary == NoiseBoundary::kAtRest) {
      // Row r is the acceleration at padded point r − 1 of [x_-1, x_0 = start, θ_1..θ_N, goal, x_N+2]
      // with x_-1 = start and x_N+2 = goal (at rest before and after): column c enters rows c..c+2.
      A = Eigen::MatrixXd::Zero(n + 2, n);
      for (int c = 0; c < n; ++c) {
        A(c, c) = 1;
        A(c + 1, c) = -2;
        A(c + 2, c) = 1;
      }
    } else {
      // Row r is the acceleration at keyframe r + 1: θ_r − 2θ_r+1 + θ_r+2 with θ_0, θ_N+1 fixed.
      A = Eigen::MatrixXd::Zero(n, n);
      for (int r = 0; r < n; ++r) {
        A(r, r) = -2;
        if (r > 0) A(r, r - 1) = 1;
        if (r + 1 < n) A(r, r + 1) = 1;
      }
    }
    R = A.transpose() * A;
    R_inv = R.llt().solve(Eigen::MatrixXd::Identity(n, n));
    covariance = R_inv / R_inv.diagonal().maxCoeff();
    L = covariance.llt().matrixL();
    M = R_inv;
    for (int c = 0; c < n; ++c) M.col(c) /= M.col(c).maxCoeff() * n;
  }
};

/// The per-keyframe probabilities of step 3 for one keyframe's K costs (in place: S becomes P).
inline void stomp_probabilities(Eigen::Ref<Eigen::VectorXd> S, double h) {
  const double lo = S.minCoeff(), hi = S.maxCoeff();
  if (!(hi - lo > 0) || !std::isfinite(hi - lo)) {
    // All equal (or an infinite spread, which the problem must not produce): no preference.
    S.setConstant(1.0 / static_cast<double>(S.size()));
    return;
  }
  for (Index k = 0; k < S.size(); ++k) S(k) = std::exp(-h * (S(k) - lo) / (hi - lo));
  S /= S.sum();
}

/// Step 3 and 4 for one dimension: the probability-weighted noise per keyframe. costs is K × N
/// (S_k,i), noise K × N (ε_k,i of this dimension); returns Σ_k P_k,i ε_k,i (before smoothing).
/// Exposed for the hand-computed test of the update rule.
inline Eigen::VectorXd stomp_weighted_noise(const Eigen::MatrixXd& costs, const Eigen::MatrixXd& noise, double h) {
  check(costs.rows() == noise.rows() && costs.cols() == noise.cols(), "stomp_weighted_noise: costs (",
        costs.rows(), " x ", costs.cols(), ") and noise (", noise.rows(), " x ", noise.cols(), ") must match");
  Eigen::VectorXd out(costs.cols()), p(costs.rows());
  for (Index i = 0; i < costs.cols(); ++i) {
    p = costs.col(i);
    stomp_probabilities(p, h);
    out(i) = p.dot(noise.col(i));
  }
  return out;
}

/// One rollout's noise: row d of eps (dims × N) is σ_d L z with z ~ N(0, I) drawn from rng (N
/// normals per dimension, in order). z is N-sized scratch. Allocation-free.
inline void stomp_noise(const StompMatrices& mats, const Eigen::VectorXd& sigma, Rng& rng, Eigen::Ref<Eigen::MatrixXd> eps,
                        Eigen::VectorXd& z) {
  const Index N = eps.cols();
  for (Index d = 0; d < eps.rows(); ++d) {
    for (Index i = 0; i < N; ++i) z(i) = rng.normal();
    eps.row(d).noalias() = sigma(d) * (mats.L.triangularView<Eigen::Lower>() * z).transpose();
  }
}

namespace detail {

struct Rollout {
  Eigen::MatrixXd Q;       // dims × (N + 2)
  Eigen::MatrixXd eps;     // dims × N
  Eigen::VectorXd extra, extra_eps;
  Eigen::VectorXd state;   // N state costs
  Eigen::VectorXd S;       // N per-keyframe costs (state + control)
  double total = 0;
  bool feasible = false;
  Index projections = 0;
};

inline void control_costs(const Eigen::MatrixXd& Q, double weight, Eigen::Ref<Eigen::VectorXd> out) {
  // The squared acceleration at each padded point (at rest before the start and after the goal);
  // the endpoints' terms go to the first and last keyframe, so the sum is ½‖Aθ + b‖²·2·w/2.
  const Index n = out.size();
  auto at = [&](Index j) { return Q.col(std::clamp<Index>(j, 0, n + 1)); };
  out.setZero();
  for (Index r = 0; r <= n + 1; ++r) {
    const double a2 = (at(r - 1) - 2 * at(r) + at(r + 1)).squaredNorm();
    out(std::clamp<Index>(r - 1, 0, n - 1)) += 0.5 * weight * a2;
  }
}

}  // namespace detail

/// ½ w θᵀRθ-style control cost of a whole trajectory Q (dims × (N + 2)), as the optimizer adds it.
inline double stomp_control_cost(const Eigen::MatrixXd& Q, double weight) {
  check(Q.cols() >= 3, "stomp_control_cost: Q needs the start, at least one keyframe and the goal, got ",
        Q.cols(), " columns");
  Eigen::VectorXd c(Q.cols() - 2);
  detail::control_costs(Q, weight, c);
  return c.sum();
}

/// A straight line from the problem's start to its goal, dims × (N + 2).
template <StompProblem P>
Eigen::MatrixXd straight_line(const P& problem, int keyframes) {
  check(keyframes >= 1, "straight_line: keyframes must be at least 1, got ", keyframes);
  const Eigen::VectorXd a = problem.start(), b = problem.goal();
  Eigen::MatrixXd Q(a.size(), keyframes + 2);
  for (int i = 0; i < keyframes + 2; ++i) Q.col(i) = a + (b - a) * (static_cast<double>(i) / (keyframes + 1));
  return Q;
}

/// Optimizes from `initial` (dims × (N + 2), its first and last columns the problem's start and
/// goal) and `initial_extra` (extra_dims()).
template <StompProblem P>
StompResult stomp(const P& problem, const Eigen::MatrixXd& initial, const Eigen::VectorXd& initial_extra,
                  const StompOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Index D = problem.dims(), E = problem.extra_dims();
  const int N = o.keyframes, K = o.rollouts, phases = problem.phases();
  check(D >= 1, "stomp: the problem must have at least one dimension, got ", D);
  check(E >= 0, "stomp: extra_dims() must not be negative, got ", E);
  check(phases >= 1, "stomp: the problem must have at least one phase, got ", phases);
  check(N >= 1, "stomp: options.keyframes must be at least 1, got ", N);
  check(K >= 2, "stomp: options.rollouts must be at least 2 (the update compares rollouts), got ", K);
  check(o.reuse_best >= 0 && o.reuse_best <= K, "stomp: options.reuse_best must be in [0, rollouts = ", K, "], got ",
        o.reuse_best);
  check(o.max_iterations >= 1, "stomp: options.max_iterations must be at least 1, got ", o.max_iterations);
  check(o.time_limit_s > 0, "stomp: options.time_limit_s must be positive, got ", o.time_limit_s);
  check(o.noise_stddev.size() == 1 || o.noise_stddev.size() == D, "stomp: options.noise_stddev needs 1 or ", D,
        " (dims) values, got ", o.noise_stddev.size());
  check(E == 0 || o.extra_noise_stddev.size() == 1 || o.extra_noise_stddev.size() == E,
        "stomp: options.extra_noise_stddev needs 1 or ", E, " (extra dims) values, got ", o.extra_noise_stddev.size());
  check(o.noise_stddev.allFinite() && (o.noise_stddev.array() >= 0).all(),
        "stomp: options.noise_stddev must be finite and non-negative");
  check(E == 0 || (o.extra_noise_stddev.allFinite() && (o.extra_noise_stddev.array() >= 0).all()),
        "stomp: options.extra_noise_stddev must be finite and non-negative");
  check(o.noise_decay > 0 && o.noise_decay <= 1, "stomp: options.noise_decay must be in (0, 1], got ", o.noise_decay);
  check(o.min_noise_fraction >= 0 && o.min_noise_fraction <= 1, "stomp: options.min_noise_fraction must be in [0, 1], got ",
        o.min_noise_fraction);
  check(std::isfinite(o.h) && o.h > 0, "stomp: options.h must be positive, got ", o.h);
  check(std::isfinite(o.control_cost_weight) && o.control_cost_weight >= 0,
        "stomp: options.control_cost_weight must be finite and non-negative, got ", o.control_cost_weight);
  check(o.convergence_window >= 1, "stomp: options.convergence_window must be at least 1, got ", o.convergence_window);
  check(o.convergence_tolerance >= 0, "stomp: options.convergence_tolerance must not be negative, got ",
        o.convergence_tolerance);
  check(o.threads >= 1, "stomp: options.threads must be at least 1, got ", o.threads);
  check(initial.rows() == D && initial.cols() == N + 2, "stomp: initial must be dims x (keyframes + 2) = ", D, " x ",
        N + 2, ", got ", initial.rows(), " x ", initial.cols());
  check_finite(initial, "stomp: initial");
  check_size(initial_extra.size(), E, "stomp: initial_extra (one per extra dimension)");
  check_finite(initial_extra, "stomp: initial_extra");
  const Eigen::VectorXd start = problem.start(), goal = problem.goal();
  check_size(start.size(), D, "stomp: problem.start()");
  check_size(goal.size(), D, "stomp: problem.goal()");
  check((initial.col(0) - start).cwiseAbs().maxCoeff() <= 1e-12 &&
            (initial.col(N + 1) - goal).cwiseAbs().maxCoeff() <= 1e-12,
        "stomp: initial's first and last columns must be the problem's start and goal");

  const StompMatrices mats(N, o.noise_boundary);
  const Eigen::VectorXd sigma0 = o.noise_stddev.size() == 1 ? Eigen::VectorXd::Constant(D, o.noise_stddev(0))
                                                             : Eigen::VectorXd(o.noise_stddev);
  const Eigen::VectorXd extra_sigma0 =
      E == 0 ? Eigen::VectorXd()
             : (o.extra_noise_stddev.size() == 1 ? Eigen::VectorXd::Constant(E, o.extra_noise_stddev(0))
                                                 : Eigen::VectorXd(o.extra_noise_stddev));
  Eigen::VectorXd sigma = sigma0, extra_sigma = extra_sigma0;

  ThreadPool pool(o.threads);
  std::vector<typename P::Workspace> workspaces;
  workspaces.reserve(static_cast<std::size_t>(o.threads));
  for (int t = 0; t < o.threads; ++t) workspaces.push_back(problem.make_workspace());

  const int slots = K + o.reuse_best;
  std::vector<detail::Rollout> roll(static_cast<std::size_t>(slots));
  for (auto& r : roll) {
    r.Q = initial;
    r.eps = Eigen::MatrixXd::Zero(D, N);
    r.extra = initial_extra;
    r.extra_eps = Eigen::VectorXd::Zero(E);
    r.state = Eigen::VectorXd::Zero(N);
    r.S = Eigen::VectorXd::Zero(N);
  }
  detail::Rollout mean = roll[0];
  const Rng master(o.seed);
  StompResult result;
  Index projections = 0;

  auto project = [&](detail::Rollout& r) -> Index {
    if constexpr (ProjectingStompProblem<P>) {
      Eigen::Ref<Eigen::MatrixXd> interior = r.Q.middleCols(1, N);
      return static_cast<Index>(problem.project(interior, r.extra));
    } else {
      (void)r;
      return 0;
    }
  };
  auto score = [&](detail::Rollout& r, int phase, typename P::Workspace& ws) {
    const StompEvaluation ev = problem.evaluate(r.Q, r.extra, phase, ws, r.state);
    detail::control_costs(r.Q, o.control_cost_weight, r.S);
    r.S += r.state;
    r.total = r.S.sum();
    r.feasible = ev.feasible;
  };

  // The initial mean (projected, like every executed parameter).
  projections += project(mean);
  int phase = 0;
  score(mean, phase, workspaces[0]);
  while (mean.feasible && phase + 1 < phases) score(mean, ++phase, workspaces[0]);

  Eigen::MatrixXd best_Q = mean.Q;
  Eigen::VectorXd best_extra = mean.extra;
  double best_total = std::numeric_limits<double>::infinity(), best_state = best_total;
  bool best_feasible = false;
  if (mean.feasible && phase == phases - 1) {
    best_total = mean.total;
    best_state = mean.state.sum();
    best_feasible = true;
    result.first_feasible_iteration = 0;
  }
  int reused = 0;  // rollouts carried over in roll[K .. K + reused)
  int since_improvement = 0;
  double window_best = best_total;
  Eigen::MatrixXd prob(slots, N), noise(slots, N);
  Eigen::VectorXd Ptot(slots), delta(N);
  std::vector<Eigen::VectorXd> z(static_cast<std::size_t>(o.threads), Eigen::VectorXd(N));
  std::vector<int> order(static_cast<std::size_t>(slots));

  StompStatus status = StompStatus::kIterationLimit;
  int it = 0;
  for (; it < o.max_iterations; ++it) {
    if (best_feasible && o.stop_at_first_feasible) {
      status = StompStatus::kFeasible;
      break;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > o.time_limit_s) {
      status = StompStatus::kTimeLimit;
      break;
    }
    // 1–2: new rollouts, noise from the task's own stream, scored on the thread's workspace.
    const int it_phase = phase;
    pool.run(K, [&](Index k, int thread) {
      detail::Rollout& r = roll[static_cast<std::size_t>(k)];
      Rng rng = master.split(static_cast<std::uint64_t>(it) * static_cast<std::uint64_t>(K) +
                             static_cast<std::uint64_t>(k));
      stomp_noise(mats, sigma, rng, r.eps, z[static_cast<std::size_t>(thread)]);
      for (Index e = 0; e < E; ++e) r.extra_eps(e) = extra_sigma(e) * rng.normal();
      r.Q.middleCols(1, N) = mean.Q.middleCols(1, N) + r.eps;
      r.Q.col(0) = start;
      r.Q.col(N + 1) = goal;
      r.extra = mean.extra + r.extra_eps;
      r.projections = project(r);
      r.eps = r.Q.middleCols(1, N) - mean.Q.middleCols(1, N);
      r.extra_eps = r.extra - mean.extra;
      score(r, it_phase, workspaces[static_cast<std::size_t>(thread)]);
    });
    const int n_roll = K + reused;
    for (int k = 0; k < K; ++k) projections += roll[static_cast<std::size_t>(k)].projections;

    // 3–4: probabilities per keyframe and the update.
    for (int k = 0; k < n_roll; ++k) {
      prob.row(k) = roll[static_cast<std::size_t>(k)].S.transpose();
      Ptot(k) = roll[static_cast<std::size_t>(k)].total;
    }
    for (Index i = 0; i < N; ++i) {
      Eigen::Ref<Eigen::VectorXd> col = prob.col(i).head(n_roll);
      stomp_probabilities(col, o.h);
    }
    {
      Eigen::Ref<Eigen::VectorXd> tot = Ptot.head(n_roll);
      stomp_probabilities(tot, o.h);
    }
    for (Index d = 0; d < D; ++d) {
      for (int k = 0; k < n_roll; ++k) noise.row(k) = roll[static_cast<std::size_t>(k)].eps.row(d);
      for (Index i = 0; i < N; ++i) delta(i) = prob.col(i).head(n_roll).dot(noise.col(i).head(n_roll));
      if (o.smooth_update) delta = mats.M * delta;
      mean.Q.row(d).segment(1, N) += delta.transpose();
    }
    for (Index e = 0; e < E; ++e) {
      double de = 0;
      for (int k = 0; k < n_roll; ++k) de += Ptot(k) * roll[static_cast<std::size_t>(k)].extra_eps(e);
      mean.extra(e) += de;
    }
    projections += project(mean);
    score(mean, phase, workspaces[0]);

    // 5: keep the best rollouts (by total cost) for the next iteration, around the new mean.
    std::iota(order.begin(), order.begin() + n_roll, 0);
    std::stable_sort(order.begin(), order.begin() + n_roll, [&](int a, int b) {
      return roll[static_cast<std::size_t>(a)].total < roll[static_cast<std::size_t>(b)].total;
    });
    reused = std::min(o.reuse_best, n_roll);
    {
      std::vector<detail::Rollout> keep;
      keep.reserve(static_cast<std::size_t>(reused));
      for (int j = 0; j < reused; ++j) keep.push_back(roll[static_cast<std::size_t>(order[static_cast<std::size_t>(j)])]);
      for (int j = 0; j < reused; ++j) {
        detail::Rollout& r = roll[static_cast<std::size_t>(K + j)];
        r = std::move(keep[static_cast<std::size_t>(j)]);
        r.eps = r.Q.middleCols(1, N) - mean.Q.middleCols(1, N);
        r.extra_eps = r.extra - mean.extra;
      }
    }
    // A feasible mean moves to the next phase; the kept rollouts were scored in the old one.
    while (mean.feasible && phase + 1 < phases) {
      score(mean, ++phase, workspaces[0]);
      reused = 0;
    }
    sigma = (sigma * o.noise_decay).cwiseMax(sigma0 * o.min_noise_fraction);
    if (E > 0) extra_sigma = (extra_sigma * o.noise_decay).cwiseMax(extra_sigma0 * o.min_noise_fraction);

    result.cost_history.push_back(mean.total);
    result.phase_history.push_back(phase);
    result.feasible_history.push_back(static_cast<char>(mean.feasible));
    if (mean.feasible && phase == phases - 1) {
      if (result.first_feasible_iteration < 0) result.first_feasible_iteration = it + 1;
      if (mean.total < best_total) {
        best_total = mean.total;
        best_state = mean.state.sum();
        best_Q = mean.Q;
        best_extra = mean.extra;
        best_feasible = true;
      }
      // Convergence: no relative improvement above the tolerance over the window.
      if (best_total < window_best - o.convergence_tolerance * std::abs(window_best) ||
          !std::isfinite(window_best)) {
        window_best = best_total;
        since_improvement = 0;
      } else if (++since_improvement >= o.convergence_window) {
        ++it;
        status = StompStatus::kConverged;
        break;
      }
    }
  }
  result.iterations = it;
  result.status = status;
  result.phase = phase;
  result.projections = projections;
  result.feasible = best_feasible;
  if (best_feasible) {
    result.Q = best_Q;
    result.extra = best_extra;
    result.cost = best_total;
    result.state_cost = best_state;
  } else {
    result.Q = mean.Q;
    result.extra = mean.extra;
    result.cost = mean.total;
    result.state_cost = mean.state.sum();
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace motiongen::planning
