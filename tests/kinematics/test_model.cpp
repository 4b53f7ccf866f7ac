// Model, builder, forward kinematics and Jacobians on hand-built robots: closed forms, finite
// differences (mimic joints included), reduced models, payloads, bad input, no allocation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "gradient_check.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/kinematics/forward_kinematics.hpp"
#include "motiongen/kinematics/jacobian.hpp"
#include "test_robots.hpp"

using namespace motiongen;
using namespace motiongen::kinematics;
using ::testing::HasSubstr;

namespace {

Eigen::VectorXd random_q(const Model<double>& model, Rng& rng) {
  Eigen::VectorXd q(model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    const auto& l = model.limits(i);
    const double lo = std::isfinite(l.lower) ? l.lower : -3.0, hi = std::isfinite(l.upper) ? l.upper : 3.0;
    q(i) = rng.uniform(lo, hi);
  }
  return q;
}

// Rotation vector of R (independent of core/so3.hpp), for small finite-difference rotations.
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// Finite-difference Jacobian of frame f: rows [dp/dq; ω] with ω from R(q+h) R(q-h)ᵀ.
Eigen::MatrixXd numeric_frame_jacobian(const Model<double>& model, int f, const Eigen::VectorXd& q, double h = 1e-6) {
  Data<double> d(model);
  Eigen::MatrixXd J(6, model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp(i) += h;
    qm(i) -= h;
    forward_kinematics(model, d, qp);
    const Pose<double> Xp = d.X_W_frame[f];
    forward_kinematics(model, d, qm);
    const Pose<double> Xm = d.X_W_frame[f];
    J.block<3, 1>(0, i) = (Xp.p - Xm.p) / (2 * h);
    J.block<3, 1>(3, i) = rotation_vector(Xp.R * Xm.R.transpose()) / (2 * h);
  }
  return J;
}

}  // namespace

TEST(Model, PlanarTwoLinkMatchesClosedForm) {
  const double l1 = 0.5, l2 = 0.3;
  const auto model = test::planar_two_link(l1, l2);
  ASSERT_EQ(model.nq(), 2);
  Data<double> data(model);
  const int tip = model.frame_index("tip");
  Rng rng(1);
  for (int k = 0; k < 20; ++k) {
    const double q1 = rng.uniform(-3, 3), q2 = rng.uniform(-3, 3);
    forward_kinematics(model, data, Eigen::Vector2d(q1, q2));
    const Eigen::Vector3d p(l1 * std::cos(q1) + l2 * std::cos(q1 + q2), l1 * std::sin(q1) + l2 * std::sin(q1 + q2), 0);
    EXPECT_LT((data.X_W_frame[tip].p - p).norm(), 1e-14);
    EXPECT_NEAR(std::atan2(data.X_W_frame[tip].R(1, 0), data.X_W_frame[tip].R(0, 0)), std::remainder(q1 + q2, 2 * M_PI),
                1e-12);
    Eigen::Matrix<double, 6, 2> J;
    frame_jacobian(model, data, tip, J);
    Eigen::Matrix<double, 6, 2> J_ref = Eigen::Matrix<double, 6, 2>::Zero();
    J_ref(0, 0) = -p.y();
    J_ref(1, 0) = p.x();
    J_ref(0, 1) = -l2 * std::sin(q1 + q2);
    J_ref(1, 1) = l2 * std::cos(q1 + q2);
    J_ref(5, 0) = J_ref(5, 1) = 1;
    EXPECT_LT((J - J_ref).norm(), 1e-13);
    // Position manipulability of a planar 2R arm is l1 l2 |sin q2|.
    EXPECT_NEAR(manipulability(J.topRows<2>()), l1 * l2 * std::abs(std::sin(q2)), 1e-12);
  }
}

TEST(Model, MimicChainsFoldIntoTheDriver) {
  const auto model = test::branching_tree();
  EXPECT_EQ(model.nq(), 4);  // ja, jb, jc, jd; je and jf mimic jb
  EXPECT_EQ(model.joint_name(0), "ja");
  const int e = model.link_index("e"), f = model.link_index("f"), b = model.link_index("b");
  EXPECT_EQ(model.q_index(e), model.q_index(b));
  EXPECT_EQ(model.q_index(f), model.q_index(b));
  EXPECT_DOUBLE_EQ(model.multiplier(e), 0.5);
  EXPECT_DOUBLE_EQ(model.offset(e), 0.1);
  // q_f = -2 (0.5 q_b + 0.1) + 0.2 = -q_b
  EXPECT_DOUBLE_EQ(model.multiplier(f), -1.0);
  EXPECT_NEAR(model.offset(f), 0.0, 1e-15);
  EXPECT_THAT([&] { (void)model.joint_index("je"); }, testing::ThrowsMessage<Error>(HasSubstr("mimic")));
  Data<double> data(model);
  forward_kinematics(model, data, Eigen::Vector4d(0.1, 0.4, 0.05, -0.3));
  EXPECT_DOUBLE_EQ(data.joint_value[e], 0.5 * 0.4 + 0.1);
  EXPECT_NEAR(data.joint_value[f], -0.4, 1e-15);
}

TEST(Model, JacobiansMatchFiniteDifferencesOnEveryFrame) {
  const auto model = test::branching_tree();
  Data<double> data(model);
  Rng rng(2);
  Eigen::MatrixXd J(6, model.nq());
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q = random_q(model, rng);
    forward_kinematics(model, data, q);
    for (int f = 0; f < model.num_frames(); ++f) {
      frame_jacobian(model, data, f, J);
      const Eigen::MatrixXd J_num = numeric_frame_jacobian(model, f, q);
      EXPECT_LT((J - J_num).lpNorm<Eigen::Infinity>(), 1e-8) << "frame " << model.frame(f).name;
    }
  }
}

TEST(Model, ChainJacobianSelectsTheChainColumns) {
  const auto model = test::branching_tree();
  const Chain arm = make_chain(model, "base", "tool_tip");
  EXPECT_EQ(arm.q_indices, (std::vector<int>{0, 1, 2}));
  const Chain branch = make_chain(model, "d", "g_point");  // only the mimic driver jb moves it
  EXPECT_EQ(branch.q_indices, (std::vector<int>{1}));
  EXPECT_THAT([&] { (void)make_chain(model, "d", "tool_tip"); }, testing::ThrowsMessage<Error>(HasSubstr("not on the path")));
  Data<double> data(model);
  Rng rng(3);
  const Eigen::VectorXd q = random_q(model, rng);
  forward_kinematics(model, data, q);
  Eigen::MatrixXd J(6, model.nq()), Jc(6, arm.size());
  frame_jacobian(model, data, model.frame_index("tool_tip"), J);
  chain_jacobian(model, data, arm, Jc);
  for (int k = 0; k < arm.size(); ++k) EXPECT_EQ(Jc.col(k), J.col(arm.q_indices[k]));
  EXPECT_EQ(arm.extract<double>(q), q.head(3));
}

TEST(Model, PointJacobianMatchesFrameJacobianAtTheSamePoint) {
  const auto model = test::branching_tree();
  Data<double> data(model);
  Rng rng(4);
  forward_kinematics(model, data, random_q(model, rng));
  const int f = model.frame_index("tool_tip");
  Eigen::MatrixXd Jf(6, model.nq()), Jp(6, model.nq());
  frame_jacobian(model, data, f, Jf);
  point_jacobian(model, data, model.frame(f).link, data.X_W_frame[f].p, Jp);
  EXPECT_LT((Jf - Jp).norm(), 1e-14);
}

TEST(Model, AcceptsEigenExpressions) {
  const auto model = test::branching_tree();
  Data<double> data(model);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Random(model.nq(), 3) * 0.1;
  forward_kinematics(model, data, Eigen::VectorXd::Zero(model.nq()));
  forward_kinematics(model, data, Q.col(1));
  const Pose<double> X1 = data.X_W_frame[model.frame_index("tool_tip")];
  Eigen::VectorXd big(model.nq() + 2);
  big.segment(1, model.nq()) = Q.col(1);
  forward_kinematics(model, data, big.segment(1, model.nq()));
  EXPECT_EQ(data.X_W_frame[model.frame_index("tool_tip")].p, X1.p);
  forward_kinematics(model, data, 2.0 * Q.col(2) - Q.col(0));
  Eigen::MatrixXd Jbig = Eigen::MatrixXd::Zero(8, model.nq() + 1);
  frame_jacobian(model, data, 0, Jbig.block(1, 0, 6, model.nq()));
  EXPECT_EQ(Jbig.row(0).norm(), 0.0);
}

TEST(Model, ForwardKinematicsAndJacobianDoNotAllocate) {
  const auto model = test::branching_tree();
  Data<double> data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nq(), 0.1);
  Eigen::MatrixXd J(6, model.nq());
  const Chain arm = make_chain(model, "base", "tool_tip");
  Eigen::MatrixXd Jc(6, arm.size());
  test::AllocationCounter guard;
  for (int k = 0; k < 10; ++k) {
    q(0) += 0.01;
    forward_kinematics(model, data, q);
    frame_jacobian(model, data, model.frame_index("tool_tip"), J);
    chain_jacobian(model, data, arm, Jc);
  }
  EXPECT_EQ(guard.count(), 0u);
}

// The inner-loop variants skip the checks only: bit for bit the checked calls' results.
TEST(Model, UncheckedVariantsGiveIdenticalResults) {
  const auto model = test::branching_tree();
  const Chain arm = make_chain(model, "base", "tool_tip");
  Data<double> a(model), b(model);
  Rng rng(5);
  Eigen::MatrixXd Ja(6, model.nq()), Jb(6, model.nq()), Jca(6, arm.size()), Jcb(6, arm.size());
  Eigen::MatrixXd Q(model.nq(), 3);
  for (int k = 0; k < 20; ++k) {
    for (int c = 0; c < 3; ++c) Q.col(c) = random_q(model, rng);
    forward_kinematics(model, a, Q.col(1));
    forward_kinematics_unchecked(model, b, Q.col(1));
    for (int f = 0; f < model.num_frames(); ++f) {
      EXPECT_EQ(a.X_W_frame[f].R, b.X_W_frame[f].R);
      EXPECT_EQ(a.X_W_frame[f].p, b.X_W_frame[f].p);
      frame_jacobian(model, a, f, Ja);
      frame_jacobian_unchecked(model, b, f, Jb);
      EXPECT_EQ(Ja, Jb);
    }
    const int link = model.frame(model.frame_index("g_point")).link;
    const Eigen::Vector3d p = a.X_W_link[link] * Eigen::Vector3d(0.1, -0.2, 0.3);
    point_jacobian(model, a, link, p, Ja);
    point_jacobian_unchecked(model, b, link, p, Jb);
    EXPECT_EQ(Ja, Jb);
    forward_kinematics(model, a, Q.col(2), arm);
    forward_kinematics_unchecked(model, b, Q.col(2), arm);
    EXPECT_EQ(a.X_W_frame[arm.tip_frame].R, b.X_W_frame[arm.tip_frame].R);
    EXPECT_EQ(a.X_W_frame[arm.tip_frame].p, b.X_W_frame[arm.tip_frame].p);
    chain_jacobian(model, a, arm, Jca);
    chain_jacobian_unchecked(model, b, arm, Jcb);
    EXPECT_EQ(Jca, Jcb);
  }
  test::AllocationCounter guard;
  forward_kinematics_unchecked(model, b, Q.col(0));
  forward_kinematics_unchecked(model, b, Q.col(0), arm);
  chain_jacobian_unchecked(model, b, arm, Jcb);
  EXPECT_EQ(guard.count(), 0u);
}

TEST(Model, BadArgumentsNameTheProblem) {
  const auto model = test::branching_tree();
  const auto other = test::planar_two_link();
  Data<double> data(model);
  EXPECT_THAT([&] { forward_kinematics(model, data, Eigen::VectorXd::Zero(3)); },
              testing::ThrowsMessage<Error>(HasSubstr("expected size 4, got 3")));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  q(2) = std::nan("");
  EXPECT_THAT([&] { forward_kinematics(model, data, q); }, testing::ThrowsMessage<Error>(HasSubstr("entry 2 is nan")));
  Data<double> wrong(other);
  EXPECT_THAT([&] { forward_kinematics(model, wrong, Eigen::VectorXd::Zero(4)); },
              testing::ThrowsMessage<Error>(HasSubstr("another model")));
  Eigen::MatrixXd J(6, 3);
  forward_kinematics(model, data, Eigen::VectorXd::Zero(4));
  EXPECT_THAT([&] { frame_jacobian(model, data, 0, J); }, testing::ThrowsMessage<Error>(HasSubstr("expected 6x4, got 6x3")));
  EXPECT_THAT([&] { frame_jacobian(model, data, 99, J); },
              testing::ThrowsMessage<Error>(HasSubstr("frame_jacobian: frame index 99 out of range")));
  EXPECT_THAT([&] { point_jacobian(model, data, 1, Eigen::Vector3d::Zero(), J); },
              testing::ThrowsMessage<Error>(HasSubstr("point_jacobian: J: expected 6x4, got 6x3")));
  const Chain arm = make_chain(model, "base", "tool_tip");
  EXPECT_THAT([&] { chain_jacobian(model, data, arm, J.leftCols(2)); },
              testing::ThrowsMessage<Error>(HasSubstr("chain_jacobian: J: expected 6x3, got 6x2")));
  EXPECT_THAT([&] { forward_kinematics(model, data, q, arm); },
              testing::ThrowsMessage<Error>(HasSubstr("forward_kinematics: q: entry 2 is nan")));
  EXPECT_THAT([&] { (void)model.frame_index("nope"); }, testing::ThrowsMessage<Error>(HasSubstr("'nope'")));
}

TEST(ModelBuilder, InvalidDescriptionsAreErrorsNamingTheElement) {
  auto base = [] {
    ModelBuilder<double> b("m");
    b.add_link("base").add_link("l1");
    return b;
  };
  {
    auto b = base();
    b.add_link("l1");
    EXPECT_THAT([&] { (void)b.build(); }, testing::ThrowsMessage<Error>(HasSubstr("duplicate link 'l1'")));
  }
  {
    auto b = base();
    b.add_joint(test::revolute("j", {0, 0, 0}, {0, 0, 1}), "nowhere", "l1");
    EXPECT_THAT([&] { (void)b.build(); }, testing::ThrowsMessage<Error>(HasSubstr("unknown parent link 'nowhere'")));
  }
  {
    auto b = base();  // no joint: two roots
    EXPECT_THAT([&] { (void)b.build(); }, testing::ThrowsMessage<Error>(HasSubstr("exactly one root")));
  }
  {
    auto b = base();
    b.add_joint(test::revolute("j", {0, 0, 0}, {0, 0, 0}), "base", "l1");
    EXPECT_THAT([&] { (void)b.build(); }, testing::ThrowsMessage<Error>(HasSubstr("'j' has a zero axis")));
  }
  {
    auto b = base();
    b.add_link("l2");
    b.add_joint(test::revolute("j1", {0, 0, 0}, {0, 0, 1}), "base", "l1");
    b.add_joint(test::revolute("j2", {0, 0, 0}, {0, 0, 1}), "base", "l2");
    b.add_joint(test::revolute("j3", {0, 0, 0}, {0, 0, 1}), "l1", "l2");
    EXPECT_THAT([&] { (void)b.build(); }, testing::ThrowsMessage<Error>(HasSubstr("child of two joints")));
  }
  {
    auto b = base();
    auto j = test::revolute("j", {0, 0, 0}, {0, 0, 1});
    j.mimic = Mimic<double>{"ghost", 1, 0};
    b.add_joint(j, "base", "l1");
    EXPECT_THAT([&] { (void)b.build(); }, testing::ThrowsMessage<Error>(HasSubstr("unknown driver joint 'ghost'")));
  }
  {
    auto b = base();
    b.add_link("l2");
    auto j1 = test::revolute("j1", {0, 0, 0}, {0, 0, 1});
    auto j2 = test::revolute("j2", {0, 0, 0}, {0, 0, 1});
    j1.mimic = Mimic<double>{"j2", 1, 0};
    j2.mimic = Mimic<double>{"j1", 1, 0};
    b.add_joint(j1, "base", "l1").add_joint(j2, "l1", "l2");
    EXPECT_THAT([&] { (void)b.build(); }, testing::ThrowsMessage<Error>(HasSubstr("cycle")));
  }
  {
    auto b = base();
    b.add_joint(test::revolute("j", {0, 0, 0}, {0, 0, 1}, 1.0, -1.0), "base", "l1");
    EXPECT_THAT([&] { (void)b.build(); }, testing::ThrowsMessage<Error>(HasSubstr("above upper limit")));
  }
  {
    auto b = base();
    b.add_joint(test::revolute("j", {0, 0, 0}, {0, 0, 1}), "base", "l1");
    b.add_frame("base", "l1");
    EXPECT_THAT([&] { (void)b.build(); }, testing::ThrowsMessage<Error>(HasSubstr("frame name 'base' is used twice")));
  }
}

TEST(ModelBuilder, LockedJointsGiveTheSameKinematics) {
  const auto full = test::branching_tree();
  ModelBuilder<double> b(full);
  b.lock_joints({{"jb", 0.7}, {"jd", -0.4}});  // je and jf mimic jb: locked too
  const auto reduced = b.build();
  ASSERT_EQ(reduced.nq(), 2);
  EXPECT_EQ(reduced.joint_name(0), "ja");
  EXPECT_EQ(reduced.joint_name(1), "jc");
  Data<double> df(full), dr(reduced);
  forward_kinematics(full, df, Eigen::Vector4d(0.3, 0.7, 0.1, -0.4));
  forward_kinematics(reduced, dr, Eigen::Vector2d(0.3, 0.1));
  for (int f = 0; f < full.num_frames(); ++f) {
    const int fr = reduced.frame_index(full.frame(f).name);
    EXPECT_LT((df.X_W_frame[f].p - dr.X_W_frame[fr].p).norm(), 1e-14) << full.frame(f).name;
    EXPECT_LT((df.X_W_frame[f].R - dr.X_W_frame[fr].R).norm(), 1e-14) << full.frame(f).name;
  }
  ModelBuilder<double> b2(full);
  EXPECT_THAT([&] { b2.lock_joint("jb", 5.0); }, testing::ThrowsMessage<Error>(HasSubstr("outside its limits")));
  EXPECT_THAT([&] { b2.lock_joint("je", 0.0); }, testing::ThrowsMessage<Error>(HasSubstr("lock its driver")));
  EXPECT_THAT([&] { b2.lock_joint("jtool", 0.0); }, testing::ThrowsMessage<Error>(HasSubstr("already fixed")));
}

TEST(ModelBuilder, PayloadCombinesMassCentreAndInertia) {
  const auto model = test::branching_tree();
  const int tool = model.link_index("tool");
  ModelBuilder<double> b(model);
  const Eigen::Vector3d c2(0.1, -0.2, 0.05);
  b.add_payload("tool", 2.0, c2);
  const auto heavy = b.build();
  const auto& in0 = model.inertia(tool);
  const auto& in = heavy.inertia(heavy.link_index("tool"));
  EXPECT_DOUBLE_EQ(in.mass, 3.0);
  EXPECT_LT((in.com - (in0.mass * in0.com + 2.0 * c2) / 3.0).norm(), 1e-15);
  // Inertia about the new centre: check against the sum of point-mass and body contributions
  // computed about the origin and shifted back.
  auto about_origin = [](const Eigen::Matrix3d& Ic, double m, const Eigen::Vector3d& c) -> Eigen::Matrix3d {
    return Ic + m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  };
  const Eigen::Matrix3d I_origin = about_origin(in0.inertia, in0.mass, in0.com) + about_origin(Eigen::Matrix3d::Zero(), 2.0, c2);
  EXPECT_LT((about_origin(in.inertia, in.mass, in.com) - I_origin).norm(), 1e-14);
  EXPECT_DOUBLE_EQ(heavy.total_mass(), model.total_mass() + 2.0);
  ModelBuilder<double> s(model);
  EXPECT_DOUBLE_EQ(s.scale_inertials(1.5).build().total_mass(), 1.5 * model.total_mass());
  EXPECT_THAT([&] { ModelBuilder<double>(model).add_payload("tool", -1.0, c2); },
              testing::ThrowsMessage<Error>(HasSubstr("must be positive")));
}

TEST(ModelBuilder, ScaleLinkInertialScalesOneLinkOnly) {
  const auto model = test::branching_tree();
  const auto scaled = ModelBuilder<double>(model).scale_link_inertial("tool", 0.8).build();
  for (int i = 0; i < model.num_links(); ++i) {
    const auto& a = model.inertia(i);
    const auto& b = scaled.inertia(i);
    const double f = model.link_name(i) == "tool" ? 0.8 : 1.0;
    EXPECT_DOUBLE_EQ(b.mass, f * a.mass) << model.link_name(i);
    EXPECT_LT((b.inertia - f * a.inertia).norm(), 1e-15) << model.link_name(i);
    EXPECT_EQ(b.com, a.com) << model.link_name(i);
  }
  EXPECT_THAT([&] { ModelBuilder<double>(model).scale_link_inertial("tool", 0.0); },
              testing::ThrowsMessage<Error>(HasSubstr("factor for link 'tool' must be positive")));
  EXPECT_THAT([&] { ModelBuilder<double>(model).scale_link_inertial("nowhere", 1.0); },
              testing::ThrowsMessage<Error>(HasSubstr("nowhere")));
}

TEST(ModelBuilder, ChainModelKeepsTheKinematicsOfThePath) {
  const auto full = test::branching_tree();
  const auto arm = chain_model(full, "a", "tool");
  EXPECT_EQ(arm.num_links(), 4);  // a, b, c, tool
  ASSERT_EQ(arm.nq(), 2);         // jb, jc (ja is above the new root)
  EXPECT_TRUE(arm.has_frame("tool_tip"));
  EXPECT_FALSE(arm.has_frame("g_point"));
  Data<double> df(full), da(arm);
  forward_kinematics(full, df, Eigen::Vector4d(0.0, 0.5, 0.1, 0.0));
  forward_kinematics(arm, da, Eigen::Vector2d(0.5, 0.1));
  const Pose<double> X_a_tip = df.X_W_link[full.link_index("a")].inverse() * df.X_W_frame[full.frame_index("tool_tip")];
  EXPECT_LT((da.X_W_frame[arm.frame_index("tool_tip")].p - X_a_tip.p).norm(), 1e-14);
  EXPECT_THAT([&] { (void)chain_model(full, "e", "g"); }, testing::ThrowsMessage<Error>(HasSubstr("driven by 'je'")));
}
