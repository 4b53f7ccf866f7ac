// PPO (rl/ppo.hpp) on standard tasks nobody in this project designed, against published returns
// (issue 15; rl-notes.md sec. 1):
//   pendulum            Gymnasium Pendulum-v1 (rl/tasks/pendulum.hpp). Published PPO: SB3 zoo
//                       −172.2 ± 104.2 after 100k steps (DLR-RM/rl-baselines3-zoo benchmark.md;
//                       γ 0.9, gSDE exploration), CleanRL's MuJoCo-default PPO fails (−1142 ± 136
//                       after 8M steps).
//   inverted_pendulum   Gymnasium InvertedPendulum-v4 in MuJoCo (sim/mujoco/inverted_pendulum.hpp),
//                       when the motiongen::mujoco component is built; the maximum return is 1000.
//   hopper              Gymnasium Hopper-v4 in MuJoCo (sim/mujoco/hopper.hpp), same condition.
//                       Published PPO: CleanRL ppo_continuous_action 2382.86 ± 271.74 after 1M
//                       steps (vwxyzjn/cleanrl docs/benchmark/ppo_continuous_action.md).
// For each task and seed: training with a progress line, a deterministic evaluation every few
// epochs on fixed evaluation starts, a final evaluation on 100 episodes, and the policy saved with
// its normalizer (policy_<task>_seed<k>.bin; reloaded and checked to act identically).
// Output: curve_<task>.csv (task, seed, env_steps, eval_return, train_return, seconds),
// summary.json (mean_return per task and seed), ppo_learning_curves.png.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/plot.hpp"
#include "motiongen/nn/training.hpp"
#include "motiongen/rl/policy.hpp"
#include "motiongen/rl/ppo.hpp"
#include "motiongen/rl/tasks/pendulum.hpp"
#include "motiongen/rl/vector_env.hpp"
#ifdef MOTIONGEN_HAVE_MUJOCO
#include "motiongen/sim/mujoco/hopper.hpp"
#include "motiongen/sim/mujoco/inverted_pendulum.hpp"
#endif

namespace {

using namespace motiongen;
namespace fs = std::filesystem;
using S = float;

struct TaskConfig {
  std::string name;
  rl::PpoOptions ppo;
  Index envs = 32;
  long steps = 0;          // environment steps of training
  long eval_every = 0;     // environment steps between evaluations
  bool anneal_lr = false;  // the learning rate decays linearly to 0 over the run (CleanRL's anneal_lr)
  Index eval_episodes = 10;
  double published = 0.0;  // the return compared with
  std::string published_source;
};

TaskConfig pendulum_config(const examples::Options& opt) {
  TaskConfig c;
  c.name = "pendulum";
  c.envs = 32;
  c.ppo.horizon = 64;
  c.ppo.minibatch = 512;
  c.ppo.mini_epochs = 10;
  c.ppo.gamma = 0.95;
  c.ppo.lambda = 0.95;
  c.ppo.learning_rate = 5e-4;  // the thesis's rate, decayed linearly: the adaptive one oscillated here (README)
  c.ppo.adaptive_lr = false;
  c.anneal_lr = true;
  c.ppo.hidden = {64, 64, 64};
  c.ppo.reward_scale = 0.1;
  c.ppo.init_log_std = -0.5;
  c.steps = opt.pick(100'000L, 100'000L, 8'192L);  // the published figure's budget
  c.eval_every = opt.pick(4'096L, 10'240L, 4'096L);
  c.eval_episodes = opt.pick(20, 10, 5);
  c.published = -172.225;
  c.published_source = "SB3 zoo PPO, 100k steps (rl-baselines3-zoo benchmark.md)";
  return c;
}

#ifdef MOTIONGEN_HAVE_MUJOCO
TaskConfig inverted_pendulum_config(const examples::Options& opt) {
  TaskConfig c;
  c.name = "inverted_pendulum";
  c.envs = 16;
  c.ppo.horizon = 64;
  c.ppo.minibatch = 256;
  c.ppo.mini_epochs = 5;
  c.ppo.gamma = 0.99;
  c.ppo.lambda = 0.95;
  c.ppo.learning_rate = 5e-4;
  c.ppo.adaptive_lr = false;
  c.anneal_lr = true;
  c.ppo.hidden = {64, 64, 64};
  c.ppo.reward_scale = 0.1;
  c.steps = opt.pick(200'000L, 100'000L, 4'096L);
  c.eval_every = opt.pick(8'192L, 10'240L, 2'048L);
  c.eval_episodes = opt.pick(10, 5, 2);
  c.published = 1000.0;
  c.published_source = "SB3 PPO, Hugging Face qgallouedec/ppo-InvertedPendulum-v2-288745441: 1000 +- 0";
  return c;
}

// CleanRL's ppo_continuous_action defaults as far as PpoOptions allows (rl-notes.md sec. 1.2):
// 2048 samples per update (here 8 environments x 256 steps), 32 minibatches of 64, 10 epochs,
// gamma 0.99, lambda 0.95, clip 0.2, clipped value loss, no entropy bonus, gradient norm 0.5,
// lr 3e-4 annealed linearly to 0, sigma 1 at the start, observations normalized. CleanRL's value
// loss weighs vf_coef 0.5 x the squared error; ours weighs ½ · critic_coef, so critic_coef 1.
// Not CleanRL's: ELU 64-64-64 networks (CleanRL: tanh 64-64), rewards scaled by 0.1 with the
// value targets normalized (CleanRL: NormalizeReward and a ±10 reward clip), PpoOptions' bounds
// loss (1e-4). Untuned: the first run reached the published return (README of sim/mujoco).
TaskConfig hopper_config(const examples::Options& opt) {
  TaskConfig c;
  c.name = "hopper";
  c.envs = 8;
  c.ppo.horizon = 256;
  c.ppo.minibatch = 64;
  c.ppo.mini_epochs = 10;
  c.ppo.gamma = 0.99;
  c.ppo.lambda = 0.95;
  c.ppo.clip = 0.2;
  c.ppo.learning_rate = 3e-4;
  c.ppo.adaptive_lr = false;
  c.anneal_lr = true;
  c.ppo.entropy_coef = 0.0;
  c.ppo.critic_coef = 1.0;
  c.ppo.max_grad_norm = 0.5;
  c.ppo.hidden = {64, 64, 64};
  c.ppo.reward_scale = 0.1;
  c.ppo.init_log_std = 0.0;
  c.steps = opt.pick(1'000'000L, 200'000L, 4'096L);  // the published figure's budget
  c.eval_every = opt.pick(50'000L, 20'480L, 2'048L);
  c.eval_episodes = opt.pick(10, 5, 2);
  c.published = 2382.86;
  c.published_source =
      "CleanRL ppo_continuous_action, 1M steps: 2382.86 +- 271.74 (vwxyzjn/cleanrl docs/benchmark/ppo_continuous_action.md)";
  return c;
}
#endif

template <class Env>
double evaluate(rl::GaussianPolicy<S>& policy, Env env, Index episodes, std::uint64_t seed) {
  Eigen::MatrixXd obs(env.observation_size(), 1), act(env.action_size(), 1);
  rl::StepResult r(env.observation_size());
  double total = 0.0;
  const Rng root(seed);
  for (Index e = 0; e < episodes; ++e) {
    Rng rng = root.split(static_cast<std::uint64_t>(e));
    env.reset(rng, obs.col(0));
    double ret = 0.0;
    for (;;) {
      policy.act(obs, act, true);
      env.step(act.col(0), r);
      ret += r.reward;
      if (r.done()) break;
      obs.col(0) = r.observation;
    }
    total += ret;
  }
  return total / static_cast<double>(episodes);
}

struct RunResult {
  double final_return = 0.0, seconds = 0.0, steps_per_second = 0.0;
  long env_steps = 0;
};

template <class Env, class Factory>
RunResult run_task(const TaskConfig& cfg, Factory make_env, std::uint64_t seed, int threads, const fs::path& out,
                   std::ofstream& curve, bool verbose) {
  std::vector<Env> envs;
  for (Index k = 0; k < cfg.envs; ++k) envs.push_back(make_env());
  rl::VectorEnv<Env> venv(std::move(envs), seed, threads);
  rl::PpoOptions ppo_options = cfg.ppo;
  ppo_options.threads = threads;  // the update's two shards on up to two threads (same result)
  rl::Ppo<S> ppo(venv.observation_size(), venv.action_size(), venv.action_low(), venv.action_high(), ppo_options, seed);
  const std::uint64_t eval_seed = 1000003ull;  // the same evaluation starts for every seed
  nn::Stopwatch sw;
  long next_eval = 0;
  double last_train = std::nan("");
  RunResult rr;
  while (ppo.env_steps() < cfg.steps) {
    if (cfg.anneal_lr)
      ppo.set_learning_rate(cfg.ppo.learning_rate *
                            std::max(1e-3, 1.0 - static_cast<double>(ppo.env_steps()) / static_cast<double>(cfg.steps)));
    const rl::PpoEpochStats st = ppo.train_epoch(venv);
    if (st.episodes > 0) last_train = st.mean_return;
    if (st.env_steps >= next_eval || st.env_steps >= cfg.steps) {
      const double ev = evaluate(ppo.policy(), make_env(), cfg.eval_episodes, eval_seed);
      curve << cfg.name << "," << seed << "," << st.env_steps << "," << ev << "," << last_train << "," << sw.seconds() << "\n";
      curve.flush();
      if (verbose)
        std::printf("  %-17s seed %llu  steps %8ld  eval %9.2f  train %9.2f  kl %.4f  lr %.2e  clip %.2f  %6.1f s\n",
                    cfg.name.c_str(), static_cast<unsigned long long>(seed), st.env_steps, ev, last_train, st.kl,
                    st.learning_rate, st.clip_fraction, sw.seconds());
      std::fflush(stdout);
      next_eval += cfg.eval_every;
    }
  }
  rr.seconds = sw.seconds();
  rr.env_steps = ppo.env_steps();
  rr.steps_per_second = static_cast<double>(rr.env_steps) / rr.seconds;
  rr.final_return = evaluate(ppo.policy(), make_env(), 100, eval_seed + 1);
  // Save, reload into a fresh policy, and check that it acts identically.
  const fs::path file = out / ("policy_" + cfg.name + "_seed" + std::to_string(seed) + ".bin");
  rl::save_policy(file.string(), ppo.policy());
  rl::GaussianPolicy<S> loaded(venv.observation_size(), venv.action_size(), cfg.ppo.hidden, 0.0, venv.action_low(),
                               venv.action_high());
  rl::load_policy(file.string(), loaded);
  const double again = evaluate(loaded, make_env(), 100, eval_seed + 1);
  check(again == rr.final_return, "ppo_standard_tasks: the reloaded policy returned ", again, ", the trained one ",
        rr.final_return);
  return rr;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const auto opt = examples::parse_options(
        argc, argv, "ppo_standard_tasks",
        "PPO on Gymnasium's Pendulum-v1 (and InvertedPendulum-v4 in MuJoCo when built), against published returns.",
        {{"tasks", "comma-separated tasks: pendulum, inverted_pendulum, hopper", "pendulum,inverted_pendulum"},
         {"seeds", "how many seeds, from --seed on", "3"},
         {"threads", "threads stepping the environments", "2"},
         {"steps", "training steps per task and seed (0: the mode's default)", "0"},
         {"lr", "initial learning rate (0: the task's default)", "0"},
         {"kl", "KL threshold of the adaptive learning rate (0: the task's default; negative: fixed rate)", "0"},
         {"anneal", "1: decay the learning rate linearly to 0, 0: do not (empty: the task's default)", ""},
         {"gamma", "discount (0: the task's default)", "0"}});
    fs::create_directories(opt.out);
    const int threads = std::stoi(opt.extra.at("threads"));
    const int n_seeds = opt.mode == examples::RunMode::kSmoke ? 1 : std::stoi(opt.extra.at("seeds"));
    nlohmann::json summary;
    summary["mode"] = examples::to_string(opt.mode);
    summary["threads"] = threads;
    for (const std::string& task : split_list(opt.extra.at("tasks"))) {
      std::ofstream curve(opt.out / ("curve_" + task + ".csv"));
      curve << "task,seed,env_steps,eval_return,train_return,seconds\n";
      for (int k = 0; k < n_seeds; ++k) {
        const std::uint64_t seed = opt.seed + static_cast<std::uint64_t>(k);
        RunResult rr;
        TaskConfig cfg;
        auto overrides = [&](TaskConfig& c) {
          if (const long v = std::stol(opt.extra.at("steps")); v > 0) c.steps = v;
          if (const double v = std::stod(opt.extra.at("lr")); v > 0) c.ppo.learning_rate = v;
          if (const double v = std::stod(opt.extra.at("kl")); v > 0) {
            c.ppo.kl_threshold = v;
            c.ppo.adaptive_lr = true;
          } else if (v < 0) {
            c.ppo.adaptive_lr = false;
          }
          if (const double v = std::stod(opt.extra.at("gamma")); v > 0) c.ppo.gamma = v;
          if (!opt.extra.at("anneal").empty()) c.anneal_lr = opt.extra.at("anneal") == "1";
        };
        if (task == "pendulum") {
          cfg = pendulum_config(opt);
          overrides(cfg);
          rr = run_task<rl::Pendulum>(cfg, [] { return rl::Pendulum(); }, seed, threads, opt.out, curve, true);
        } else if (task == "inverted_pendulum") {
#ifdef MOTIONGEN_HAVE_MUJOCO
          cfg = inverted_pendulum_config(opt);
          overrides(cfg);
          rr = run_task<sim::mujoco::InvertedPendulum>(cfg, [] { return sim::mujoco::InvertedPendulum(); }, seed, threads,
                                                       opt.out, curve, true);
#else
          std::printf("inverted_pendulum: skipped (motiongen::mujoco not built; install libmujoco-dev libqhull-dev)\n");
          break;
#endif
        } else if (task == "hopper") {
#ifdef MOTIONGEN_HAVE_MUJOCO
          cfg = hopper_config(opt);
          overrides(cfg);
          rr = run_task<sim::mujoco::Hopper>(cfg, [] { return sim::mujoco::Hopper(); }, seed, threads, opt.out, curve,
                                             true);
#else
          std::printf("hopper: skipped (motiongen::mujoco not built; install libmujoco-dev libqhull-dev)\n");
          break;
#endif
        } else {
          std::fprintf(stderr, "ppo_standard_tasks: unknown task '%s' (pendulum, inverted_pendulum, hopper)\n",
                       task.c_str());
          return 2;
        }
        std::printf("%s seed %llu: mean return %.2f over 100 deterministic episodes (published %.1f: %s); %ld steps in "
                    "%.1f s (%.0f steps/s)\n",
                    task.c_str(), static_cast<unsigned long long>(seed), rr.final_return, cfg.published,
                    cfg.published_source.c_str(), rr.env_steps, rr.seconds, rr.steps_per_second);
        summary["tasks"][task]["published_return"] = cfg.published;
        summary["tasks"][task]["published_source"] = cfg.published_source;
        summary["tasks"][task]["seeds"][std::to_string(seed)] = {{"mean_return", rr.final_return},
                                                                 {"env_steps", rr.env_steps},
                                                                 {"seconds", rr.seconds},
                                                                 {"steps_per_second", rr.steps_per_second}};
      }
    }
    std::ofstream(opt.out / "summary.json") << summary.dump(2) << "\n";
    const bool figures = examples::run_plot_script("rl/plot_ppo_standard_tasks.py", opt.out);
    std::printf("wrote %s (summary.json, curve_*.csv, policies%s)\n", opt.out.string().c_str(), figures ? ", figures" : "");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ppo_standard_tasks: %s\n", e.what());
    return 1;
  }
}
