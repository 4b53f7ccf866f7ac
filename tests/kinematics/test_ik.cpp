// SDLS inverse kinematics (Buss & Kim 2005) on every example arm: success rate on random
// reachable targets (checked independently: FK of the answer and the joint limits), warm starts,
// unreachable targets, determinism, the DLS and pseudo-inverse variants, bad input, no allocation.
// Iteration budgets only: a time budget would make the tests flaky under sanitizers.
#include <algorithm>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/kinematics/ik.hpp"
#include "motiongen/kinematics/urdf.hpp"

using namespace motiongen;
using namespace motiongen::kinematics;
using ::testing::HasSubstr;

namespace {

struct ArmCase {
  std::string urdf, base, tip;
  std::vector<std::pair<std::string, double>> locked;
};

void PrintTo(const ArmCase& c, std::ostream* os) { *os << c.urdf << " " << c.base << " -> " << c.tip; }

Model<double> load(const ArmCase& c) {
  auto m = load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/" + c.urdf);
  if (!c.locked.empty()) m = ModelBuilder<double>(m).lock_joints(c.locked).build();
  return m;
}

Eigen::VectorXd random_chain_q(const Model<double>& m, const Chain& chain, const Eigen::VectorXd& base, Rng& rng) {
  Eigen::VectorXd q = base;
  for (int i : chain.q_indices) {
    const auto& l = m.limits(i);
    q(i) = (std::isfinite(l.lower) && std::isfinite(l.upper)) ? rng.uniform(l.lower, l.upper) : rng.uniform(-M_PI, M_PI);
  }
  return q;
}

// Independent check of an answer: FK, the error of every component, and the limits.
bool solves(const Model<double>& m, Data<double>& d, const Chain& chain, const IkTarget<double>& t,
            const Eigen::VectorXd& q, double tol) {
  forward_kinematics(m, d, q);
  const Pose<double>& X = d.X_W_frame[static_cast<std::size_t>(chain.tip_frame)];
  const Vector6<double> e = pose_error(t.p, t.R, X.p, X.R);
  for (int i = 0; i < m.nq(); ++i)
    if (q(i) < m.limits(i).lower || q(i) > m.limits(i).upper) return false;
  return e.cwiseAbs().maxCoeff() < tol;
}

class IkArms : public ::testing::TestWithParam<ArmCase> {};

TEST_P(IkArms, SolvesAtLeast99PercentOfRandomReachableTargets) {
  const Model<double> m = load(GetParam());
  Data<double> data(m), check_data(m);
  const Chain chain = make_chain(m, GetParam().base, GetParam().tip);
  const Eigen::VectorXd mid = m.neutral_configuration();
  IkOptions<double> opt;
  opt.restarts = 50;
  opt.max_iterations = 3000;
  opt.seed = 5;
  IkResult<double> res(m);
  Rng rng(31);
  int solved = 0, claimed = 0;
  const int n = 1000;
  long iterations = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd q_goal = random_chain_q(m, chain, mid, rng);
    forward_kinematics(m, check_data, q_goal);
    const auto target = IkTarget<double>::from_pose(check_data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)]);
    sdls_solve(m, data, chain, target, mid, opt, res);
    claimed += res.converged;
    const bool ok = solves(m, check_data, chain, target, res.q, 1e-5);
    solved += ok;
    iterations += res.iterations;
    if (res.converged) {
      EXPECT_TRUE(ok) << "claimed convergence that FK does not confirm";
    }
  }
  RecordProperty("solve_rate", std::to_string(double(solved) / n));
  EXPECT_GE(solved, 990) << "solved " << solved << " of " << n << ", mean iterations " << double(iterations) / n;
  EXPECT_EQ(solved, claimed);
}

TEST_P(IkArms, WarmStartFromANearbySeedConvergesInAFewIterations) {
  const Model<double> m = load(GetParam());
  Data<double> data(m), check_data(m);
  const Chain chain = make_chain(m, GetParam().base, GetParam().tip);
  IkResult<double> res(m);
  IkOptions<double> opt;  // restarts = 0: deterministic in the seed
  Rng rng(32);
  std::vector<int> iterations;
  for (int k = 0; k < 50; ++k) {
    // Stay away from the limits so that the nearby seed is in range.
    Eigen::VectorXd q_goal = random_chain_q(m, chain, m.neutral_configuration(), rng);
    for (int i : chain.q_indices) q_goal(i) = 0.8 * q_goal(i) + 0.2 * m.neutral_configuration()(i);
    forward_kinematics(m, check_data, q_goal);
    const auto target = IkTarget<double>::from_pose(check_data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)]);
    Eigen::VectorXd seed = q_goal;
    for (int i : chain.q_indices) seed(i) += rng.uniform(-0.02, 0.02);
    sdls_solve(m, data, chain, target, seed, opt, res);
    EXPECT_TRUE(res.converged);
    EXPECT_TRUE(solves(m, check_data, chain, target, res.q, 1e-5));
    iterations.push_back(res.iterations);
  }
  // Newton-like near the solution; SDLS damps near-singular directions on purpose, so a few
  // configurations close to a singularity take longer.
  std::sort(iterations.begin(), iterations.end());
  EXPECT_LE(iterations[iterations.size() / 2], 5) << "median";
  EXPECT_LE(iterations.back(), 40) << "max";
}

INSTANTIATE_TEST_SUITE_P(
    Arms, IkArms,
    ::testing::Values(ArmCase{"baxter/baxter.urdf", "base", "left_hand", {}},
                      ArmCase{"baxter/baxter.urdf", "base", "right_hand", {}},
                      ArmCase{"centauro/centauro.urdf", "torso_2", "arm1_7", {{"torso_yaw", 0.0}}},
                      ArmCase{"centauro/centauro.urdf", "torso_2", "arm2_7", {{"torso_yaw", 0.0}}},
                      ArmCase{"ur5e_sih/ur5e_sih.urdf", "base_link", "tool0", {}}),
    [](const auto& info) {
      std::string s = info.param.urdf.substr(0, info.param.urdf.find('/')) + "_" + info.param.tip;
      return s;
    });

const ArmCase kBaxterLeft{"baxter/baxter.urdf", "base", "left_hand", {}};

TEST(Ik, UnreachableTargetReturnsTheBestConfigurationAndSaysSo) {
  const Model<double> m = load(kBaxterLeft);
  Data<double> data(m);
  const Chain chain = make_chain(m, "base", "left_hand");
  const Eigen::VectorXd seed = m.neutral_configuration();
  forward_kinematics(m, data, seed);
  const Pose<double> X0 = data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)];
  IkTarget<double> t = IkTarget<double>::from_pose(X0);
  t.p += Eigen::Vector3d(3.0, 0, 0);  // 3 m further than the arm reaches
  IkOptions<double> opt;
  opt.max_iterations = 200;
  IkResult<double> res(m);
  sdls_solve(m, data, chain, t, seed, opt, res);
  EXPECT_FALSE(res.converged);
  EXPECT_NE(res.status, IkStatus::kConverged);
  EXPECT_LT(res.position_error, 3.0);  // it moved towards the target
  EXPECT_GT(res.position_error, 1.0);
  // The returned configuration is the one whose error is reported.
  forward_kinematics(m, data, res.q);
  const Pose<double>& X = data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)];
  EXPECT_NEAR((t.p - X.p).norm(), res.position_error, 1e-12);
  for (int i = 0; i < m.nq(); ++i) {
    EXPECT_GE(res.q(i), m.limits(i).lower);
    EXPECT_LE(res.q(i), m.limits(i).upper);
  }
}

TEST(Ik, IsDeterministicWithoutRestartsAndSeededWithThem) {
  const Model<double> m = load(kBaxterLeft);
  Data<double> data(m);
  const Chain chain = make_chain(m, "base", "left_hand");
  Rng rng(33);
  const Eigen::VectorXd q_goal = random_chain_q(m, chain, m.neutral_configuration(), rng);
  forward_kinematics(m, data, q_goal);
  const auto t = IkTarget<double>::from_pose(data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)]);
  for (int restarts : {0, 10}) {
    IkOptions<double> opt;
    opt.restarts = restarts;
    opt.seed = 9;
    IkResult<double> a(m), b(m);
    sdls_solve(m, data, chain, t, m.neutral_configuration(), opt, a);
    sdls_solve(m, data, chain, t, m.neutral_configuration(), opt, b);
    EXPECT_EQ(a.q, b.q);
    EXPECT_EQ(a.iterations, b.iterations);
  }
}

TEST(Ik, StepReducesTheErrorAndVariantsConvergeFromNearby) {
  const Model<double> m = load(kBaxterLeft);
  Data<double> data(m);
  const Chain chain = make_chain(m, "base", "left_hand");
  Rng rng(34);
  Eigen::VectorXd q_goal = m.neutral_configuration();
  for (int i : chain.q_indices) q_goal(i) += rng.uniform(-0.3, 0.3);
  forward_kinematics(m, data, q_goal);
  const auto t = IkTarget<double>::from_pose(data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)]);
  for (IkMethod method : {IkMethod::kSdls, IkMethod::kDls, IkMethod::kPseudoInverse}) {
    IkOptions<double> opt;
    opt.method = method;
    opt.max_iterations = 2000;
    IkResult<double> res(m);
    Eigen::VectorXd q = m.neutral_configuration();
    forward_kinematics(m, data, q);
    const double e0 = (t.p - data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)].p).norm();
    sdls_step(m, data, chain, t, q, opt, res);
    forward_kinematics(m, data, q);
    EXPECT_LT((t.p - data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)].p).norm(), e0) << to_string(method);
    sdls_solve(m, data, chain, t, m.neutral_configuration(), opt, res);
    EXPECT_TRUE(res.converged) << to_string(method) << ": " << to_string(res.status) << " after " << res.iterations;
  }
}

TEST(Ik, PositionOnlyTargets) {
  const Model<double> m = load(kBaxterLeft);
  Data<double> data(m);
  const Chain chain = make_chain(m, "base", "left_hand");
  Rng rng(35);
  const Eigen::VectorXd q_goal = random_chain_q(m, chain, m.neutral_configuration(), rng);
  forward_kinematics(m, data, q_goal);
  IkTarget<double> t = IkTarget<double>::from_pose(data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)]);
  t.orientation_weight = 0;
  t.R = Eigen::Matrix3d::Identity();  // ignored
  IkOptions<double> opt;
  opt.restarts = 10;
  IkResult<double> res(m);
  sdls_solve(m, data, chain, t, m.neutral_configuration(), opt, res);
  EXPECT_TRUE(res.converged);
  EXPECT_LT(res.position_error, 2e-5);
}

TEST(Ik, SolveAndStepDoNotAllocate) {
  const Model<double> m = load(kBaxterLeft);
  Data<double> data(m);
  const Chain chain = make_chain(m, "base", "left_hand");
  Rng rng(36);
  const Eigen::VectorXd q_goal = random_chain_q(m, chain, m.neutral_configuration(), rng);
  forward_kinematics(m, data, q_goal);
  const auto t = IkTarget<double>::from_pose(data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)]);
  IkOptions<double> opt;
  opt.restarts = 5;
  IkResult<double> res(m);
  Eigen::VectorXd q = m.neutral_configuration();
  const Eigen::VectorXd seed = m.neutral_configuration();
  test::AllocationCounter guard;
  sdls_solve(m, data, chain, t, seed, opt, res);
  sdls_step(m, data, chain, t, q, opt, res);
  EXPECT_EQ(guard.count(), 0u);
}

TEST(Ik, BadInputIsAnError) {
  const Model<double> m = load(kBaxterLeft);
  Data<double> data(m);
  const Chain chain = make_chain(m, "base", "left_hand");
  IkResult<double> res(m);
  IkOptions<double> opt;
  const Eigen::VectorXd seed = m.neutral_configuration();
  IkTarget<double> t;
  t.p << 0.5, 0.5, 0.2;
  EXPECT_THAT([&] { sdls_solve(m, data, chain, t, Eigen::VectorXd::Zero(3), opt, res); },
              testing::ThrowsMessage<Error>(HasSubstr("sdls_solve: q_seed: expected size 14, got 3")));
  IkTarget<double> nan_t = t;
  nan_t.p(1) = std::nan("");
  EXPECT_THAT([&] { sdls_solve(m, data, chain, nan_t, seed, opt, res); },
              testing::ThrowsMessage<Error>(HasSubstr("target position: entry 1 is nan")));
  IkTarget<double> bad_R = t;
  bad_R.R(0, 0) = 2;
  EXPECT_THAT([&] { sdls_solve(m, data, chain, bad_R, seed, opt, res); },
              testing::ThrowsMessage<Error>(HasSubstr("not a rotation matrix")));
  Eigen::VectorXd outside = seed;
  outside(m.joint_index("left_e1")) = 3.0;
  EXPECT_THAT([&] { sdls_solve(m, data, chain, t, outside, opt, res); },
              testing::ThrowsMessage<Error>(HasSubstr("seed of joint 'left_e1' (3) is outside its limits")));
  IkOptions<double> bad_opt;
  bad_opt.max_iterations = 0;
  EXPECT_THAT([&] { sdls_solve(m, data, chain, t, seed, bad_opt, res); },
              testing::ThrowsMessage<Error>(HasSubstr("max_iterations must be >= 1")));
  const Model<double> other = load(ArmCase{"ur5e_sih/ur5e_sih.urdf", "base_link", "tool0", {}});
  const Chain other_chain = make_chain(other, "base_link", "tool0");
  EXPECT_THAT([&] { sdls_solve(m, data, other_chain, t, seed, opt, res); },
              testing::ThrowsMessage<Error>(HasSubstr("made for another model")));
}

}  // namespace
