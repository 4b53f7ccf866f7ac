// Environment: the seam between the learners (PPO, SAC) and a task.
//
// A learner sees a task only through this concept: it resets it with a random stream, steps it
// with an action and reads what comes back, all in buffers the caller owns, so an episode
// allocates nothing. Observations and actions are double vectors (MuJoCo's mjtNum and the plants
// are double); a learner that runs its networks in float converts at this boundary.
//
// Actions are in the task's own units within [action_low(), action_high()]. The learners'
// policies produce actions in [-1, 1] per dimension and map them affinely onto those bounds
// (`rl::scale_action`), as rl_games does with `clip_actions` and `rescale_actions`. An action
// outside the bounds or a non-finite one is the caller's error: environments refuse it with a
// motiongen::Error naming the entry (they never clip silently), unless the task's own published
// definition clips (Gymnasium's Pendulum-v1 does; that environment says so).
//
// An episode ends in one of two ways, kept apart because they are learned from differently:
//   terminated: the task reached a terminal state (the pole fell); its value is 0, no bootstrap.
//   truncated:  a time limit cut the episode; the state is not terminal, so the learner
//               bootstraps from the value of `observation` (the last state of the episode).
#pragma once

#include <cmath>
#include <concepts>

#include "motiongen/core/error.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::rl {

/// What one step reports, in caller-owned storage. `observation` is sized once by the caller
/// (observation_size()) and written, never resized, by the environment.
struct StepResult {
  Eigen::VectorXd observation;  // the state after the step (on an episode end: the final state)
  double reward = 0.0;
  bool terminated = false;      // a terminal state: no bootstrap
  bool truncated = false;       // a time limit: bootstrap from `observation`

  StepResult() = default;
  explicit StepResult(Index observation_size) : observation(Eigen::VectorXd::Zero(observation_size)) {}
  [[nodiscard]] bool done() const { return terminated || truncated; }
};

/// How environments receive vectors: any contiguous double column binds without a copy.
using EnvVector = Eigen::Ref<const Eigen::VectorXd>;
using EnvVectorOut = Eigen::Ref<Eigen::VectorXd>;

template <class E>
concept Environment = requires(E& env, const E& const_env, Rng& rng, EnvVectorOut obs, const EnvVector& action,
                               StepResult& result) {
  // Sizes of the observation and action vectors.
  { const_env.observation_size() } -> std::convertible_to<Index>;
  { const_env.action_size() } -> std::convertible_to<Index>;
  // Per-dimension action bounds (finite, low < high), in the task's units.
  { const_env.action_low() } -> std::convertible_to<const Eigen::VectorXd&>;
  { const_env.action_high() } -> std::convertible_to<const Eigen::VectorXd&>;
  // Starts an episode, drawing every random choice from rng only, and writes the first
  // observation into obs (size observation_size()).
  { env.reset(rng, obs) };
  // Applies the action for one control period and reports the outcome. Stochastic tasks keep the
  // stream they were reset with (a copy or split of rng), so an episode depends on its reset
  // stream only. Throws motiongen::Error on a wrong size, a non-finite or out-of-bounds action,
  // or a step after the episode ended and before the next reset.
  { env.step(action, result) };
};

/// The affine map of a policy's action a ∈ [-1, 1]ⁿ onto [low, high]: low + (a + 1)(high − low)/2.
inline void scale_action(const EnvVector& unit, const Eigen::VectorXd& low, const Eigen::VectorXd& high,
                         EnvVectorOut out) {
  out = low + (unit.array() + 1.0).matrix().cwiseProduct(high - low) * 0.5;
}

/// Entry checks the environments share: sizes, finite values, the action within its bounds.
inline void check_action(const char* env_name, const EnvVector& action, const Eigen::VectorXd& low,
                         const Eigen::VectorXd& high) {
  check(action.size() == low.size(), env_name, ": the action has ", action.size(), " entries, expected ",
        low.size());
  for (Index i = 0; i < action.size(); ++i) {
    check(std::isfinite(action[i]), env_name, ": action[", i, "] is not finite (", action[i], ")");
    check(action[i] >= low[i] && action[i] <= high[i], env_name, ": action[", i, "] = ", action[i],
          " is outside its bounds [", low[i], ", ", high[i], "]");
  }
}

inline void check_step_result(const char* env_name, const StepResult& result, Index observation_size) {
  check(result.observation.size() == observation_size, env_name, ": StepResult::observation has ",
        result.observation.size(), " entries, expected ", observation_size, " (size it once with StepResult(n))");
}

}  // namespace motiongen::rl
