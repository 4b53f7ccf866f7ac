// A quick end-to-end run of the supervised pipeline on the simulated Baxter: two minutes of
// recorded functional trajectories, FIN and an MLP correction model trained briefly on the
// inverted data, then held-back trajectories: the corrected references must track better than
// the baseline controller alone.
#include <gtest/gtest.h>

#include "motiongen/kinematics/limits_file.hpp"
#include "motiongen/kinematics/urdf.hpp"
#include "motiongen/nn/models.hpp"
#include "motiongen/sim/baxter.hpp"
#include "motiongen/tracking/learning.hpp"

namespace motiongen::tracking {
namespace {

TEST(EndToEnd, ACorrectionModelTrainedOnTwoMinutesBeatsTheBaselineOnUnseenTrajectories) {
  const auto arm = kinematics::chain_model(
      kinematics::with_acceleration_limits(
          kinematics::load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.urdf"),
          std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.limits"),
      "base", "left_gripper");
  sim::FlexibleJointArm plant(arm, sim::baxter_flexible_joint_params());
  FunctionalTrajectoryGenerator gen(arm, {});
  auto always = [](const Eigen::VectorXd&) { return true; };
  Rng rng(5);
  const auto ds = record_dataset(plant, gen, rng, 120.0, {0.6, 0.8, 1.0}, always, [](double) {});
  ASSERT_GE(ds.duration_s(), 120.0);
  Rng split_rng(6);
  const auto split = nn::train_validation_split(static_cast<Index>(ds.records.size()), 0.2, split_rng);
  const auto inv_tr = inverted_data(ds, split.train), inv_va = inverted_data(ds, split.validation);
  const auto fwd_tr = forward_data(ds, split.train);
  const auto sx = row_statistics(fwd_tr.x), sy = row_statistics(fwd_tr.y);
  nn::Network mlp(standardized(nn::make_mlp<double>()));
  Rng init(7);
  mlp.init(init);
  set_statistics(mlp, sx, sy);
  TrainOptions o;
  o.learning_rate = 2e-4;
  o.batch = 24;
  o.max_epochs = 60;
  o.time_budget_s = 60.0;
  const auto report = train(mlp, inv_tr, inv_va, sy.scale, o, [](int, double, double, double) {});
  EXPECT_LT(report.best_validation, report.validation_loss.front());

  Rng test_rng(8), plant_rng(9);
  PlantObservation obs(7);
  Execution ex;
  double base = 0, corrected = 0;
  for (int k = 0; k < 6; ++k) {
    const auto tr = gen.sample(test_rng, 1.0, always);
    const auto& R = tr.reference;
    execute(plant, plant_rng, R.q(), R.q(), R.qd(), {}, ex, obs);
    base += joint_errors(R.q(), R.qd(), ex.q, ex.qd).joint_pos;
    const auto c = corrected_command(mlp, false, R.q(), R.qd(), R.qdd());
    execute(plant, plant_rng, R.q(), c.q, c.qd, {}, ex, obs);
    corrected += joint_errors(R.q(), R.qd(), ex.q, ex.qd).joint_pos;
  }
  EXPECT_LT(corrected, 0.9 * base) << "baseline " << base / 6 << " rad, corrected " << corrected / 6 << " rad per point";
}

}  // namespace
}  // namespace motiongen::tracking
