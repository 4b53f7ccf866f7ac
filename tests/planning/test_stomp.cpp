// The generic STOMP core on problems that are not robots: the fixed matrices and the update rule
// against hand-computed values, one iteration replayed by hand, a point around a disc, phases,
// projections, determinism across thread counts, and the option errors.
#include <atomic>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "motiongen/planning/stomp.hpp"
#include "error_message.hpp"

namespace {

using namespace motiongen;
using namespace motiongen::planning;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using motiongen::test::error_message;
using ::testing::HasSubstr;

// A point in the plane from (0, 0) to (1, 1) around a disc. Transition costs (the largest
// penetration along 16 samples of each segment) are shared out to the keyframes at its ends.
struct DiscProblem {
  struct Workspace {
    VectorXd transition;
  };
  Eigen::Vector2d centre{0.5, 0.5};
  double radius = 0.25;
  double infeasible = 100;
  int n_phases = 1;

  Index dims() const { return 2; }
  Index extra_dims() const { return 0; }
  VectorXd start() const { return Eigen::Vector2d(0, 0); }
  VectorXd goal() const { return Eigen::Vector2d(1, 1); }
  int phases() const { return n_phases; }
  Workspace make_workspace() const { return {}; }

  double penetration(const Eigen::Vector2d& p) const { return std::max(0.0, radius - (p - centre).norm()); }

  StompEvaluation evaluate(const Eigen::Ref<const MatrixXd>& Q, const Eigen::Ref<const VectorXd>&, int phase,
                           Workspace& ws, Eigen::Ref<VectorXd> costs) const {
    const Index n = Q.cols() - 2;
    ws.transition.resize(n + 1);
    bool feasible = true;
    for (Index t = 0; t <= n; ++t) {
      double worst = 0;
      for (int s = 0; s <= 16; ++s) {
        const Eigen::Vector2d p = Q.col(t) + (Q.col(t + 1) - Q.col(t)) * (s / 16.0);
        worst = std::max(worst, penetration(p));
      }
      // Phase 1 also prices the segment's length (a "dynamic" cost switched on when feasible).
      const double length = phase >= 1 ? (Q.col(t + 1) - Q.col(t)).norm() : 0.0;
      ws.transition(t) = worst > 0 ? infeasible * (1 + worst) : length;
      feasible = feasible && worst == 0;
    }
    for (Index i = 0; i < n; ++i)
      costs(i) = (i == 0 ? ws.transition(0) : 0.5 * ws.transition(i)) +
                 (i == n - 1 ? ws.transition(n) : 0.5 * ws.transition(i + 1));
    return {feasible, costs.sum()};
  }
};
static_assert(StompProblem<DiscProblem>);
static_assert(!ProjectingStompProblem<DiscProblem>);

// Dense check of a piecewise-linear path against the disc.
double worst_penetration(const DiscProblem& p, const MatrixXd& Q) {
  double worst = 0;
  for (Index t = 0; t + 1 < Q.cols(); ++t)
    for (int s = 0; s <= 1000; ++s)
      worst = std::max(worst, p.penetration(Q.col(t) + (Q.col(t + 1) - Q.col(t)) * (s / 1000.0)));
  return worst;
}

StompOptions disc_options() {
  StompOptions o;
  o.keyframes = 10;
  o.rollouts = 10;
  o.reuse_best = 5;
  o.max_iterations = 300;
  o.noise_stddev = VectorXd::Constant(1, 0.3);
  o.control_cost_weight = 1.0;
  o.seed = 7;
  return o;
}

TEST(StompMatrices, HandComputedForThreeKeyframes) {
  const StompMatrices m(3);
  MatrixXd R(3, 3);
  R << 6, -4, 1, -4, 6, -4, 1, -4, 6;
  EXPECT_LT((m.R - R).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((m.R * m.R_inv - MatrixXd::Identity(3, 3)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(m.covariance.diagonal().maxCoeff(), 1.0, 1e-12);
  EXPECT_LT((m.L * m.L.transpose() - m.covariance).cwiseAbs().maxCoeff(), 1e-12);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.M.col(c).maxCoeff(), 1.0 / 3.0, 1e-12);
  // M is R⁻¹ with columns scaled: each column parallel to R⁻¹'s.
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.M.col(c).normalized().dot(m.R_inv.col(c).normalized()), 1.0, 1e-12);
  // Fixed ends (accelerations at the keyframes only): the corners lose the boundary row's 1.
  const StompMatrices f(3, NoiseBoundary::kFixedEnds);
  R << 5, -4, 1, -4, 6, -4, 1, -4, 5;
  EXPECT_LT((f.R - R).cwiseAbs().maxCoeff(), 1e-12);
  // The first keyframe's relative noise for N = 10, as the enum's comment states.
  const StompMatrices rest10(10, NoiseBoundary::kAtRest), fixed10(10, NoiseBoundary::kFixedEnds);
  EXPECT_NEAR(std::sqrt(rest10.covariance(0, 0)), 0.28, 0.01);
  EXPECT_NEAR(std::sqrt(fixed10.covariance(0, 0)), 0.34, 0.01);
}

TEST(StompUpdate, ProbabilitiesAndWeightedNoiseByHand) {
  VectorXd S(2);
  S << 0, 1;
  stomp_probabilities(S, 10);
  const double e = std::exp(-10.0);
  EXPECT_NEAR(S(0), 1 / (1 + e), 1e-15);
  EXPECT_NEAR(S(1), e / (1 + e), 1e-15);
  VectorXd same = VectorXd::Constant(4, 3.0);
  stomp_probabilities(same, 10);
  EXPECT_LT((same.array() - 0.25).abs().maxCoeff(), 1e-15);

  // K = 3 rollouts, N = 2 keyframes, h = 1: keyframe 0 costs (0, 1, 2), keyframe 1 (2, 2, 0).
  MatrixXd costs(3, 2), noise(3, 2);
  costs << 0, 2, 1, 2, 2, 0;
  noise << 1, 10, -1, 20, 3, 30;
  const VectorXd w = stomp_weighted_noise(costs, noise, 1.0);
  const double a = 1, b = std::exp(-0.5), c = std::exp(-1.0);
  EXPECT_NEAR(w(0), (a * 1 + b * -1 + c * 3) / (a + b + c), 1e-14);
  // keyframe 1: (2 - 0)/(2 - 0) = 1 for the first two, 0 for the third.
  EXPECT_NEAR(w(1), (c * 10 + c * 20 + a * 30) / (c + c + a), 1e-14);
}

// A problem that is never feasible, so that the result is the last mean: one iteration of a 1-D
// problem is replayed here by hand from the same random streams.
struct Quadratic1d {
  struct Workspace {};
  Index dims() const { return 1; }
  Index extra_dims() const { return 1; }
  VectorXd start() const { return VectorXd::Constant(1, 0.0); }
  VectorXd goal() const { return VectorXd::Constant(1, 1.0); }
  int phases() const { return 1; }
  Workspace make_workspace() const { return {}; }
  StompEvaluation evaluate(const Eigen::Ref<const MatrixXd>& Q, const Eigen::Ref<const VectorXd>& extra, int,
                           Workspace&, Eigen::Ref<VectorXd> costs) const {
    for (Index i = 0; i < costs.size(); ++i) costs(i) = (Q(0, i + 1) - 2.0) * (Q(0, i + 1) - 2.0) + extra(0) * extra(0);
    return {false, costs.sum()};
  }
};

TEST(Stomp, OneIterationMatchesTheHandComputedUpdate) {
  const Quadratic1d problem;
  StompOptions o;
  o.keyframes = 2;
  o.rollouts = 3;
  o.reuse_best = 0;
  o.max_iterations = 1;
  o.noise_stddev = VectorXd::Constant(1, 0.5);
  o.extra_noise_stddev = VectorXd::Constant(1, 0.25);
  o.h = 10;
  o.control_cost_weight = 0.0;
  o.smooth_update = true;
  o.seed = 11;
  MatrixXd Q0(1, 4);
  Q0 << 0, 0.25, 0.5, 1;
  VectorXd x0(1);
  x0 << 0.3;
  const StompResult r = stomp(problem, Q0, x0, o);
  ASSERT_EQ(r.iterations, 1);
  ASSERT_FALSE(r.feasible);

  const StompMatrices m(2, o.noise_boundary);
  const Rng master(11);
  MatrixXd eps(3, 2), costs(3, 2);
  VectorXd e_extra(3), totals(3);
  for (int k = 0; k < 3; ++k) {
    Rng rng = master.split(static_cast<std::uint64_t>(k));
    Eigen::Vector2d z;
    z(0) = rng.normal();
    z(1) = rng.normal();
    eps.row(k) = 0.5 * (m.L * z).transpose();
    e_extra(k) = 0.25 * rng.normal();
    const double x = 0.3 + e_extra(k);
    for (int i = 0; i < 2; ++i) costs(k, i) = std::pow(Q0(0, i + 1) + eps(k, i) - 2.0, 2) + x * x;
    totals(k) = costs.row(k).sum();
  }
  const VectorXd update = m.M * stomp_weighted_noise(costs, eps, 10);
  stomp_probabilities(totals, 10);
  EXPECT_NEAR(r.Q(0, 1), 0.25 + update(0), 1e-12);
  EXPECT_NEAR(r.Q(0, 2), 0.5 + update(1), 1e-12);
  EXPECT_EQ(r.Q(0, 0), 0.0);
  EXPECT_EQ(r.Q(0, 3), 1.0);
  EXPECT_NEAR(r.extra(0), 0.3 + totals.dot(e_extra), 1e-12);
}

TEST(Stomp, ControlCostIsHalfTheSquaredAccelerationsAtRestOutside) {
  MatrixXd Q(1, 4);
  Q << 0, 1, 3, 3;
  // Padded: 0 0 1 3 3 3 → accelerations at points 0..3: 1, 1, -2, 0.
  EXPECT_NEAR(stomp_control_cost(Q, 2.0), 0.5 * 2.0 * (1 + 1 + 4 + 0), 1e-14);
}

TEST(Stomp, PointAroundADisc) {
  const DiscProblem problem;
  const StompOptions o = disc_options();
  const MatrixXd Q0 = straight_line(problem, o.keyframes);
  ASSERT_GT(worst_penetration(problem, Q0), 0.2);  // the straight line goes through the centre
  const StompResult r = stomp(problem, Q0, VectorXd(), o);
  ASSERT_TRUE(r.feasible) << to_string(r.status) << " after " << r.iterations;
  EXPECT_EQ(worst_penetration(problem, r.Q), 0.0);
  EXPECT_GE(r.first_feasible_iteration, 1);
  EXPECT_EQ(r.cost_history.size(), static_cast<std::size_t>(r.iterations));
  // A detour around a 0.25 disc is at most a few tenths longer than the diagonal.
  double length = 0;
  for (Index t = 0; t + 1 < r.Q.cols(); ++t) length += (r.Q.col(t + 1) - r.Q.col(t)).norm();
  EXPECT_LT(length, 2.0);
}

TEST(Stomp, SameResultForAnyThreadCount) {
  const DiscProblem problem;
  StompOptions o = disc_options();
  o.max_iterations = 60;
  const MatrixXd Q0 = straight_line(problem, o.keyframes);
  o.threads = 1;
  const StompResult a = stomp(problem, Q0, VectorXd(), o);
  o.threads = 2;
  const StompResult b = stomp(problem, Q0, VectorXd(), o);
  o.threads = 3;
  const StompResult c = stomp(problem, Q0, VectorXd(), o);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.cost_history, b.cost_history);
  EXPECT_EQ(a.cost_history, c.cost_history);
  EXPECT_TRUE(a.Q == b.Q && a.Q == c.Q);
  // A different seed gives a different run.
  o.seed = 8;
  const StompResult d = stomp(problem, Q0, VectorXd(), o);
  EXPECT_NE(a.cost_history, d.cost_history);
}

TEST(Stomp, SecondPhaseStartsOnceFeasible) {
  DiscProblem problem;
  problem.n_phases = 2;
  const StompOptions o = disc_options();
  const StompResult r = stomp(problem, straight_line(problem, o.keyframes), VectorXd(), o);
  ASSERT_TRUE(r.feasible);
  EXPECT_EQ(r.phase, 1);
  ASSERT_FALSE(r.phase_history.empty());
  EXPECT_EQ(r.phase_history.front(), 0);
  EXPECT_EQ(r.phase_history.back(), 1);
  // The phase never goes back, and phase 1 is entered on a feasible mean.
  for (std::size_t i = 1; i < r.phase_history.size(); ++i) {
    EXPECT_GE(r.phase_history[i], r.phase_history[i - 1]);
    if (r.phase_history[i] > r.phase_history[i - 1]) {
      EXPECT_TRUE(r.feasible_history[i]);
    }
  }
}

// Keyframes must stay in the box [−0.1, 1.1]²; the projection clips them, and every scored
// candidate must already be inside.
struct BoxedDisc : DiscProblem {
  mutable std::atomic<int> outside{0};
  Index project(Eigen::Ref<MatrixXd> Q, Eigen::Ref<VectorXd>) const {
    Index n = 0;
    for (Index c = 0; c < Q.cols(); ++c)
      for (Index j = 0; j < Q.rows(); ++j) {
        const double v = std::clamp(Q(j, c), -0.1, 1.1);
        n += v != Q(j, c);
        Q(j, c) = v;
      }
    return n;
  }
  StompEvaluation evaluate(const Eigen::Ref<const MatrixXd>& Q, const Eigen::Ref<const VectorXd>& e, int phase,
                           Workspace& ws, Eigen::Ref<VectorXd> costs) const {
    if ((Q.array() < -0.1).any() || (Q.array() > 1.1).any()) ++outside;
    return DiscProblem::evaluate(Q, e, phase, ws, costs);
  }
};
static_assert(ProjectingStompProblem<BoxedDisc>);

TEST(Stomp, ProjectionIsAppliedBeforeScoring) {
  const BoxedDisc problem;
  StompOptions o = disc_options();
  o.noise_stddev = VectorXd::Constant(1, 1.0);  // large noise: many candidates leave the box
  o.max_iterations = 30;
  o.threads = 2;
  const StompResult r = stomp(problem, straight_line(problem, o.keyframes), VectorXd(), o);
  EXPECT_GT(r.projections, 0);
  EXPECT_EQ(problem.outside.load(), 0);
  EXPECT_TRUE((r.Q.array() >= -0.1).all() && (r.Q.array() <= 1.1).all());
}

TEST(Stomp, StopsAtFirstFeasibleWhenAsked) {
  const DiscProblem problem;
  StompOptions o = disc_options();
  o.stop_at_first_feasible = true;
  const StompResult r = stomp(problem, straight_line(problem, o.keyframes), VectorXd(), o);
  ASSERT_TRUE(r.feasible);
  EXPECT_EQ(r.status, StompStatus::kFeasible);
  EXPECT_EQ(r.iterations, r.first_feasible_iteration);
}

TEST(Stomp, BadOptionsAreNamed) {
  const DiscProblem problem;
  const MatrixXd Q0 = straight_line(problem, 10);
  auto with = [&](auto edit) {
    StompOptions o = disc_options();
    edit(o);
    return error_message([&] { (void)stomp(problem, Q0, VectorXd(), o); });
  };
  EXPECT_THAT(with([](StompOptions& o) { o.rollouts = 1; }), HasSubstr("options.rollouts"));
  EXPECT_THAT(with([](StompOptions& o) { o.reuse_best = 11; }), HasSubstr("options.reuse_best"));
  EXPECT_THAT(with([](StompOptions& o) { o.noise_stddev = VectorXd::Constant(3, 0.1); }),
              HasSubstr("options.noise_stddev needs 1 or 2"));
  EXPECT_THAT(with([](StompOptions& o) { o.noise_decay = 0; }), HasSubstr("options.noise_decay"));
  EXPECT_THAT(with([](StompOptions& o) { o.h = -1; }), HasSubstr("options.h"));
  EXPECT_THAT(with([](StompOptions& o) { o.threads = 0; }), HasSubstr("options.threads"));
  EXPECT_THAT(with([](StompOptions& o) { o.keyframes = 9; }), HasSubstr("initial must be dims x (keyframes + 2)"));
  MatrixXd moved = Q0;
  moved(0, 0) = 0.1;
  EXPECT_THAT(error_message([&] { (void)stomp(problem, moved, VectorXd(), disc_options()); }),
              HasSubstr("first and last columns must be the problem's start and goal"));
  MatrixXd nan = Q0;
  nan(1, 4) = std::nan("");
  EXPECT_THAT(error_message([&] { (void)stomp(problem, nan, VectorXd(), disc_options()); }), HasSubstr("initial"));
}

}  // namespace
