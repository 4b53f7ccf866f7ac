// The MuJoCo bridge's overhead on Gymnasium's InvertedPendulum-v4 model:
//   BM_RawMjStep                mj_step on the model with a fixed ctrl, and the same resets the
//                               environment makes (mj_resetData, U(±0.01) noise, mj_forward) when
//                               the pole passes 0.2 rad; items/s = physics steps per second
//   BM_InvertedPendulumEnvStep  InvertedPendulum::step with the same fixed action, reset when an
//                               episode ends; items/s = environment steps per second (2 physics
//                               steps each)
//   BM_PpoInvertedPendulum/threads  PPO end to end on 16 such environments (the configuration of
//                               examples/rl/ppo_standard_tasks: 64 steps collected per
//                               environment, then 5 mini-epochs of minibatch 256, 64-64-64 ELU
//                               networks in float); items/s = environment steps per second,
//                               collection, policy inference and the update included
//   BM_RawMjStepHopper          mj_step on Gymnasium's Hopper-v4 model (contacts) with ctrl drawn
//                               from U(−1, 1) at every step (as a fresh policy's σ = 1 actions;
//                               with contacts the step's cost depends on the states visited),
//                               reset (mj_resetData, U(±5e-3) noise, mj_forward) when it falls
//                               (z < 0.7 or |angle| > 0.2) or after 4,000 steps
//   BM_PpoHopper/threads        PPO end to end on 8 Hopper environments (the example's Hopper
//                               configuration: 256 steps per environment, 10 mini-epochs of
//                               minibatch 64, 64-64-64 ELU networks in float); 4 physics steps per
//                               environment step
// The bridge's cost per physics step is 1 − 2 · (env items/s) / (raw items/s), from one run; PPO's
// end-to-end rate against the raw rate is 2 · (PPO items/s) / (raw items/s).
#include <benchmark/benchmark.h>

#include <cmath>

#include <vector>

#include "common/ppo_epochs.hpp"
#include "motiongen/rl/ppo.hpp"
#include "motiongen/rl/vector_env.hpp"
#include "motiongen/sim/mujoco/hopper.hpp"
#include "motiongen/sim/mujoco/inverted_pendulum.hpp"

namespace {

using namespace motiongen;
using motiongen::sim::mujoco::Hopper;
using motiongen::sim::mujoco::InvertedPendulum;

constexpr double kAction = 0.1;  // a fixed push: the pole falls within a few dozen steps

void BM_RawMjStep(benchmark::State& state) {
  const auto model = InvertedPendulum::make_model();
  sim::mujoco::Data data(*model);
  const mjModel* m = model->get();
  mjData* d = data.get();
  Rng rng(1);
  auto reset = [&] {
    mj_resetData(m, d);
    for (int i = 0; i < 2; ++i) d->qpos[i] += rng.uniform(-0.01, 0.01);
    for (int i = 0; i < 2; ++i) d->qvel[i] += rng.uniform(-0.01, 0.01);
    mj_forward(m, d);
  };
  reset();
  long long resets = 0;
  for (auto _ : state) {
    d->ctrl[0] = kAction;
    mj_step(m, d);
    if (std::abs(d->qpos[1]) > InvertedPendulum::kAngleLimit) {
      reset();
      ++resets;
    }
    benchmark::DoNotOptimize(d->qpos);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["resets"] = static_cast<double>(resets);
}
BENCHMARK(BM_RawMjStep);

void BM_InvertedPendulumEnvStep(benchmark::State& state) {
  InvertedPendulum env;
  Rng rng(1);
  Eigen::Vector4d obs;
  rl::StepResult result(4);
  const Eigen::VectorXd action = Eigen::VectorXd::Constant(1, kAction);
  env.reset(rng, obs);
  long long resets = 0;
  for (auto _ : state) {
    env.step(action, result);
    if (result.done()) {
      env.reset(rng, obs);
      ++resets;
    }
    benchmark::DoNotOptimize(result.observation.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["resets"] = static_cast<double>(resets);
  state.counters["physics_steps_per_item"] = InvertedPendulum::kFrameSkip;
}
BENCHMARK(BM_InvertedPendulumEnvStep);

void BM_PpoInvertedPendulum(benchmark::State& state) {
  rl::PpoOptions o;
  o.horizon = 64;
  o.minibatch = 256;
  o.mini_epochs = 5;
  o.gamma = 0.99;
  o.adaptive_lr = false;
  o.hidden = {64, 64, 64};
  o.reward_scale = 0.1;
  const auto model = InvertedPendulum::make_model();
  std::vector<InvertedPendulum> envs;
  for (int k = 0; k < 16; ++k) envs.emplace_back(model);
  o.threads = static_cast<int>(state.range(0));
  rl::VectorEnv<InvertedPendulum> venv(std::move(envs), 1, static_cast<int>(state.range(0)));
  rl::Ppo<float> ppo(4, 1, venv.action_low(), venv.action_high(), o, 1);
  bench::time_ppo_epochs(state, ppo, venv);
}
BENCHMARK(BM_PpoInvertedPendulum)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_RawMjStepHopper(benchmark::State& state) {
  const auto model = Hopper::make_model();
  sim::mujoco::Data data(*model);
  const mjModel* m = model->get();
  mjData* d = data.get();
  Rng rng(1);
  auto reset = [&] {
    mj_resetData(m, d);
    for (int i = 0; i < 6; ++i) d->qpos[i] += rng.uniform(-Hopper::kResetNoise, Hopper::kResetNoise);
    for (int i = 0; i < 6; ++i) d->qvel[i] += rng.uniform(-Hopper::kResetNoise, Hopper::kResetNoise);
    mj_forward(m, d);
  };
  reset();
  long long resets = 0, since_reset = 0;
  for (auto _ : state) {
    for (int i = 0; i < 3; ++i) d->ctrl[i] = rng.uniform(-1.0, 1.0);
    mj_step(m, d);
    if (d->qpos[1] < Hopper::kHealthyZMin || std::abs(d->qpos[2]) > Hopper::kHealthyAngle || ++since_reset >= 4000) {
      reset();
      ++resets;
      since_reset = 0;
    }
    benchmark::DoNotOptimize(d->qpos);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["resets"] = static_cast<double>(resets);
}
BENCHMARK(BM_RawMjStepHopper);

void BM_PpoHopper(benchmark::State& state) {
  rl::PpoOptions o;
  o.horizon = 256;
  o.minibatch = 64;
  o.mini_epochs = 10;
  o.gamma = 0.99;
  o.adaptive_lr = false;
  o.learning_rate = 3e-4;
  o.critic_coef = 1.0;
  o.max_grad_norm = 0.5;
  o.hidden = {64, 64, 64};
  o.reward_scale = 0.1;
  const auto model = Hopper::make_model();
  std::vector<Hopper> envs;
  for (int k = 0; k < 8; ++k) envs.emplace_back(model);
  o.threads = static_cast<int>(state.range(0));
  rl::VectorEnv<Hopper> venv(std::move(envs), 1, static_cast<int>(state.range(0)));
  rl::Ppo<float> ppo(11, 3, venv.action_low(), venv.action_high(), o, 1);
  bench::time_ppo_epochs(state, ppo, venv);
  state.counters["physics_steps_per_item"] = Hopper::kFrameSkip;
}
BENCHMARK(BM_PpoHopper)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
