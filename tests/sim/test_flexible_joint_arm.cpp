// The flexible-joint plant: physics (energy with everything dissipative off, the gravity hold at
// reset), the inner loop (latency, clipping, the two controllers), determinism, payload and the
// errors a user can run into.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "error_message.hpp"
#include "motiongen/kinematics/urdf.hpp"
#include "motiongen/sim/baxter.hpp"

namespace motiongen::sim {
namespace {

using ::testing::HasSubstr;

const kinematics::Model<double>& baxter_left() {
  static const auto model = kinematics::chain_model(
      kinematics::load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.urdf"), "base", "left_gripper");
  return model;
}

Eigen::VectorXd mid_configuration() {
  Eigen::VectorXd q(7);
  q << 0.3, -0.5, 0.2, 1.2, -0.3, 0.8, 0.1;
  return q;
}

// Drives the plant along a smooth joint move of `seconds` (20 Hz references, cosine blend).
double track(FlexibleJointArm& plant, Rng& rng, double seconds, Eigen::VectorXd* per_joint = nullptr) {
  PlantObservation obs(7);
  const Eigen::VectorXd q0 = mid_configuration();
  Eigen::VectorXd delta(7);
  delta << 0.6, 0.4, -0.5, -0.6, 0.7, -0.5, 0.8;
  plant.reset(rng, q0, obs);
  const int n = static_cast<int>(std::lround(seconds / plant.dt()));
  double err = 0.0;
  if (per_joint) per_joint->setZero(7);
  for (int k = 1; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    const Eigen::VectorXd q = q0 + delta * 0.5 * (1 - std::cos(M_PI * s));
    const Eigen::VectorXd qd = delta * 0.5 * M_PI * std::sin(M_PI * s) / seconds;
    plant.command(q, qd, obs);
    err += (q - obs.q).cwiseAbs().sum();
    if (per_joint) *per_joint += (q - obs.q).cwiseAbs();
  }
  if (per_joint) *per_joint /= n;
  return err / n;
}

TEST(FlexibleJointArm, SatisfiesThePlantConcept) {
  static_assert(Plant<FlexibleJointArm>);
  FlexibleJointArm plant(baxter_left(), baxter_flexible_joint_params());
  EXPECT_EQ(plant.dof(), 7);
  EXPECT_DOUBLE_EQ(plant.dt(), 0.05);
}

TEST(FlexibleJointArm, ConservesEnergyWithControlFrictionAndDampingOff) {
  // Undamped links, springs and rotors, no torque: RK4 at 1 ms must keep the total energy while
  // the arm swings under gravity and the springs oscillate.
  const auto links = kinematics::ModelBuilder<double>(baxter_left()).clear_friction().build();
  FlexibleJointParams p = baxter_flexible_joint_params();
  p.spring_damping.setZero();
  p.motor_viscous.setZero();
  p.motor_coulomb.setZero();
  FlexibleJointArm plant(links, p);
  Rng rng(3);
  PlantObservation obs(7);
  plant.reset(rng, mid_configuration(), obs);
  const double e0 = plant.energy();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  double lo = e0, hi = e0, swing_q = 0.0, pe_lo = 1e300, pe_hi = -1e300;
  kinematics::Data<double> data(plant.model());
  for (int step = 0; step < 2000; ++step) {
    plant.step_torque(zero);
    const double e = plant.energy();
    lo = std::min(lo, e);
    hi = std::max(hi, e);
    const double pe = kinematics::potential_energy(plant.model(), data, plant.state().q);
    pe_lo = std::min(pe_lo, pe);
    pe_hi = std::max(pe_hi, pe);
    swing_q = std::max(swing_q, (plant.state().q - mid_configuration()).cwiseAbs().maxCoeff());
  }
  // The rotors are unpowered, so the arm sags and swings on its springs: energy flows between
  // gravity, springs and motion (J), a real test of the integrator and not of a resting state.
  // Measured: 4.9e-5 J of drift over 2 s (77.75 J total).
  EXPECT_GT(swing_q, 0.05);
  EXPECT_GT(pe_hi - pe_lo, 1.0);
  EXPECT_LT(hi - lo, 2e-4) << "energy drifted from " << e0 << " to [" << lo << ", " << hi << "]";
}

TEST(FlexibleJointArm, ResetHoldsTheArmAgainstGravity) {
  FlexibleJointParams p = baxter_flexible_joint_params();
  p.encoder_noise = p.velocity_noise = 0.0;
  FlexibleJointArm plant(baxter_left(), p);
  Rng rng(1);
  PlantObservation obs(7);
  const Eigen::VectorXd q0 = mid_configuration();
  plant.reset(rng, q0, obs);
  EXPECT_TRUE(obs.q.isApprox(q0));
  EXPECT_TRUE(obs.has_effort);
  // The springs carry gravity: effort = K (θ − q) = g(q0), non-trivial at the shoulder pitch.
  kinematics::Data<double> data(plant.model());
  Eigen::VectorXd g(7);
  kinematics::gravity_torques(plant.model(), data, q0, g);
  EXPECT_TRUE(obs.effort.isApprox(g, 1e-9));
  EXPECT_GT(std::abs(g(1)), 10.0);
  // Commanding the start point keeps it there (up to the controller's model errors).
  for (int k = 0; k < 20; ++k) plant.command(q0, Eigen::VectorXd::Zero(7), obs);
  EXPECT_LT((obs.q - q0).cwiseAbs().maxCoeff(), 0.05);
}

TEST(FlexibleJointArm, SameSeedSameEpisodeAndTheSeedMatters) {
  FlexibleJointArm a(baxter_left(), baxter_flexible_joint_params());
  FlexibleJointArm b(baxter_left(), baxter_flexible_joint_params());
  Rng ra(11), rb(11), rc(12);
  Eigen::VectorXd ea, eb, ec;
  const double xa = track(a, ra, 2.0, &ea), xb = track(b, rb, 2.0, &eb);
  EXPECT_EQ(xa, xb);
  EXPECT_EQ(a.state().q, b.state().q);
  const double xc = track(b, rc, 2.0, &ec);
  EXPECT_NE(xa, xc);  // encoder noise differs
}

TEST(FlexibleJointArm, InverseDynamicsBeatsThePositionControllerAndErrorGrowsWithSpeed) {
  FlexibleJointParams id = baxter_flexible_joint_params(), pos = id;
  pos.controller = InnerController::kPosition;
  FlexibleJointArm a(baxter_left(), id), b(baxter_left(), pos);
  Rng r1(5), r2(5), r3(5);
  const double e_id = track(a, r1, 2.0), e_pos = track(b, r2, 2.0), e_id_slow = track(a, r3, 4.0);
  EXPECT_GT(e_pos, 1.5 * e_id);
  EXPECT_GT(e_id, e_id_slow);
  EXPECT_GT(e_id, 1e-3);  // a flexible arm does lag
}

TEST(FlexibleJointArm, AnUnknownPayloadIncreasesTheError) {
  const auto p = baxter_flexible_joint_params();
  FlexibleJointArm bare(baxter_left(), p), loaded(baxter_left(), p, Payload{1.1, "left_gripper", {0, 0, 0.05}});
  EXPECT_NEAR(loaded.model().total_mass() - bare.model().total_mass(), 1.1, 1e-12);
  EXPECT_DOUBLE_EQ(loaded.internal_model().total_mass(), bare.internal_model().total_mass());
  Rng r1(2), r2(2);
  Eigen::VectorXd j_bare, j_loaded;
  const double e_bare = track(bare, r1, 2.0, &j_bare), e_loaded = track(loaded, r2, 2.0, &j_loaded);
  EXPECT_GT(e_loaded, 1.2 * e_bare);
  EXPECT_GT(j_loaded(1), j_bare(1));  // the shoulder pitch carries the extra weight
}

TEST(FlexibleJointArm, LatencyDelaysTheResponse) {
  FlexibleJointParams fast = baxter_flexible_joint_params(), slow = fast;
  fast.latency_s = 0.0;
  slow.latency_s = 0.03;
  FlexibleJointArm a(baxter_left(), fast), b(baxter_left(), slow);
  Rng r1(4), r2(4);
  EXPECT_GT(track(b, r2, 2.0), track(a, r1, 2.0));
}

TEST(FlexibleJointArm, ClipsReferencesOutsideTheLimitsAndCountsThem) {
  FlexibleJointArm plant(baxter_left(), baxter_flexible_joint_params());
  Rng rng(1);
  PlantObservation obs(7);
  plant.reset(rng, mid_configuration(), obs);
  Eigen::VectorXd q = mid_configuration();
  q(3) = plant.model().upper_limits()(3) + 0.2;  // elbow beyond its limit
  plant.command(q, Eigen::VectorXd::Zero(7), obs);
  EXPECT_EQ(plant.clipped_references(), 1);
  plant.command(mid_configuration(), Eigen::VectorXd::Zero(7), obs);
  EXPECT_EQ(plant.clipped_references(), 1);
  plant.reset(rng, mid_configuration(), obs);
  EXPECT_EQ(plant.clipped_references(), 0);
}

TEST(FlexibleJointArm, CommandsAllocateNothing) {
  FlexibleJointArm plant(baxter_left(), baxter_flexible_joint_params());
  Rng rng(1);
  PlantObservation obs(7);
  const Eigen::VectorXd q = mid_configuration(), qd = Eigen::VectorXd::Constant(7, 0.1);
  plant.reset(rng, q, obs);
  test::AllocationCounter guard;
  plant.command(q, qd, obs);
  plant.command(q, qd, obs);
  EXPECT_EQ(guard.count(), 0u);
}

TEST(FlexibleJointArm, BadInputNamesWhatIsWrong) {
  auto p = baxter_flexible_joint_params();
  p.stiffness(2) = -1;
  EXPECT_THAT(test::error_message([&] { FlexibleJointArm(baxter_left(), p); }), HasSubstr("stiffness[2]"));
  p = baxter_flexible_joint_params();
  p.kp.resize(6);
  EXPECT_THAT(test::error_message([&] { FlexibleJointArm(baxter_left(), p); }), HasSubstr("kp has 6 entries"));
  p = baxter_flexible_joint_params();
  p.dt_s = 0.0505;
  EXPECT_THAT(test::error_message([&] { FlexibleJointArm(baxter_left(), p); }), HasSubstr("not a multiple"));
  p = baxter_flexible_joint_params();
  p.latency_s = 0.05;
  EXPECT_THAT(test::error_message([&] { FlexibleJointArm(baxter_left(), p); }), HasSubstr("latency_s"));
  EXPECT_THAT(test::error_message([&] { FlexibleJointArm(baxter_left(), baxter_flexible_joint_params(), Payload{1.0, "nowhere", {}}); }),
              HasSubstr("payload link 'nowhere'"));

  FlexibleJointArm plant(baxter_left(), baxter_flexible_joint_params());
  Rng rng(1);
  PlantObservation obs(7);
  Eigen::VectorXd q = mid_configuration();
  q(0) = 5.0;
  EXPECT_THAT(test::error_message([&] { plant.reset(rng, q, obs); }), HasSubstr("outside the limits of joint 'left_s0'"));
  plant.reset(rng, mid_configuration(), obs);
  q = mid_configuration();
  q(4) = std::nan("");
  EXPECT_THAT(test::error_message([&] { plant.command(q, Eigen::VectorXd::Zero(7), obs); }), HasSubstr("q_ref"));
  EXPECT_THAT(test::error_message([&] { plant.command(mid_configuration(), Eigen::VectorXd::Zero(6), obs); }),
              HasSubstr("qd_ref"));
  PlantObservation wrong(6);
  EXPECT_THAT(test::error_message([&] { plant.command(mid_configuration(), Eigen::VectorXd::Zero(7), wrong); }),
              HasSubstr("PlantObservation"));
}

TEST(FlexibleJointArm, UnstableGainsAreReportedAsDivergence) {
  auto p = baxter_flexible_joint_params();
  p.kp *= 40.0;  // far above the springs' stiffness: the link-side loop goes unstable
  p.kd.setZero();
  FlexibleJointArm plant(baxter_left(), p);
  Rng rng(1);
  EXPECT_THAT(test::error_message([&] { track(plant, rng, 20.0); }), HasSubstr("diverged"));
}

}  // namespace
}  // namespace motiongen::sim
