// Inverse kinematics on every example arm, for Levenberg-Marquardt (the default) and SDLS (Buss &
// Kim 2005): success rate on random reachable targets (checked independently: FK of the answer and
// the joint limits) and the mean iteration count of the TRAC-IK-style protocol, warm starts,
// unreachable targets, determinism, the LM and DLS steps against an independent SVD, joint limits
// held by the active set, the pseudo-inverse variant, bad input, no allocation. Iteration budgets
// only: a time budget would make the tests flaky under sanitizers.
#include <algorithm>
#include <tuple>

#include <Eigen/SVD>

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

Vector6<double> tip_error(const Data<double>& d, const Chain& chain, const IkTarget<double>& t) {
  const Pose<double>& X = d.X_W_frame[static_cast<std::size_t>(chain.tip_frame)];
  return pose_error(t.p, t.R, X.p, X.R);
}

class IkArms : public ::testing::TestWithParam<std::tuple<ArmCase, IkMethod>> {
 protected:
  const ArmCase& arm() const { return std::get<0>(GetParam()); }
  IkMethod method() const { return std::get<1>(GetParam()); }
};

TEST_P(IkArms, SolvesAtLeast99PercentOfRandomReachableTargets) {
  const Model<double> m = load(arm());
  Data<double> data(m), check_data(m);
  const Chain chain = make_chain(m, arm().base, arm().tip);
  const Eigen::VectorXd mid = m.neutral_configuration();
  IkOptions<double> opt;
  opt.method = method();
  opt.restarts = 50;
  opt.max_iterations = 3000;
  opt.seed = 5;
  IkResult<double> res(m);
  IkWorkspace<double> ws(m);
  Rng rng(31);
  int solved = 0, claimed = 0;
  const int n = 1000;
  long iterations = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd q_goal = random_chain_q(m, chain, mid, rng);
    forward_kinematics(m, check_data, q_goal);
    const auto target = IkTarget<double>::from_pose(check_data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)]);
    solve_ik(m, data, chain, target, mid, opt, ws, res);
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
  const Model<double> m = load(arm());
  Data<double> data(m), check_data(m);
  const Chain chain = make_chain(m, arm().base, arm().tip);
  IkResult<double> res(m);
  IkWorkspace<double> ws(m);
  IkOptions<double> opt;  // restarts = 0: deterministic in the seed
  opt.method = method();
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
    solve_ik(m, data, chain, target, seed, opt, ws, res);
    EXPECT_TRUE(res.converged);
    EXPECT_TRUE(solves(m, check_data, chain, target, res.q, 1e-5));
    iterations.push_back(res.iterations);
  }
  // Newton-like near the solution (LM's damping vanishes with the error); SDLS damps near-singular
  // directions on purpose, so a few configurations close to a singularity take longer.
  std::sort(iterations.begin(), iterations.end());
  EXPECT_LE(iterations[iterations.size() / 2], 5) << "median";
  EXPECT_LE(iterations.back(), 40) << "max";
}

// The TRAC-IK protocol in iterations (its time budget replaced by an iteration budget, so the
// test is finite and deterministic): 300 targets, seed midway between the limits, seeded
// restarts. The bounds are ~2x the measured means (LM ~11-15, SDLS ~70-90 on 10,000 targets).
TEST_P(IkArms, ProtocolMeanIterationsStayLow) {
  const Model<double> m = load(arm());
  Data<double> data(m), check_data(m);
  const Chain chain = make_chain(m, arm().base, arm().tip);
  const Eigen::VectorXd mid = m.neutral_configuration();
  IkOptions<double> opt;
  opt.method = method();
  opt.restarts = 1000;
  opt.max_iterations = 5000;
  opt.seed = 1;
  IkResult<double> res(m);
  IkWorkspace<double> ws(m);
  Rng rng(37);
  const int n = 300;
  long iterations = 0;
  int solved = 0;
  for (int k = 0; k < n; ++k) {
    forward_kinematics(m, check_data, random_chain_q(m, chain, mid, rng));
    const auto target = IkTarget<double>::from_pose(check_data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)]);
    solve_ik(m, data, chain, target, mid, opt, ws, res);
    iterations += res.iterations;
    solved += solves(m, check_data, chain, target, res.q, 1e-5);
  }
  EXPECT_EQ(solved, n);
  EXPECT_LE(double(iterations) / n, method() == IkMethod::kSdls ? 200.0 : 30.0);
}

INSTANTIATE_TEST_SUITE_P(
    Arms, IkArms,
    ::testing::Combine(::testing::Values(ArmCase{"baxter/baxter.urdf", "base", "left_hand", {}},
                                         ArmCase{"baxter/baxter.urdf", "base", "right_hand", {}},
                                         ArmCase{"centauro/centauro.urdf", "torso_2", "arm1_7", {{"torso_yaw", 0.0}}},
                                         ArmCase{"centauro/centauro.urdf", "torso_2", "arm2_7", {{"torso_yaw", 0.0}}},
                                         ArmCase{"ur5e_sih/ur5e_sih.urdf", "base_link", "tool0", {}}),
                       ::testing::Values(IkMethod::kLevenbergMarquardt, IkMethod::kSdls)),
    [](const auto& info) {
      const ArmCase& c = std::get<0>(info.param);
      return c.urdf.substr(0, c.urdf.find('/')) + "_" + c.tip +
             (std::get<1>(info.param) == IkMethod::kSdls ? "_sdls" : "_lm");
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
  for (IkMethod method : {IkMethod::kLevenbergMarquardt, IkMethod::kSdls}) {
    SCOPED_TRACE(to_string(method));
    IkOptions<double> opt;
    opt.method = method;
    opt.max_iterations = 200;
    IkResult<double> res(m);
    IkWorkspace<double> ws(m);
    solve_ik(m, data, chain, t, seed, opt, ws, res);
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
}

TEST(Ik, IsDeterministicWithoutRestartsAndSeededWithThem) {
  const Model<double> m = load(kBaxterLeft);
  Data<double> data(m);
  const Chain chain = make_chain(m, "base", "left_hand");
  Rng rng(33);
  const Eigen::VectorXd q_goal = random_chain_q(m, chain, m.neutral_configuration(), rng);
  forward_kinematics(m, data, q_goal);
  const auto t = IkTarget<double>::from_pose(data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)]);
  for (IkMethod method : {IkMethod::kLevenbergMarquardt, IkMethod::kSdls}) {
    for (int restarts : {0, 10}) {
      IkOptions<double> opt;
      opt.method = method;
      opt.restarts = restarts;
      opt.seed = 9;
      IkResult<double> a(m), b(m);
      IkWorkspace<double> ws(m);
      solve_ik(m, data, chain, t, m.neutral_configuration(), opt, ws, a);
      solve_ik(m, data, chain, t, m.neutral_configuration(), opt, ws, b);
      EXPECT_EQ(a.q, b.q) << to_string(method);
      EXPECT_EQ(a.iterations, b.iterations) << to_string(method);
    }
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
  for (IkMethod method : {IkMethod::kLevenbergMarquardt, IkMethod::kSdls, IkMethod::kDls, IkMethod::kPseudoInverse}) {
    IkOptions<double> opt;
    opt.method = method;
    opt.max_iterations = 2000;
    IkResult<double> res(m);
    IkWorkspace<double> ws(m);
    Eigen::VectorXd q = m.neutral_configuration();
    forward_kinematics(m, data, q);
    const double e0 = (t.p - data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)].p).norm();
    ik_step(m, data, chain, t, q, opt, ws);
    forward_kinematics(m, data, q);
    EXPECT_LT((t.p - data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)].p).norm(), e0) << to_string(method);
    solve_ik(m, data, chain, t, m.neutral_configuration(), opt, ws, res);
    EXPECT_TRUE(res.converged) << to_string(method) << ": " << to_string(res.status) << " after " << res.iterations;
  }
}

// The LM and DLS steps (6 x 6 Cholesky in task space) against the joint-space formula
// (Jᵀ J + λ I)⁻¹ Jᵀ e_w from an independent SVD of J, away from the limits.
TEST(Ik, DampedStepsMatchAnIndependentSvd) {
  const Model<double> m = load(kBaxterLeft);
  Data<double> data(m);
  const Chain chain = make_chain(m, "base", "left_hand");
  Rng rng(38);
  Eigen::VectorXd q = m.neutral_configuration();
  for (int i : chain.q_indices) q(i) += rng.uniform(-0.3, 0.3);
  Eigen::VectorXd q_goal = q;
  for (int i : chain.q_indices) q_goal(i) += rng.uniform(-0.1, 0.1);
  forward_kinematics(m, data, q_goal);
  const auto t = IkTarget<double>::from_pose(data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)]);
  forward_kinematics(m, data, q);
  Eigen::MatrixXd J(6, chain.size());
  chain_jacobian(m, data, chain, J);
  const Pose<double>& X = data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)];
  const Vector6<double> e = pose_error(t.p, t.R, X.p, X.R);  // small: no target clamping
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  for (IkMethod method : {IkMethod::kLevenbergMarquardt, IkMethod::kDls}) {
    IkOptions<double> opt;
    opt.method = method;
    const double lambda = method == IkMethod::kDls ? opt.dls_lambda * opt.dls_lambda
                                                   : opt.lm_error_damping * 0.5 * e.squaredNorm() + opt.lm_bias_damping;
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(chain.size());
    for (int i = 0; i < svd.singularValues().size(); ++i) {
      const double s = svd.singularValues()(i);
      expected += s / (s * s + lambda) * svd.matrixU().col(i).dot(e) * svd.matrixV().col(i);
    }
    ASSERT_LT(expected.cwiseAbs().maxCoeff(), opt.max_dls_step);  // not clamped
    IkResult<double> res(m);
    IkWorkspace<double> ws(m);
    const Vector6<double> e_step = ik_step_direction(m, data, chain, t, q, opt, ws);
    EXPECT_LT((e_step - e).norm(), 1e-15);
    EXPECT_LT((ws.dq.head(chain.size()) - expected).norm(), 1e-9 * expected.norm()) << to_string(method);
  }
}

// A joint on its limit whose step points out of it is held (the step is recomputed without it)
// rather than projected: no projection, the joint stays, the error still falls.
TEST(Ik, JointsOnALimitPushedOutwardAreHeld) {
  const Model<double> m = load(kBaxterLeft);
  Data<double> data(m);
  const Chain chain = make_chain(m, "base", "left_hand");
  const int j = m.joint_index("left_s0");
  Eigen::VectorXd q = m.neutral_configuration();
  q(j) = m.limits(j).lower;
  Eigen::VectorXd q_goal = q;
  q_goal(j) -= 0.2;  // beyond the limit: the target pulls joint j outward
  for (int i : chain.q_indices)
    if (i != j) q_goal(i) += 0.05;
  Data<double> goal_data(m);
  forward_kinematics(m, goal_data, q_goal);
  const auto t = IkTarget<double>::from_pose(goal_data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)]);
  for (IkMethod method : {IkMethod::kLevenbergMarquardt, IkMethod::kSdls, IkMethod::kDls, IkMethod::kPseudoInverse}) {
    IkOptions<double> opt;
    opt.method = method;
    IkResult<double> res(m);
    IkWorkspace<double> ws(m);
    Eigen::VectorXd q1 = q;
    forward_kinematics(m, data, q1);
    const double e0 = tip_error(data, chain, t).norm();
    EXPECT_EQ(ik_step(m, data, chain, t, q1, opt, ws), 0) << to_string(method);
    EXPECT_EQ(q1(j), m.limits(j).lower) << to_string(method);
    forward_kinematics(m, data, q1);
    const double e1 = tip_error(data, chain, t).norm();
    EXPECT_LT(e1, e0) << to_string(method);
  }
}

// The workspace is scratch only, carrying nothing from one solve to the next: one workspace
// shared by both arms' alternating solves gives what a fresh workspace gives.
TEST(Ik, OneWorkspaceServesSeveralChains) {
  const Model<double> m = load(kBaxterLeft);
  Data<double> data(m);
  const Chain left = make_chain(m, "base", "left_hand"), right = make_chain(m, "base", "right_hand");
  Rng rng(39);
  IkWorkspace<double> shared(m);
  IkOptions<double> opt;
  opt.restarts = 5;
  for (int k = 0; k < 5; ++k) {
    for (const Chain* chain : {&left, &right}) {
      forward_kinematics(m, data, random_chain_q(m, *chain, m.neutral_configuration(), rng));
      const auto t = IkTarget<double>::from_pose(data.X_W_frame[static_cast<std::size_t>(chain->tip_frame)]);
      IkResult<double> a(m), b(m);
      IkWorkspace<double> fresh(m);
      solve_ik(m, data, *chain, t, m.neutral_configuration(), opt, shared, a);
      solve_ik(m, data, *chain, t, m.neutral_configuration(), opt, fresh, b);
      // Not bit for bit: Eigen's vectorized reductions depend on the buffers' alignment.
      EXPECT_LT((a.q - b.q).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_EQ(a.iterations, b.iterations);
      EXPECT_EQ(a.converged, b.converged);
    }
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
  IkWorkspace<double> ws(m);
  solve_ik(m, data, chain, t, m.neutral_configuration(), opt, ws, res);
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
  IkResult<double> res(m);
  IkWorkspace<double> ws(m);
  Eigen::VectorXd seed = m.neutral_configuration();
  seed(m.joint_index("left_s1")) = m.limits(m.joint_index("left_s1")).lower;  // the active set too
  Eigen::VectorXd q = seed;
  for (IkMethod method : {IkMethod::kLevenbergMarquardt, IkMethod::kSdls, IkMethod::kDls, IkMethod::kPseudoInverse}) {
    IkOptions<double> opt;
    opt.method = method;
    opt.restarts = 5;
    test::AllocationCounter guard;
    solve_ik(m, data, chain, t, seed, opt, ws, res);
    ik_step(m, data, chain, t, q, opt, ws);
    EXPECT_EQ(guard.count(), 0u) << to_string(method);
  }
}

TEST(Ik, BadInputIsAnError) {
  const Model<double> m = load(kBaxterLeft);
  Data<double> data(m);
  const Chain chain = make_chain(m, "base", "left_hand");
  IkResult<double> res(m);
  IkWorkspace<double> ws(m);
  IkOptions<double> opt;
  const Eigen::VectorXd seed = m.neutral_configuration();
  IkTarget<double> t;
  t.p << 0.5, 0.5, 0.2;
  EXPECT_THAT([&] { solve_ik(m, data, chain, t, Eigen::VectorXd::Zero(3), opt, ws, res); },
              testing::ThrowsMessage<Error>(HasSubstr("solve_ik: q_seed: expected size 14, got 3")));
  IkTarget<double> nan_t = t;
  nan_t.p(1) = std::nan("");
  EXPECT_THAT([&] { solve_ik(m, data, chain, nan_t, seed, opt, ws, res); },
              testing::ThrowsMessage<Error>(HasSubstr("target position: entry 1 is nan")));
  IkTarget<double> bad_R = t;
  bad_R.R(0, 0) = 2;
  EXPECT_THAT([&] { solve_ik(m, data, chain, bad_R, seed, opt, ws, res); },
              testing::ThrowsMessage<Error>(HasSubstr("not a rotation matrix")));
  Eigen::VectorXd outside = seed;
  outside(m.joint_index("left_e1")) = 3.0;
  EXPECT_THAT([&] { solve_ik(m, data, chain, t, outside, opt, ws, res); },
              testing::ThrowsMessage<Error>(HasSubstr("seed of joint 'left_e1' (3) is outside its limits")));
  IkOptions<double> bad_opt;
  bad_opt.max_iterations = 0;
  EXPECT_THAT([&] { solve_ik(m, data, chain, t, seed, bad_opt, ws, res); },
              testing::ThrowsMessage<Error>(HasSubstr("max_iterations must be >= 1")));
  IkOptions<double> bad_lm = opt;
  bad_lm.lm_bias_damping = 0;
  EXPECT_THAT([&] { solve_ik(m, data, chain, t, seed, bad_lm, ws, res); },
              testing::ThrowsMessage<Error>(HasSubstr("lm_bias_damping and dls_lambda > 0")));
  IkOptions<double> bad_stall = opt;
  bad_stall.stall_iterations = 0;
  EXPECT_THAT([&] { solve_ik(m, data, chain, t, seed, bad_stall, ws, res); },
              testing::ThrowsMessage<Error>(HasSubstr("stall_iterations must be >= 1")));
  const Model<double> other = load(ArmCase{"ur5e_sih/ur5e_sih.urdf", "base_link", "tool0", {}});
  const Chain other_chain = make_chain(other, "base_link", "tool0");
  EXPECT_THAT([&] { solve_ik(m, data, other_chain, t, seed, opt, ws, res); },
              testing::ThrowsMessage<Error>(HasSubstr("made for another model")));
  IkWorkspace<double> other_ws(other);
  EXPECT_THAT([&] { solve_ik(m, data, chain, t, seed, opt, other_ws, res); },
              testing::ThrowsMessage<Error>(HasSubstr("solve_ik: workspace (made for another model)")));
  // Same nq, other limits: a variant with one limit narrowed.
  ModelBuilder<double> nb("baxter_narrowed");
  for (int l = 0; l < m.num_links(); ++l) nb.add_link(m.link_name(l), m.inertia(l));
  for (int l = 1; l < m.num_links(); ++l) {
    Joint<double> j = m.joint(l);
    if (j.name == "left_e1") j.limits.upper = 1.0;
    nb.add_joint(j, m.link_name(m.parent(l)), m.link_name(l));
  }
  const Model<double> narrow = nb.build();
  ASSERT_EQ(narrow.nq(), m.nq());
  IkWorkspace<double> narrow_ws(narrow);
  EXPECT_THAT([&] { solve_ik(m, data, chain, t, seed, opt, narrow_ws, res); },
              testing::ThrowsMessage<Error>(HasSubstr("its limits of joint 'left_e1' are [")));
  Eigen::VectorXd q = seed;
  EXPECT_THAT([&] { ik_step(m, data, chain, t, q, opt, other_ws); },
              testing::ThrowsMessage<Error>(HasSubstr("ik_step: workspace (made for another model)")));
}

}  // namespace
