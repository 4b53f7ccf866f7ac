// Generalized advantage estimation (Schulman et al. 2016, "High-Dimensional Continuous Control
// Using Generalized Advantage Estimation", eq. 16) over a rollout of T steps × N environments.
//
// Inputs are T × N (row t = step t, column = environment):
//   reward(t, n)      r_t
//   value(t, n)       V(s_t)
//   next_value(t, n)  V(s_{t+1}), the value of the state the step led to: on a truncated step
//                     the value of the final observation (the episode was cut, the state is not
//                     terminal: bootstrap), on a terminated step anything (it is not used)
//   terminated(t, n)  the step reached a terminal state (its next value counts as 0)
//   done(t, n)        the episode ended at this step (terminated or truncated): the advantage
//                     recursion restarts, since step t + 1 belongs to a new episode
// Then δ_t = r_t + γ (1 − term_t) V(s_{t+1}) − V(s_t), A_t = δ_t + γ λ (1 − done_t) A_{t+1}, and
// the value targets are A_t + V(s_t). This is exact for truncation; rl_games' value_bootstrap
// approximates it by adding γ V(s_t) to the reward.
#pragma once

#include "motiongen/core/error.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::rl {

using BoolMatrix = Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic>;

inline void compute_gae(const Eigen::MatrixXd& reward, const Eigen::MatrixXd& value, const Eigen::MatrixXd& next_value,
                        const BoolMatrix& terminated, const BoolMatrix& done, double gamma, double lambda,
                        Eigen::MatrixXd& advantage, Eigen::MatrixXd& returns) {
  const Index T = reward.rows(), N = reward.cols();
  check(value.rows() == T && value.cols() == N && next_value.rows() == T && next_value.cols() == N &&
            terminated.rows() == T && terminated.cols() == N && done.rows() == T && done.cols() == N,
        "compute_gae: reward, value, next_value, terminated and done must all be ", T, " x ", N);
  check(gamma >= 0 && gamma <= 1, "compute_gae: gamma must lie in [0, 1], got ", gamma);
  check(lambda >= 0 && lambda <= 1, "compute_gae: lambda must lie in [0, 1], got ", lambda);
  advantage.resize(T, N);
  returns.resize(T, N);
  for (Index n = 0; n < N; ++n) {
    double next_adv = 0.0;
    for (Index t = T - 1; t >= 0; --t) {
      check(!terminated(t, n) || done(t, n), "compute_gae: step ", t, " of environment ", n,
            " is terminated but not done");
      const double bootstrap = terminated(t, n) ? 0.0 : gamma * next_value(t, n);
      const double delta = reward(t, n) + bootstrap - value(t, n);
      const double a = delta + (done(t, n) ? 0.0 : gamma * lambda * next_adv);
      advantage(t, n) = a;
      returns(t, n) = a + value(t, n);
      next_adv = a;
    }
  }
}

}  // namespace motiongen::rl
