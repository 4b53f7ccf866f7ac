// Functional trajectories (ch. 2.5), execution on a Plant and the metrics (eq. 2.9-2.11).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_message.hpp"
#include "motiongen/kinematics/limits_file.hpp"
#include "motiongen/kinematics/urdf.hpp"
#include "motiongen/tracking/execution.hpp"
#include "motiongen/tracking/functional_trajectories.hpp"

namespace motiongen::tracking {
namespace {

using ::testing::HasSubstr;

const kinematics::Model<double>& baxter_left() {
  static const auto model = kinematics::chain_model(
      kinematics::with_acceleration_limits(
          kinematics::load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.urdf"),
          std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.limits"),
      "base", "left_gripper");
  return model;
}

auto always = [](const Eigen::VectorXd&) { return true; };

TEST(FunctionalTrajectories, WaypointsAreSeparatedInTheRegionAndReachedAndTheTimingKeepsTheLimits) {
  FunctionalTrajectoryGenerator gen(baxter_left(), {});
  const auto& opt = gen.options();
  Rng rng(1);
  kinematics::Data<double> data(baxter_left());
  const int tip = baxter_left().frame_index("left_gripper");
  int with_waypoints = 0;
  const int n = 30;
  for (int k = 0; k < n; ++k) {
    const double speed = std::vector<double>{0.6, 0.8, 1.0}[k % 3];
    const auto tr = gen.sample(rng, speed, always);
    ASSERT_GE(tr.points.size(), 2u);
    ASSERT_LE(tr.points.size(), 4u);
    with_waypoints += tr.points.size() > 2;
    for (std::size_t i = 0; i < tr.points.size(); ++i) {
      EXPECT_TRUE((tr.points[i].array() >= opt.region_min.array()).all() &&
                  (tr.points[i].array() <= opt.region_max.array()).all());
      for (std::size_t j = 0; j < i; ++j) EXPECT_GE((tr.points[i] - tr.points[j]).norm(), opt.min_separation);
    }
    const auto& R = tr.reference;
    EXPECT_NEAR(R.times()(1) - R.times()(0), opt.dt, 1e-12);
    // Start and goal: the tool is at the first and last point (IK tolerance 1e-4 per component).
    kinematics::forward_kinematics(baxter_left(), data, R.q().col(0));
    EXPECT_LT((kinematics::frame_pose(baxter_left(), data, tip).p - tr.points.front()).norm(), 1e-3);
    kinematics::forward_kinematics(baxter_left(), data, R.q().col(R.q().cols() - 1));
    EXPECT_LT((kinematics::frame_pose(baxter_left(), data, tip).p - tr.points.back()).norm(), 1e-3);
    EXPECT_LE(R.qd().cwiseAbs().maxCoeff(), speed + 1e-9);
    EXPECT_GT(R.qd().cwiseAbs().maxCoeff(), 0.5 * speed);  // it does move at about that speed
    EXPECT_LE(R.qdd().cwiseAbs().maxCoeff(), 1.0 + 1e-6);  // baxter.limits: 1 rad/s²
  }
  // About 60 % have extra waypoints (binomial, n = 30: 0.6 ± 0.27 at 3 sigma).
  EXPECT_GT(with_waypoints, 9);
  EXPECT_LT(with_waypoints, 27);
  EXPECT_EQ(gen.rejections().accepted, n);
}

TEST(FunctionalTrajectories, TheCallersCheckRejectsAndIsCounted) {
  FunctionalTrajectoryGenerator gen(baxter_left(), {});
  Rng rng(2);
  // Reject any trajectory whose elbow bends beyond 1.5 rad anywhere.
  const auto tr = gen.sample(rng, 1.0, [](const Eigen::VectorXd& q) { return q(3) < 1.5; });
  EXPECT_LT(tr.reference.q().row(3).maxCoeff(), 1.5);
  EXPECT_GT(gen.rejections().configuration, 0);
  EXPECT_GT(gen.rejections().ik_failed + gen.rejections().too_close + gen.rejections().configuration, 0);
}

TEST(FunctionalTrajectories, SameSeedSameTrajectory) {
  FunctionalTrajectoryGenerator a(baxter_left(), {}), b(baxter_left(), {});
  Rng ra(9), rb(9);
  EXPECT_EQ(a.sample(ra, 0.8, always).reference.q(), b.sample(rb, 0.8, always).reference.q());
}

TEST(FunctionalTrajectories, ErrorsNameTheProblem) {
  FunctionalTrajectoryOptions o;
  o.region_max.x() = o.region_min.x();
  EXPECT_THAT(test::error_message([&] { FunctionalTrajectoryGenerator(baxter_left(), o); }), HasSubstr("region_min"));
  const auto no_acc = kinematics::chain_model(
      kinematics::load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.urdf"), "base", "left_gripper");
  EXPECT_THAT(test::error_message([&] { FunctionalTrajectoryGenerator(no_acc, {}); }), HasSubstr("acceleration limit"));
  FunctionalTrajectoryGenerator gen(baxter_left(), {});
  Rng rng(1);
  EXPECT_THAT(test::error_message([&] { gen.sample(rng, 2.0, always); }), HasSubstr("exceeds the velocity limit"));
  FunctionalTrajectoryOptions few;
  few.max_draws = 3;
  FunctionalTrajectoryGenerator never(baxter_left(), few);
  EXPECT_THAT(test::error_message([&] { never.sample(rng, 1.0, [](const Eigen::VectorXd&) { return false; }); }),
              HasSubstr("no valid trajectory in 3 draws"));
}

// The caller's own tool points (the square of thesis fig. 2.8c): the tool passes through every
// corner (the arm stops there, so the nearest 50 ms sample is within a fraction of a millimetre).
TEST(FunctionalTrajectories, ThroughGivenPointsVisitsEveryPointInOrderWithinTheLimits) {
  FunctionalTrajectoryGenerator gen(baxter_left(), {});
  const Eigen::Vector3d c(0.6, 0.45, 0.0);  // a 30 cm square the tool reaches pointing down
  const std::vector<Eigen::Vector3d> square = {c + Eigen::Vector3d(-0.15, -0.15, 0), c + Eigen::Vector3d(0.15, -0.15, 0),
                                               c + Eigen::Vector3d(0.15, 0.15, 0), c + Eigen::Vector3d(-0.15, 0.15, 0),
                                               c + Eigen::Vector3d(-0.15, -0.15, 0)};
  const auto tr = gen.through(square, 0.8, always);
  const auto& R = tr.reference;
  kinematics::Data<double> data(baxter_left());
  const int tip = baxter_left().frame_index("left_gripper");
  Index last = -1;
  for (std::size_t k = 0; k < square.size(); ++k) {
    double best = 1e9;
    Index at = -1;
    for (Index t = last + 1; t < R.q().cols(); ++t) {
      kinematics::forward_kinematics(baxter_left(), data, R.q().col(t));
      const double d = (kinematics::frame_pose(baxter_left(), data, tip).p - square[k]).norm();
      if (d < best) best = d, at = t;
    }
    EXPECT_LT(best, 2e-3) << "corner " << k;
    EXPECT_GT(at, last) << "corner " << k << " visited out of order";
    last = at;
  }
  EXPECT_LE(R.qd().cwiseAbs().maxCoeff(), 0.8 + 1e-9);
  EXPECT_LE(R.qdd().cwiseAbs().maxCoeff(), 1.0 + 1e-6);
  EXPECT_EQ(gen.rejections().accepted + gen.rejections().total_rejected(), 0);  // not a draw
  // The same points and seed give the same trajectory.
  EXPECT_EQ(gen.through(square, 0.8, always).reference.q(), R.q());
}

TEST(FunctionalTrajectories, ThroughNamesWhatFails) {
  FunctionalTrajectoryGenerator gen(baxter_left(), {});
  const Eigen::Vector3d a(0.6, 0.3, 0.0), far(3.0, 0.0, 0.0);
  EXPECT_THAT(test::error_message([&] { gen.through({a, far}, 1.0, always); }), HasSubstr("IK did not reach point 1"));
  EXPECT_THAT(test::error_message([&] { gen.through({a}, 1.0, always); }), HasSubstr("at least 2 points"));
  EXPECT_THAT(test::error_message([&] { gen.through({a, Eigen::Vector3d(NAN, 0, 0)}, 1.0, always); }),
              HasSubstr("point 1 is not finite"));
  EXPECT_THAT(test::error_message([&] { gen.through({a, a + Eigen::Vector3d(0, 0.2, 0)}, 2.0, always); }),
              HasSubstr("exceeds the velocity limit"));
  EXPECT_THAT(test::error_message([&] {
                gen.through({a, a + Eigen::Vector3d(0, 0.2, 0)}, 1.0, [](const Eigen::VectorXd&) { return false; });
              }),
              HasSubstr("the caller's check rejects the configuration at sample 0"));
}

// A plant that lands exactly on each reference one period late (q) and reports qd as sent.
class DelayPlant {
 public:
  Index dof() const { return 2; }
  double dt() const { return 0.05; }
  void reset(Rng&, const PlantVector& q0, PlantObservation& obs) {
    last_ = q0;
    obs.q = q0;
    obs.qd.setZero();
  }
  void command(const PlantVector& q, const PlantVector& qd, PlantObservation& obs) {
    obs.q = last_;
    obs.qd = qd;
    last_ = q;
  }

 private:
  Eigen::VectorXd last_;
};
static_assert(Plant<DelayPlant>);

TEST(Execution, MetricsMatchHandComputedValuesAndTheExtraTimeCountsPeriods) {
  // Reference: joint 0 goes 0, 0.1, 0.3; joint 1 stays at 1.
  Eigen::MatrixXd q_r(2, 3), qd_r(2, 3);
  q_r << 0, 0.1, 0.3, 1, 1, 1;
  qd_r << 0, 2, 4, 0, 0, 0;
  DelayPlant plant;
  Rng rng(1);
  PlantObservation obs(2);
  Execution ex;
  execute(plant, rng, q_r, q_r, qd_r, {}, ex, obs);
  // Observed q lags one period: 0, 0, 0.1; then one extra command reaches 0.3.
  EXPECT_DOUBLE_EQ(ex.q(0, 2), 0.1);
  EXPECT_TRUE(ex.reached_goal);
  EXPECT_NEAR(ex.extra_time_s, 0.05, 1e-12);
  const auto e = joint_errors(q_r, qd_r, ex.q, ex.qd);
  // e_q = (0 + 0.1 + 0.2) / 3; e_qd = 0 (qd echoed).
  EXPECT_NEAR(e.joint_pos, 0.1, 1e-12);
  EXPECT_NEAR(e.per_joint_pos(0), 0.1, 1e-12);
  EXPECT_NEAR(e.per_joint_pos(1), 0.0, 1e-12);
  EXPECT_NEAR(e.joint_vel, 0.0, 1e-12);
  Eigen::MatrixXd qd_o = qd_r;
  qd_o(1, 1) = 0.3;
  EXPECT_NEAR(joint_errors(q_r, qd_r, ex.q, qd_o).joint_vel, 0.1, 1e-12);
}

TEST(Execution, TheExtraTimeHoldsTheGoalNotTheLastCorrectedCommand) {
  Eigen::MatrixXd q_r(2, 3), qd_r = Eigen::MatrixXd::Zero(2, 3);
  q_r << 0, 0.1, 0.3, 1, 1, 1;
  Eigen::MatrixXd q_c = q_r;
  q_c(0, 2) = 0.35;  // a correction that overshoots the goal by 0.05 rad
  DelayPlant plant;
  Rng rng(1);
  PlantObservation obs(2);
  Execution ex;
  execute(plant, rng, q_r, q_c, qd_r, {}, ex, obs);
  EXPECT_TRUE(ex.reached_goal);  // holding 0.35 would never come within 0.01 rad of 0.3
  EXPECT_NEAR(ex.extra_time_s, 0.10, 1e-12);  // 0.35 arrives, then the goal one period later
}

TEST(Execution, EefErrorIsTheMeanToolDistance) {
  const auto& m = baxter_left();
  kinematics::Data<double> data(m);
  const int tip = m.frame_index("left_gripper");
  Eigen::MatrixXd q_r = Eigen::MatrixXd::Zero(7, 2), q_o = q_r;
  q_r(3, 0) = q_r(3, 1) = q_o(3, 0) = 1.0;
  q_o(3, 1) = 1.1;
  kinematics::forward_kinematics(m, data, q_r.col(1));
  const Eigen::Vector3d a = kinematics::frame_pose(m, data, tip).p;
  kinematics::forward_kinematics(m, data, q_o.col(1));
  const Eigen::Vector3d b = kinematics::frame_pose(m, data, tip).p;
  EXPECT_NEAR(eef_error(m, data, tip, q_r, q_o), 0.5 * (a - b).norm(), 1e-12);
  EXPECT_GT((a - b).norm(), 0.01);
}

TEST(Execution, WrongShapesAreErrors) {
  DelayPlant plant;
  Rng rng(1);
  PlantObservation obs(2);
  Execution ex;
  Eigen::MatrixXd q(2, 3), bad(2, 2);
  q.setZero();
  bad.setZero();
  EXPECT_THAT(test::error_message([&] { execute(plant, rng, q, bad, q, {}, ex, obs); }), HasSubstr("commands must be 2 x 3"));
  EXPECT_THAT(test::error_message([&] { joint_errors(q, q, bad, bad); }), HasSubstr("dof x N"));
}

}  // namespace
}  // namespace motiongen::tracking
