// The simulated flexible-joint Baxter and the correction pipeline:
//   BM_Aba                      one ABA call on the arm (the baseline: RK4 makes 4 per step)
//   BM_PlantStep                one 1 ms physics step with the inner controller's torque
//   BM_PlantCommand             one 50 ms command period (50 steps + 50 controller evaluations)
//   BM_CorrectedCommand/<model> the corrected command of one functional trajectory (inputs, model,
//                               Savitzky-Golay filter), MLP and FIN_f-DWH (untrained weights: the
//                               cost does not depend on them)
#include <benchmark/benchmark.h>

#include "motiongen/kinematics/limits_file.hpp"
#include "motiongen/kinematics/urdf.hpp"
#include "motiongen/nn/models.hpp"
#include "motiongen/sim/baxter.hpp"
#include "motiongen/tracking/learning.hpp"

namespace {

using namespace motiongen;

const kinematics::Model<double>& arm() {
  static const auto model = kinematics::chain_model(
      kinematics::with_acceleration_limits(
          kinematics::load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.urdf"),
          std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.limits"),
      "base", "left_gripper");
  return model;
}

Eigen::VectorXd q_mid() {
  Eigen::VectorXd q(7);
  q << 0.3, -0.5, 0.2, 1.2, -0.3, 0.8, 0.1;
  return q;
}

void BM_Aba(benchmark::State& state) {
  const auto model = sim::FlexibleJointArm::plant_model(arm(), sim::baxter_flexible_joint_params(), {});
  kinematics::Data<double> data(model);
  const Eigen::VectorXd q = q_mid(), qd = Eigen::VectorXd::Constant(7, 0.3), tau = Eigen::VectorXd::Constant(7, 1.0);
  Eigen::VectorXd qdd(7);
  kinematics::DynamicsOptions no_armature;
  no_armature.armature = false;
  for (auto _ : state) {
    kinematics::aba_unchecked(model, data, q, qd, tau, qdd, nullptr, no_armature);
    benchmark::DoNotOptimize(qdd.data());
  }
}
BENCHMARK(BM_Aba);

void BM_PlantStep(benchmark::State& state) {
  sim::FlexibleJointArm plant(arm(), sim::baxter_flexible_joint_params());
  Rng rng(1);
  PlantObservation obs(7);
  plant.reset(rng, q_mid(), obs);
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(7, 0.5);
  for (auto _ : state) {
    plant.step_torque(tau);
    benchmark::DoNotOptimize(plant.state().q.data());
  }
}
BENCHMARK(BM_PlantStep);

void BM_PlantCommand(benchmark::State& state) {
  sim::FlexibleJointArm plant(arm(), sim::baxter_flexible_joint_params());
  Rng rng(1);
  PlantObservation obs(7);
  const Eigen::VectorXd q = q_mid(), qd = Eigen::VectorXd::Constant(7, 0.05);
  plant.reset(rng, q, obs);
  for (auto _ : state) {
    plant.command(q, qd, obs);
    benchmark::DoNotOptimize(obs.q.data());
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(0.05 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlantCommand)->Unit(benchmark::kMicrosecond);

template <class Core>
void corrected(benchmark::State& state, Core core, bool sequence) {
  nn::Network net(tracking::standardized(std::move(core)));
  Rng rng(2);
  net.init(rng);
  tracking::Statistics in{Eigen::VectorXd::Zero(42), Eigen::VectorXd::Ones(42)}, out{Eigen::VectorXd::Zero(14), Eigen::VectorXd::Ones(14)};
  tracking::set_statistics(net, in, out);
  tracking::FunctionalTrajectoryGenerator gen(arm(), {});
  const auto tr = gen.sample(rng, 1.0, [](const Eigen::VectorXd&) { return true; });
  const auto& R = tr.reference;
  for (auto _ : state) {
    auto c = tracking::corrected_command(net, sequence, R.q(), R.qd(), R.qdd());
    benchmark::DoNotOptimize(c.q.data());
  }
  state.counters["steps"] = static_cast<double>(R.q().cols());
}
void BM_CorrectedCommand_MLP(benchmark::State& s) { corrected(s, nn::make_mlp<double>(), false); }
void BM_CorrectedCommand_FIN_f_DWH(benchmark::State& s) {
  corrected(s, nn::make_fin_dwh<double>(42, 7, true, nn::InitialState::kSteadyState), true);
}
BENCHMARK(BM_CorrectedCommand_MLP)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CorrectedCommand_FIN_f_DWH)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
