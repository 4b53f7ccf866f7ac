// rl/ hot paths (issue 15):
//   BM_VectorEnvStep/N/threads     one vectorized step of N Pendulum-v1 environments
//   BM_PolicyInference/B           the thesis's actor 57 → 512 → 256 → 128 → 11 (ELU, float) on B
//                                  observations (normalization, forward, sampling)
//   BM_PpoEpoch/threads            one PPO epoch with the thesis's networks on a synthetic task of
//                                  the pre-grasp task's sizes (57 observations, 11 actions): 64
//                                  environments × 16 steps collected, 5 mini-epochs of minibatch
//                                  512; items = environment steps
//   BM_PpoPendulumEpoch/threads    one PPO epoch of the Pendulum example's configuration
//   BM_InvertedPendulum*           (with motiongen::mujoco) the raw mj_step rate of the model and
//                                  PPO end to end on it (collection + update), environment steps/s
#include <benchmark/benchmark.h>

#include <vector>

#include "motiongen/rl/policy.hpp"
#include "common/ppo_epochs.hpp"
#include "motiongen/rl/ppo.hpp"
#include "motiongen/rl/tasks/pendulum.hpp"
#include "motiongen/rl/vector_env.hpp"
#ifdef MOTIONGEN_HAVE_MUJOCO
#include "motiongen/sim/mujoco/inverted_pendulum.hpp"
#endif

namespace {

using namespace motiongen;
using namespace motiongen::rl;

void BM_VectorEnvStep(benchmark::State& state) {
  const auto n = static_cast<Index>(state.range(0));
  VectorEnv<Pendulum> venv(std::vector<Pendulum>(static_cast<std::size_t>(n)), 1, static_cast<int>(state.range(1)));
  venv.reset();
  const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(1, n, 0.3);
  for (auto _ : state) {
    venv.step(a);
    benchmark::DoNotOptimize(venv.observations().data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_VectorEnvStep)->Args({64, 1})->Args({64, 2})->Args({1024, 1})->Args({1024, 2})->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_PolicyInference(benchmark::State& state) {
  const auto B = static_cast<Index>(state.range(0));
  GaussianPolicy<float> policy(57, 11, HiddenSizes{}, 0.0, Eigen::VectorXd::Constant(11, -1.0),
                               Eigen::VectorXd::Constant(11, 1.0));
  Rng rng(1);
  policy.actor().init(rng);
  Eigen::MatrixXd obs = Eigen::MatrixXd::Random(57, B), act(11, B);
  policy.prepare(B);
  for (auto _ : state) {
    policy.act(obs, act, false, &rng);
    benchmark::DoNotOptimize(act.data());
  }
  state.SetItemsProcessed(state.iterations() * B);
}
BENCHMARK(BM_PolicyInference)->Arg(64)->Arg(1024)->Unit(benchmark::kMicrosecond);

// A task of the pre-grasp sizes whose dynamics cost nothing: the observation drifts with the
// action, the reward is its negative norm, episodes end after 100 steps.
class SyntheticTask {
 public:
  SyntheticTask() : low_(Eigen::VectorXd::Constant(11, -1.0)), high_(Eigen::VectorXd::Constant(11, 1.0)), x_(57) {}
  [[nodiscard]] Index observation_size() const { return 57; }
  [[nodiscard]] Index action_size() const { return 11; }
  [[nodiscard]] const Eigen::VectorXd& action_low() const { return low_; }
  [[nodiscard]] const Eigen::VectorXd& action_high() const { return high_; }
  void reset(Rng& rng, EnvVectorOut obs) {
    for (Index i = 0; i < 57; ++i) x_[i] = rng.uniform(-1.0, 1.0);
    t_ = 0;
    obs = x_;
  }
  void step(const EnvVector& a, StepResult& r) {
    for (Index i = 0; i < 57; ++i) x_[i] = 0.95 * x_[i] + 0.05 * a[i % 11];
    r.reward = -x_.norm();
    r.terminated = false;
    r.truncated = ++t_ >= 100;
    r.observation = x_;
  }

 private:
  Eigen::VectorXd low_, high_, x_;
  int t_ = 0;
};
static_assert(Environment<SyntheticTask>);

void BM_PpoEpoch(benchmark::State& state) {
  PpoOptions o;  // thesis networks and rates
  o.horizon = 16;
  o.minibatch = 512;
  o.threads = static_cast<int>(state.range(0));
  VectorEnv<SyntheticTask> venv(std::vector<SyntheticTask>(64), 1, 1);
  Ppo<float> ppo(57, 11, venv.action_low(), venv.action_high(), o, 1);
  bench::time_ppo_epochs(state, ppo, venv);
}
BENCHMARK(BM_PpoEpoch)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_PpoPendulumEpoch(benchmark::State& state) {
  PpoOptions o;  // examples/rl/ppo_standard_tasks.cpp's Pendulum settings
  o.horizon = 64;
  o.minibatch = 512;
  o.mini_epochs = 10;
  o.hidden = {64, 64, 64};
  o.adaptive_lr = false;
  o.reward_scale = 0.1;
  o.init_log_std = -0.5;
  o.threads = static_cast<int>(state.range(0));
  VectorEnv<Pendulum> venv(std::vector<Pendulum>(32), 1, static_cast<int>(state.range(0)));
  Ppo<float> ppo(3, 1, venv.action_low(), venv.action_high(), o, 1);
  bench::time_ppo_epochs(state, ppo, venv);
}
BENCHMARK(BM_PpoPendulumEpoch)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
