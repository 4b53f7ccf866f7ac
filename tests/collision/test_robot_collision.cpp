// Robot spheres (PlanningRobot), self-collision and the collision report.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "motiongen/collision/collision_report.hpp"
#include "motiongen/collision/static_body.hpp"
#include "motiongen/collision/trajectory_validation.hpp"
#include "motiongen/collision/voxel_sdf.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/kinematics/model_builder.hpp"
#include "motiongen/kinematics/urdf.hpp"
#include "error_message.hpp"
#include "sdf_test_util.hpp"

namespace motiongen::collision {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;
using motiongen::test::error_message;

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
  int num_frames() const { return 1; }  // the tip (end of link 2), x along link 2
  friend void sphere_centers(const TwoLinkRobot&, Data&, const Eigen::Ref<const MatrixX<double>>& Q,
                             Eigen::Ref<Matrix3X<double>> P) {
    for (Index k = 0; k < Q.cols(); ++k) {
      const double a = Q(0, k), b = Q(0, k) + Q(1, k);
      P.col(2 * k) = 0.5 * Vector3d(std::cos(a), std::sin(a), 0);
      P.col(2 * k + 1) = 2.0 * P.col(2 * k) + 0.5 * Vector3d(std::cos(b), std::sin(b), 0);
    }
  }
  friend void sphere_centers(const TwoLinkRobot& r, Data& d, const Eigen::Ref<const MatrixX<double>>& Q,
                             Eigen::Ref<Matrix3X<double>> P, std::span<Pose<double>> X) {
    sphere_centers(r, d, Q, P);
    for (Index k = 0; k < Q.cols(); ++k) {
      const double b = Q(0, k) + Q(1, k);
      X[static_cast<std::size_t>(k)] =
          Pose<double>{Eigen::AngleAxisd(b, Vector3d::UnitZ()).toRotationMatrix(), P.col(2 * k + 1)};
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
  EXPECT_NE(error_message([&] { (void)checks_for_segment(two, VectorXd::Zero(2), VectorXd::Zero(3), 0.01); })
                .find("q_b"), std::string::npos);
  EXPECT_NE(error_message([&] { (void)checks_for_segment(two, Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), 0.0); })
                .find("delta"), std::string::npos);
  const SphereRobot<double> robot(centauro());
  auto data = robot.make_data();
  Matrix3X<double> P(3, 112);
  EXPECT_NE(error_message([&] { sphere_centers(robot, data, VectorXd::Zero(3), P); }).find("one row per joint"),
            std::string::npos);
  VectorXd q = VectorXd::Zero(robot.dof());
  q(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_message([&] { sphere_centers(robot, data, q, P); }).find("Q"), std::string::npos);
  Matrix3X<double> small(3, 5);
  EXPECT_NE(error_message([&] { sphere_centers(robot, data, VectorXd::Zero(robot.dof()), small); }).find("P"),
            std::string::npos);
  EXPECT_NE(error_message([&] { (void)robot.sphere_index("no_such_sphere"); }).find("no_such_sphere"),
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
  EXPECT_NE(error_message([&] { (void)acm.allowed(0, 1000); }).find("out of range"), std::string::npos);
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
  EXPECT_NE(error_message([&] { pairs.evaluate(Matrix3X<double>(3, 3), 0.0, r); }).find("centres P"),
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

// The report of one configuration with the environment, static-body and self parts in that order.
template <class R, class FE, class FS>
CollisionResult<double> report_at(const R& robot, const FE& env, double env_margin, const FS& body, double body_margin,
                                  const SelfCollisionPairs<double>& self, double padding, const VectorXd& q,
                                  double self_margin = 0.0) {
  const auto parts = collision_parts(environment_part(env, env_margin), static_body_part(body, body_margin),
                                     self_part(self, self_margin));
  CollisionOptions<double> options;
  options.padding = padding;
  CollisionScratch<R> scratch(robot);
  CollisionResult<double> result(parts.size(), robot.num_spheres());
  collision_report(robot, parts, options, q, scratch, result);
  return result;
}

TEST(CollisionReport, SphereHalfInsideABoxAndEachClamp) {
  // Box face at x = 1.6: sphere 1 (r 0.2 at x = 1.5) has d = 0.1, d_p = r - d = 0.1 = r/2.
  TwoLinkScene s(1.6);
  const SelfCollisionPairs<double> self(s.robot, s.acm, 0.0);
  const VectorXd q0 = VectorXd::Zero(2);
  auto report = report_at(s.robot, s.box, 0.0, s.nothing, 0.0, self, 0.0, q0);
  const double total = ball(0.1) + ball(0.2);
  const auto& e = report[0];
  EXPECT_NEAR(e.min_clearance, -0.1, 1e-12);
  EXPECT_EQ(e.closest_sphere, 1);
  EXPECT_NEAR(e.penetration(1), 0.1, 1e-12);
  EXPECT_EQ(e.penetration(0), 0.0);
  EXPECT_NEAR(e.overlap_volume, ball(0.2) - ball(0.1), 1e-12);  // shell between r/2 and r
  EXPECT_NEAR(e.eta, (ball(0.2) - ball(0.1)) / total, 1e-12);
  EXPECT_EQ(e.colliding, 1);
  EXPECT_TRUE(report.in_collision());
  EXPECT_EQ(report[1].min_clearance, std::numeric_limits<double>::infinity());

  // Margin and padding move the reference: with padding 0.02 and margin 0.03 the depth is
  // 0.1 + 0.05 and the clearance -0.12.
  const SelfCollisionPairs<double> self_padded(s.robot, s.acm, 0.02);
  report = report_at(s.robot, s.box, 0.03, s.nothing, 0.0, self_padded, 0.02, q0);
  EXPECT_NEAR(report[0].penetration(1), 0.15, 1e-12);
  EXPECT_NEAR(report[0].min_clearance, -0.12, 1e-12);
  EXPECT_NEAR(report[0].penetration_sum, 0.15, 1e-12);

  // Centre inside the box (face at 1.4): depth 0.3 > r is reported unclamped, the volume clamps
  // to the whole sphere.
  TwoLinkScene deep(1.4);
  report = report_at(deep.robot, deep.box, 0.0, deep.nothing, 0.0, self, 0.0, q0);
  EXPECT_NEAR(report[0].penetration(1), 0.3, 1e-12);
  EXPECT_NEAR(report[0].overlap_volume, ball(0.2), 1e-12);
  // Both spheres whole: eta = 1 exactly.
  TwoLinkScene all(0.0, 3.0);
  report = report_at(all.robot, all.box, 0.0, all.nothing, 0.0, self, 0.0, q0);
  EXPECT_NEAR(report[0].eta, 1.0, 1e-12);
  // Far: no penetration, eta 0, clearance exact.
  TwoLinkScene far(2.5);
  report = report_at(far.robot, far.box, 0.0, far.nothing, 0.0, self, 0.0, q0);
  EXPECT_EQ(report[0].eta, 0.0);
  EXPECT_NEAR(report[0].min_clearance, 0.8, 1e-12);
  EXPECT_FALSE(report.in_collision());
}

TEST(CollisionReport, SelfPartClampsEachSphereToItsRadius) {
  TwoLinkRobot robot;
  AllowedCollisionMatrix acm(3);
  const SelfCollisionPairs<double> self(robot, acm, 0.0, 1.0);
  PrimitiveUnion<double> nothing;
  // The centres are cos(q2 / 2) apart: 1 m stretched out, no overlap.
  auto report = report_at(robot, nothing, 0.0, nothing, 0.0, self, 0.0, VectorXd::Zero(2));
  EXPECT_EQ(report[2].overlap_volume, 0.0);
  // Fold until the centres are 0.15 apart: overlap 0.1 + 0.2 - 0.15 = 0.15 -> sphere 0 (r 0.1)
  // clamps to whole, sphere 1 (r 0.2) has d_p = 0.15.
  report = report_at(robot, nothing, 0.0, nothing, 0.0, self, 0.0, Eigen::Vector2d(0.3, 2 * std::acos(0.15)));
  EXPECT_NEAR(report[2].penetration(0), 0.15, 1e-9);
  EXPECT_NEAR(report[2].penetration(1), 0.15, 1e-9);
  const double v1 = ball(0.2) - ball(0.05);
  EXPECT_NEAR(report[2].overlap_volume, ball(0.1) + v1, 1e-9);
  EXPECT_NEAR(report[2].eta, (ball(0.1) + v1) / (ball(0.1) + ball(0.2)), 1e-9);
  EXPECT_EQ(report[2].colliding, 1);
}

// A voxel shelf-like environment and a static-body field from the Centauro model.
struct CentauroWorld {
  SphereRobot<double> robot{centauro(), {"left_hand_tcp", "right_hand_tcp"}};
  VoxelSdf<double> env;
  StaticBodyField<double> body;
  SelfCollisionPairs<double> self;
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
  // The report's inputs as the planner sets them up: rigid and adjacent links allowed, 1 cm
  // padding, margins 5 cm (environment) and 1 cm (static body), each arm's first link masked out
  // of the static-body test.
  CentauroWorld()
      : env(make_env()),
        body(centauro(), StaticBodyOptions<double>{}),
        self(robot, AllowedCollisionMatrix::adjacent_and_rigid(centauro()), 0.01) {}
  [[nodiscard]] auto parts() const {
    return collision_parts(environment_part(env, 0.05), static_body_part(body.field(), 0.01, body.sphere_mask(robot)),
                           self_part(self));
  }
  [[nodiscard]] static CollisionOptions<double> options() {
    CollisionOptions<double> o;
    o.padding = 0.01;
    return o;
  }
};

TEST(CollisionReport, LowerBoundPathEqualsEvaluatingEverySphere) {
  const CentauroWorld w;
  const auto parts = w.parts();
  CollisionScratch<SphereRobot<double>> scratch(w.robot);
  CollisionResult<double> fast(3, 112), full(3, 112);
  auto fast_options = w.options(), full_options = w.options();
  full_options.all_distances = true;
  Rng rng(13);
  Index exact_fast = 0, exact_full = 0, hits = 0;
  for (int t = 0; t < 300; ++t) {
    const VectorXd q = random_q(w.robot, rng);
    collision_report(w.robot, parts, full_options, q, scratch, full);
    collision_report(w.robot, parts, fast_options, q, scratch, fast);
    const Matrix3X<double> centers = scratch.centers_of(0);
    const VoxelSdf<double>* field_of[2] = {&w.env, &w.body.field()};
    for (std::size_t part = 0; part < 2; ++part) {
      const auto* a = &fast[part];
      const auto* b = &full[part];
      ASSERT_EQ(a->min_clearance, b->min_clearance);
      ASSERT_TRUE(a->min_clearance_exact);
      // The closest sphere may differ on ties (two spheres outside the region); its clearance may not.
      const Index c = a->closest_sphere;
      ASSERT_GE(c, 0);
      ASSERT_EQ(field_of[part]->distance(centers.col(c)) - w.robot.radii()(c) - 0.01, a->min_clearance);
      ASSERT_EQ((a->penetration - b->penetration).cwiseAbs().maxCoeff(), 0.0);
      ASSERT_NEAR(a->overlap_volume, b->overlap_volume, 1e-12 * (1 + b->overlap_volume));
      ASSERT_EQ(a->colliding, b->colliding);
      ASSERT_EQ(a->outside_count, b->outside_count);
    }
    exact_fast += fast[0].exact_queries;
    exact_full += full[0].exact_queries;
    hits += fast[0].within_margin > 0;
    // Brute-force check of the environment part against the field directly.
    double best = std::numeric_limits<double>::infinity();
    for (Index i = 0; i < 112; ++i) best = std::min(best, w.env.distance(centers.col(i)) - w.robot.radii()(i) - 0.01);
    ASSERT_EQ(fast[0].min_clearance, best);
  }
  EXPECT_GT(hits, 10);
  EXPECT_LT(exact_fast, exact_full);  // the bounds saved work
}

// With an activation distance the report may stop at a lower bound: the minimum is exact below
// the activation distance, and otherwise a bound that is itself above it; penetrations never differ.
TEST(CollisionReport, ActivationDistanceKeepsTheMinimumExactBelowIt) {
  const CentauroWorld w;
  const auto parts = w.parts();
  CollisionScratch<SphereRobot<double>> scratch(w.robot);
  CollisionResult<double> fast(3, 112), full(3, 112);
  auto fast_options = w.options(), full_options = w.options();
  fast_options.activation_distance = 0.1;
  full_options.all_distances = true;
  Rng rng(29);
  Index exact = 0, bounded = 0, saved = 0;
  for (int t = 0; t < 300; ++t) {
    const VectorXd q = random_q(w.robot, rng);
    collision_report(w.robot, parts, fast_options, q, scratch, fast);
    collision_report(w.robot, parts, full_options, q, scratch, full);
    for (std::size_t part = 0; part < 2; ++part) {
      const auto* a = &fast[part];
      const auto* b = &full[part];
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
    EXPECT_NE(error_message([&] { VoxelSdf<double>(grid, bad); }).find("block_size"), std::string::npos) << bad;
}

TEST(CollisionReport, AllocatesNothingAndGradientsMatchTheField) {
  const CentauroWorld w;
  const auto parts = w.parts();
  auto options = w.options();
  CollisionScratch<SphereRobot<double>> scratch(w.robot);
  CollisionResult<double> report(parts.size(), w.robot.num_spheres());
  const VectorXd q = w.robot.model().neutral_configuration();
  collision_report(w.robot, parts, options, q, scratch, report);  // warm-up (first use)
  options.gradients = true;
  collision_report(w.robot, parts, options, q, scratch, report);
  for (bool gradients : {false, true}) {
    options.gradients = gradients;
    motiongen::test::AllocationCounter guard;
    collision_report(w.robot, parts, options, q, scratch, report);
    EXPECT_EQ(guard.count(), 0u) << "gradients " << gradients;
  }
  // Gradients agree with finite differences of the field at the sphere centres.
  for (Index i = 0; i < 112; i += 17) {
    const Vector3d c = scratch.centers_of(0).col(i);
    Vector3d fd;
    for (int a = 0; a < 3; ++a) {
      Vector3d e = Vector3d::Zero();
      e(a) = 1e-6;
      fd(a) = (w.env.distance(c + e) - w.env.distance(c - e)) / 2e-6;
    }
    EXPECT_LT((fd - report[0].gradient.col(i)).norm(), 1e-5);
  }
}

// A batch of K configurations gives, for each, exactly the single-configuration report; one
// scratch serves batches of different sizes (growing once), and a repeated batch allocates nothing.
TEST(CollisionReport, BatchEqualsPerConfigurationAndScratchIsReused) {
  const CentauroWorld w;
  const Sphere<double> held(Pose<double>{}, 0.05);  // a ball in the left hand's TCP frame
  const Pose<double> X_F_O{Matrix3<double>::Identity(), Vector3d(0, 0, 0.1)};
  const auto parts = collision_parts(environment_part(w.env, 0.05),
                                     static_body_part(w.body.field(), 0.01, w.body.sphere_mask(w.robot)),
                                     self_part(w.self), attached_part(held, 0, X_F_O, 0.02));
  Rng rng(41);
  constexpr Index K = 20;
  MatrixX<double> Q(w.robot.dof(), K);
  for (Index k = 0; k < K; ++k) Q.col(k) = random_q(w.robot, rng);
  for (bool gradients : {false, true}) {
    auto options = w.options();
    options.gradients = gradients;
    CollisionScratch<SphereRobot<double>> scratch(w.robot);  // made for one configuration: grows
    auto batch = make_collision_results(w.robot, parts, K);
    collision_report(w.robot, parts, options, Q, scratch, batch);
    CollisionScratch<SphereRobot<double>> single_scratch(w.robot);
    CollisionResult<double> single(parts.size(), w.robot.num_spheres());
    for (Index k = 0; k < K; ++k) {
      collision_report(w.robot, parts, options, Q.col(k), single_scratch, single);
      ASSERT_EQ((scratch.centers_of(k) - single_scratch.centers_of(0)).cwiseAbs().maxCoeff(), 0.0);
      const auto& b = batch[static_cast<std::size_t>(k)];
      for (std::size_t p = 0; p < parts.size(); ++p) {
        ASSERT_EQ(b[p].min_clearance, single[p].min_clearance) << "configuration " << k << " part " << p;
        ASSERT_EQ(b[p].closest_sphere, single[p].closest_sphere);
        ASSERT_EQ(b[p].penetration, single[p].penetration);
        ASSERT_EQ(b[p].eta, single[p].eta);
        ASSERT_EQ(b[p].colliding, single[p].colliding);
        ASSERT_EQ(b[p].exact_queries, single[p].exact_queries);
        if (gradients && p != 2) {
          ASSERT_EQ(b[p].gradient, single[p].gradient);
        }
      }
    }
    // The grown scratch, reused for a smaller and then the same batch: same answers, no allocation.
    auto three = make_collision_results(w.robot, parts, 3);
    collision_report(w.robot, parts, options, Q.leftCols(3), scratch, three);
    for (std::size_t k = 0; k < 3; ++k) ASSERT_EQ(three[k][0].min_clearance, batch[k][0].min_clearance);
    {
      motiongen::test::AllocationCounter guard;
      collision_report(w.robot, parts, options, Q, scratch, batch);
      EXPECT_EQ(guard.count(), 0u) << "gradients " << gradients;
    }
  }
}

// K rollouts split over two threads, one scratch each, each writing its slice of one results
// vector from its slice of Q (no copies): the same answers as one serial call.
TEST(CollisionReport, RolloutsOnThreadsWithOneScratchEach) {
  const CentauroWorld w;
  const auto parts = w.parts();
  const auto options = w.options();
  constexpr Index K = 24, half = K / 2;
  Rng rng(53);
  MatrixX<double> Q(w.robot.dof(), K);
  for (Index k = 0; k < K; ++k) Q.col(k) = random_q(w.robot, rng);
  CollisionScratch<SphereRobot<double>> serial_scratch(w.robot, K);
  auto serial = make_collision_results(w.robot, parts, K);
  collision_report(w.robot, parts, options, Q, serial_scratch, serial);
  auto threaded = make_collision_results(w.robot, parts, K);
  std::vector<CollisionScratch<SphereRobot<double>>> scratch;
  for (int t = 0; t < 2; ++t) scratch.emplace_back(w.robot, half);
  const std::span<CollisionResult<double>> all(threaded);
  std::thread first([&] { collision_report(w.robot, parts, options, Q.leftCols(half), scratch[0], all.first(half)); });
  std::thread second([&] { collision_report(w.robot, parts, options, Q.rightCols(half), scratch[1], all.last(half)); });
  first.join();
  second.join();
  for (std::size_t k = 0; k < static_cast<std::size_t>(K); ++k)
    for (std::size_t p = 0; p < parts.size(); ++p) {
      ASSERT_EQ(threaded[k][p].min_clearance, serial[k][p].min_clearance) << k << " " << p;
      ASSERT_EQ(threaded[k][p].penetration, serial[k][p].penetration) << k << " " << p;
    }
}

// An attached field moves with its frame: on the two-link arm a ball of radius 0.1 held 0.2 m
// along the tip frame's x axis is tested against sphere 0 (r 0.1, at the middle of link 1).
TEST(CollisionReport, AttachedFieldFollowsItsFrame) {
  TwoLinkScene s(2.5);
  const SelfCollisionPairs<double> self(s.robot, s.acm, 0.0);
  const Sphere<double> ball_O(Pose<double>{}, 0.1);
  const Pose<double> X_F_O{Matrix3<double>::Identity(), Vector3d(0.2, 0, 0)};
  const std::vector<std::uint8_t> only_sphere0 = {1, 0};
  const auto without = collision_parts(environment_part(s.box, 0.0), self_part(self));
  const auto with = collision_parts(environment_part(s.box, 0.0), self_part(self),
                                    attached_part(ball_O, 0, X_F_O, 0.05, only_sphere0));
  CollisionOptions<double> options;
  options.gradients = true;
  CollisionScratch<TwoLinkRobot> scratch(s.robot);
  CollisionResult<double> a(without.size(), 2), b(with.size(), 2);
  // Stretched out: the ball is at (1.7, 0, 0), 1.2 m from sphere 0: clearance 1.0.
  collision_report(s.robot, with, options, Eigen::Vector2d(0, 0), scratch, b);
  EXPECT_NEAR(b[2].min_clearance, 1.0, 1e-12);
  EXPECT_EQ(b[2].penetration_sum, 0.0);
  // q2 = pi/2: the tip is at (1, 0.5) facing +y, the ball at (1, 0.7); sphere 0 at (0.5, 0).
  const Eigen::Vector2d q(0, std::numbers::pi / 2);
  collision_report(s.robot, without, options, q, scratch, a);
  collision_report(s.robot, with, options, q, scratch, b);
  const Vector3d offset(-0.5, -0.7, 0);
  EXPECT_NEAR(b[2].min_clearance, offset.norm() - 0.2, 1e-12);
  EXPECT_EQ(b[2].closest_sphere, 0);
  EXPECT_LT((b[2].gradient.col(0) - offset.normalized()).norm(), 1e-12);  // rotated back to the world
  EXPECT_EQ(b[2].distance(1), std::numeric_limits<double>::infinity());  // masked out
  // The other parts are the same with and without it.
  for (std::size_t p = 0; p < 2; ++p) EXPECT_EQ(a[p].min_clearance, b[p].min_clearance);
  // Folded (q2 = pi): the tip is on sphere 0 facing -x, the ball at (0.3, 0): 0.2 apart, so the
  // spheres touch (clearance 0) and the margin 0.05 gives d_p = 0.05.
  collision_report(s.robot, with, options, Eigen::Vector2d(0, std::numbers::pi), scratch, b);
  EXPECT_NEAR(b[2].min_clearance, 0.0, 1e-12);
  EXPECT_NEAR(b[2].penetration(0), 0.05, 1e-12);
  EXPECT_EQ(b[2].within_margin, 1);
  EXPECT_GT(b[2].eta, 0.0);
  EXPECT_GT(b.min_clearance(), -1e-12);
  collision_report(s.robot, without, options, Eigen::Vector2d(0, std::numbers::pi), scratch, a);
  EXPECT_GT(a.min_clearance(), b.min_clearance());
}

// A part written outside collision/: the floor z = height, a user's own CollisionPartFor type.
struct FloorPart {
  double height = 0;
  void validate(const PartContext<double>& c) const {
    check(std::isfinite(height), "collision_report: part ", c.index, " (floor): height must be finite");
  }
  void evaluate(const PartInput<double>& in, PartScratch<double>&, PartReport<double>& out) const {
    out = PartReport<double>{};
    out.penetration = VectorXd::Zero(in.centers.cols());
    out.distance = VectorXd::Zero(in.centers.cols());
    for (Index i = 0; i < in.centers.cols(); ++i) {
      const double clearance = in.centers(2, i) - height - in.radii(i) - in.options.padding;
      if (clearance < out.min_clearance) {
        out.min_clearance = clearance;
        out.closest_sphere = i;
      }
      out.colliding += clearance < 0;
    }
  }
};
static_assert(CollisionPartFor<FloorPart, double>);

TEST(CollisionReport, AUserPartJoinsTheFold) {
  TwoLinkScene s(2.5);
  const SelfCollisionPairs<double> self(s.robot, s.acm, 0.0);
  // The arm lies in z = 0: a floor at z = -0.25 is 0.05 below sphere 1 (r 0.2), 0.15 below sphere 0.
  const auto parts = collision_parts(environment_part(s.box, 0.0), FloorPart{-0.25}, self_part(self));
  CollisionScratch<TwoLinkRobot> scratch(s.robot);
  CollisionResult<double> r(parts.size(), 2);
  collision_report(s.robot, parts, CollisionOptions<double>{}, Eigen::Vector2d(0, 0), scratch, r);
  EXPECT_NEAR(r[1].min_clearance, 0.05, 1e-12);
  EXPECT_EQ(r[1].closest_sphere, 1);
  EXPECT_FALSE(r.in_collision());
  EXPECT_NEAR(r[0].min_clearance, 0.8, 1e-12);  // the others are unchanged by it
  const auto raised = collision_parts(environment_part(s.box, 0.0), FloorPart{-0.05}, self_part(self));
  collision_report(s.robot, raised, CollisionOptions<double>{}, Eigen::Vector2d(0, 0), scratch, r);
  EXPECT_EQ(r[1].colliding, 2);
  EXPECT_TRUE(r.in_collision());
  EXPECT_THAT(motiongen::test::error_message([&] {
                collision_report(s.robot, collision_parts(FloorPart{std::nan("")}), CollisionOptions<double>{},
                                 Eigen::Vector2d(0, 0), scratch, r);
              }),
              ::testing::HasSubstr("collision_report: part 0 (floor): height must be finite"));
  EXPECT_THAT(motiongen::test::error_message([&] {
                collision_report(s.robot, collision_parts(FloorPart{0.0}), CollisionOptions<double>{},
                                 Eigen::Vector2d(0, 0), scratch, r);
              }),
              ::testing::HasSubstr("results[0] was made for 3 parts, the call has 1"));
}

TEST(CollisionReport, BadInputNamesWhatIsWrong) {
  const CentauroWorld w;
  const auto parts = w.parts();
  const auto options = w.options();
  CollisionScratch<SphereRobot<double>> scratch(w.robot);
  auto results = make_collision_results(w.robot, parts, 4);
  MatrixX<double> Q = MatrixX<double>::Zero(w.robot.dof(), 4);
  const auto message = [&](auto&& f) { return motiongen::test::error_message(f); };
  using ::testing::HasSubstr;
  EXPECT_THAT(message([&] { collision_report(w.robot, parts, options, MatrixX<double>::Zero(3, 4), scratch, results); }),
              HasSubstr("Q must have one row per joint"));
  Q(2, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(message([&] { collision_report(w.robot, parts, options, Q, scratch, results); }),
              HasSubstr("Q(2, 3) (joint 2 of configuration 3) is not finite"));
  Q(2, 3) = 0;
  auto three = make_collision_results(w.robot, parts, 3);
  EXPECT_THAT(message([&] { collision_report(w.robot, parts, options, Q, scratch, three); }),
              HasSubstr("results has 3 entries, Q has 4 configurations"));
  const auto two_parts = collision_parts(environment_part(w.env, 0.05), self_part(w.self));
  EXPECT_THAT(message([&] { collision_report(w.robot, two_parts, options, Q, scratch, results); }),
              HasSubstr("results[0] was made for 3 parts, the call has 2"));
  EXPECT_THAT(message([&] { collision_report(w.robot, collision_parts(environment_part(w.env, -0.1)), options, Q,
                                             scratch, results); }),
              HasSubstr("part 0 (environment): margin must be finite and >= 0"));
  EXPECT_THAT(message([&] {
                collision_report(w.robot, collision_parts(self_part(w.self), static_body_part(w.env, 0.0, {1, 1, 1})),
                                 options, Q.col(0), scratch, results[0]);
              }),
              HasSubstr("part 1 (static body): the sphere mask has 3 entries, the robot 112 spheres"));
  auto padded = options;
  padded.padding = 0.02;
  EXPECT_THAT(message([&] { collision_report(w.robot, parts, padded, Q, scratch, results); }),
              HasSubstr("part 2 (self): the pairs use padding 0.01, the options 0.02"));
  const Sphere<double> held(Pose<double>{}, 0.05);
  EXPECT_THAT(message([&] {
                collision_report(w.robot, collision_parts(attached_part(held, 2, Pose<double>{}, 0.0)), options,
                                 Q.col(0), scratch, results[0]);
              }),
              HasSubstr("part 0 (attached field): frame 2 is not one the robot reports (it reports 2)"));
  const SphereRobot<double> plain(centauro());  // no frames reported
  CollisionScratch<SphereRobot<double>> wrong(plain);
  EXPECT_THAT(message([&] { collision_report(w.robot, parts, options, Q, wrong, results); }),
              HasSubstr("the scratch was made for a robot with 112 spheres and 0 frames, this one has 112 and 2"));
}

// The same pass that computes the sphere centres gives the requested frames' poses, equal to
// forward_kinematics + frame_pose; an unknown frame name is an error naming it.
TEST(SphereRobot, ReportsRequestedFramePosesFromTheSamePass) {
  const SphereRobot<double> robot(centauro(), {"left_hand_tcp", "right_hand_tcp", "torso_2"});
  ASSERT_EQ(robot.num_frames(), 3);
  EXPECT_EQ(robot.frame_slot("right_hand_tcp"), 1);
  auto data = robot.make_data();
  kinematics::Data<double> full(centauro());
  Rng rng(43);
  constexpr Index K = 5;
  MatrixX<double> Q(robot.dof(), K);
  for (Index k = 0; k < K; ++k) Q.col(k) = random_q(robot, rng);
  Matrix3X<double> P(3, 112 * K), P_only(3, 112 * K);
  std::vector<Pose<double>> X(3 * K);
  {
    motiongen::test::AllocationCounter guard;
    sphere_centers(robot, data, Q, P, std::span<Pose<double>>(X));
    EXPECT_EQ(guard.count(), 0u);
  }
  sphere_centers(robot, data, Q, P_only);
  EXPECT_EQ(P, P_only);
  for (Index k = 0; k < K; ++k) {
    kinematics::forward_kinematics(centauro(), full, Q.col(k));
    for (int f = 0; f < 3; ++f) {
      const Pose<double>& expected = kinematics::frame_pose(centauro(), full, centauro().frame_index(robot.frame_name(f)));
      const Pose<double>& got = X[static_cast<std::size_t>(k * 3 + f)];
      ASSERT_LT((got.p - expected.p).norm(), 1e-12) << robot.frame_name(f);
      ASSERT_LT((got.R - expected.R).norm(), 1e-12) << robot.frame_name(f);
    }
  }
  std::vector<Pose<double>> short_X(2);
  EXPECT_THAT(motiongen::test::error_message([&] { sphere_centers(robot, data, Q, P, std::span<Pose<double>>(short_X)); }),
              ::testing::HasSubstr("X must hold frames x configurations = 3 x 5 poses, got 2"));
  EXPECT_THAT(motiongen::test::error_message([&] { SphereRobot<double>(centauro(), {"no_such_frame"}); }),
              ::testing::HasSubstr("no frame named 'no_such_frame'"));
}

// ---- Checking density: one rule for the planner and the validator ----------------------------

// An ExactChecker that never collides; it records how far any sphere moved between two checks.
struct TravelRecorder {
  Index n = 2;
  Eigen::Matrix3Xd last;
  double max_travel = 0;
  int size() const { return static_cast<int>(n); }
  void check_exact(const Eigen::Ref<const Eigen::MatrixXd>& P, bool, ExactCheck& out) {
    if (last.cols() == P.cols()) max_travel = std::max(max_travel, (P - last).colwise().norm().maxCoeff());
    last = P;
    out = ExactCheck{};
  }
};
static_assert(ExactChecker<TravelRecorder>);

// The generic validator (Eigen only) cuts each segment exactly as checks_for_segment does, and no
// sphere moves more than delta between two checks (the two-link arm's bound is exact).
TEST(CheckingDensity, ValidatorAndPlannerUseOneRule) {
  const TwoLinkRobot two;
  auto data = two.make_data();
  Rng rng(47);
  MatrixX<double> Q(2, 6);
  for (Index k = 0; k < Q.cols(); ++k) Q.col(k) = Eigen::Vector2d(rng.uniform(-3, 3), rng.uniform(-3, 3));
  for (const double delta : {0.05, 0.2}) {
    TravelRecorder checker;
    const auto centres = [&](const VectorXd& q, Eigen::Matrix3Xd& P) { sphere_centers(two, data, q, P); };
    const TrajectoryCheck r = validate_trajectory(checker, centres, Q, two.motion_bound(), delta);
    Index expected = 1;
    for (Index k = 0; k + 1 < Q.cols(); ++k) expected += checks_for_segment(two, Q.col(k), Q.col(k + 1), delta) - 1;
    EXPECT_TRUE(r.valid);
    EXPECT_EQ(r.configurations_checked, expected) << delta;
    EXPECT_LE(checker.max_travel, delta * (1 + 1e-12)) << delta;
    EXPECT_GT(checker.max_travel, 0.5 * delta) << delta;  // not needlessly dense
    // The robot form takes the robot's own bound and centres: the same checks.
    TravelRecorder again;
    EXPECT_EQ(validate_trajectory(again, two, Q, delta).configurations_checked, expected);
    EXPECT_EQ(again.max_travel, checker.max_travel);
  }
  EXPECT_THAT(motiongen::test::error_message([&] {
                TravelRecorder c;
                (void)validate_trajectory(c, [](const VectorXd&, Eigen::Matrix3Xd&) {}, Q, two.motion_bound(), -1.0);
              }),
              ::testing::HasSubstr("validate_trajectory: delta (the largest sphere travel between checks)"));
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
  const std::string msg = error_message([&] { StaticBodyField<double>(m, StaticBodyOptions<double>{}); });
  std::filesystem::remove_all(dir);
  EXPECT_NE(msg.find("opened"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lid"), std::string::npos) << msg;
  EXPECT_NE(msg.find("hole"), std::string::npos) << msg;
}

}  // namespace
}  // namespace motiongen::collision
