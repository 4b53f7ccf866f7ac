// Downstream consumer of the mujoco component: InvertedPendulum-v4 through the installed (or added)
// motiongen::mujoco target, one episode with no push. Exit code 0 only if the pole fell within the
// episode and every observation stayed finite.
#include <cstdio>

#include <motiongen/sim/mujoco/inverted_pendulum.hpp>

int main() {
  try {
    using namespace motiongen;
    sim::mujoco::InvertedPendulum env;
    Rng rng(1);
    Eigen::Vector4d obs;
    rl::StepResult result(env.observation_size());
    env.reset(rng, obs);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(env.action_size());
    int steps = 0;
    do {
      env.step(zero, result);
      ++steps;
    } while (!result.done());
    std::printf("consumer_mujoco: MuJoCo %s, InvertedPendulum fell after %d steps (pole at %.3f rad)\n",
                mj_versionString(), steps, result.observation[1]);
    return result.terminated && !result.truncated && result.observation.allFinite() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer_mujoco: %s\n", e.what());
    return 1;
  }
}
