// Model<S>::cast<T>(): every number converted (placements, axes, limits, joint dynamics with
// stiffness, mimic coefficients, inertials, frames, collision elements, gravity), names and layout
// kept; a float model's FK, Jacobians and dynamics within float precision of the double model's
// on Baxter, Centauro, the vendor arm (mimic joints) and the hand-built tree. Joint stiffness:
// settable, validated, kept by cast and by derived models.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "motiongen/core/rng.hpp"
#include "motiongen/kinematics/dynamics.hpp"
#include "motiongen/kinematics/jacobian.hpp"
#include "motiongen/kinematics/urdf.hpp"
#include "test_robots.hpp"

using namespace motiongen;
using namespace motiongen::kinematics;
using ::testing::HasSubstr;

namespace {


std::vector<std::pair<std::string, Model<double>>> cast_models() {
  std::vector<std::pair<std::string, Model<double>>> out;
  out.emplace_back("baxter", load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.urdf"));
  out.emplace_back("centauro", load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/centauro/centauro.urdf"));
  out.emplace_back("vendor", load_urdf_file(test::kVendorArmUrdf, UrdfOptions{{MOTIONGEN_TEST_DATA_DIR}}));
  out.emplace_back("tree", test::branching_tree());
  return out;
}

Eigen::VectorXd random_q(const Model<double>& m, Rng& rng) {
  Eigen::VectorXd q(m.nq());
  for (int i = 0; i < m.nq(); ++i) {
    const auto& l = m.limits(i);
    q(i) = (std::isfinite(l.lower) && std::isfinite(l.upper)) ? rng.uniform(l.lower, l.upper) : rng.uniform(-3, 3);
  }
  return q;
}

// Float carries ~6e-8 relative precision; after ~25 composed transforms of metre-sized links,
// 2e-5 m and 2e-5 rad bound the accumulated rounding with margin (measured: a few 1e-6).
constexpr double kFloatTol = 2e-5;

}  // namespace

TEST(Cast, FloatModelKeepsEveryDescriptionField) {
  for (const auto& [name, md] : cast_models()) {
    SCOPED_TRACE(name);
    const Model<float> mf = md.cast<float>();
    EXPECT_EQ(mf.name(), md.name());
    ASSERT_EQ(mf.nq(), md.nq());
    ASSERT_EQ(mf.num_links(), md.num_links());
    ASSERT_EQ(mf.num_frames(), md.num_frames());
    EXPECT_FLOAT_EQ(static_cast<float>(md.total_mass()), mf.total_mass());
    EXPECT_EQ(mf.gravity(), md.gravity().cast<float>());
    EXPECT_EQ(mf.has_mimic_joints(), md.has_mimic_joints());
    for (int i = 0; i < md.num_links(); ++i) {
      EXPECT_EQ(mf.link_name(i), md.link_name(i));
      EXPECT_EQ(mf.parent(i), md.parent(i));
      EXPECT_EQ(mf.q_index(i), md.q_index(i));
      EXPECT_EQ(mf.multiplier(i), static_cast<float>(md.multiplier(i)));
      EXPECT_EQ(mf.offset(i), static_cast<float>(md.offset(i)));
      EXPECT_EQ(mf.axis_kind(i), md.axis_kind(i));
      const Joint<double>& jd = md.joint(i);
      const Joint<float>& jf = mf.joint(i);
      EXPECT_EQ(jf.name, jd.name);
      EXPECT_EQ(jf.type, jd.type);
      EXPECT_EQ(jf.origin.p, jd.origin.p.cast<float>());
      EXPECT_EQ(jf.axis, jd.axis.cast<float>());
      EXPECT_EQ(jf.limits.upper, static_cast<float>(jd.limits.upper));
      EXPECT_EQ(jf.limits.effort, static_cast<float>(jd.limits.effort));
      EXPECT_EQ(jf.dynamics.damping, static_cast<float>(jd.dynamics.damping));
      EXPECT_EQ(jf.mimic.has_value(), jd.mimic.has_value());
      if (jd.mimic) {
        EXPECT_EQ(jf.mimic->driver, jd.mimic->driver);
        EXPECT_EQ(jf.mimic->multiplier, static_cast<float>(jd.mimic->multiplier));
      }
      EXPECT_EQ(mf.inertia(i).inertia, md.inertia(i).inertia.cast<float>());
      EXPECT_EQ(mf.inertia(i).com, md.inertia(i).com.cast<float>());
    }
    for (int f = 0; f < md.num_frames(); ++f) {
      EXPECT_EQ(mf.frame(f).name, md.frame(f).name);
      EXPECT_EQ(mf.frame(f).link, md.frame(f).link);
      EXPECT_EQ(mf.frame(f).placement.R, md.frame(f).placement.R.cast<float>());
    }
    ASSERT_EQ(mf.collision_elements().size(), md.collision_elements().size());
    for (std::size_t c = 0; c < md.collision_elements().size(); ++c) {
      const auto& ed = md.collision_elements()[c];
      const auto& ef = mf.collision_elements()[c];
      EXPECT_EQ(ef.name, ed.name);
      EXPECT_EQ(ef.link, ed.link);
      EXPECT_EQ(ef.type, ed.type);
      EXPECT_EQ(ef.size, ed.size.cast<float>());
      EXPECT_EQ(ef.origin.p, ed.origin.p.cast<float>());
      EXPECT_EQ(ef.mesh_uri, ed.mesh_uri);
    }
    EXPECT_EQ(mf.source_directory(), md.source_directory());
    // double -> double is the identity, float -> double within float precision.
    const Model<double> back = mf.cast<double>();
    EXPECT_EQ(md.cast<double>().steps()[1].R_origin, md.steps()[1].R_origin);
    EXPECT_LT((back.lower_limits() - md.lower_limits()).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(Cast, FloatForwardKinematicsAndJacobiansMatchDouble) {
  for (const auto& [name, md] : cast_models()) {
    SCOPED_TRACE(name);
    const Model<float> mf = md.cast<float>();
    Data<double> dd(md);
    Data<float> df(mf);
    Rng rng(41);
    Eigen::MatrixXd Jd(6, md.nq());
    Eigen::MatrixXf Jf(6, mf.nq());
    double worst_p = 0, worst_R = 0, worst_J = 0;
    for (int k = 0; k < 20; ++k) {
      const Eigen::VectorXd q = random_q(md, rng);
      forward_kinematics(md, dd, q);
      forward_kinematics(mf, df, q.cast<float>());
      for (int f = 0; f < md.num_frames(); ++f) {
        worst_p = std::max(worst_p, (df.X_W_frame[f].p.cast<double>() - dd.X_W_frame[f].p).cwiseAbs().maxCoeff());
        worst_R = std::max(worst_R, (df.X_W_frame[f].R.cast<double>() - dd.X_W_frame[f].R).cwiseAbs().maxCoeff());
      }
      const int f = md.num_frames() - 1;
      frame_jacobian(md, dd, f, Jd);
      frame_jacobian(mf, df, f, Jf);
      worst_J = std::max(worst_J, (Jf.cast<double>() - Jd).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst_p, kFloatTol);
    EXPECT_LT(worst_R, kFloatTol);
    EXPECT_LT(worst_J, kFloatTol);
    EXPECT_GT(worst_p, 0.0);  // it really ran in float
  }
}

TEST(Cast, FloatDynamicsMatchDouble) {
  for (const auto& [name, m0] : cast_models()) {
    SCOPED_TRACE(name);
    ModelBuilder<double> b(m0);
    for (int i = 0; i < m0.nq(); ++i) b.set_armature(m0.joint_name(i), 0.02 + 0.005 * i);
    const Model<double> md = b.build();
    const Model<float> mf = md.cast<float>();
    Data<double> dd(md);
    Data<float> df(mf);
    Rng rng(42);
    const int n = md.nq();
    for (int k = 0; k < 5; ++k) {
      const Eigen::VectorXd q = random_q(md, rng), qd = Eigen::VectorXd::Random(n), qdd = Eigen::VectorXd::Random(n);
      Eigen::VectorXd td(n), ad(n);
      Eigen::VectorXf tf(n), af(n);
      rnea(md, dd, q, qd, qdd, td);
      rnea(mf, df, q.cast<float>(), qd.cast<float>(), qdd.cast<float>(), tf);
      const double scale = std::max(1.0, td.cwiseAbs().maxCoeff());
      EXPECT_LT((tf.cast<double>() - td).cwiseAbs().maxCoeff(), 1e-4 * scale);
      Eigen::MatrixXd Md(n, n);
      Eigen::MatrixXf Mf(n, n);
      crba(md, dd, q, Md);
      crba(mf, df, q.cast<float>(), Mf);
      EXPECT_LT((Mf.cast<double>() - Md).cwiseAbs().maxCoeff(), 1e-4 * std::max(1.0, Md.cwiseAbs().maxCoeff()));
      forward_dynamics(md, dd, q, qd, td, ad);
      forward_dynamics(mf, df, q.cast<float>(), qd.cast<float>(), td.cast<float>(), af);
      EXPECT_LT((af.cast<double>() - ad).cwiseAbs().maxCoeff(), 2e-2 * std::max(1.0, ad.cwiseAbs().maxCoeff()));
    }
  }
}

TEST(Stiffness, IsSettableValidatedAndKeptByCastAndDerivedModels) {
  const Model<double> tree = test::branching_tree();
  EXPECT_EQ(tree.joint_stiffness(), Eigen::VectorXd::Zero(tree.nq()));  // rigid by default
  ModelBuilder<double> b(tree);
  b.set_stiffness("ja", 1500.0).set_stiffness("jc", 2.5e4);
  const Model<double> sea = b.build();
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(sea.nq());
  expected(sea.joint_index("ja")) = 1500.0;
  expected(sea.joint_index("jc")) = 2.5e4;
  EXPECT_EQ(sea.joint_stiffness(), expected);
  EXPECT_EQ(sea.joint(sea.joint_link(sea.joint_index("ja"))).dynamics.stiffness, 1500.0);
  // Kept by a derived model, a chain model and cast (both ways).
  EXPECT_EQ(ModelBuilder<double>(sea).add_payload("tool", 0.5, Eigen::Vector3d::Zero()).build().joint_stiffness(), expected);
  EXPECT_EQ(chain_model(sea, "base", "tool").joint_stiffness(), expected.head(3));
  EXPECT_EQ(sea.cast<float>().joint_stiffness(), expected.cast<float>());
  EXPECT_EQ(sea.cast<float>().cast<double>().joint_stiffness(), expected);
  // Rigid dynamics ignore it (compared with the same model rebuilt without it: a rebuild
  // renormalizes the axes, which may move their last bits).
  const Model<double> rigid = ModelBuilder<double>(tree).build();
  Data<double> d0(rigid), d1(sea);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(tree.nq(), 0.1), v = Eigen::VectorXd::Constant(tree.nq(), 0.2);
  Eigen::VectorXd t0(tree.nq()), t1(tree.nq());
  rnea(rigid, d0, q, v, v, t0);
  rnea(sea, d1, q, v, v, t1);
  EXPECT_EQ(t0, t1);
  // Bad values name the joint and the value.
  ModelBuilder<double> bad(tree);
  EXPECT_THAT([&] { bad.set_stiffness("ja", -1.0); },
              testing::ThrowsMessage<Error>(HasSubstr("stiffness of joint 'ja' must be >= 0 and finite, got -1")));
  EXPECT_THAT([&] { bad.set_stiffness("jb", std::nan("")); },
              testing::ThrowsMessage<Error>(HasSubstr("stiffness of joint 'jb' must be >= 0 and finite, got nan")));
  EXPECT_THAT([&] { bad.set_stiffness("jtool", 10.0); }, testing::ThrowsMessage<Error>(HasSubstr("'jtool' is fixed")));
  EXPECT_THAT([&] { bad.set_stiffness("nope", 10.0); }, testing::ThrowsMessage<Error>(HasSubstr("no joint named 'nope'")));
  // A Joint given directly with bad dynamics is caught by build().
  ModelBuilder<double> direct("direct");
  direct.add_link("base").add_link("tip");
  Joint<double> j = test::revolute("j", {0, 0, 0}, {0, 0, 1});
  j.dynamics.stiffness = -3.0;
  direct.add_joint(j, "base", "tip");
  EXPECT_THAT([&] { (void)direct.build(); },
              testing::ThrowsMessage<Error>(HasSubstr("joint 'j' has stiffness -3; it must be >= 0 and finite")));
}
