// VectorEnv: N copies of an environment stepped together, in parallel threads when asked.
//
// Environment i draws every reset from its own stream Rng(seed).split(i), and thread t always
// steps the same block of environments (core/parallel.hpp), so a fixed seed gives the same
// observations, rewards and episode ends whatever the thread count (tested). An environment
// whose episode ends is reset at once (automatic reset): its column of observations() is then
// the new episode's first observation, and final_observations() keeps the state the episode
// ended in, which a learner needs to bootstrap a truncated episode.
//
// Buffers are owned here and sized once; a step allocates nothing beyond what the environments
// themselves do.
#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "motiongen/core/parallel.hpp"
#include "motiongen/rl/environment.hpp"
#include "motiongen/rl/gae.hpp"

namespace motiongen::rl {

template <Environment E>
class VectorEnv {
 public:
  /// `envs` (at least one, all of the same sizes and bounds), the seed of the reset streams, and
  /// the number of threads (1 = the calling thread only).
  VectorEnv(std::vector<E> envs, std::uint64_t seed, int threads = 1)
      : envs_(std::move(envs)), pool_(std::make_unique<ThreadPool>(threads)) {
    check(!envs_.empty(), "VectorEnv: needs at least one environment");
    const Index n = size();
    obs_size_ = envs_[0].observation_size();
    act_size_ = envs_[0].action_size();
    check(obs_size_ >= 1 && act_size_ >= 1, "VectorEnv: observation and action sizes must be positive, got ",
          obs_size_, " and ", act_size_);
    low_ = envs_[0].action_low();
    high_ = envs_[0].action_high();
    check(low_.size() == act_size_ && high_.size() == act_size_, "VectorEnv: action bounds have sizes ", low_.size(),
          " and ", high_.size(), ", expected ", act_size_);
    for (Index i = 0; i < act_size_; ++i)
      check(std::isfinite(low_[i]) && std::isfinite(high_[i]) && low_[i] < high_[i], "VectorEnv: action bound ", i,
            " is [", low_[i], ", ", high_[i], "], need finite low < high");
    for (Index k = 1; k < n; ++k) {
      const E& e = envs_[static_cast<std::size_t>(k)];
      check(e.observation_size() == obs_size_ && e.action_size() == act_size_ && e.action_low() == low_ &&
                e.action_high() == high_,
            "VectorEnv: environment ", k, " differs from environment 0 in its sizes or action bounds");
    }
    const Rng root(seed);
    rngs_.reserve(static_cast<std::size_t>(n));
    results_.reserve(static_cast<std::size_t>(n));
    for (Index k = 0; k < n; ++k) {
      rngs_.push_back(root.split(static_cast<std::uint64_t>(k)));
      results_.emplace_back(obs_size_);
    }
    obs_ = Eigen::MatrixXd::Zero(obs_size_, n);
    final_obs_ = Eigen::MatrixXd::Zero(obs_size_, n);
    reward_ = Eigen::VectorXd::Zero(n);
    terminated_ = BoolMatrix::Constant(1, n, false);
    truncated_ = BoolMatrix::Constant(1, n, false);
    episode_return_ = Eigen::VectorXd::Zero(n);
    episode_length_ = Eigen::VectorXi::Zero(n);
    finished_return_ = Eigen::VectorXd::Zero(n);
    finished_length_ = Eigen::VectorXi::Zero(n);
  }

  [[nodiscard]] Index size() const { return static_cast<Index>(envs_.size()); }
  [[nodiscard]] Index observation_size() const { return obs_size_; }
  [[nodiscard]] Index action_size() const { return act_size_; }
  [[nodiscard]] const Eigen::VectorXd& action_low() const { return low_; }
  [[nodiscard]] const Eigen::VectorXd& action_high() const { return high_; }
  [[nodiscard]] int threads() const { return pool_->size(); }
  [[nodiscard]] E& env(Index i) { return envs_[static_cast<std::size_t>(i)]; }

  /// Resets every environment (each from its own stream, which continues across episodes).
  void reset() {
    pool_->run(size(), [this](Index k, int) {
      envs_[static_cast<std::size_t>(k)].reset(rngs_[static_cast<std::size_t>(k)], obs_.col(k));
    });
    episode_return_.setZero();
    episode_length_.setZero();
    terminated_.setConstant(false);
    truncated_.setConstant(false);
    started_ = true;
  }

  /// Steps every environment with its column of `actions` (action_size() × size(), task units).
  void step(const Eigen::Ref<const Eigen::MatrixXd>& actions) {
    check(started_, "VectorEnv::step: call reset() first");
    check(actions.rows() == act_size_ && actions.cols() == size(), "VectorEnv::step: actions are ", actions.rows(), "x",
          actions.cols(), ", expected ", act_size_, "x", size());
    pool_->run(size(), [this, &actions](Index k, int) {
      const auto ks = static_cast<std::size_t>(k);
      StepResult& r = results_[ks];
      envs_[ks].step(actions.col(k), r);
      reward_[k] = r.reward;
      terminated_(0, k) = r.terminated;
      truncated_(0, k) = r.truncated;
      episode_return_[k] += r.reward;
      episode_length_[k] += 1;
      if (r.done()) {
        final_obs_.col(k) = r.observation;
        finished_return_[k] = episode_return_[k];
        finished_length_[k] = episode_length_[k];
        episode_return_[k] = 0.0;
        episode_length_[k] = 0;
        envs_[ks].reset(rngs_[ks], obs_.col(k));
      } else {
        obs_.col(k) = r.observation;
      }
    });
  }

  /// Current observations (after an episode end: the next episode's first one).
  [[nodiscard]] const Eigen::MatrixXd& observations() const { return obs_; }
  /// The last step's rewards, and which environments ended an episode in it.
  [[nodiscard]] const Eigen::VectorXd& rewards() const { return reward_; }
  [[nodiscard]] const BoolMatrix& terminated() const { return terminated_; }
  [[nodiscard]] const BoolMatrix& truncated() const { return truncated_; }
  [[nodiscard]] bool done(Index k) const { return terminated_(0, k) || truncated_(0, k); }
  /// Column k is the final state of the episode environment k ended in the last step (valid
  /// where done(k)).
  [[nodiscard]] const Eigen::MatrixXd& final_observations() const { return final_obs_; }
  /// Return and length of the episode environment k ended in the last step (valid where done(k)).
  [[nodiscard]] double finished_return(Index k) const { return finished_return_[k]; }
  [[nodiscard]] int finished_length(Index k) const { return finished_length_[k]; }

 private:
  std::vector<E> envs_;
  std::unique_ptr<ThreadPool> pool_;
  std::vector<Rng> rngs_;
  std::vector<StepResult> results_;
  Index obs_size_ = 0, act_size_ = 0;
  Eigen::VectorXd low_, high_;
  Eigen::MatrixXd obs_, final_obs_;
  Eigen::VectorXd reward_, episode_return_, finished_return_;
  Eigen::VectorXi episode_length_, finished_length_;
  BoolMatrix terminated_, truncated_;
  bool started_ = false;
};

}  // namespace motiongen::rl
