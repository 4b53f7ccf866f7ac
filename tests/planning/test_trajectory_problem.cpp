// The robot trajectory problem on a planar two-link arm with sphere collision elements and a box
// in the way: each cost component's values, bounds, weights and infeasible cases; a user-defined
// component; the checking density; planning around the box with exact (FCL) validation; a planted
// trajectory through the box failing validation; determinism across thread counts.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_message.hpp"
#include "motiongen/collision/collision.hpp"
#include "motiongen/collision/fcl.hpp"
#include "motiongen/collision/scene_field.hpp"
#include "motiongen/kinematics/urdf.hpp"
#include "motiongen/planning/costs.hpp"
#include "motiongen/planning/initial_trajectory.hpp"
#include "motiongen/planning/plan.hpp"
#include "motiongen/planning/trajectory_problem.hpp"

namespace {

using namespace motiongen;
using namespace motiongen::planning;
namespace mc = motiongen::collision;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using motiongen::test::error_message;
using ::testing::HasSubstr;

// Two 0.5 m links turning about z, spheres of 5 cm radius every 12.5 cm.
std::string arm_urdf() {
  std::string s = R"(<robot name="planar">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.25 0 0"/><mass value="1"/><inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>)";
  for (double x : {0.125, 0.25, 0.375})
    s += "<collision><origin xyz=\"" + std::to_string(x) + " 0 0\"/><geometry><sphere radius=\"0.05\"/></geometry></collision>";
  s += R"(</link>
  <link name="l2"><inertial><origin xyz="0.25 0 0"/><mass value="1"/><inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>)";
  for (double x : {0.125, 0.25, 0.375, 0.5})
    s += "<collision><origin xyz=\"" + std::to_string(x) + " 0 0\"/><geometry><sphere radius=\"0.05\"/></geometry></collision>";
  s += R"(</link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" velocity="2" effort="40"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.5 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" velocity="2" effort="20"/></joint>
  <joint name="jt" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0.55 0 0"/></joint>
</robot>)";
  return s;
}

kinematics::Model<double> arm_model() {
  auto m = kinematics::load_urdf_string(arm_urdf());
  // Gravity along −z does no work on a planar arm turning about z; the torque cost sees inertia.
  return kinematics::ModelBuilder<double>(m).set_acceleration_limit("j1", 4.0).set_acceleration_limit("j2", 4.0).build();
}

// A 0.2 m box centred at (0.85, 0, 0): the stretched arm at j1 = 0 passes through it.
mc::Scene<double> box_scene() {
  mc::Scene<double> scene;
  scene.name = "box";
  scene.region = Eigen::AlignedBox3d(Vector3d(-1.5, -1.5, -0.5), Vector3d(1.5, 1.5, 0.5));
  mc::SceneObject<double> box;
  box.name = "box";
  box.shape = mc::SceneShape::kBox;
  box.size = Vector3d(0.2, 0.2, 0.4);
  box.X_W_O.p = Vector3d(0.85, 0, 0);
  scene.objects.push_back(box);
  scene.padding = 0.01;
  scene.environment_margin = 0.02;
  return scene;
}

struct Fixture {
  kinematics::Model<double> model = arm_model();
  mc::SphereRobot<double> robot{model, {"tip"}};
  mc::Scene<double> scene = box_scene();
  mc::PrimitiveUnion<double> field = mc::scene_primitive_union(scene);
  mc::AllowedCollisionMatrix acm = mc::AllowedCollisionMatrix::adjacent_and_rigid(model);
  mc::SelfCollisionPairs<double> self{robot, acm, scene.padding};
  mc::SelfCollisionPairs<double> self_exact{robot, acm, 0.0};
  mc::CollisionOptions<double> options;
  VectorXd start = (VectorXd(2) << -1.2, 0.3).finished();
  VectorXd goal = (VectorXd(2) << 1.2, -0.3).finished();

  Fixture() { options.padding = scene.padding; }

  auto parts() const {
    return mc::collision_parts(mc::environment_part(field, scene.environment_margin), mc::self_part(self));
  }
  TrajectorySettings settings() const {
    TrajectorySettings s;
    s.start = start;
    s.goal = goal;
    s.check_delta = 0.02;
    return s;
  }
  auto problem(ObstacleSeverity severity = ObstacleSeverity::kOverlapVolume) const {
    ObstacleCost obstacle;
    obstacle.severity = severity;
    return TrajectoryProblem(robot, parts(), options, settings(), obstacle, JointLimitsCost(model), DurationCost{},
                             TorqueCost<double>(model));
  }
};

PlanOptions plan_options(std::uint64_t seed, int threads = 1) {
  PlanOptions o;
  o.stomp.keyframes = 10;
  o.stomp.rollouts = 10;
  o.stomp.max_iterations = 400;
  o.stomp.noise_stddev = VectorXd::Constant(1, 0.8);
  o.stomp.noise_decay = 0.995;
  o.stomp.extra_noise_stddev = VectorXd::Constant(1, 0.2);
  o.stomp.control_cost_weight = 0.1;
  o.stomp.seed = seed;
  o.stomp.threads = threads;
  return o;
}

TEST(ObstacleCost, ValuesBoundsAndSeverities) {
  Fixture f;
  const auto parts = f.parts();
  mc::CollisionScratch<mc::SphereRobot<double>> scratch(f.robot);
  auto results = mc::make_collision_results(f.robot, parts, 1);
  auto report = [&](double q1, double q2) {
    mc::collision_report(f.robot, parts, f.options, Eigen::Vector2d(q1, q2), scratch, results);
    return results[0];
  };
  ObstacleCost c;
  c.weight = 0.5;
  c.distance_max = 0.2;
  // Far from the box (arm pointing along −x): zero.
  EXPECT_EQ(c.configuration_cost(report(3.1, 0)).value, 0.0);
  // Stretched through the box: infeasible, at least C.
  const auto inside = report(0, 0);
  const ComponentCost hit = c.configuration_cost(inside);
  EXPECT_FALSE(hit.feasible);
  EXPECT_GE(hit.value, c.infeasible);
  // Near but outside the margin: in (0, weight].
  double q = 0.0;
  ComponentCost near{};
  for (q = 0.0; q < 1.5; q += 0.01) {
    near = c.configuration_cost(report(q, 0));
    if (near.feasible) break;
  }
  ASSERT_TRUE(near.feasible);
  EXPECT_GT(near.value, 0.0);
  EXPECT_LE(near.value, c.weight);
  // Severity variants: all infeasible; deeper collisions cost more under each.
  for (auto s : {ObstacleSeverity::kPenetrationSum, ObstacleSeverity::kMinimumDistance, ObstacleSeverity::kOverlapVolume}) {
    c.severity = s;
    const ComponentCost deep = c.configuration_cost(report(0, 0));
    const ComponentCost shallow = c.configuration_cost(report(0.15, 0));
    EXPECT_FALSE(deep.feasible);
    EXPECT_FALSE(shallow.feasible) << to_string(s);
    EXPECT_GT(deep.value, shallow.value) << to_string(s);
  }
  c.weight = 1.5;
  EXPECT_THAT(error_message([&] { c.validate(); }), HasSubstr("ObstacleCost: weight must be in [0, 1]"));
}

// An infeasible transition costs more the more of its checks collide and the deeper they do, and
// never less than C; a grazing contact and a deep one must not cost the same (the earlier rule,
// the mean floored at C, gave C to both).
TEST(ObstacleCost, InfeasibleTransitionsAreGradedByExtentAndDepth) {
  Fixture f;
  const auto parts = f.parts();
  mc::CollisionScratch<mc::SphereRobot<double>> scratch(f.robot);
  auto report = [&](double q1) {
    auto r = mc::make_collision_results(f.robot, parts, 1);
    mc::collision_report(f.robot, parts, f.options, Eigen::Vector2d(q1, 0), scratch, r);
    return r[0];
  };
  ObstacleCost c;
  const auto free = report(3.1), shallow = report(0.15), deep = report(0.0);
  ASSERT_TRUE(c.configuration_cost(free).feasible);
  ASSERT_FALSE(c.configuration_cost(shallow).feasible);
  ASSERT_GT(c.configuration_cost(deep).value, c.configuration_cost(shallow).value);
  // A transition whose ends are free, with five intermediate checks.
  auto transition_cost = [&](std::vector<mc::CollisionResult<double>> inter) {
    const std::vector<mc::CollisionResult<double>> keys = {free, free};
    const std::vector<Index> order = {0, 1, 2, 3, 4};
    TransitionContext ctx;
    ctx.index = 0;
    ctx.transitions = 1;
    ctx.order = order;
    ctx.key_results = keys;
    ctx.inter_results = inter;
    ObstacleCost::Workspace ws;
    return c.evaluate(ctx, ws);
  };
  const ComponentCost none = transition_cost({free, free, free, free, free});
  const ComponentCost one = transition_cost({free, free, shallow, free, free});
  const ComponentCost two = transition_cost({free, shallow, shallow, free, free});
  const ComponentCost one_deep = transition_cost({free, free, deep, free, free});
  EXPECT_TRUE(none.feasible);
  EXPECT_LT(none.value, 1.0);
  for (const ComponentCost* k : {&one, &two, &one_deep}) {
    EXPECT_FALSE(k->feasible);
    EXPECT_GT(k->value, c.infeasible);
  }
  EXPECT_GT(two.value, one.value);
  EXPECT_GT(one_deep.value, one.value);
  // The rule itself: C (1 + Σ_inf value / C / checks), 7 checks.
  EXPECT_NEAR(one.value, c.infeasible * (1 + c.configuration_cost(shallow).value / c.infeasible / 7.0), 1e-9);
}

TransitionContext keyframe_context(const MatrixXd& Q, const MatrixXd& vel, const MatrixXd& acc, double T) {
  TransitionContext ctx;
  ctx.Q = &Q;
  ctx.velocity = &vel;
  ctx.acceleration = &acc;
  ctx.transitions = Q.cols() - 1;
  ctx.duration = T;
  ctx.dt = T / static_cast<double>(Q.cols() - 1);
  return ctx;
}

TEST(JointLimitsCost, VelocityAccelerationAndPosition) {
  const auto model = arm_model();
  JointLimitsCost c(model);
  c.weight = 0.8;
  c.validate(2);
  MatrixXd Q(2, 3), zero = MatrixXd::Zero(2, 3);
  Q << 0, 0.5, 1.0, 0, 0, 0;
  // dt = 1 s: 0.5 rad/s of 2 → 0.25 of the limit.
  auto ctx = keyframe_context(Q, zero, zero, 2.0);
  ComponentCost r = c.evaluate(ctx, *std::make_unique<JointLimitsCost::Workspace>());
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR(r.value, 0.8 * 0.25, 1e-12);
  // dt = 0.1 s: 5 rad/s, over the limit.
  ctx = keyframe_context(Q, zero, zero, 0.2);
  JointLimitsCost::Workspace ws;
  r = c.evaluate(ctx, ws);
  EXPECT_FALSE(r.feasible);
  EXPECT_GE(r.value, c.infeasible);
  // An acceleration of 3 of 4 rad/s² at the far keyframe.
  MatrixXd acc = zero;
  acc(1, 1) = 3.0;
  ctx = keyframe_context(Q, zero, acc, 20.0);
  EXPECT_NEAR(c.evaluate(ctx, ws).value, 0.8 * 0.75, 1e-12);
  // Outside the position limits.
  Q(0, 1) = 2.6;
  ctx = keyframe_context(Q, zero, zero, 20.0);
  EXPECT_FALSE(c.evaluate(ctx, ws).feasible);
  c.velocity(1) = 0;
  EXPECT_THAT(error_message([&] { c.validate(2); }), HasSubstr("velocity and acceleration limits must be positive"));
}

TEST(DurationAndTorqueCost, BoundsAndRatios) {
  DurationCost d;
  d.duration_min = 1;
  d.duration_max = 5;
  d.weight = 0.5;
  MatrixXd Q = MatrixXd::Zero(2, 3), zero = MatrixXd::Zero(2, 3);
  DurationCost::Workspace dws;
  EXPECT_NEAR(d.evaluate(keyframe_context(Q, zero, zero, 3.0), dws).value, 0.5 * 0.5, 1e-12);
  EXPECT_FALSE(d.evaluate(keyframe_context(Q, zero, zero, 6.0), dws).feasible);
  EXPECT_EQ(d.phase(), CostPhase::kDynamic);

  const auto model = arm_model();
  TorqueCost<double> t(model, 1.0);
  t.validate(2);
  auto tws = t.make_workspace();
  // At rest, no gravity torque about z: zero.
  EXPECT_NEAR(t.evaluate(keyframe_context(Q, zero, zero, 3.0), tws).value, 0.0, 1e-12);
  // A large acceleration exceeds the 40 / 20 Nm limits.
  MatrixXd acc = MatrixXd::Constant(2, 3, 100.0);
  const ComponentCost hard = t.evaluate(keyframe_context(Q, zero, acc, 3.0), tws);
  EXPECT_FALSE(hard.feasible);
  // A small one is a fraction of the limits, squared, in (0, 1).
  acc.setConstant(1.0);
  const ComponentCost soft = t.evaluate(keyframe_context(Q, zero, acc, 3.0), tws);
  EXPECT_TRUE(soft.feasible);
  EXPECT_GT(soft.value, 0.0);
  EXPECT_LT(soft.value, 1.0);
}

TEST(OrientationCost, AngleAgainstTolerance) {
  Fixture f;
  const auto parts = f.parts();
  mc::CollisionScratch<mc::SphereRobot<double>> scratch(f.robot, 3);
  auto results = mc::make_collision_results(f.robot, parts, 3);
  MatrixXd Q(2, 3);
  Q << 0.0, 0.05, 0.1, 0, 0, 0;
  mc::collision_report(f.robot, parts, f.options, Q, scratch, results);
  MatrixXd zero = MatrixXd::Zero(2, 3);
  TransitionContext ctx = keyframe_context(Q, zero, zero, 2.0);
  ctx.key_results = results;
  std::vector<Pose<double>> frames(scratch.frames.begin(), scratch.frames.begin() + 3);
  ctx.key_frames = frames;
  ctx.num_frames = 1;
  OrientationCost c;
  c.weight = 1.0;
  // The tip's x axis should point along world x within 0.2 rad: transition 0 turns it 0.05 rad.
  c.constraints.push_back({0, Vector3d::UnitX(), Vector3d::UnitX(), 0.2});
  c.validate(1);
  OrientationCost::Workspace ws;
  ctx.index = 0;
  EXPECT_NEAR(c.evaluate(ctx, ws).value, 0.05 / 0.2, 1e-9);
  c.constraints[0].tolerance = 0.04;
  EXPECT_FALSE(c.evaluate(ctx, ws).feasible);
  c.constraints[0].frame = 3;
  EXPECT_THAT(error_message([&] { c.validate(1); }), HasSubstr("is not one of the robot's 1 reported frames"));
}

// A user's component: keep joint 2 (the elbow) below 1 rad, written outside the library.
struct ElbowCost {
  struct Workspace {
    int calls = 0;
  };
  double limit = 1.0;
  Workspace make_workspace() const { return {}; }
  CostPhase phase() const { return CostPhase::kKinematic; }
  std::string name() const { return "elbow"; }
  ComponentCost evaluate(const TransitionContext& ctx, Workspace& ws) const {
    ++ws.calls;
    const double e = std::max(std::abs((*ctx.Q)(1, ctx.index)), std::abs((*ctx.Q)(1, ctx.index + 1)));
    if (e > limit) return {1000.0 * (1 + e), false};
    return {e / limit, true};
  }
};
static_assert(CostComponent<ElbowCost>);

TEST(TrajectoryProblem, UserComponentIsPluggedIn) {
  Fixture f;
  const TrajectoryProblem problem(f.robot, f.parts(), f.options, f.settings(), ObstacleCost{}, ElbowCost{0.5});
  EXPECT_EQ(problem.phases(), 1);  // no dynamic component
  EXPECT_EQ(problem.cost_names()[1], "elbow");
  auto ws = problem.make_workspace();
  MatrixXd Q = MatrixXd::Zero(2, 12);
  for (int i = 0; i < 12; ++i) Q(0, i) = 3.0 - 0.01 * i;  // far from the box
  Q(1, 5) = 0.9;                                           // the elbow over the user's limit
  VectorXd costs(10), T = VectorXd::Constant(1, 5.0);
  const StompEvaluation e = problem.evaluate(Q, T, 0, ws, costs);
  EXPECT_FALSE(e.feasible);
  EXPECT_EQ(std::get<1>(ws.costs).calls, 11);  // every transition
  // Keyframe 5 is column 5: interior index 4 carries half of transitions 4 and 5.
  EXPECT_GE(costs(4), 1000.0);
  EXPECT_LT(costs(0), 1000.0);
}

TEST(TrajectoryProblem, CheckingDensityBoundsSphereTravel) {
  Fixture f;
  const auto problem = f.problem();
  auto ws = problem.make_workspace();
  MatrixXd Q(2, 12);
  for (int i = 0; i < 12; ++i) Q.col(i) = f.start + (f.goal - f.start) * (i / 11.0);
  VectorXd costs(10), T = VectorXd::Constant(1, 5.0);
  (void)problem.evaluate(Q, T, 1, ws, costs);
  // Between consecutive checks of a transition, either the clearances at both ends certify the
  // gap (travel bound <= their sum) or no sphere moves more than check_delta.
  Index uncertified_gaps = 0;
  for (Index t = 0; t <= 10; ++t) {
    const Eigen::Vector2d d = Q.col(t + 1) - Q.col(t);
    const double travel = f.robot.motion_bound().cwiseProduct(d.cwiseAbs()).sum();
    std::vector<std::pair<double, double>> checks{{0.0, ws.clearance(t)}, {1.0, ws.clearance(t + 1)}};
    for (Index k = 0; k < ws.inter_count[static_cast<std::size_t>(t)]; ++k) {
      const Index i = ws.order[static_cast<std::size_t>(ws.inter_begin[static_cast<std::size_t>(t)] + k)];
      const double s = (ws.Q_inter.col(i) - Q.col(t)).dot(d) / d.squaredNorm();
      checks.emplace_back(s, ws.inter_clearance(i));
    }
    std::sort(checks.begin(), checks.end());
    for (std::size_t g = 0; g + 1 < checks.size(); ++g) {
      const double gap = travel * (checks[g + 1].first - checks[g].first);
      const bool certified = checks[g].second > 0 && checks[g + 1].second > 0 &&
                             gap <= checks[g].second + checks[g + 1].second;
      if (!certified) {
        ++uncertified_gaps;
        EXPECT_LE(gap, 0.02 + 1e-12) << "transition " << t << " gap " << g;
      }
    }
  }
  EXPECT_GT(uncertified_gaps, 0);  // the line through the box needs dense checks there
  EXPECT_GT(ws.stats.intermediate_checks, 0);
  // With the arm swinging on the far side of the box, the keyframes' clearances certify every
  // transition: no intermediate check.
  for (int i = 0; i < 12; ++i) Q.col(i) = Eigen::Vector2d(3.0 - 0.02 * i, 0.0);
  (void)problem.evaluate(Q, T, 1, ws, costs);
  EXPECT_EQ(ws.stats.certified_pieces, 11);
  EXPECT_EQ(ws.stats.intermediate_checks, 0);
}

TEST(TrajectoryProblem, PlansAroundTheBoxAndValidatesExactly) {
  Fixture f;
  const auto problem = f.problem();
  mc::FclScene fcl(f.scene);
  mc::FclSphereSet spheres(fcl, f.robot.radii());
  WithSelfCollision checker(spheres, f.self_exact);
  const auto limits = JointLimitVectors::of(f.model);
  const MatrixXd initial = straight_line(problem, 10);
  const PlanResult r = plan(problem, f.robot, initial, checker, limits, plan_options(3));
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_TRUE(r.validation.valid);
  EXPECT_EQ(r.stomp.phase, 1);
  EXPECT_LE(r.validation.max_velocity_ratio, 1.0 + 1e-9);
  EXPECT_LE(r.validation.max_acceleration_ratio, 1.0 + 1e-9);
  EXPECT_GT(r.duration, 0.0);
  EXPECT_NEAR(r.trajectory.q().col(0)(0), f.start(0), 1e-12);
  EXPECT_NEAR(r.trajectory.q().rightCols(1)(0), f.goal(0), 1e-12);

  // The straight line itself (planted) goes through the box: exact validation must fail it.
  const JointTrajectory line = time_parameterize(initial, limits.velocity, limits.acceleration);
  const ValidationReport bad = validate_plan(checker, f.robot, initial, line, limits.lower, limits.upper,
                                             limits.velocity, limits.acceleration);
  EXPECT_FALSE(bad.valid);
  EXPECT_THAT(bad.reason, HasSubstr("exact collision"));
  EXPECT_THAT(bad.reason, HasSubstr("box"));
}

TEST(TrajectoryProblem, SameTrajectoryOnOneAndTwoThreads) {
  Fixture f;
  const auto problem = f.problem(ObstacleSeverity::kPenetrationSum);
  const MatrixXd initial = straight_line(problem, 10);
  PlanOptions o = plan_options(5, 1);
  o.stomp.max_iterations = 40;
  const StompResult a = stomp(problem, initial, VectorXd::Constant(1, 4.0), o.stomp);
  o.stomp.threads = 2;
  const StompResult b = stomp(problem, initial, VectorXd::Constant(1, 4.0), o.stomp);
  EXPECT_EQ(a.cost_history, b.cost_history);
  EXPECT_TRUE(a.Q == b.Q);
}

TEST(InitialTrajectory, CartesianLineKeepsTheTipOnTheSegment) {
  const auto model = arm_model();
  const auto chain = kinematics::make_chain(model, "base", "tip");
  const VectorXd a = (VectorXd(2) << -0.6, 1.2).finished(), b = (VectorXd(2) << 0.6, 0.9).finished();
  const CartesianLine line = cartesian_line(model, {chain}, a, b, 8, {}, /*orientation_weight*/ 0.0);
  EXPECT_EQ(line.ik_solves, 8);
  EXPECT_EQ(line.ik_failures, 0);
  ASSERT_EQ(line.Q.cols(), 10);
  EXPECT_TRUE(line.Q.col(0) == a && line.Q.col(9) == b);
  kinematics::Data<double> data(model);
  auto tip = [&](const VectorXd& q) {
    kinematics::forward_kinematics(model, data, q);
    return Vector3d(data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)].p);
  };
  const Vector3d pa = tip(a), pb = tip(b);
  for (Index i = 1; i <= 8; ++i) {
    const Vector3d expected = pa + (pb - pa) * (static_cast<double>(i) / 9.0);
    EXPECT_LT((tip(line.Q.col(i)) - expected).norm(), 1e-4) << "keyframe " << i;
  }
  EXPECT_THAT(error_message([&] { (void)cartesian_line(model, {}, a, b, 8); }), HasSubstr("no chains"));
}

TEST(TrajectoryProblem, BadSettingsAreNamed) {
  Fixture f;
  TrajectorySettings s = f.settings();
  s.goal(1) = 3.0;
  EXPECT_THAT(error_message([&] { TrajectoryProblem p(f.robot, f.parts(), f.options, s, ObstacleCost{}); }),
              HasSubstr("settings.goal joint 1 (3) is outside its limits"));
  s = f.settings();
  s.check_delta = 0;
  EXPECT_THAT(error_message([&] { TrajectoryProblem p(f.robot, f.parts(), f.options, s, ObstacleCost{}); }),
              HasSubstr("settings.check_delta must be positive"));
  s = f.settings();
  ObstacleCost bad;
  bad.distance_max = -1;
  EXPECT_THAT(error_message([&] { TrajectoryProblem p(f.robot, f.parts(), f.options, s, bad); }),
              HasSubstr("distance_max must be positive"));
}

}  // namespace
