// PPO (Schulman et al. 2017, "Proximal Policy Optimization Algorithms", arXiv 1707.06347) as
// thesis ch. 5.3 trains its pre-grasp policy, with the mechanics of rl_games (rl-notes.md
// sec. 3.2), on any rl::Environment stepped by a VectorEnv.
//
// One epoch: `horizon` steps of every environment with the current policy, then `mini_epochs`
// passes over the T·N samples in shuffled minibatches:
//   actor loss   mean −min(ρ A, clip(ρ, 1 ± ε) A),  ρ = exp(log π − log π_old)
//   critic loss  ½ c_v · mean max((v − R)², (v_old + clip(v − v_old, ±ε) − R)²)   (value clipping)
//   − c_H · entropy + c_b · Σ (max(μ − 1.1, 0)² + min(μ + 1.1, 0)²)   (rl_games' bounds loss)
// with GAE(λ) advantages (rl/gae.hpp; exact bootstrap of truncated episodes from their final
// observation), advantages normalized over the batch, observations normalized by running
// statistics (updated while collecting), value targets normalized by running statistics of the
// returns, the actor's and critic's gradients clipped together to one norm, Adam, and either a
// fixed learning rate or rl_games' adaptive one (÷1.5 when the epoch's mean KL exceeds twice the
// threshold, ×1.5 below half of it, within [1e-6, 1e-2]).
//
// Each minibatch's gradient is computed in `shards` fixed slices (2 by default), each with its own
// workspaces and gradient vectors, on up to `threads` threads, and summed in slice order: the
// result depends on the number of slices, never on the threads (tested).
//
// The networks are separate: the actor (policy.hpp: ELU MLP for μ beside a free log-std) and a
// critic of the same hidden sizes with one output. Networks run in S (float by default);
// environments, statistics and advantages are double. Deterministic for a seed: the reset
// streams are the VectorEnv's, action noise and minibatch order come from this object's Rng in a
// fixed order, so the thread count changes nothing (tested).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>
#include <vector>

#include "motiongen/nn/optimizer.hpp"
#include "motiongen/nn/training.hpp"
#include "motiongen/rl/gae.hpp"
#include "motiongen/rl/gaussian.hpp"
#include "motiongen/rl/policy.hpp"
#include "motiongen/rl/vector_env.hpp"

namespace motiongen::rl {

struct PpoOptions {
  Index horizon = 32;         // steps per environment per epoch (rl_games' horizon_length)
  Index minibatch = 1024;     // samples per gradient step; must divide horizon × environments
  Index mini_epochs = 5;
  double gamma = 0.95;        // thesis ch. 5.3
  double lambda = 0.95;       // GAE λ (rl_games' tau)
  double clip = 0.2;          // ε of the ratio and of the value clipping (rl_games' e_clip)
  double learning_rate = 5e-4;  // thesis ch. 5.3
  bool adaptive_lr = true;    // rl_games' AdaptiveScheduler, once per mini-epoch ("standard")
  double kl_threshold = 0.008;
  double entropy_coef = 0.0;
  double critic_coef = 4.0;   // the critic loss weighs ½ · critic_coef
  double bounds_loss_coef = 1e-4;
  double max_grad_norm = 1.0;
  double reward_scale = 1.0;  // rewards are multiplied by it before anything else
  bool normalize_observations = true;
  bool normalize_value = true;
  bool normalize_advantage = true;
  bool clip_value = true;
  Index shards = 2;           // each minibatch's gradient is computed in this many fixed slices,
  int threads = 1;            // on this many threads (the result depends on shards only)
  HiddenSizes hidden{};       // 512, 256, 128 (thesis)
  double init_log_std = 0.0;  // σ = 1, as rl_games' fixed_sigma
};

/// What one epoch did (returns are in the task's units, before reward_scale).
struct PpoEpochStats {
  long epoch = 0;
  long env_steps = 0;           // total so far
  Index episodes = 0;           // episodes that ended in this epoch
  double mean_return = std::nan("");  // their mean return (NaN when none ended)
  double mean_length = std::nan("");
  double actor_loss = 0, critic_loss = 0, entropy = 0, kl = 0, clip_fraction = 0, learning_rate = 0;
  double grad_norm = 0;         // mean pre-clip gradient norm
  double collect_seconds = 0, update_seconds = 0;
};

/// One sample's clipped surrogate −min(ρA, clip(ρ, 1 ± ε)A) and its derivative with respect to
/// log π (ρ = exp(log π − log π_old), so ∂ρ/∂log π = ρ). Where the clipped branch is the minimum
/// the loss does not depend on log π: the derivative is 0 and `clipped` is set.
struct SurrogateTerm {
  double loss = 0, dloss_dlogp = 0;
  bool clipped = false;
};
inline SurrogateTerm clipped_surrogate(double ratio, double advantage, double eps) {
  const double s1 = ratio * advantage, s2 = std::clamp(ratio, 1.0 - eps, 1.0 + eps) * advantage;
  if (s1 <= s2) return {-s1, -advantage * ratio, false};
  return {-s2, 0.0, true};
}

/// One sample's critic loss max((v − R)², (v_old + clip(v − v_old, ±ε) − R)²) (or (v − R)² without
/// clipping) and its derivative with respect to v.
struct ValueTerm {
  double loss = 0, dloss_dv = 0;
};
inline ValueTerm value_loss(double v, double v_old, double target, double eps, bool clip) {
  const double l1 = (v - target) * (v - target);
  if (!clip) return {l1, 2.0 * (v - target)};
  const double vc = v_old + std::clamp(v - v_old, -eps, eps);
  const double l2 = (vc - target) * (vc - target);
  if (l2 > l1) return {l2, std::abs(v - v_old) < eps ? 2.0 * (vc - target) : 0.0};
  return {l1, 2.0 * (v - target)};
}

/// One sample's whole PPO loss as a function of the networks' outputs for it: the mean μ and
/// log-std ℓ of the policy and the critic's value v (normalized units), weighted by `weight` (1/M
/// of a minibatch of M):
///   weight · (surrogate(log π(a | μ, ℓ) − log π_old, A) + c_b Σ (max(μ − 1.1, 0)² + min(μ + 1.1, 0)²)
///             − c_H H(ℓ) + ½ c_V value_loss(v, v_old, R))
/// (rl_games' a_loss, bounds loss, entropy and critic loss). Adds its gradient into d_mu, d_ls and
/// d_v; returns the weighted total and, unweighted, the surrogate and critic terms for the logs.
struct SampleLoss {
  double total = 0, surrogate = 0, critic = 0;
  bool clipped = false;
};
template <class Act, class Mu, class Ls, class DM, class DL>
SampleLoss ppo_sample_loss(const PpoOptions& opt, const Eigen::MatrixBase<Act>& action, const Eigen::MatrixBase<Mu>& mu,
                           const Eigen::MatrixBase<Ls>& log_std, double logp_old, double advantage, double v,
                           double v_old, double ret, double weight, Eigen::MatrixBase<DM> const& d_mu_const,
                           Eigen::MatrixBase<DL> const& d_ls_const, double& d_v) {
  auto& d_mu = const_cast<Eigen::MatrixBase<DM>&>(d_mu_const);
  auto& d_ls = const_cast<Eigen::MatrixBase<DL>&>(d_ls_const);
  using S = typename DM::Scalar;
  SampleLoss out;
  const double ratio = std::exp(gaussian::log_prob(action, mu, log_std) - logp_old);
  const SurrogateTerm sur = clipped_surrogate(ratio, advantage, opt.clip);
  out.surrogate = sur.loss;
  out.clipped = sur.clipped;
  if (!sur.clipped) gaussian::add_log_prob_grad(action, mu, log_std, sur.dloss_dlogp * weight, d_mu, d_ls);
  double bounds = 0.0;
  for (Index i = 0; i < mu.size(); ++i) {
    const double m = static_cast<double>(mu[i]);
    const double hi = std::max(m - 1.1, 0.0), lo = std::min(m + 1.1, 0.0);
    bounds += hi * hi + lo * lo;
    d_mu[i] += static_cast<S>(opt.bounds_loss_coef * 2.0 * (hi + lo) * weight);
    d_ls[i] -= static_cast<S>(opt.entropy_coef * weight);
  }
  const ValueTerm vt = value_loss(v, v_old, ret, opt.clip, opt.clip_value);
  out.critic = vt.loss;
  d_v += 0.5 * opt.critic_coef * vt.dloss_dv * weight;
  out.total = weight * (sur.loss + opt.bounds_loss_coef * bounds - opt.entropy_coef * gaussian::entropy(log_std) +
                        0.5 * opt.critic_coef * vt.loss);
  return out;
}

template <class S = float>
class Ppo {
 public:
  using Critic = EluMlp<S>;

  Ppo(Index obs_size, Index act_size, const Eigen::VectorXd& action_low, const Eigen::VectorXd& action_high,
      PpoOptions opt, std::uint64_t seed)
      : opt_(opt),
        policy_(obs_size, act_size, opt.hidden, opt.init_log_std, action_low, action_high),
        critic_(make_elu_mlp<S>(obs_size, opt.hidden, 1)),
        value_stats_(1),
        actor_adam_(policy_.actor().param_size()),
        critic_adam_(critic_.param_size()),
        rng_(seed),
        lr_(opt.learning_rate) {
    check(opt.shards >= 1 && opt.threads >= 1, "Ppo: shards and threads must be >= 1, got ", opt.shards, " and ",
          opt.threads);
    pool_ = std::make_unique<ThreadPool>(static_cast<int>(std::min<Index>(opt.threads, opt.shards)));
    check(opt.horizon >= 1 && opt.minibatch >= 1 && opt.mini_epochs >= 1, "Ppo: horizon, minibatch and mini_epochs must be >= 1");
    check(opt.gamma >= 0 && opt.gamma <= 1 && opt.lambda >= 0 && opt.lambda <= 1, "Ppo: gamma and lambda must lie in [0, 1]");
    check(opt.clip > 0 && opt.learning_rate > 0 && opt.kl_threshold > 0 && opt.max_grad_norm > 0 && opt.reward_scale > 0,
          "Ppo: clip, learning_rate, kl_threshold, max_grad_norm and reward_scale must be positive");
    check(opt.entropy_coef >= 0 && opt.critic_coef >= 0 && opt.bounds_loss_coef >= 0, "Ppo: loss coefficients must be >= 0");
    Rng init = rng_.split(0);
    policy_.actor().init(init);
    critic_.init(init);
    // The mean layer starts small (as PPO implementations scale the last policy layer by 0.01),
    // so the first actions are centred on the bounds' middle with σ = e^init_log_std.
    // The mean network's parameters come first in the actor's vector (Concat lays its children
    // back to back).
    const EluMlp<S> mlp = make_elu_mlp<S>(obs_size, opt.hidden, act_size);
    policy_.actor().params().segment(mlp.last_offset(), mlp.last().param_size()) *= S(0.01);
  }

  [[nodiscard]] GaussianPolicy<S>& policy() { return policy_; }
  [[nodiscard]] const GaussianPolicy<S>& policy() const { return policy_; }
  [[nodiscard]] nn::Network<Critic>& critic() { return critic_; }
  [[nodiscard]] const PpoOptions& options() const { return opt_; }
  [[nodiscard]] double learning_rate() const { return lr_; }
  /// Sets the learning rate of the next update: a caller's schedule (e.g. the linear decay to 0
  /// over the run that CleanRL uses; with adaptive_lr the adaptive rule continues from it).
  void set_learning_rate(double lr) {
    check(lr > 0 && std::isfinite(lr), "Ppo::set_learning_rate: need a positive finite rate, got ", lr);
    lr_ = lr;
  }
  [[nodiscard]] long env_steps() const { return env_steps_; }

  /// One collection of `horizon` steps on `envs` and the update on it. The first call resets
  /// `envs`; later calls continue its episodes.
  template <Environment E>
  PpoEpochStats train_epoch(VectorEnv<E>& envs) {
    check(envs.observation_size() == policy_.observation_size() && envs.action_size() == policy_.action_size(),
          "Ppo::train_epoch: the environments' sizes (", envs.observation_size(), ", ", envs.action_size(),
          ") differ from the policy's (", policy_.observation_size(), ", ", policy_.action_size(), ")");
    check(envs.action_low() == policy_.action_low() && envs.action_high() == policy_.action_high(),
          "Ppo::train_epoch: the environments' action bounds differ from the policy's");
    const Index N = envs.size(), T = opt_.horizon, batch = N * T;
    check(batch % opt_.minibatch == 0, "Ppo: the batch (horizon ", T, " x ", N, " environments = ", batch,
          ") is not a multiple of the minibatch size ", opt_.minibatch);
    allocate(N);
    PpoEpochStats st;
    st.epoch = ++epoch_;
    const auto t0 = std::chrono::steady_clock::now();
    collect(envs, st);
    const auto t1 = std::chrono::steady_clock::now();
    update(st);
    const auto t2 = std::chrono::steady_clock::now();
    st.collect_seconds = std::chrono::duration<double>(t1 - t0).count();
    st.update_seconds = std::chrono::duration<double>(t2 - t1).count();
    st.env_steps = env_steps_;
    st.learning_rate = lr_;
    return st;
  }

  /// Value estimates V(s) in task units (after reward_scale) for raw observations (tests, logs).
  Eigen::VectorXd values(const Eigen::Ref<const Eigen::MatrixXd>& obs) {
    MatrixX<S> x(obs.rows(), obs.cols()), v(1, obs.cols());
    policy_.observation_stats().normalize(obs, x);
    auto ws = critic_.make_workspace(nn::Shape{1, obs.cols()});
    critic_.forward(x, v, ws);
    Eigen::VectorXd out(obs.cols());
    for (Index j = 0; j < obs.cols(); ++j) out[j] = value_of(v(0, j));
    return out;
  }

 private:
  struct Shard {
    Index begin = 0, count = 0;  // columns [begin, begin + count) of each minibatch
    MatrixX<S> x, y, dy, v, dv;
    std::unique_ptr<typename GaussianActor<S>::Workspace> actor_ws;
    std::unique_ptr<typename Critic::Workspace> critic_ws;
    VectorX<S> actor_grad, critic_grad;
    Eigen::VectorXd mu, ls;
    double actor_loss = 0, critic_loss = 0, kl = 0, clipped = 0;
  };

  double value_of(S z) const {
    return opt_.normalize_value ? value_stats_.denormalize(static_cast<double>(z)) : static_cast<double>(z);
  }
  double value_to_net(double v) const { return opt_.normalize_value ? value_stats_.normalize_one(v) : v; }

  void allocate(Index N) {
    if (N == n_envs_) return;
    n_envs_ = N;
    const Index O = policy_.observation_size(), A = policy_.action_size(), T = opt_.horizon, B = N * T;
    const Index M = opt_.minibatch;
    obs_ = MatrixX<S>(O, B);
    act_ = Eigen::MatrixXd(A, B);
    mu_ = Eigen::MatrixXd(A, B);
    logp_ = Eigen::VectorXd(B);
    reward_ = Eigen::MatrixXd(T, N);
    value_ = Eigen::MatrixXd(T, N);
    next_value_ = Eigen::MatrixXd(T, N);
    terminated_ = BoolMatrix(T, N);
    done_ = BoolMatrix(T, N);
    x_step_ = MatrixX<S>(O, N);
    y_step_ = MatrixX<S>(2 * A, N);
    v_step_ = MatrixX<S>(1, N);
    env_actions_ = Eigen::MatrixXd(A, N);
    actor_ws_step_ = std::make_unique<typename GaussianActor<S>::Workspace>(policy_.actor().make_workspace(nn::Shape{1, N}));
    critic_ws_step_ = std::make_unique<typename Critic::Workspace>(critic_.make_workspace(nn::Shape{1, N}));
    // Minibatch shards: fixed contiguous slices of every minibatch (the result depends on their
    // number, never on the threads computing them).
    const Index K = std::min(opt_.shards, M);
    shards_.clear();
    shards_.resize(static_cast<std::size_t>(K));
    for (Index k = 0; k < K; ++k) {
      Shard& sh = shards_[static_cast<std::size_t>(k)];
      sh.begin = ThreadPool::block_begin(M, static_cast<int>(K), static_cast<int>(k));
      sh.count = ThreadPool::block_begin(M, static_cast<int>(K), static_cast<int>(k + 1)) - sh.begin;
      sh.x = MatrixX<S>(O, sh.count);
      sh.y = MatrixX<S>(2 * A, sh.count);
      sh.dy = MatrixX<S>(2 * A, sh.count);
      sh.v = MatrixX<S>(1, sh.count);
      sh.dv = MatrixX<S>(1, sh.count);
      sh.actor_ws = std::make_unique<typename GaussianActor<S>::Workspace>(policy_.actor().make_workspace(nn::Shape{1, sh.count}));
      sh.critic_ws = std::make_unique<typename Critic::Workspace>(critic_.make_workspace(nn::Shape{1, sh.count}));
      sh.actor_grad = VectorX<S>::Zero(policy_.actor().param_size());
      sh.critic_grad = VectorX<S>::Zero(critic_.param_size());
      sh.mu = Eigen::VectorXd(A);
      sh.ls = Eigen::VectorXd(A);
    }
    final_value_ = Eigen::VectorXd(N);
    order_.resize(static_cast<std::size_t>(B));
    std::iota(order_.begin(), order_.end(), Index{0});
    started_ = false;
  }

  // Critic values (task units after reward_scale) of raw observations into out (N entries).
  template <class Obs>
  void critic_values(const Obs& raw, Eigen::Ref<Eigen::VectorXd> out) {
    policy_.observation_stats().normalize(raw, x_step_);
    critic_.forward(x_step_, v_step_, *critic_ws_step_);
    for (Index j = 0; j < out.size(); ++j) out[j] = value_of(v_step_(0, j));
  }

  template <Environment E>
  void collect(VectorEnv<E>& envs, PpoEpochStats& st) {
    const Index N = envs.size(), T = opt_.horizon, A = policy_.action_size();
    if (!started_) {
      envs.reset();
      started_ = true;
    }
    log_std_old_ = policy_.log_std().template cast<double>();
    const Eigen::ArrayXd sigma = log_std_old_.array().exp();
    double return_sum = 0.0, length_sum = 0.0;
    for (Index t = 0; t < T; ++t) {
      const Eigen::MatrixXd& raw = envs.observations();
      if (opt_.normalize_observations) policy_.observation_stats().update(raw);
      policy_.observation_stats().normalize(raw, x_step_);
      obs_.middleCols(t * N, N) = x_step_;
      policy_.actor().forward(x_step_, y_step_, *actor_ws_step_);
      critic_.forward(x_step_, v_step_, *critic_ws_step_);
      for (Index n = 0; n < N; ++n) {
        const Index c = t * N + n;
        value_(t, n) = value_of(v_step_(0, n));
        for (Index i = 0; i < A; ++i) {
          const double mu = static_cast<double>(y_step_(i, n));
          const double a = mu + sigma[i] * rng_.normal();
          mu_(i, c) = mu;
          act_(i, c) = a;
          const double unit = std::clamp(a, -1.0, 1.0);  // rl_games' clip_actions
          env_actions_(i, n) = policy_.action_low()[i] + (unit + 1.0) * 0.5 * (policy_.action_high()[i] - policy_.action_low()[i]);
        }
        logp_[c] = gaussian::log_prob(act_.col(c), mu_.col(c), log_std_old_);
      }
      envs.step(env_actions_);
      bool any_truncated = false;
      for (Index n = 0; n < N; ++n) {
        reward_(t, n) = envs.rewards()[n] * opt_.reward_scale;
        terminated_(t, n) = envs.terminated()(0, n);
        done_(t, n) = envs.done(n);
        any_truncated = any_truncated || envs.truncated()(0, n);
        if (envs.done(n)) {
          ++st.episodes;
          return_sum += envs.finished_return(n);
          length_sum += envs.finished_length(n);
        }
      }
      if (any_truncated) {
        // V of the final observations bootstraps the truncated episodes.
        critic_values(envs.final_observations(), final_value_);
        for (Index n = 0; n < N; ++n)
          if (envs.truncated()(0, n)) next_value_(t, n) = final_value_[n];
      }
    }
    // V(s_{t+1}) for the steps that did not end an episode: the next row's values, and for the
    // last row the values of the observations the next epoch starts from.
    critic_values(envs.observations(), final_value_);
    for (Index t = 0; t < T; ++t)
      for (Index n = 0; n < N; ++n)
        if (!done_(t, n)) next_value_(t, n) = t + 1 < T ? value_(t + 1, n) : final_value_[n];
        else if (terminated_(t, n)) next_value_(t, n) = 0.0;
    env_steps_ += N * T;
    if (st.episodes > 0) {
      st.mean_return = return_sum / static_cast<double>(st.episodes);
      st.mean_length = length_sum / static_cast<double>(st.episodes);
    }
  }

  void update(PpoEpochStats& st) {
    const Index T = opt_.horizon, N = n_envs_, B = T * N, M = opt_.minibatch;
    compute_gae(reward_, value_, next_value_, terminated_, done_, opt_.gamma, opt_.lambda, adv_, ret_);
    // Flatten to the sample order c = t·N + n (row-major over T × N).
    adv_flat_.resize(B);
    ret_flat_.resize(B);
    vold_flat_.resize(B);
    for (Index t = 0; t < T; ++t)
      for (Index n = 0; n < N; ++n) {
        adv_flat_[t * N + n] = adv_(t, n);
        ret_flat_[t * N + n] = ret_(t, n);
        vold_flat_[t * N + n] = value_(t, n);
      }
    if (opt_.normalize_advantage) {
      const double mean = adv_flat_.mean();
      const double sd = std::sqrt((adv_flat_.array() - mean).square().sum() / static_cast<double>(B));
      adv_flat_ = (adv_flat_.array() - mean) / (sd + 1e-8);
    }
    if (opt_.normalize_value) value_stats_.update(ret_flat_.transpose());
    for (Index c = 0; c < B; ++c) {
      ret_flat_[c] = value_to_net(ret_flat_[c]);
      vold_flat_[c] = value_to_net(vold_flat_[c]);
    }
    auto& actor = policy_.actor();
    double a_loss = 0, c_loss = 0, ent = 0, kl_sum = 0, clipped = 0, gnorm = 0;
    long steps = 0, samples = 0;
    const Index K = static_cast<Index>(shards_.size());
    for (Index e = 0; e < opt_.mini_epochs; ++e) {
      rng_.shuffle(order_.begin(), order_.end());
      double epoch_kl = 0;
      long epoch_samples = 0;
      for (Index b0 = 0; b0 < B; b0 += M) {
        pool_->run(K, [&](Index k, int) { shard_gradient(shards_[static_cast<std::size_t>(k)], b0); });
        // Reduced in shard order, whichever thread computed which shard.
        actor.grads() = shards_[0].actor_grad;
        critic_.grads() = shards_[0].critic_grad;
        for (Index k = 0; k < K; ++k) {
          const Shard& sh = shards_[static_cast<std::size_t>(k)];
          if (k > 0) {
            actor.grads() += sh.actor_grad;
            critic_.grads() += sh.critic_grad;
          }
          a_loss += sh.actor_loss;
          c_loss += sh.critic_loss;
          kl_sum += sh.kl;
          epoch_kl += sh.kl;
          clipped += sh.clipped;
        }
        ent += gaussian::entropy(shards_[0].ls) * static_cast<double>(M);
        samples += M;
        epoch_samples += M;
        const double norm = std::sqrt(static_cast<double>(actor.grads().squaredNorm()) +
                                      static_cast<double>(critic_.grads().squaredNorm()));
        check(std::isfinite(norm), "Ppo: the gradient is not finite (epoch ", epoch_, ")");
        gnorm += norm;
        if (norm > opt_.max_grad_norm) {
          const S scale = static_cast<S>(opt_.max_grad_norm / norm);
          actor.grads() *= scale;
          critic_.grads() *= scale;
        }
        actor_adam_.step(actor.params(), actor.grads(), lr_);
        critic_adam_.step(critic_.params(), critic_.grads(), lr_);
        ++steps;
      }
      if (opt_.adaptive_lr) {
        const double kl = epoch_kl / static_cast<double>(epoch_samples);
        if (kl > 2.0 * opt_.kl_threshold) lr_ = std::max(lr_ / 1.5, 1e-6);
        else if (kl < 0.5 * opt_.kl_threshold) lr_ = std::min(lr_ * 1.5, 1e-2);
      }
    }
    const double ns = static_cast<double>(samples);
    st.actor_loss = a_loss / ns;
    st.critic_loss = c_loss / ns;
    st.entropy = ent / ns;
    st.kl = kl_sum / ns;
    st.clip_fraction = clipped / ns;
    st.grad_norm = gnorm / static_cast<double>(steps);
  }

  // One shard of the minibatch starting at b0: its samples' losses and their gradients with respect
  // to both networks' parameters (into the shard's own vectors), each scaled by 1/M of the whole
  // minibatch, so that the shards' sum is the minibatch's gradient.
  void shard_gradient(Shard& sh, Index b0) {
    const Index A = policy_.action_size(), n = sh.count;
    const double inv_m = 1.0 / static_cast<double>(opt_.minibatch);
    const auto& actor = policy_.actor();
    sh.actor_grad.setZero();
    sh.critic_grad.setZero();
    sh.actor_loss = sh.critic_loss = sh.kl = sh.clipped = 0;
    for (Index j = 0; j < n; ++j) sh.x.col(j) = obs_.col(order_[static_cast<std::size_t>(b0 + sh.begin + j)]);
    actor.layer().forward(actor.params(), sh.x, sh.y, *sh.actor_ws);
    critic_.layer().forward(critic_.params(), sh.x, sh.v, *sh.critic_ws);
    sh.ls = sh.y.col(0).tail(A).template cast<double>();
    sh.dy.setZero();
    for (Index j = 0; j < n; ++j) {
      const Index c = order_[static_cast<std::size_t>(b0 + sh.begin + j)];
      sh.mu = sh.y.col(j).head(A).template cast<double>();
      double dv = 0.0;
      const SampleLoss l = ppo_sample_loss(opt_, act_.col(c), sh.mu, sh.ls, logp_[c], adv_flat_[c],
                                           static_cast<double>(sh.v(0, j)), vold_flat_[c], ret_flat_[c], inv_m,
                                           sh.dy.col(j).head(A), sh.dy.col(j).tail(A), dv);
      sh.dv(0, j) = static_cast<S>(dv);
      sh.actor_loss += l.surrogate;
      sh.critic_loss += l.critic;
      if (l.clipped) sh.clipped += 1;
      sh.kl += gaussian::kl(mu_.col(c), log_std_old_, sh.mu, sh.ls);
    }
    actor.layer().backward(actor.params(), *sh.actor_ws, sh.dy, nn::no_input_grad<S>(), 0, sh.actor_grad);
    critic_.layer().backward(critic_.params(), *sh.critic_ws, sh.dv, nn::no_input_grad<S>(), 0, sh.critic_grad);
  }

  PpoOptions opt_;
  GaussianPolicy<S> policy_;
  nn::Network<Critic> critic_;
  RunningMeanStd value_stats_;
  nn::Adam<S> actor_adam_, critic_adam_;
  Rng rng_;
  double lr_;
  long epoch_ = 0, env_steps_ = 0;
  Index n_envs_ = 0;
  bool started_ = false;
  // Rollout (sample c = t·N + n).
  MatrixX<S> obs_;
  Eigen::MatrixXd act_, mu_;
  Eigen::VectorXd logp_, log_std_old_;
  Eigen::MatrixXd reward_, value_, next_value_, adv_, ret_;
  BoolMatrix terminated_, done_;
  Eigen::VectorXd adv_flat_, ret_flat_, vold_flat_, final_value_;
  // Step buffers.
  MatrixX<S> x_step_, y_step_, v_step_;
  Eigen::MatrixXd env_actions_;
  std::unique_ptr<typename GaussianActor<S>::Workspace> actor_ws_step_;
  std::unique_ptr<typename Critic::Workspace> critic_ws_step_;
  std::vector<Shard> shards_;
  std::unique_ptr<ThreadPool> pool_;
  std::vector<Index> order_;
};

}  // namespace motiongen::rl
