// The simulated Baxter against the thesis's baseline figures (table 2.1, 2.3, 3.1, fig. 2.6), on
// functional trajectories at 20 Hz: what sim/baxter.hpp's parameters were chosen to reproduce.
// 20 trajectories per setting (about 75 points each); the figures in baxter.hpp are from 100.
// No self-collision check on the trajectories here (the example applies the Baxter spheres).
#include <gtest/gtest.h>

#include "motiongen/kinematics/limits_file.hpp"
#include "motiongen/kinematics/urdf.hpp"
#include "motiongen/sim/baxter.hpp"
#include "motiongen/tracking/execution.hpp"
#include "motiongen/tracking/functional_trajectories.hpp"

namespace motiongen::sim {
namespace {

const kinematics::Model<double>& baxter_left() {
  static const auto model = kinematics::chain_model(
      kinematics::with_acceleration_limits(
          kinematics::load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.urdf"),
          std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.limits"),
      "base", "left_gripper");
  return model;
}

struct Figures {
  double e_q = 0, e_qd = 0, eef_cm = 0, extra_s = 0;
  Eigen::VectorXd per_joint = Eigen::VectorXd::Zero(7);
};

Figures run(const FlexibleJointParams& params, double speed, double payload_kg = 0.0, int n = 20) {
  FlexibleJointArm plant(baxter_left(), params,
                         payload_kg > 0 ? Payload{payload_kg, "left_gripper", Eigen::Vector3d(0, 0, 0.05)} : Payload{});
  tracking::FunctionalTrajectoryGenerator gen(baxter_left(), {});
  Rng traj_rng(7), plant_rng(8);  // the same trajectories for every setting
  PlantObservation obs(7);
  tracking::Execution ex;
  kinematics::Data<double> data(baxter_left());
  const int tip = baxter_left().frame_index("left_gripper");
  Figures f;
  for (int k = 0; k < n; ++k) {
    const auto tr = gen.sample(traj_rng, speed, [](const Eigen::VectorXd&) { return true; });
    const auto& R = tr.reference;
    tracking::execute(plant, plant_rng, R.q(), R.q(), R.qd(), {}, ex, obs);
    const auto e = tracking::joint_errors(R.q(), R.qd(), ex.q, ex.qd);
    f.e_q += e.joint_pos / n;
    f.e_qd += e.joint_vel / n;
    f.per_joint += e.per_joint_pos / n;
    f.eef_cm += 100 * tracking::eef_error(baxter_left(), data, tip, R.q(), ex.q) / n;
    f.extra_s += ex.extra_time_s / n;
  }
  return f;
}

TEST(BaxterCalibration, InverseDynamicsControllerMatchesTables21And31WithinThirtyPercent) {
  const Figures f = run(baxter_flexible_joint_params(), 1.0);
  EXPECT_NEAR(f.e_q, 6.9e-2, 0.3 * 6.9e-2) << "joint position error per point, rad";
  // Not calibrated: a quarter of the thesis's 32.55e-2 rad/s (sim/README.md); a broad band.
  EXPECT_GT(f.e_qd, 5e-2) << "joint velocity error per point, rad/s";
  EXPECT_LT(f.e_qd, 40e-2) << "joint velocity error per point, rad/s";
  EXPECT_NEAR(f.extra_s, 0.75, 0.3 * 0.75) << "extra time, s";
  EXPECT_GT(f.eef_cm, 1.5);  // "around 3 cm" (table 2.2: 2.98); measured 2.1-2.3
  EXPECT_LT(f.eef_cm, 4.5);
  // Table 3.1: the shoulder yaw carries the most, the shoulders and elbow roll most of the rest.
  Eigen::Index worst = 0;
  f.per_joint.maxCoeff(&worst);
  EXPECT_EQ(worst, 0) << f.per_joint.transpose();
  EXPECT_GT(f.per_joint.head(3).sum(), 0.6 * f.e_q) << f.per_joint.transpose();
  EXPECT_LT(f.per_joint.tail(3).sum(), 0.25 * f.e_q) << f.per_joint.transpose();
}

TEST(BaxterCalibration, ThePositionControllerIsAboutTwiceAsBad) {
  auto params = baxter_flexible_joint_params();
  const double id = run(params, 1.0).e_q;
  params.controller = InnerController::kPosition;
  const double pos = run(params, 1.0).e_q;
  EXPECT_NEAR(pos, 0.157, 0.3 * 0.157);  // thesis: 0.157 against 0.069 rad
  EXPECT_GT(pos / id, 1.8);
  EXPECT_LT(pos / id, 3.5);
}

TEST(BaxterCalibration, TheErrorGrowsWithSpeedAndWithPayload) {
  const auto params = baxter_flexible_joint_params();
  const double slow = run(params, 0.6).e_q, mid = run(params, 0.8).e_q, fast = run(params, 1.0).e_q;
  EXPECT_LT(slow, mid);  // fig. 2.6
  EXPECT_LT(mid, fast);
  const double p25 = run(params, 1.0, 0.25).e_q, p50 = run(params, 1.0, 0.5).e_q, p110 = run(params, 1.0, 1.1).e_q;
  EXPECT_LT(fast, p25);  // table 2.3: 7.37, 8.01, 10.83 (e-2 rad) against 6.90
  EXPECT_LT(p25, p50);
  EXPECT_LT(p50, p110);
  EXPECT_NEAR(p110 / fast, 10.83 / 6.90, 0.3 * 10.83 / 6.90);
}

}  // namespace
}  // namespace motiongen::sim
