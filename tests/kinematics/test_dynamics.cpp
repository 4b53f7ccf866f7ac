// Dynamics: RNEA against KDL's ChainIdSolver_RNE (with rotor inertia), ABA(RNEA(q, v, a)) = a,
// CRBA against RNEA columns, RNEA against finite differences of the energies (Lagrange's
// equations), energy conservation of a free swing, payloads, external wrenches, friction terms,
// mimic joints, reduced models, bad input and no allocation.
#include <functional>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <urdf_parser/urdf_parser.h>

#include "alloc_counter.hpp"
#include "gradient_check.hpp"
#include "kdl_bridge.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/kinematics/dynamics.hpp"
#include "motiongen/kinematics/jacobian.hpp"
#include "motiongen/kinematics/urdf.hpp"
#include "test_robots.hpp"

using namespace motiongen;
using namespace motiongen::kinematics;
using ::testing::HasSubstr;

namespace {

const std::string kBaxter = std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.urdf";

Eigen::VectorXd random_in_limits(const Model<double>& m, Rng& rng) {
  Eigen::VectorXd q(m.nq());
  for (int i = 0; i < m.nq(); ++i) {
    const auto& l = m.limits(i);
    q(i) = (std::isfinite(l.lower) && std::isfinite(l.upper)) ? rng.uniform(l.lower, l.upper) : rng.uniform(-3, 3);
  }
  return q;
}

Eigen::VectorXd random_vector(int n, Rng& rng, double scale) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = scale * rng.uniform(-1, 1);
  return v;
}

// Baxter with armature on every joint (URDF cannot say it) and with or without its friction.
Model<double> baxter_with_armature(bool friction) {
  const auto base = load_urdf_file(kBaxter);
  ModelBuilder<double> b(base);
  for (int i = 0; i < base.nq(); ++i) b.set_armature(base.joint_name(i), 0.05 + 0.01 * i);
  if (!friction) b.clear_friction();
  return b.build();
}

struct DynCase {
  std::string urdf, base, tip;
};

void PrintTo(const DynCase& c, std::ostream* os) { *os << c.urdf << " " << c.base << " -> " << c.tip; }

class RneaVsKdl : public ::testing::TestWithParam<DynCase> {};

// The arm as its own model (chain_model), with armature on every joint and no friction (KDL
// models rotor inertia but no friction).
TEST_P(RneaVsKdl, TorquesAgreeIncludingRotorInertia) {
  const DynCase& c = GetParam();
  const std::string path = std::string(MOTIONGEN_MODELS_DIR) + "/" + c.urdf;
  const Model<double> arm0 = chain_model(load_urdf_file(path), c.base, c.tip);
  ModelBuilder<double> b(arm0);
  b.clear_friction();
  for (int i = 0; i < arm0.nq(); ++i) b.set_armature(arm0.joint_name(i), 0.05 + 0.01 * i);
  const Model<double> model = b.build();
  Data<double> data(model);
  const auto urdf_model = urdf::parseURDFFile(path);
  ASSERT_TRUE(urdf_model);
  std::vector<std::string> names;
  const KDL::Chain chain = test::kdl_chain(*urdf_model, c.base, c.tip, &names, [&](const std::string& j) {
    return model.joint(model.joint_link(model.joint_index(j))).dynamics.armature;
  });
  KDL::ChainIdSolver_RNE kdl_rne(chain, KDL::Vector(0, 0, -9.81));
  ASSERT_EQ(static_cast<int>(names.size()), model.nq());
  for (int i = 0; i < model.nq(); ++i) ASSERT_EQ(model.joint_name(i), names[static_cast<std::size_t>(i)]);
  Rng rng(21);
  double max_err = 0, max_tau = 0;
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = random_in_limits(model, rng), qd = random_vector(model.nq(), rng, 2.0),
                          qdd = random_vector(model.nq(), rng, 5.0);
    Eigen::VectorXd tau(model.nq());
    rnea(model, data, q, qd, qdd, tau);
    const unsigned n = chain.getNrOfJoints();
    KDL::JntArray kq(n), kqd(n), kqdd(n), ktau(n);
    kq.data = q;
    kqd.data = qd;
    kqdd.data = qdd;
    KDL::Wrenches fext(chain.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_GE(kdl_rne.CartToJnt(kq, kqd, kqdd, fext, ktau), 0);
    max_err = std::max(max_err, (ktau.data - tau).lpNorm<Eigen::Infinity>());
    max_tau = std::max(max_tau, ktau.data.lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(max_err, 1e-10 * std::max(1.0, max_tau)) << "largest torque " << max_tau;
}

INSTANTIATE_TEST_SUITE_P(Arms, RneaVsKdl,
                         ::testing::Values(DynCase{"baxter/baxter.urdf", "base", "left_hand"},
                                           DynCase{"baxter/baxter.urdf", "base", "right_hand"},
                                           DynCase{"centauro/centauro.urdf", "torso_2", "arm1_7"},
                                           DynCase{"centauro/centauro.urdf", "torso_2", "right_hand_tcp"},
                                           DynCase{"ur5e_sih/ur5e_sih.urdf", "base_link", "tool0"}));

// Models for the consistency tests: Baxter with friction and armature (ABA path), the vendor arm
// (mimic joints: CRBA + Cholesky path) and the hand-built tree (prismatic, general axes, mimics).
std::vector<std::pair<std::string, Model<double>>> dynamics_models() {
  std::vector<std::pair<std::string, Model<double>>> out;
  out.emplace_back("baxter", baxter_with_armature(true));
  ModelBuilder<double> vb(load_urdf_file(test::kVendorArmUrdf));
  vb.set_armature("joint1", 0.02).set_armature("joint5", 0.01).set_armature("finger_left_joint", 0.005);
  out.emplace_back("vendor", vb.build());
  out.emplace_back("tree", test::branching_tree());
  return out;
}

TEST(Dynamics, ForwardDynamicsInvertsInverseDynamics) {
  for (const auto& [name, model] : dynamics_models()) {
    Data<double> data(model);
    Rng rng(22);
    double max_err = 0;
    for (int k = 0; k < 50; ++k) {
      const Eigen::VectorXd q = random_in_limits(model, rng), qd = random_vector(model.nq(), rng, 1.5),
                            qdd = random_vector(model.nq(), rng, 3.0);
      Eigen::VectorXd tau(model.nq()), qdd2(model.nq());
      rnea(model, data, q, qd, qdd, tau);
      forward_dynamics(model, data, q, qd, tau, qdd2);
      max_err = std::max(max_err, (qdd2 - qdd).lpNorm<Eigen::Infinity>());
    }
    EXPECT_LT(max_err, 1e-8) << name;
  }
}

TEST(Dynamics, CrbaMatchesRneaColumnsAndIsSymmetricPositiveDefinite) {
  for (const auto& [name, model] : dynamics_models()) {
    Data<double> data(model);
    Rng rng(23);
    const int n = model.nq();
    for (int k = 0; k < 10; ++k) {
      const Eigen::VectorXd q = random_in_limits(model, rng);
      Eigen::MatrixXd M(n, n), M_rnea(n, n);
      Eigen::VectorXd g(n), col(n);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
      rnea(model, data, q, zero, zero, g);
      for (int j = 0; j < n; ++j) {
        rnea(model, data, q, zero, Eigen::VectorXd::Unit(n, j), col);
        M_rnea.col(j) = col - g;
      }
      crba(model, data, q, M);
      EXPECT_LT((M - M_rnea).lpNorm<Eigen::Infinity>(), 1e-12 * std::max(1.0, M.norm())) << name;
      EXPECT_LT((M - M.transpose()).lpNorm<Eigen::Infinity>(), 1e-12) << name;
      EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(M).info(), Eigen::Success) << name;  // positive definite
    }
  }
}

// Lagrange: τ(q, q̇, 0) − g(q) = Ṁ q̇ − ∂T/∂q, and g(q) = ∂U/∂q, M = ∂²T/∂q̇², all by finite
// differences of the energies, which are computed from link velocities and positions only.
TEST(Dynamics, RneaSatisfiesLagrangesEquationsByFiniteDifferences) {
  for (const auto& [name, model0] : dynamics_models()) {
    ModelBuilder<double> b(model0);
    const Model<double> model = b.clear_friction().build();
    Data<double> data(model);
    Rng rng(24);
    const int n = model.nq();
    const Eigen::VectorXd q = random_in_limits(model, rng), qd = random_vector(n, rng, 1.0);
    Eigen::VectorXd g(n), h(n);
    gravity_torques(model, data, q, g);
    const Eigen::VectorXd dU = test::numerical_gradient([&](const Eigen::VectorXd& x) { return potential_energy(model, data, x); }, q);
    EXPECT_LT(test::relative_error(g, dU), 1e-7) << name;
    // M from the kinetic energy's Hessian in q̇ (T is quadratic in q̇: exact second differences).
    Eigen::MatrixXd M(n, n), M_fd(n, n);
    crba(model, data, q, M);
    const double e = 1e-3;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        auto T = [&](double di, double dj) {
          Eigen::VectorXd v = qd;
          v(i) += di;
          v(j) += dj;
          return kinetic_energy(model, data, q, v);
        };
        M_fd(i, j) = (T(e, e) - T(e, -e) - T(-e, e) + T(-e, -e)) / (4 * e * e);
      }
    EXPECT_LT(test::relative_error(M, M_fd), 1e-7) << name;
    // Coriolis and centrifugal terms.
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    rnea(model, data, q, qd, zero, h);
    const double hq = 1e-6;
    Eigen::MatrixXd Mp(n, n), Mm(n, n);
    crba(model, data, Eigen::VectorXd(q + hq * qd), Mp);
    crba(model, data, Eigen::VectorXd(q - hq * qd), Mm);
    const Eigen::VectorXd Mdot_qd = (Mp - Mm) / (2 * hq) * qd;
    const Eigen::VectorXd dTdq =
        test::numerical_gradient([&](const Eigen::VectorXd& x) { return kinetic_energy(model, data, x, qd); }, q);
    EXPECT_LT(test::relative_error(Eigen::VectorXd(h - g), Eigen::VectorXd(Mdot_qd - dTdq)), 1e-6) << name;
  }
}

TEST(Dynamics, FreeSwingConservesEnergy) {
  for (const auto& [name, model0] : dynamics_models()) {
    ModelBuilder<double> b(model0);
    const Model<double> model = b.clear_friction().build();
    Data<double> data(model);
    Rng rng(25);
    const int n = model.nq();
    Eigen::VectorXd q = random_in_limits(model, rng), qd = random_vector(n, rng, 0.5);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    auto energy = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
      return kinetic_energy(model, data, x, v) + potential_energy(model, data, x);
    };
    auto accel = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
      Eigen::VectorXd a(n);
      forward_dynamics(model, data, x, v, zero, a);
      return a;
    };
    const double E0 = energy(q, qd), dt = 1e-3;
    double scale = 0;
    for (int k = 0; k < 300; ++k) {  // 0.3 s of RK4 (limits are not enforced: a free swing)
      const Eigen::VectorXd k1v = accel(q, qd), k1q = qd;
      const Eigen::VectorXd k2v = accel(q + 0.5 * dt * k1q, qd + 0.5 * dt * k1v), k2q = qd + 0.5 * dt * k1v;
      const Eigen::VectorXd k3v = accel(q + 0.5 * dt * k2q, qd + 0.5 * dt * k2v), k3q = qd + 0.5 * dt * k2v;
      const Eigen::VectorXd k4v = accel(q + dt * k3q, qd + dt * k3v), k4q = qd + dt * k3v;
      q += dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
      qd += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      scale = std::max(scale, kinetic_energy(model, data, q, qd));
    }
    EXPECT_GT(scale, 1e-3) << name << ": the swing should actually move";
    EXPECT_LT(std::abs(energy(q, qd) - E0), 1e-6 * std::max(1.0, scale)) << name;
  }
}

TEST(Dynamics, PayloadChangesGravityTorquesByTheAnalyticAmount) {
  const Model<double> model = load_urdf_file(kBaxter);
  const Eigen::Vector3d c(0.01, -0.02, 0.1);  // payload centre in the left_hand frame
  const double mass = 2.5;
  ModelBuilder<double> b(model);
  const Model<double> heavy = b.add_payload("left_hand", mass, c).build();
  Data<double> d(model), dh(heavy);
  Rng rng(26);
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q = random_in_limits(model, rng);
    Eigen::VectorXd g(model.nq()), gh(model.nq());
    gravity_torques(model, d, q, g);
    gravity_torques(heavy, dh, q, gh);
    const int hand = model.link_index("left_hand");
    const Eigen::Vector3d p_W = d.X_W_link[hand] * c;
    Eigen::MatrixXd J(6, model.nq());
    point_jacobian(model, d, hand, p_W, J);
    // Holding m at p_W against gravity takes τ = −J_vᵀ (m g).
    const Eigen::VectorXd expected = -J.topRows<3>().transpose() * (mass * model.gravity());
    EXPECT_LT((gh - g - expected).lpNorm<Eigen::Infinity>(), 1e-10);
  }
}

TEST(Dynamics, ExternalWrenchesEnterThroughTheJacobianTranspose) {
  for (const auto& [name, model] : dynamics_models()) {
    Data<double> data(model);
    Rng rng(27);
    const int n = model.nq();
    const Eigen::VectorXd q = random_in_limits(model, rng), qd = random_vector(n, rng, 1.0), qdd = random_vector(n, rng, 1.0);
    LinkWrenches<double> w(static_cast<std::size_t>(model.num_links()), Vector6<double>::Zero());
    const int link = model.num_links() - 1;
    w[static_cast<std::size_t>(link)] << 3.0, -1.0, 2.0, 0.4, 0.1, -0.3;
    Eigen::VectorXd tau(n), tau_w(n), qdd2(n);
    rnea(model, data, q, qd, qdd, tau);
    rnea(model, data, q, qd, qdd, tau_w, &w);
    Eigen::MatrixXd J(6, n);
    point_jacobian(model, data, link, data.X_W_link[static_cast<std::size_t>(link)].p, J);
    EXPECT_LT((tau_w - (tau - J.transpose() * w[static_cast<std::size_t>(link)])).lpNorm<Eigen::Infinity>(), 1e-10) << name;
    forward_dynamics(model, data, q, qd, tau_w, qdd2, &w);
    EXPECT_LT((qdd2 - qdd).lpNorm<Eigen::Infinity>(), 1e-8) << name;
  }
}

TEST(Dynamics, FrictionAndArmatureTermsAreExact) {
  const Model<double> with = baxter_with_armature(true);
  ModelBuilder<double> b(with);
  b.set_friction("left_e1", 0.7, 1.5);
  const Model<double> fr = b.build();
  ModelBuilder<double> b0(fr);
  const Model<double> none = b0.clear_friction().build();
  Data<double> d1(fr), d0(none);
  Rng rng(28);
  const Eigen::VectorXd q = random_in_limits(fr, rng), qd = random_vector(fr.nq(), rng, 1.0),
                        qdd = random_vector(fr.nq(), rng, 1.0);
  Eigen::VectorXd t1(fr.nq()), t0(fr.nq());
  rnea(fr, d1, q, qd, qdd, t1);
  rnea(none, d0, q, qd, qdd, t0);
  for (int i = 0; i < fr.nq(); ++i) {
    const auto& dyn = fr.joint(fr.joint_link(i)).dynamics;
    const double sign = qd(i) > 0 ? 1.0 : -1.0;
    EXPECT_NEAR(t1(i) - t0(i), dyn.damping * qd(i) + dyn.friction * sign, 1e-10) << fr.joint_name(i);
  }
  EXPECT_DOUBLE_EQ(fr.joint(fr.joint_link(fr.joint_index("left_e1"))).dynamics.friction, 1.5);
}

TEST(Dynamics, ReducedModelKeepsTheTorquesOfItsJoints) {
  const Model<double> full = load_urdf_file(kBaxter);
  Rng rng(29);
  const Eigen::VectorXd q = random_in_limits(full, rng);
  ModelBuilder<double> b(full);
  std::vector<std::pair<std::string, double>> locks;
  for (const char* j : {"right_s0", "right_s1", "right_e0", "right_e1", "right_w0", "right_w1", "right_w2", "left_s0"})
    locks.emplace_back(j, q(full.joint_index(j)));
  const Model<double> reduced = b.lock_joints(locks).build();
  ASSERT_EQ(reduced.nq(), 6);
  Data<double> df(full), dr(reduced);
  Eigen::VectorXd qr(6), gf(full.nq()), gr(6);
  for (int i = 0; i < 6; ++i) qr(i) = q(full.joint_index(reduced.joint_name(i)));
  gravity_torques(full, df, q, gf);
  gravity_torques(reduced, dr, qr, gr);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(gr(i), gf(full.joint_index(reduced.joint_name(i))), 1e-10);
}

TEST(Dynamics, BatchedRneaMatchesSingleCalls) {
  const Model<double> model = baxter_with_armature(true);
  Data<double> data(model);
  Rng rng(30);
  const int K = 5, n = model.nq();
  Eigen::MatrixXd Q(n, K), Qd(n, K), Qdd(n, K), Tau(n, K);
  for (int k = 0; k < K; ++k) {
    Q.col(k) = random_in_limits(model, rng);
    Qd.col(k) = random_vector(n, rng, 1);
    Qdd.col(k) = random_vector(n, rng, 1);
  }
  rnea_batch(model, data, Q, Qd, Qdd, Tau);
  for (int k = 0; k < K; ++k) {
    Eigen::VectorXd t(n);
    rnea(model, data, Q.col(k), Qd.col(k), Qdd.col(k), t);
    EXPECT_LT((t - Tau.col(k)).lpNorm<Eigen::Infinity>(), 1e-12);  // blocks may vectorize differently
  }
}

// Armature is a choice: without it CRBA gives the rigid-link mass matrix, and the two differ by
// exactly armature_diagonal (added last, so every other entry is bit for bit the same).
TEST(Dynamics, CrbaWithAndWithoutArmatureDifferByTheArmatureDiagonal) {
  const DynamicsOptions rigid{.armature = false};
  for (auto [name, model] : dynamics_models()) {
    // The tree has no armature of its own: give it some, on a mimic joint too (m² folds in).
    if (name == "tree") model = ModelBuilder<double>(model).set_armature("ja", 0.02).set_armature("je", 0.03).build();
    Data<double> data(model);
    Rng rng(43);
    const int n = model.nq();
    const Eigen::VectorXd B = armature_diagonal(model);
    ASSERT_GT(B.maxCoeff(), 0.0) << name;  // every model here has armature somewhere
    for (int k = 0; k < 5; ++k) {
      const Eigen::VectorXd q = random_in_limits(model, rng);
      Eigen::MatrixXd M(n, n), M_rigid(n, n);
      crba(model, data, q, M);
      crba(model, data, q, M_rigid, rigid);
      Eigen::MatrixXd off = M - M_rigid;
      EXPECT_LT((off.diagonal() - B).cwiseAbs().maxCoeff(), 1e-14 * std::max(1.0, M.diagonal().maxCoeff())) << name;
      off.diagonal().setZero();
      EXPECT_EQ(off, Eigen::MatrixXd::Zero(n, n)) << name;
      EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(M_rigid).info(), Eigen::Success) << name;
    }
  }
}

// Under both choices RNEA, CRBA, ABA / forward dynamics and the kinetic energy describe one system:
// τ(q̈) − τ(0) = M q̈, forward dynamics inverts RNEA, and the choices differ by B q̈ and ½ q̇ᵀ B q̇.
TEST(Dynamics, ArmatureChoiceIsConsistentAcrossAlgorithms) {
  for (auto [name, model] : dynamics_models()) {
    if (name == "tree") model = ModelBuilder<double>(model).set_armature("ja", 0.02).set_armature("je", 0.03).build();
    Data<double> data(model);
    Rng rng(44);
    const int n = model.nq();
    const Eigen::VectorXd B = armature_diagonal(model);
    for (bool armature : {true, false}) {
      SCOPED_TRACE(name + (armature ? " with armature" : " without armature"));
      const DynamicsOptions opt{.armature = armature};
      for (int k = 0; k < 10; ++k) {
        const Eigen::VectorXd q = random_in_limits(model, rng), qd = random_vector(n, rng, 1.5),
                              qdd = random_vector(n, rng, 3.0), zero = Eigen::VectorXd::Zero(n);
        Eigen::VectorXd tau(n), h(n), qdd2(n);
        Eigen::MatrixXd M(n, n);
        rnea(model, data, q, qd, qdd, tau, nullptr, opt);
        rnea(model, data, q, qd, zero, h, nullptr, opt);
        crba(model, data, q, M, opt);
        EXPECT_LT((tau - h - M * qdd).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, tau.cwiseAbs().maxCoeff()));
        forward_dynamics(model, data, q, qd, tau, qdd2, nullptr, opt);
        EXPECT_LT((qdd2 - qdd).cwiseAbs().maxCoeff(), 1e-8);
        if (!model.has_mimic_joints()) {
          aba(model, data, q, qd, tau, qdd2, nullptr, opt);
          EXPECT_LT((qdd2 - qdd).cwiseAbs().maxCoeff(), 1e-8);
        }
        if (!armature) {
          Eigen::VectorXd tau_arm(n);
          rnea(model, data, q, qd, qdd, tau_arm);
          EXPECT_LT((tau_arm - tau - B.cwiseProduct(qdd)).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, tau.cwiseAbs().maxCoeff()));
          EXPECT_NEAR(kinetic_energy(model, data, q, qd) - kinetic_energy(model, data, q, qd, opt),
                      0.5 * qd.dot(B.cwiseProduct(qd)), 1e-12);
        }
      }
    }
  }
}

// The inner-loop variants skip the checks only: bit for bit the checked calls' results.
TEST(Dynamics, UncheckedVariantsGiveIdenticalResults) {
  for (const auto& [name, model] : dynamics_models()) {
    Data<double> a(model), b(model);
    Rng rng(40);
    const int n = model.nq();
    for (int k = 0; k < 5; ++k) {
      const Eigen::VectorXd q = random_in_limits(model, rng), qd = random_vector(n, rng, 1.0),
                            qdd = random_vector(n, rng, 2.0);
      Eigen::VectorXd ta(n), tb(n);
      rnea(model, a, q, qd, qdd, ta);
      rnea_unchecked(model, b, q, qd, qdd, tb);
      EXPECT_EQ(ta, tb) << name;
      Eigen::MatrixXd Ma(n, n), Mb(n, n);
      crba(model, a, q, Ma);
      crba_unchecked(model, b, q, Mb);
      EXPECT_EQ(Ma, Mb) << name;
      if (!model.has_mimic_joints()) {
        Eigen::VectorXd qa(n), qb(n);
        aba(model, a, q, qd, ta, qa);
        aba_unchecked(model, b, q, qd, ta, qb);
        EXPECT_EQ(qa, qb) << name;
      }
    }
    const Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
    Eigen::VectorXd t(n);
    test::AllocationCounter guard;
    rnea_unchecked(model, b, z, z, z, t);
    EXPECT_EQ(guard.count(), 0u) << name;
  }
}

TEST(Dynamics, DoesNotAllocate) {
  for (const auto& [name, model] : dynamics_models()) {
    Data<double> data(model);
    const int n = model.nq();
    Eigen::VectorXd q = Eigen::VectorXd::Constant(n, 0.1), qd = Eigen::VectorXd::Constant(n, 0.2),
                    qdd = Eigen::VectorXd::Constant(n, 0.3), tau(n), out(n);
    Eigen::MatrixXd M(n, n);
    LinkWrenches<double> w(static_cast<std::size_t>(model.num_links()), Vector6<double>::Zero());
    test::AllocationCounter guard;
    rnea(model, data, q, qd, qdd, tau, &w);
    gravity_torques(model, data, q, out);
    crba(model, data, q, M);
    forward_dynamics(model, data, q, qd, tau, out, &w);
    EXPECT_EQ(guard.count(), 0u) << name;
  }
}

TEST(Dynamics, BadInputIsAnError) {
  const Model<double> vendor = load_urdf_file(test::kVendorArmUrdf);
  Data<double> data(vendor);
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(vendor.nq());
  Eigen::VectorXd out(vendor.nq());
  EXPECT_THAT([&] { aba(vendor, data, z, z, z, out); }, testing::ThrowsMessage<Error>(HasSubstr("mimic joints")));
  EXPECT_THAT([&] { rnea(vendor, data, z, Eigen::VectorXd::Zero(2), z, out); },
              testing::ThrowsMessage<Error>(HasSubstr("rnea: qd: expected size 5, got 2")));
  Eigen::VectorXd bad = z;
  bad(1) = std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { rnea(vendor, data, z, z, bad, out); }, testing::ThrowsMessage<Error>(HasSubstr("rnea: qdd: entry 1 is inf")));
  LinkWrenches<double> w(3, Vector6<double>::Zero());
  EXPECT_THAT([&] { rnea(vendor, data, z, z, z, out, &w); }, testing::ThrowsMessage<Error>(HasSubstr("one external wrench per link")));
  Eigen::MatrixXd M(2, 2);
  EXPECT_THAT([&] { crba(vendor, data, z, M); }, testing::ThrowsMessage<Error>(HasSubstr("crba: M: expected 5x5, got 2x2")));
  Eigen::MatrixXd M5(5, 5);
  EXPECT_THAT([&] { crba(vendor, data, bad, M5); }, testing::ThrowsMessage<Error>(HasSubstr("crba: q: entry 1 is inf")));
  // The batch validates every column once before its unchecked inner loop.
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(5, 4), T(5, 4);
  Q(3, 2) = std::nan("");
  EXPECT_THAT([&] { rnea_batch(vendor, data, Eigen::MatrixXd::Zero(5, 4), Q, Eigen::MatrixXd::Zero(5, 4), T); },
              testing::ThrowsMessage<Error>(HasSubstr("rnea_batch: Qd: entry (3, 2) is nan")));
  EXPECT_THAT([&] { nonlinear_effects(vendor, data, z, bad, out); },
              testing::ThrowsMessage<Error>(HasSubstr("nonlinear_effects: qd: entry 1 is inf")));
}

}  // namespace
