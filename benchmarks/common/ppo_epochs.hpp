// The timed loop the PPO benchmarks share (bench_rl, bench_mujoco): one warm-up epoch (it resets
// the environments and sizes the buffers), then one train_epoch per iteration. items/s is
// environment steps per second, collection, policy inference and the update included;
// collect_share is the collection's share of the epochs' time.
#pragma once

#include <benchmark/benchmark.h>

#include "motiongen/rl/ppo.hpp"
#include "motiongen/rl/vector_env.hpp"

namespace motiongen::bench {

template <class S, class E>
void time_ppo_epochs(benchmark::State& state, rl::Ppo<S>& ppo, rl::VectorEnv<E>& venv) {
  ppo.train_epoch(venv);
  double collect = 0, update = 0;
  for (auto _ : state) {
    const auto st = ppo.train_epoch(venv);
    collect += st.collect_seconds;
    update += st.update_seconds;
  }
  state.SetItemsProcessed(state.iterations() * venv.size() * ppo.options().horizon);
  state.counters["collect_share"] = collect / (collect + update);
}

}  // namespace motiongen::bench
