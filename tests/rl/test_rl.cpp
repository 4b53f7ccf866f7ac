// rl/: every piece against hand-computed values or finite differences, determinism across thread
// counts, save/load, and errors. The learning runs themselves are examples/rl (timed, not tests).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#include "alloc_counter.hpp"
#include "error_message.hpp"
#include "motiongen/rl/environment.hpp"
#include "motiongen/rl/gae.hpp"
#include "motiongen/rl/gaussian.hpp"
#include "motiongen/rl/policy.hpp"
#include "motiongen/rl/ppo.hpp"
#include "motiongen/rl/running_stats.hpp"
#include "motiongen/rl/tasks/pendulum.hpp"
#include "motiongen/rl/vector_env.hpp"

namespace motiongen::rl {
namespace {

using ::testing::HasSubstr;

TEST(RunningMeanStd, BatchMergesEqualTheWholeStream) {
  Rng rng(3);
  Eigen::MatrixXd all(2, 10);
  for (Index j = 0; j < 10; ++j) all.col(j) << rng.normal() * 3 + 1, rng.uniform(-5, 2);
  RunningMeanStd st(2);
  st.update(all.leftCols(3));
  st.update(all.middleCols(3, 1));
  st.update(all.rightCols(6));
  const Eigen::VectorXd mean = all.rowwise().mean();
  const Eigen::VectorXd var = (all.colwise() - mean).array().square().rowwise().sum() / 10.0;
  EXPECT_NEAR((st.mean() - mean).cwiseAbs().maxCoeff(), 0.0, 1e-14);
  EXPECT_NEAR((st.var() - var).cwiseAbs().maxCoeff(), 0.0, 1e-13);
  EXPECT_EQ(st.count(), 10.0);
  // Hand-computed: mean 2, var 2/3 for {1, 2, 3}; normalized 3 -> 1/sqrt(2/3 + 1e-5).
  RunningMeanStd h(1);
  h.update(Eigen::RowVector3d(1, 2, 3));
  Eigen::MatrixXd z(1, 2);
  h.normalize(Eigen::RowVector2d(3, 100), z);
  EXPECT_NEAR(z(0, 0), 1.0 / std::sqrt(2.0 / 3.0 + 1e-5), 1e-12);
  EXPECT_EQ(z(0, 1), 5.0);  // clamped to the clip
  EXPECT_NEAR(h.denormalize(h.normalize_one(7.5)), 7.5, 1e-12);
  EXPECT_THAT(test::error_message([&] { h.update(Eigen::RowVector2d(1, std::nan(""))); }), HasSubstr("non-finite"));
  EXPECT_THAT(test::error_message([&] { h.update(Eigen::MatrixXd(2, 3)); }), HasSubstr("rows"));
}

TEST(Gaussian, LogProbEntropyKlAgainstHandValuesAndGradientsAgainstFiniteDifferences) {
  const Eigen::Vector2d a(0.3, -1.0), mu(0.1, -0.5), ls(std::log(0.5), 0.2);
  // Hand: z = (0.4, -0.5/e^0.2); log p = -0.5 Σz² - Σℓ - log 2π.
  const double z2 = 0.4 * 0.4 + std::pow(0.5 / std::exp(0.2), 2);
  EXPECT_NEAR(gaussian::log_prob(a, mu, ls), -0.5 * z2 - (std::log(0.5) + 0.2) - std::log(2 * std::numbers::pi), 1e-14);
  EXPECT_NEAR(gaussian::entropy(ls), std::log(0.5) + 0.2 + (1 + std::log(2 * std::numbers::pi)), 1e-14);
  EXPECT_NEAR(gaussian::kl(mu, ls, mu, ls), 0.0, 1e-15);
  // One dimension: KL(N(0,1) || N(1, 2²)) = log 2 + (1 + 1)/8 - 1/2.
  EXPECT_NEAR(gaussian::kl(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1),
                           Eigen::VectorXd::Constant(1, std::log(2.0))),
              std::log(2.0) + 0.25 - 0.5, 1e-14);
  Eigen::Vector2d dmu = Eigen::Vector2d::Zero(), dls = Eigen::Vector2d::Zero();
  gaussian::add_log_prob_grad(a, mu, ls, 1.0, dmu, dls);
  const double h = 1e-6;
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector2d mp = mu, mm = mu, lp = ls, lm = ls;
    mp[i] += h;
    mm[i] -= h;
    lp[i] += h;
    lm[i] -= h;
    EXPECT_NEAR(dmu[i], (gaussian::log_prob(a, mp, ls) - gaussian::log_prob(a, mm, ls)) / (2 * h), 1e-8);
    EXPECT_NEAR(dls[i], (gaussian::log_prob(a, mu, lp) - gaussian::log_prob(a, mu, lm)) / (2 * h), 1e-8);
  }
}

TEST(Gae, MatchesHandComputedAdvantagesWithTerminationAndTruncation) {
  // Two environments, three steps, γ = 0.9, λ = 0.5. Env 0 terminates at t = 1; env 1 is
  // truncated at t = 0 (bootstrapped from its final observation's value 10).
  const double g = 0.9, l = 0.5;
  Eigen::MatrixXd r(3, 2), v(3, 2), nv(3, 2);
  r << 1, 2, 0, 1, 3, -1;
  v << 0.5, 1.0, 0.2, 0.4, 1.5, 0.3;
  nv << 0.2, 10.0, 99.0, 0.3, 2.0, 0.7;  // row t: V(s_{t+1}); 99 is unused (terminal)
  BoolMatrix term = BoolMatrix::Constant(3, 2, false), done = BoolMatrix::Constant(3, 2, false);
  term(1, 0) = done(1, 0) = true;
  done(0, 1) = true;
  Eigen::MatrixXd adv, ret;
  compute_gae(r, v, nv, term, done, g, l, adv, ret);
  // Env 0: t2 δ = 3 + 0.9·2 − 1.5 = 3.3; t1 δ = 0 − 0.2 = −0.2 (terminal, episode ends);
  // t0 δ = 1 + 0.9·0.2 − 0.5 = 0.68, A0 = 0.68 + 0.45·(−0.2) = 0.59.
  EXPECT_NEAR(adv(2, 0), 3.3, 1e-12);
  EXPECT_NEAR(adv(1, 0), -0.2, 1e-12);
  EXPECT_NEAR(adv(0, 0), 0.59, 1e-12);
  // Env 1: t2 δ = −1 + 0.9·0.7 − 0.3 = −0.67; t1 δ = 1 + 0.27 − 0.4 = 0.87, A1 = 0.87 + 0.45·(−0.67);
  // t0 (truncated) δ = 2 + 9 − 1 = 10, no recursion past the end.
  EXPECT_NEAR(adv(2, 1), -0.67, 1e-12);
  EXPECT_NEAR(adv(1, 1), 0.87 - 0.45 * 0.67, 1e-12);
  EXPECT_NEAR(adv(0, 1), 10.0, 1e-12);
  EXPECT_NEAR((ret - adv - v).cwiseAbs().maxCoeff(), 0.0, 1e-14);
  BoolMatrix bad = term;
  bad(2, 1) = true;  // terminated but not done
  EXPECT_THAT(test::error_message([&] { compute_gae(r, v, nv, bad, done, g, l, adv, ret); }), HasSubstr("terminated but not done"));
  EXPECT_THAT(test::error_message([&] { compute_gae(r, v, nv, term, done, 1.5, l, adv, ret); }), HasSubstr("gamma"));
}

TEST(PpoLosses, ClippedSurrogateAndValueLossAgainstHandValuesAndFiniteDifferences) {
  // ρ = 1.1 inside [0.8, 1.2]: unclipped, loss −ρA, d/dlogπ = −ρA.
  auto s = clipped_surrogate(1.1, 2.0, 0.2);
  EXPECT_NEAR(s.loss, -2.2, 1e-15);
  EXPECT_NEAR(s.dloss_dlogp, -2.2, 1e-15);
  EXPECT_FALSE(s.clipped);
  // ρ = 1.5 with A > 0: the clipped 1.2·A is the minimum; no gradient.
  s = clipped_surrogate(1.5, 2.0, 0.2);
  EXPECT_NEAR(s.loss, -2.4, 1e-15);
  EXPECT_EQ(s.dloss_dlogp, 0.0);
  EXPECT_TRUE(s.clipped);
  // ρ = 1.5 with A < 0: the unclipped ρA is the minimum (pessimistic bound keeps the gradient).
  s = clipped_surrogate(1.5, -1.0, 0.2);
  EXPECT_NEAR(s.loss, 1.5, 1e-15);
  EXPECT_NEAR(s.dloss_dlogp, 1.5, 1e-15);
  // ρ = 0.5 with A < 0: clipped at 0.8.
  s = clipped_surrogate(0.5, -1.0, 0.2);
  EXPECT_NEAR(s.loss, 0.8, 1e-15);
  EXPECT_TRUE(s.clipped);
  // Finite differences in log π where the loss is smooth.
  for (double logr : {-0.1, 0.05, 0.3, -0.4})
    for (double adv : {1.3, -0.7}) {
      const double h = 1e-7;
      const auto c = clipped_surrogate(std::exp(logr), adv, 0.2);
      const double fd = (clipped_surrogate(std::exp(logr + h), adv, 0.2).loss - clipped_surrogate(std::exp(logr - h), adv, 0.2).loss) / (2 * h);
      EXPECT_NEAR(c.dloss_dlogp, fd, 1e-6) << logr << " " << adv;
    }
  // Value loss: v = 1.0, v_old = 0.5, R = 2: unclipped (1-2)² = 1; clipped v_c = 0.7, (0.7-2)² = 1.69
  // is larger, and |v − v_old| = 0.5 > ε: no gradient.
  auto vt = value_loss(1.0, 0.5, 2.0, 0.2, true);
  EXPECT_NEAR(vt.loss, 1.69, 1e-12);
  EXPECT_EQ(vt.dloss_dv, 0.0);
  vt = value_loss(1.0, 0.5, 2.0, 0.2, false);
  EXPECT_NEAR(vt.loss, 1.0, 1e-15);
  EXPECT_NEAR(vt.dloss_dv, -2.0, 1e-15);
  // Inside the clip range both branches agree.
  vt = value_loss(0.6, 0.5, 2.0, 0.2, true);
  EXPECT_NEAR(vt.loss, 1.96, 1e-12);
  EXPECT_NEAR(vt.dloss_dv, -2.8, 1e-12);
  for (double v : {0.1, 0.45, 0.62, 1.3}) {
    const double h = 1e-7;
    const double fd = (value_loss(v + h, 0.5, 0.9, 0.2, true).loss - value_loss(v - h, 0.5, 0.9, 0.2, true).loss) / (2 * h);
    EXPECT_NEAR(value_loss(v, 0.5, 0.9, 0.2, true).dloss_dv, fd, 1e-6) << v;
  }
}

// The assembly of one sample's terms (surrogate through log π, bounds loss, entropy, clipped
// critic) into the gradient with respect to the network outputs μ, ℓ and v, which the networks'
// own (finite-difference-tested) backward passes then carry to the parameters.
TEST(PpoLosses, SampleLossGradientWithRespectToTheNetworkOutputsAgainstFiniteDifferences) {
  PpoOptions opt;
  opt.entropy_coef = 0.01;
  opt.bounds_loss_coef = 0.3;  // large enough to matter against the FD tolerance
  opt.critic_coef = 4.0;
  const Eigen::Vector3d a(0.3, -1.4, 0.9);
  const Eigen::Vector3d ls(-0.2, 0.1, -0.5);
  const double v_old = 0.4, ret = 1.1, w = 1.0 / 64;
  int clipped = 0, unclipped = 0;
  // μ inside and outside the ±1.1 bounds; advantages of both signs; v inside and beyond the clip.
  for (const Eigen::Vector3d& mu : {Eigen::Vector3d(0.2, -1.3, 0.8), Eigen::Vector3d(1.4, -0.9, 0.7)})
    for (double adv : {0.8, -1.2})
      for (double logp_shift : {0.05, -0.6, 0.7})
        for (double v : {0.45, 0.9}) {
          const double logp_old = gaussian::log_prob(a, mu, ls) - logp_shift;
          Eigen::Vector3d dmu = Eigen::Vector3d::Zero(), dls = Eigen::Vector3d::Zero();
          double dv = 0.0;
          const auto l = ppo_sample_loss(opt, a, mu, ls, logp_old, adv, v, v_old, ret, w, dmu, dls, dv);
          (l.clipped ? clipped : unclipped) += 1;
          auto total = [&](const Eigen::Vector3d& m, const Eigen::Vector3d& s, double vv) {
            Eigen::Vector3d g1 = Eigen::Vector3d::Zero(), g2 = Eigen::Vector3d::Zero();
            double g3 = 0.0;
            return ppo_sample_loss(opt, a, m, s, logp_old, adv, vv, v_old, ret, w, g1, g2, g3).total;
          };
          const double h = 1e-6;
          for (int i = 0; i < 3; ++i) {
            Eigen::Vector3d e = Eigen::Vector3d::Zero();
            e[i] = h;
            EXPECT_NEAR(dmu[i], (total(mu + e, ls, v) - total(mu - e, ls, v)) / (2 * h), 1e-8) << "mu " << i;
            EXPECT_NEAR(dls[i], (total(mu, ls + e, v) - total(mu, ls - e, v)) / (2 * h), 1e-8) << "ls " << i;
          }
          EXPECT_NEAR(dv, (total(mu, ls, v + h) - total(mu, ls, v - h)) / (2 * h), 1e-8);
          // The unweighted parts for the logs.
          EXPECT_NEAR(l.critic, value_loss(v, v_old, ret, opt.clip, true).loss, 1e-15);
        }
  EXPECT_GT(clipped, 0);  // both branches of the surrogate were exercised
  EXPECT_GT(unclipped, 0);
}

TEST(Pendulum, OneStepMatchesGymnasiumsEquationsAndTruncatesAt200) {
  Pendulum env;
  Eigen::Vector3d obs;
  env.set_state(0.5, -1.0, obs);
  EXPECT_NEAR(obs[0], std::cos(0.5), 1e-15);
  StepResult r(3);
  env.step(Eigen::VectorXd::Constant(1, 1.5), r);
  // Reward on the state before the step; θ̇' = θ̇ + (15 sin θ + 3u)·0.05; θ' = θ + θ̇'·0.05.
  EXPECT_NEAR(r.reward, -(0.25 + 0.1 * 1.0 + 0.001 * 2.25), 1e-15);
  const double thd = -1.0 + (15.0 * std::sin(0.5) + 4.5) * 0.05;
  EXPECT_NEAR(r.observation[2], thd, 1e-15);
  EXPECT_NEAR(r.observation[1], std::sin(0.5 + thd * 0.05), 1e-15);
  EXPECT_NEAR(Pendulum::angle_normalize(3 * std::numbers::pi), -std::numbers::pi, 1e-12);
  EXPECT_NEAR(Pendulum::angle_normalize(-0.25), -0.25, 1e-15);
  int steps = 1;
  while (!r.done()) {
    env.step(Eigen::VectorXd::Zero(1), r);
    ++steps;
  }
  EXPECT_EQ(steps, 200);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Zero(1), r); }), HasSubstr("call reset"));
  Rng rng(1);
  env.reset(rng, obs);
  EXPECT_LE(std::abs(obs[2]), 1.0);
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Constant(1, 2.5), r); }), HasSubstr("outside its bounds"));
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Constant(1, std::nan("")), r); }), HasSubstr("not finite"));
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Zero(2), r); }), HasSubstr("2 entries"));
  StepResult wrong(2);
  EXPECT_THAT(test::error_message([&] { env.step(Eigen::VectorXd::Zero(1), wrong); }), HasSubstr("StepResult::observation"));
}

// Runs `steps` vectorized steps with actions from a fixed stream and records everything.
Eigen::MatrixXd vector_env_trace(int threads, Index n_env, int steps) {
  VectorEnv<Pendulum> venv(std::vector<Pendulum>(static_cast<std::size_t>(n_env)), 42, threads);
  venv.reset();
  Rng act_rng(7);
  Eigen::MatrixXd trace(4 * n_env, steps);
  Eigen::MatrixXd a(1, n_env);
  for (int s = 0; s < steps; ++s) {
    for (Index k = 0; k < n_env; ++k) a(0, k) = act_rng.uniform(-2.0, 2.0);
    venv.step(a);
    for (Index k = 0; k < n_env; ++k) {
      trace.block(4 * k, s, 3, 1) = venv.observations().col(k);
      trace(4 * k + 3, s) = venv.rewards()[k] + (venv.done(k) ? 1000.0 * venv.final_observations()(2, k) : 0.0);
    }
  }
  return trace;
}

TEST(VectorEnv, SameSeedGivesTheSameEpisodesWhateverTheThreadCountAndResetsAutomatically) {
  const Eigen::MatrixXd t1 = vector_env_trace(1, 5, 450), t2 = vector_env_trace(2, 5, 450), t3 = vector_env_trace(3, 5, 450);
  EXPECT_TRUE(t1 == t2);
  EXPECT_TRUE(t1 == t3);
  // Automatic reset: 450 steps hold two 200-step episodes per environment; after the reset the
  // observation is a new episode's start (|θ̇| ≤ 1), and the final observation is kept.
  VectorEnv<Pendulum> venv(std::vector<Pendulum>(3), 5, 2);
  venv.reset();
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(1, 3);
  for (int s = 0; s < 199; ++s) venv.step(zero);
  EXPECT_FALSE(venv.done(0));
  const Eigen::MatrixXd before = venv.observations();
  venv.step(zero);
  for (Index k = 0; k < 3; ++k) {
    EXPECT_TRUE(venv.truncated()(0, k));
    EXPECT_EQ(venv.finished_length(k), 200);
    EXPECT_LE(std::abs(venv.observations()(2, k)), 1.0);
    EXPECT_NE(venv.final_observations().col(k), before.col(k));  // one more step was taken
  }
  // Environments draw their resets from their own streams: environment 1 differs from 0.
  EXPECT_NE(venv.observations().col(0), venv.observations().col(1));
  EXPECT_THAT(test::error_message([&] { venv.step(Eigen::MatrixXd::Zero(1, 2)); }), HasSubstr("expected 1x3"));
  VectorEnv<Pendulum> fresh(std::vector<Pendulum>(2), 5, 1);
  EXPECT_THAT(test::error_message([&] { fresh.step(Eigen::MatrixXd::Zero(1, 2)); }), HasSubstr("reset() first"));
  EXPECT_THAT(test::error_message([] { VectorEnv<Pendulum>(std::vector<Pendulum>{}, 1, 1); }), HasSubstr("at least one"));
}

TEST(VectorEnv, StepAllocatesNothing) {
  VectorEnv<Pendulum> venv(std::vector<Pendulum>(4), 5, 1);
  venv.reset();
  const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(1, 4, 0.5);
  venv.step(a);
  test::AllocationCounter guard;
  for (int s = 0; s < 300; ++s) venv.step(a);  // crosses an automatic reset
  EXPECT_EQ(guard.count(), 0u);
}

PpoOptions small_ppo() {
  PpoOptions o;
  o.horizon = 16;
  o.minibatch = 32;
  o.mini_epochs = 2;
  o.hidden = {16, 16, 8};
  o.reward_scale = 0.1;
  return o;
}

Eigen::VectorXd ppo_params_after(int threads, int epochs) {
  VectorEnv<Pendulum> venv(std::vector<Pendulum>(4), 11, threads);
  PpoOptions o = small_ppo();
  o.shards = 3;  // the minibatch's gradient in three slices, on `threads` threads
  o.threads = threads;
  auto ppo = std::make_unique<Ppo<double>>(3, 1, venv.action_low(), venv.action_high(), o, 11);
  for (int e = 0; e < epochs; ++e) {
    const auto st = ppo->train_epoch(venv);
    EXPECT_EQ(st.env_steps, 64L * (e + 1));
    EXPECT_TRUE(std::isfinite(st.actor_loss) && std::isfinite(st.critic_loss) && std::isfinite(st.kl));
  }
  Eigen::VectorXd p(ppo->policy().actor().param_size() + ppo->critic().param_size());
  p << ppo->policy().actor().params(), ppo->critic().params();
  return p;
}

TEST(Ppo, DeterministicForASeedWhateverTheThreadCount) {
  const Eigen::VectorXd p1 = ppo_params_after(1, 8), p2 = ppo_params_after(2, 8), p3 = ppo_params_after(3, 8);
  EXPECT_TRUE(p1 == p2);
  EXPECT_TRUE(p1 == p3);
  // Training moved the parameters (the comparison can fail).
  VectorEnv<Pendulum> venv(std::vector<Pendulum>(4), 11, 1);
  Ppo<double> fresh(3, 1, venv.action_low(), venv.action_high(), small_ppo(), 11);
  EXPECT_GT((p1.head(fresh.policy().actor().param_size()) - fresh.policy().actor().params()).norm(), 1e-3);
  PpoOptions bad = small_ppo();
  bad.minibatch = 48;
  Ppo<double> odd(3, 1, venv.action_low(), venv.action_high(), bad, 1);
  EXPECT_THAT(test::error_message([&] { odd.train_epoch(venv); }), HasSubstr("not a multiple of the minibatch"));
}

TEST(Ppo, LearnsAOneStepBanditTowardsItsBestAction) {
  // A one-state bandit: reward = −(a − 0.5)², episodes of one step (terminated). PPO must move
  // the policy mean towards 0.5 and shrink σ.
  struct Bandit {
    Eigen::VectorXd low = Eigen::VectorXd::Constant(1, -1.0), high = Eigen::VectorXd::Constant(1, 1.0);
    Index observation_size() const { return 1; }
    Index action_size() const { return 1; }
    const Eigen::VectorXd& action_low() const { return low; }
    const Eigen::VectorXd& action_high() const { return high; }
    void reset(Rng&, EnvVectorOut obs) { obs[0] = 1.0; }
    void step(const EnvVector& a, StepResult& r) {
      r.reward = -(a[0] - 0.5) * (a[0] - 0.5);
      r.terminated = true;
      r.truncated = false;
      r.observation[0] = 1.0;
    }
  };
  static_assert(Environment<Bandit>);
  PpoOptions o = small_ppo();
  o.normalize_observations = false;
  o.init_log_std = -1.0;
  o.learning_rate = 3e-3;
  o.reward_scale = 1.0;
  VectorEnv<Bandit> venv(std::vector<Bandit>(8), 3, 1);
  Ppo<double> ppo(1, 1, venv.action_low(), venv.action_high(), o, 3);
  for (int e = 0; e < 60; ++e) ppo.train_epoch(venv);
  Eigen::MatrixXd act(1, 1);
  ppo.policy().act(Eigen::MatrixXd::Ones(1, 1), act, true);
  EXPECT_NEAR(act(0, 0), 0.5, 0.1);
  EXPECT_LT(ppo.policy().log_std()[0], -1.0);
  // The critic learned the expected reward of the current policy (about −σ², near 0).
  EXPECT_NEAR(ppo.values(Eigen::MatrixXd::Ones(1, 1))[0], 0.0, 0.05);
}

// In double, as every test here: one scalar type keeps this file's compile time down (the float
// networks run in examples/rl's smoke run, which also reloads its saved float policies).
TEST(Policy, SavedAndLoadedPolicyActsIdentically) {
  VectorEnv<Pendulum> venv(std::vector<Pendulum>(4), 2, 1);
  PpoOptions o = small_ppo();
  Ppo<double> ppo(3, 1, venv.action_low(), venv.action_high(), o, 2);
  for (int e = 0; e < 3; ++e) ppo.train_epoch(venv);
  const auto dir = std::filesystem::temp_directory_path() / "motiongen_test_rl";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "policy.bin").string();
  save_policy(file, ppo.policy());
  GaussianPolicy<double> loaded(3, 1, o.hidden, 0.0, venv.action_low(), venv.action_high());
  load_policy(file, loaded);
  EXPECT_TRUE(loaded.actor().params() == ppo.policy().actor().params());
  EXPECT_TRUE(loaded.observation_stats().mean() == ppo.policy().observation_stats().mean());
  Eigen::MatrixXd obs = venv.observations(), a1(1, 4), a2(1, 4);
  ppo.policy().act(obs, a1, true);
  loaded.act(obs, a2, true);
  EXPECT_TRUE(a1 == a2);
  Rng r1(9), r2(9);
  ppo.policy().act(obs, a1, false, &r1);
  loaded.act(obs, a2, false, &r2);
  EXPECT_TRUE(a1 == a2);
  EXPECT_TRUE((a1.array() >= -2.0).all() && (a1.array() <= 2.0).all());
  // Deterministic acting allocates nothing once prepared.
  {
    test::AllocationCounter guard;
    loaded.act(obs, a2, true);
    EXPECT_EQ(guard.count(), 0u);
  }
  // Errors: another shape, a flipped byte, a truncated file, another file type; the policy is kept.
  GaussianPolicy<double> other(3, 1, HiddenSizes{16, 16, 4}, 0.0, venv.action_low(), venv.action_high());
  EXPECT_THAT(test::error_message([&] { load_policy(file, other); }), HasSubstr("actor mismatch"));
  std::vector<char> bytes;
  {
    std::ifstream f(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  auto write = [&](const std::vector<char>& b) {
    std::ofstream f(file, std::ios::binary | std::ios::trunc);
    f.write(b.data(), static_cast<std::streamsize>(b.size()));
  };
  std::vector<char> flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  write(flipped);
  const Eigen::VectorXd before = loaded.actor().params();
  EXPECT_THAT(test::error_message([&] { load_policy(file, loaded); }), HasSubstr("checksum"));
  EXPECT_TRUE(loaded.actor().params() == before);
  write(std::vector<char>(bytes.begin(), bytes.begin() + 40));
  EXPECT_THAT(test::error_message([&] { load_policy(file, loaded); }), HasSubstr(file));
  write(std::vector<char>{'h', 'e', 'l', 'l', 'o', 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_THAT(test::error_message([&] { load_policy(file, loaded); }), HasSubstr("not a motiongen policy file"));
  EXPECT_THAT(test::error_message([&] { load_policy((dir / "missing.bin").string(), loaded); }), HasSubstr("cannot open"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace motiongen::rl
