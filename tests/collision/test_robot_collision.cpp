// Robot spheres (PlanningRobot), self-collision and the collision report.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "motiongen/collision/collision_report.hpp"
#include "motiongen/collision/static_body.hpp"
#include "motiongen/collision/voxel_sdf.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/kinematics/model_builder.hpp"
#include "motiongen/kinematics/urdf.hpp"
#include "sdf_test_util.hpp"

namespace motiongen::collision {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;
using test::thrown_message;

const kinematics::Model<double>& centauro() {
  static const kinematics::Model<double> model = kinematics::ModelBuilder<double>(
      kinematics::load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/centauro/centauro.urdf"))
      .lock_joints({{"torso_yaw", 0.0}}).build();
  return model;
}

VectorXd random_q(const SphereRobot<double>& robot, Rng& rng) {
  VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) q(i) = rng.uniform(robot.lower_limits()(i), robot.upper_limits()(i));
  return q;
}

// A hand-written PlanningRobot: a planar two-link arm in the x-y plane (joint axes z), link
// lengths 1 and 0.5, sphere 0 (r 0.1) at the middle of link 1 and sphere 1 (r 0.2) at the end of
// link 2. Folding joint 2 by pi brings them together. The second implementation DESIGN.md asks for.
struct TwoLinkRobot {
  using Scalar = double;
  struct Data {};
  VectorXd r = (VectorXd(2) << 0.1, 0.2).finished();
  VectorXd lo = VectorXd::Constant(2, -3.0), hi = VectorXd::Constant(2, 3.0);
  VectorXd bound = (VectorXd(2) << 1.5, 0.5).finished();  // exact: reach from each joint
  int dof() const { return 2; }
  Index num_spheres() const { return 2; }
  int num_links() const { return 3; }
  int sphere_link(Index s) const { return static_cast<int>(s) + 1; }
  const VectorXd& radii() const { return r; }
  const VectorXd& lower_limits() const { return lo; }
  const VectorXd& upper_limits() const { return hi; }
  const VectorXd& motion_bound() const { return bound; }
  Data make_data() const { return {}; }
  friend void sphere_centers(const TwoLinkRobot&, Data&, const Eigen::Ref<const MatrixX<double>>& Q,
                             Eigen::Ref<Matrix3X<double>> P) {
    for (Index k = 0; k < Q.cols(); ++k) {
      const double a = Q(0, k), b = Q(0, k) + Q(1, k);
      P.col(2 * k) = 0.5 * Vector3d(std::cos(a), std::sin(a), 0);
      P.col(2 * k + 1) = 2.0 * P.col(2 * k) + 0.5 * Vector3d(std::cos(b), std::sin(b), 0);
    }
  }
};
static_assert(PlanningRobot<TwoLinkRobot>);

double ball(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// ---- SphereRobot ---------------------------------------------------------------------------

TEST(SphereRobot, CentauroHas112SpheresMatchingFullForwardKinematics) {
  const SphereRobot<double> robot(centauro());
  ASSERT_EQ(robot.num_spheres(), 112);
  auto data = robot.make_data();
  kinematics::Data<double> full(centauro());
  Rng rng(3);
  Matrix3X<double> P(3, 112);
  for (int t = 0; t < 20; ++t) {
    const VectorXd q = random_q(robot, rng);
    sphere_centers(robot, data, q, P);
    kinematics::forward_kinematics(centauro(), full, q);
    for (Index s = 0; s < 112; ++s) {
      const Vector3d expected = full.X_W_link[static_cast<std::size_t>(robot.sphere_link(s))] * robot.sphere_offset(s);
      ASSERT_LT((P.col(s) - expected).norm(), 1e-12) << robot.sphere_name(s);
    }
  }
}

TEST(SphereRobot, BatchedCentresEqualOneAtATimeAndAllocateNothing) {
  const SphereRobot<double> robot(centauro());
  auto data = robot.make_data();
  Rng rng(5);
  MatrixX<double> Q(robot.dof(), 7);
  for (int k = 0; k < 7; ++k) Q.col(k) = random_q(robot, rng);
  Matrix3X<double> P(3, 112 * 7), one(3, 112);
  {
    motiongen::test::AllocationCounter guard;
    sphere_centers(robot, data, Q, P);
    EXPECT_EQ(guard.count(), 0u);
  }
  for (int k = 0; k < 7; ++k) {
    sphere_centers(robot, data, Q.col(k), one);
    EXPECT_EQ((P.middleCols(k * 112, 112) - one).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(SphereRobot, MotionBoundHoldsAlongSegmentsAndIsNotVacuous) {
  const SphereRobot<double> robot(centauro());
  auto data = robot.make_data();
  Rng rng(7);
  Matrix3X<double> Pa(3, 112), Pb(3, 112);
  double tightest = 0;
  for (int t = 0; t < 300; ++t) {
    const VectorXd qa = random_q(robot, rng);
    VectorXd dq(robot.dof());
    const double scale = std::pow(10.0, rng.uniform(-3.0, 0.0));
    for (int i = 0; i < robot.dof(); ++i) dq(i) = scale * rng.uniform(-1.0, 1.0);
    sphere_centers(robot, data, qa, Pa);
    const double bound = robot.motion_bound().dot(dq.cwiseAbs());
    // Every point of the segment, not only its end (the bound covers the whole path).
    for (double f : {0.25, 0.5, 1.0}) {
      const VectorXd qb = qa + f * dq;
      sphere_centers(robot, data, qb, Pb);
      const double moved = (Pb - Pa).colwise().norm().maxCoeff();
      ASSERT_LE(moved, f * bound * (1 + 1e-12) + 1e-15);
      if (f == 1.0) tightest = std::max(tightest, moved / bound);
    }
  }
  EXPECT_GT(tightest, 0.2);  // the bound is within a factor 5 of the worst motion seen
  // Joints that move no sphere have bound 0; the arms' shoulders the largest.
  EXPECT_GT(robot.motion_bound().maxCoeff(), 0.5);
}

TEST(SphereRobot, ChecksForSegmentAndBadInput) {
  const TwoLinkRobot two;
  EXPECT_EQ(checks_for_segment(two, Eigen::Vector2d(0, 0), Eigen::Vector2d(0.25, 0.0), 0.125), 4);  // 0.375 m of travel
  EXPECT_EQ(checks_for_segment(two, Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0), 0.01), 2);
  EXPECT_NE(thrown_message([&] { (void)checks_for_segment(two, VectorXd::Zero(2), VectorXd::Zero(3), 0.01); })
                .find("q_b"), std::string::npos);
  EXPECT_NE(thrown_message([&] { (void)checks_for_segment(two, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), 0.0); })
                .find("delta"), std::string::npos);
  const SphereRobot<double> robot(centauro());
  auto data = robot.make_data();
  Matrix3X<double> P(3, 112);
  EXPECT_NE(thrown_message([&] { sphere_centers(robot, data, VectorXd::Zero(3), P); }).find("one row per joint"),
            std::string::npos);
  VectorXd q = VectorXd::Zero(robot.dof());
  q(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(thrown_message([&] { sphere_centers(robot, data, q, P); }).find("Q"), std::string::npos);
  Matrix3X<double> small(3, 5);
  EXPECT_NE(thrown_message([&] { sphere_centers(robot, data, VectorXd::Zero(robot.dof()), small); }).find("P"),
            std::string::npos);
  EXPECT_NE(thrown_message([&] { (void)robot.sphere_index("no_such_sphere"); }).find("no_such_sphere"),
            std::string::npos);
}

// ---- Self-collision ------------------------------------------------------------------------

TEST(SelfCollision, DefaultMatrixExcludesRigidAndAdjacentLinksOnly) {
  const auto& m = centauro();
  const auto acm = AllowedCollisionMatrix::adjacent_and_rigid(m);
  const int a1 = m.link_index("arm1_1"), a2 = m.link_index("arm1_2"), a3 = m.link_index("arm1_3");
  const int b4 = m.link_index("arm2_4");
  EXPECT_TRUE(acm.allowed(a1, a2));   // one moving joint apart
  EXPECT_FALSE(acm.allowed(a1, a3));  // two joints apart
  EXPECT_FALSE(acm.allowed(a3, b4));  // other arm
  EXPECT_TRUE(acm.allowed(a3, a3));
  EXPECT_NE(thrown_message([&] { (void)acm.allowed(0, 1000); }).find("out of range"), std::string::npos);
}

TEST(SelfCollision, PairsOverlappingAtHomeAreAllowedAndHomeIsThenFree) {
  const SphereRobot<double> robot(centauro());
  auto acm = AllowedCollisionMatrix::adjacent_and_rigid(centauro());
  const VectorXd home = centauro().neutral_configuration();
  Matrix3X<double> P(3, 112);
  auto data = robot.make_data();
  sphere_centers(robot, data, home, P);
  SelfCollisionResult<double> r;
  SelfCollisionPairs<double>(robot, acm, 0.01).evaluate(P, 0.0, r);
  ASSERT_GT(r.colliding_pairs, 0);  // the elbow's links 3 and 5 overlap by design
  const int added = acm.allow_overlapping_at(robot, home, 0.01);
  EXPECT_GT(added, 0);
  EXPECT_TRUE(acm.allowed(centauro().link_index("arm1_3"), centauro().link_index("arm1_5")));
  SelfCollisionPairs<double>(robot, acm, 0.01).evaluate(P, 0.0, r);
  EXPECT_EQ(r.colliding_pairs, 0);
  EXPECT_GE(r.min_clearance, 0.0);
}

TEST(SelfCollision, EqualsBruteForceOverTheSamePairs) {
  const SphereRobot<double> robot(centauro());
  const auto acm = AllowedCollisionMatrix::adjacent_and_rigid(centauro());
  const double pad = 0.01, margin = 0.02;
  // A huge activation distance: every admitted pair is computed exactly.
  const SelfCollisionPairs<double> exact(robot, acm, pad, 100.0);
  const SelfCollisionPairs<double> fast(robot, acm, pad, 0.0);
  Index different_links = 0;
  for (Index i = 0; i < 112; ++i)
    for (Index j = i + 1; j < 112; ++j) different_links += robot.sphere_link(i) != robot.sphere_link(j);
  EXPECT_EQ(exact.num_all_pairs(), different_links);
  EXPECT_LT(exact.num_sphere_pairs(), exact.num_all_pairs());
  auto data = robot.make_data();
  Rng rng(11);
  Matrix3X<double> P(3, 112);
  SelfCollisionResult<double> a, b;
  int colliding_configs = 0;
  for (int t = 0; t < 200; ++t) {
    sphere_centers(robot, data, random_q(robot, rng), P);
    // Brute force over admitted pairs.
    VectorXd pen = VectorXd::Zero(112);
    double best = std::numeric_limits<double>::infinity();
    for (Index i = 0; i < 112; ++i)
      for (Index j = i + 1; j < 112; ++j) {
        if (acm.allowed(robot.sphere_link(i), robot.sphere_link(j))) continue;
        const double c = (P.col(i) - P.col(j)).norm() - robot.radii()(i) - robot.radii()(j) - 2 * pad;
        best = std::min(best, c);
        pen(i) = std::max(pen(i), margin - c);
        pen(j) = std::max(pen(j), margin - c);
      }
    exact.evaluate(P, margin, a);
    fast.evaluate(P, margin, b);
    ASSERT_NEAR(a.min_clearance, best, 1e-12);
    ASSERT_LT((a.penetration - pen).cwiseAbs().maxCoeff(), 1e-12);
    ASSERT_LT((b.penetration - pen).cwiseAbs().maxCoeff(), 1e-12);  // the pre-test loses nothing
    if (best < margin) {
      ASSERT_NEAR(b.min_clearance, best, 1e-12);
    } else {
      ASSERT_GE(b.min_clearance, margin);  // a bound above the activation distance
      ASSERT_LE(b.min_clearance, best + 1e-12);
    }
    EXPECT_LE(b.sphere_pairs_tested, a.sphere_pairs_tested);
    colliding_configs += best < 0;
  }
  EXPECT_GT(colliding_configs, 0);  // random configurations do collide sometimes
}

TEST(SelfCollision, PairDepthIsTheLargestOverlapWithAnyPartner) {
  const TwoLinkRobot two;
  AllowedCollisionMatrix acm(3);
  const SelfCollisionPairs<double> pairs(two, acm, 0.0, 1.0);
  ASSERT_EQ(pairs.num_sphere_pairs(), 1);
  // Spheres at distance 0.25 with radii 0.1 and 0.2: overlap 0.05.
  Matrix3X<double> P(3, 2);
  P.col(0) = Vector3d(0, 0, 0);
  P.col(1) = Vector3d(0.25, 0, 0);
  SelfCollisionResult<double> r;
  pairs.evaluate(P, 0.0, r);
  EXPECT_NEAR(r.penetration(0), 0.05, 1e-15);
  EXPECT_NEAR(r.penetration(1), 0.05, 1e-15);
  EXPECT_NEAR(r.min_clearance, -0.05, 1e-15);
  EXPECT_EQ(r.colliding_pairs, 1);
  acm.allow(1, 2);
  const SelfCollisionPairs<double> none(two, acm, 0.0, 1.0);
  EXPECT_EQ(none.num_sphere_pairs(), 0);
  none.evaluate(P, 0.0, r);
  EXPECT_EQ(r.penetration.maxCoeff(), 0.0);
  EXPECT_NE(thrown_message([&] { pairs.evaluate(Matrix3X<double>(3, 3), 0.0, r); }).find("centres P"),
            std::string::npos);
}

// ---- Collision report ----------------------------------------------------------------------

// The two-link arm at q = (0, 0) has spheres at (0.5, 0, 0) r 0.1 and (1.5, 0, 0) r 0.2. The box
// is a 1 m cube whose -x face is at box_min_x (or, with size, any cube).
struct TwoLinkScene {
  TwoLinkRobot robot;
  AllowedCollisionMatrix acm{3};
  PrimitiveUnion<double> nothing;
  Box<double> box;
  explicit TwoLinkScene(double box_min_x, double size = 1.0)
      : box(Pose<double>{Matrix3<double>::Identity(), Vector3d(box_min_x + size / 2, 0, 0)}, Vector3d::Constant(size)) {
    acm.allow(1, 2);
  }
};

TEST(CollisionReport, SphereHalfInsideABoxAndEachClamp) {
  // Box face at x = 1.6: sphere 1 (r 0.2 at x = 1.5) has d = 0.1, d_p = r - d = 0.1 = r/2.
  TwoLinkScene s(1.6);
  const SelfCollisionPairs<double> self(s.robot, s.acm, 0.0);
  auto fields = make_collision_fields(s.box, 0.0, s.nothing, 0.0, 0.0);
  CollisionReport<TwoLinkRobot> report(s.robot);
  collision_report(s.robot, fields, self, Eigen::Vector2d(0, 0), report);
  const double total = ball(0.1) + ball(0.2);
  const auto& e = report.environment;
  EXPECT_NEAR(e.min_clearance, -0.1, 1e-12);
  EXPECT_EQ(e.closest_sphere, 1);
  EXPECT_NEAR(e.penetration(1), 0.1, 1e-12);
  EXPECT_EQ(e.penetration(0), 0.0);
  EXPECT_NEAR(e.overlap_volume, ball(0.2) - ball(0.1), 1e-12);  // shell between r/2 and r
  EXPECT_NEAR(e.eta, (ball(0.2) - ball(0.1)) / total, 1e-12);
  EXPECT_EQ(e.colliding, 1);
  EXPECT_TRUE(report.in_collision());
  EXPECT_EQ(report.static_body.min_clearance, std::numeric_limits<double>::infinity());

  // Margin and padding move the reference: with padding 0.02 and margin 0.03 the depth is
  // 0.1 + 0.05 and the clearance -0.12.
  const SelfCollisionPairs<double> self_padded(s.robot, s.acm, 0.02);
  fields = make_collision_fields(s.box, 0.03, s.nothing, 0.0, 0.02);
  collision_report(s.robot, fields, self_padded, Eigen::Vector2d(0, 0), report);
  EXPECT_NEAR(report.environment.penetration(1), 0.15, 1e-12);
  EXPECT_NEAR(report.environment.min_clearance, -0.12, 1e-12);
  EXPECT_NEAR(report.environment.penetration_sum, 0.15, 1e-12);

  // Centre inside the box (face at 1.4): depth 0.3 > r is reported unclamped, the volume clamps
  // to the whole sphere.
  TwoLinkScene deep(1.4);
  fields = make_collision_fields(deep.box, 0.0, deep.nothing, 0.0, 0.0);
  collision_report(deep.robot, fields, self, Eigen::Vector2d(0, 0), report);
  EXPECT_NEAR(report.environment.penetration(1), 0.3, 1e-12);
  EXPECT_NEAR(report.environment.overlap_volume, ball(0.2), 1e-12);
  // Both spheres whole: eta = 1 exactly.
  TwoLinkScene all(0.0, 3.0);
  fields = make_collision_fields(all.box, 0.0, all.nothing, 0.0, 0.0);
  collision_report(all.robot, fields, self, Eigen::Vector2d(0, 0), report);
  EXPECT_NEAR(report.environment.eta, 1.0, 1e-12);
  // Far: no penetration, eta 0, clearance exact.
  TwoLinkScene far(2.5);
  fields = make_collision_fields(far.box, 0.0, far.nothing, 0.0, 0.0);
  collision_report(far.robot, fields, self, Eigen::Vector2d(0, 0), report);
  EXPECT_EQ(report.environment.eta, 0.0);
  EXPECT_NEAR(report.environment.min_clearance, 0.8, 1e-12);
  EXPECT_FALSE(report.in_collision());
}

TEST(CollisionReport, SelfPartClampsEachSphereToItsRadius) {
  TwoLinkRobot robot;
  AllowedCollisionMatrix acm(3);
  const SelfCollisionPairs<double> self(robot, acm, 0.0, 1.0);
  PrimitiveUnion<double> nothing;
  auto fields = make_collision_fields(nothing, 0.0, nothing, 0.0, 0.0);
  CollisionReport<TwoLinkRobot> report(robot);
  // The centres are cos(q2 / 2) apart: 1 m stretched out, no overlap.
  collision_report(robot, fields, self, Eigen::Vector2d(0, 0), report);
  EXPECT_EQ(report.self.overlap_volume, 0.0);
  // Fold until the centres are 0.15 apart: overlap 0.1 + 0.2 - 0.15 = 0.15 -> sphere 0 (r 0.1)
  // clamps to whole, sphere 1 (r 0.2) has d_p = 0.15.
  collision_report(robot, fields, self, Eigen::Vector2d(0.3, 2 * std::acos(0.15)), report);
  EXPECT_NEAR(report.self.penetration(0), 0.15, 1e-9);
  EXPECT_NEAR(report.self.penetration(1), 0.15, 1e-9);
  const double v1 = ball(0.2) - ball(0.05);
  EXPECT_NEAR(report.self.overlap_volume, ball(0.1) + v1, 1e-9);
  EXPECT_NEAR(report.self.eta, (ball(0.1) + v1) / (ball(0.1) + ball(0.2)), 1e-9);
  EXPECT_EQ(report.self.colliding, 1);
}

// A voxel shelf-like environment and a static-body field from the Centauro model.
struct CentauroWorld {
  SphereRobot<double> robot{centauro()};
  VoxelSdf<double> env;
  StaticBodyField<double> body;
  static VoxelSdf<double> make_env() {
    GridSpec<double> spec;
    spec.min_G = Vector3d(-0.2, -1.0, -0.3);
    spec.max_G = Vector3d(1.4, 1.0, 1.4);
    spec.resolution = 0.04;  // coarse: fast under sanitizers; the logic does not depend on h
    OccupancyGrid<double> grid(spec);
    const Pose<double> X{Matrix3<double>::Identity(), Vector3d(0.75, 0, 0.5)};
    grid.add(Box<double>(X, Vector3d(0.3, 1.0, 0.05)));
    grid.add(Box<double>(Pose<double>{Matrix3<double>::Identity(), Vector3d(0.6, 0.3, 0.9)}, Vector3d(0.1, 0.1, 0.6)));
    return VoxelSdf<double>(grid);
  }
  CentauroWorld() : env(make_env()), body(centauro(), StaticBodyOptions<double>{}) {}
  // The report's inputs as the planner sets them up: rigid and adjacent links allowed, 1 cm
  // padding, margins 5 cm (environment) and 1 cm (static body), each arm's first link masked out
  // of the static-body test.
  [[nodiscard]] SelfCollisionPairs<double> self_pairs() const {
    return SelfCollisionPairs<double>(robot, AllowedCollisionMatrix::adjacent_and_rigid(centauro()), 0.01);
  }
  [[nodiscard]] CollisionFields<VoxelSdf<double>, VoxelSdf<double>> masked_fields() const {
    auto fields = make_collision_fields(env, 0.05, body.field(), 0.01, 0.01);
    fields.static_body_spheres = body.sphere_mask(robot);
    return fields;
  }
};

TEST(CollisionReport, LowerBoundPathEqualsEvaluatingEverySphere) {
  const CentauroWorld w;
  const SelfCollisionPairs<double> self = w.self_pairs();
  const auto fields = w.masked_fields();
  CollisionReport<SphereRobot<double>> fast(w.robot), full(w.robot);
  full.all_distances = true;
  Rng rng(13);
  Index exact_fast = 0, exact_full = 0, hits = 0;
  for (int t = 0; t < 300; ++t) {
    const VectorXd q = random_q(w.robot, rng);
    collision_report(w.robot, fields, self, q, fast);
    collision_report(w.robot, fields, self, q, full);
    const VoxelSdf<double>* field_of[2] = {&w.env, &w.body.field()};
    int part = 0;
    for (auto [a, b] : {std::pair{&fast.environment, &full.environment}, std::pair{&fast.static_body, &full.static_body}}) {
      ASSERT_EQ(a->min_clearance, b->min_clearance);
      ASSERT_TRUE(a->min_clearance_exact);
      // The closest sphere may differ on ties (two spheres outside the region); its clearance may not.
      const Index c = a->closest_sphere;
      ASSERT_GE(c, 0);
      ASSERT_EQ(field_of[part++]->distance(fast.centers.col(c)) - w.robot.radii()(c) - 0.01, a->min_clearance);
      ASSERT_EQ((a->penetration - b->penetration).cwiseAbs().maxCoeff(), 0.0);
      ASSERT_NEAR(a->overlap_volume, b->overlap_volume, 1e-12 * (1 + b->overlap_volume));
      ASSERT_EQ(a->colliding, b->colliding);
      ASSERT_EQ(a->outside_count, b->outside_count);
    }
    exact_fast += fast.environment.exact_queries;
    exact_full += full.environment.exact_queries;
    hits += fast.environment.within_margin > 0;
    // Brute-force check of the environment part against the field directly.
    double best = std::numeric_limits<double>::infinity();
    for (Index i = 0; i < 112; ++i)
      best = std::min(best, w.env.distance(fast.centers.col(i)) - w.robot.radii()(i) - 0.01);
    ASSERT_EQ(fast.environment.min_clearance, best);
  }
  EXPECT_GT(hits, 10);
  EXPECT_LT(exact_fast, exact_full);  // the bounds saved work
}

// With an activation distance the report may stop at a lower bound: the minimum is exact below
// the activation distance, and otherwise a bound that is itself above it; penetrations never differ.
TEST(CollisionReport, ActivationDistanceKeepsTheMinimumExactBelowIt) {
  const CentauroWorld w;
  const SelfCollisionPairs<double> self = w.self_pairs();
  const auto fields = w.masked_fields();
  CollisionReport<SphereRobot<double>> fast(w.robot), full(w.robot);
  fast.activation_distance = 0.1;
  full.all_distances = true;
  Rng rng(29);
  Index exact = 0, bounded = 0, saved = 0;
  for (int t = 0; t < 300; ++t) {
    const VectorXd q = random_q(w.robot, rng);
    collision_report(w.robot, fields, self, q, fast);
    collision_report(w.robot, fields, self, q, full);
    for (auto [a, b] : {std::pair{&fast.environment, &full.environment}, std::pair{&fast.static_body, &full.static_body}}) {
      ASSERT_EQ((a->penetration - b->penetration).cwiseAbs().maxCoeff(), 0.0);
      ASSERT_EQ(a->colliding, b->colliding);
      ASSERT_EQ(a->outside_count, b->outside_count);
      if (b->min_clearance < 0.1) {
        ASSERT_TRUE(a->min_clearance_exact);
        ASSERT_EQ(a->min_clearance, b->min_clearance);
        ++exact;
      } else {
        ASSERT_LE(a->min_clearance, b->min_clearance);
        ASSERT_TRUE(a->min_clearance_exact ? a->min_clearance == b->min_clearance : a->min_clearance >= 0.1);
        bounded += !a->min_clearance_exact;
      }
      saved += b->exact_queries - a->exact_queries;
      ASSERT_EQ(a->bound_queries, w.robot.num_spheres());
    }
  }
  EXPECT_GT(exact, 50);
  EXPECT_GT(bounded, 10) << exact;
  EXPECT_GT(saved, 300 * 150);  // most spheres need no exact value
}

TEST(CollisionReport, BatchedBlockBoundsAreExactLowerBoundsBothPolicies) {
  const CentauroWorld w;
  Rng rng(17);
  Matrix3X<double> P(3, 4000);
  const AlignedBox3<double> wide(Vector3d(-1.5, -1.5, -1.2), Vector3d(2.0, 1.5, 1.8));  // beyond both grids
  for (Index i = 0; i < P.cols(); ++i) P.col(i) = test::random_point(rng, wide);
  Eigen::VectorXd lb(P.cols());
  Index outside_env = 0, outside_body = 0;
  for (const VoxelSdf<double>* f : {&w.env, &w.body.field()}) {
    f->lower_bounds(P, lb);
    for (Index i = 0; i < P.cols(); ++i) {
      const double d = f->distance(P.col(i));
      ASSERT_NEAR(lb(i), f->lower_bound(P.col(i)), 1e-9);  // outside: two roundings of one distance
      ASSERT_LE(lb(i), d + 1e-12) << P.col(i).transpose();
      if (!f->contains(P.col(i))) (f == &w.env ? outside_env : outside_body) += 1;
    }
  }
  EXPECT_GT(outside_env, 100);   // kCollision: kOutsideDistance there (== distance)
  EXPECT_GT(outside_body, 100);  // kLowerBound: the border bound (<= distance)
  // The static body's bound outside its grid is positive and grows with the distance to it.
  EXPECT_GT(w.body.field().lower_bound(Vector3d(1.9, 0, 0)), w.body.field().lower_bound(Vector3d(1.0, 0, 0)));
}

TEST(CollisionReport, EveryBlockSizeBoundsTheFieldAndBadSizesAreRejected) {
  GridSpec<double> spec;
  spec.min_G = Vector3d(-0.5, -0.5, -0.5);
  spec.max_G = Vector3d(0.5, 0.5, 0.5);
  spec.resolution = 0.02;
  OccupancyGrid<double> grid(spec);
  grid.add(Box<double>(Pose<double>{Matrix3<double>::Identity(), Vector3d(0.1, 0, 0)}, Vector3d(0.2, 0.3, 0.05)));
  Rng rng(19);
  Matrix3X<double> P(3, 2000);
  for (Index i = 0; i < P.cols(); ++i) P.col(i) = test::random_point(rng, AlignedBox3<double>(spec.min_G, spec.max_G));
  Eigen::VectorXd lb(P.cols());
  double previous_mean = -1e9;
  for (Index block : {2, 4, 8, 16, 64}) {
    const VoxelSdf<double> f(grid, block);
    EXPECT_EQ(f.block_size(), block);
    f.lower_bounds(P, lb);
    for (Index i = 0; i < P.cols(); ++i) ASSERT_LE(lb(i), f.distance(P.col(i)) + 1e-12) << "block " << block;
    // Bigger blocks give looser (smaller) bounds on average.
    EXPECT_LE(lb.mean(), previous_mean == -1e9 ? 1e9 : previous_mean + 1e-12);
    previous_mean = lb.mean();
  }
  for (Index bad : {0, 1, 3, 12, 128})
    EXPECT_NE(thrown_message([&] { VoxelSdf<double>(grid, bad); }).find("block_size"), std::string::npos) << bad;
}

TEST(CollisionReport, AllocatesNothingAndRejectsBadInput) {
  const CentauroWorld w;
  const auto acm = AllowedCollisionMatrix::adjacent_and_rigid(centauro());
  const SelfCollisionPairs<double> self(w.robot, acm, 0.01);
  auto fields = make_collision_fields(w.env, 0.05, w.body.field(), 0.01, 0.01);
  CollisionReport<SphereRobot<double>> report(w.robot);
  const VectorXd q = w.robot.model().neutral_configuration();
  collision_report(w.robot, fields, self, q, report);  // warm-up (first use)
  report.gradients = true;
  collision_report(w.robot, fields, self, q, report);
  for (bool gradients : {false, true}) {
    report.gradients = gradients;
    motiongen::test::AllocationCounter guard;
    collision_report(w.robot, fields, self, q, report);
    EXPECT_EQ(guard.count(), 0u) << "gradients " << gradients;
  }
  // Gradients agree with finite differences of the field at the sphere centres.
  for (Index i = 0; i < 112; i += 17) {
    const Vector3d c = report.centers.col(i);
    Vector3d fd;
    for (int a = 0; a < 3; ++a) {
      Vector3d e = Vector3d::Zero();
      e(a) = 1e-6;
      fd(a) = (w.env.distance(c + e) - w.env.distance(c - e)) / 2e-6;
    }
    EXPECT_LT((fd - report.gradient_env.col(i)).norm(), 1e-5);
  }
  EXPECT_NE(thrown_message([&] { collision_report(w.robot, fields, self, VectorXd::Zero(3), report); }).find("q"),
            std::string::npos);
  auto bad = fields;
  bad.environment_margin = -0.1;
  EXPECT_NE(thrown_message([&] { collision_report(w.robot, bad, self, q, report); }).find(">= 0"), std::string::npos);
  bad = fields;
  bad.static_body_spheres.assign(5, 1);
  EXPECT_NE(thrown_message([&] { collision_report(w.robot, bad, self, q, report); }).find("static_body_spheres"),
            std::string::npos);
  bad = fields;
  bad.padding = 0.02;
  EXPECT_NE(thrown_message([&] { collision_report(w.robot, bad, self, q, report); }).find("padding"),
            std::string::npos);
}

TEST(StaticBody, FieldCoversTheModelsStaticShapesAndMasksFirstArmLinks) {
  const CentauroWorld w;
  // Every static element's centre is inside the field; a point 30 cm in front of the chest is not.
  int inside = 0;
  for (const auto& e : centauro().collision_elements()) {
    if (e.name.find("_static_") == std::string::npos) continue;
    kinematics::Data<double> d(centauro());
    kinematics::forward_kinematics(centauro(), d, centauro().neutral_configuration());
    const Vector3d c = d.X_W_link[static_cast<std::size_t>(e.link)] * e.origin.p;
    EXPECT_LT(w.body.field().distance(c), 0.0) << e.name;
    ++inside;
  }
  EXPECT_EQ(inside, static_cast<int>(w.body.element_names().size()));
  EXPECT_GE(inside, 6);
  const auto mask = w.body.sphere_mask(w.robot);
  ASSERT_EQ(mask.size(), 112u);
  Index masked = 0;
  for (Index s = 0; s < 112; ++s) {
    masked += mask[static_cast<std::size_t>(s)] == 0;
    if (w.robot.sphere_name(s).rfind("arm1_1", 0) == 0) {
      EXPECT_EQ(mask[static_cast<std::size_t>(s)], 0);
    }
    if (w.robot.sphere_name(s).rfind("arm1_4", 0) == 0) {
      EXPECT_EQ(mask[static_cast<std::size_t>(s)], 1);
    }
  }
  EXPECT_GT(masked, 0);
  EXPECT_LT(masked, 20);
}

// A mesh on a static link (the vendor arm's link1, made static by locking joint1) is filled as a
// solid: negative inside, and within the documented one-sided bounds of the exact union of the
// static shapes (the STL is a 0.08 x 0.08 x 0.16 m box, tests/data/vendor_robot/README.md).
TEST(StaticBody, MeshesOnStaticLinksAreFilledAsSolids) {
  const std::string data = MOTIONGEN_TEST_DATA_DIR;
  const kinematics::Model<double> arm =
      kinematics::ModelBuilder<double>(kinematics::load_urdf_file(data + "/vendor_robot/urdf/vendor_arm.urdf",
                                                                  kinematics::UrdfOptions{{data}}))
          .lock_joints({{"joint1", 0.0}})
          .build();
  const StaticBodyField<double> body(arm, StaticBodyOptions<double>{0.01, 0.1});
  const auto& names = body.element_names();
  ASSERT_NE(std::find(names.begin(), names.end(), "link1_shell"), names.end());
  kinematics::Data<double> d(arm);
  kinematics::forward_kinematics(arm, d, arm.neutral_configuration());
  PrimitiveUnion<double> exact;
  for (const auto& e : arm.collision_elements()) {
    if (std::find(names.begin(), names.end(), e.name) == names.end()) continue;
    const Pose<double> X = d.X_W_link[static_cast<std::size_t>(e.link)] * e.origin;
    switch (e.type) {
      case kinematics::ShapeType::kBox: exact.add(Box<double>(X, e.size)); break;
      case kinematics::ShapeType::kCylinder: exact.add(Cylinder<double>(X, e.size.x(), e.size.y())); break;
      case kinematics::ShapeType::kSphere: exact.add(Sphere<double>(X, e.radius())); break;
      case kinematics::ShapeType::kMesh: exact.add(Box<double>(X, Vector3d(0.08, 0.08, 0.16))); break;
    }
  }
  const auto shell = std::find_if(arm.collision_elements().begin(), arm.collision_elements().end(),
                                  [](const auto& e) { return e.name == "link1_shell"; });
  const Pose<double> X_shell = d.X_W_link[static_cast<std::size_t>(shell->link)] * shell->origin;
  EXPECT_LT(body.field().distance(X_shell.p), -0.03);  // the box's centre: 4 cm deep
  Rng rng(31);
  const AlignedBox3<double> region = body.field().bounds();
  int near = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vector3d p = test::random_point(rng, region);
    const double truth = exact.distance(p);
    // Outside only: inside overlapping parts the union's minimum is not its signed distance.
    if (truth <= 0.0 || truth > 0.08) continue;
    ++near;
    const double error = body.field().distance(p) - truth;
    ASSERT_LE(error, 0.45 * 0.01) << p.transpose();  // the dangerous side, below the 1 cm padding
    ASSERT_GE(error, -2.0 * 0.01) << p.transpose();
  }
  EXPECT_GT(near, 300) << near;
}

// A mesh that is not closed on a static link is an error naming the model, element and edge.
TEST(StaticBody, OpenMeshOnAStaticLinkIsAnErrorNamingTheElement) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("motiongen_static_open_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream stl(dir / "open.stl");
    stl << "solid open\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\nvertex 0 0.1 0\n"
           "endloop\nendfacet\nendsolid open\n";
    std::ofstream urdf(dir / "open.urdf");
    urdf << "<robot name=\"opened\"><link name=\"base\"><collision name=\"lid\"><geometry>"
            "<mesh filename=\"open.stl\"/></geometry></collision></link></robot>\n";
  }
  const kinematics::Model<double> m = kinematics::load_urdf_file(dir / "open.urdf");
  const std::string msg = thrown_message([&] { StaticBodyField<double>(m, StaticBodyOptions<double>{}); });
  std::filesystem::remove_all(dir);
  EXPECT_NE(msg.find("opened"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lid"), std::string::npos) << msg;
  EXPECT_NE(msg.find("hole"), std::string::npos) << msg;
}

}  // namespace
}  // namespace motiongen::collision
