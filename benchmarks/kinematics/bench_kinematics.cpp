// Kinematics and dynamics kernels: motiongen beside KDL (Debian's orocos-kdl) on the same
// chains, same run — FK (checked, and the unchecked inner-loop variant), Jacobian, RNEA (KDL: ChainIdSolver_RNE), and motiongen's ABA, CRBA and
// gravity torques.
//
// Fixture-style: models and solvers are built once; inputs come from a seeded pool of 256 random
// in-limit configurations (velocities and accelerations uniform in ±1 rad/s, ±2 rad/s²). Each arm
// model holds the base -> tip path only, so both libraries compute the same links; "FullBaxter"
// computes all 25 links and frames of both arms. The KDL RNE benchmark reports, as the counter
// max_abs_diff_Nm, the largest difference to motiongen's RNEA over the pool (friction removed,
// since KDL has none); Google Benchmark prints counters with SI prefixes (49.7f = 4.97e-14).
#include <benchmark/benchmark.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <urdf_parser/urdf_parser.h>

#include "kdl_bridge.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/kinematics/dynamics.hpp"
#include "motiongen/kinematics/forward_kinematics.hpp"
#include "motiongen/kinematics/jacobian.hpp"
#include "motiongen/kinematics/urdf.hpp"

using namespace motiongen;
using namespace motiongen::kinematics;

namespace {

struct ArmCase {
  const char* label;
  std::string urdf, base, tip;
};

const std::vector<ArmCase>& arm_cases() {
  static const std::vector<ArmCase> cases{
      {"Baxter_left", std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.urdf", "base", "left_hand"},
      {"Centauro_left", std::string(MOTIONGEN_MODELS_DIR) + "/centauro/centauro.urdf", "torso_2", "arm1_7"},
      {"UR5e", std::string(MOTIONGEN_MODELS_DIR) + "/ur5e_sih/ur5e_sih.urdf", "base_link", "tool0"},
  };
  return cases;
}

struct Fixture {
  explicit Fixture(const ArmCase& c)
      : full(load_urdf_file(c.urdf)),
        arm(chain_model(full, c.base, c.tip)),
        data(arm),
        chain(make_chain(arm, c.base, c.tip)),
        J(6, chain.size()),
        urdf_model(urdf::parseURDFFile(c.urdf)),
        kdl(test::kdl_chain(*urdf_model, c.base, c.tip)),
        kdl_fk(kdl),
        kdl_jac(kdl),
        kdl_J(kdl.getNrOfJoints()),
        kdl_rne(kdl, KDL::Vector(arm.gravity().x(), arm.gravity().y(), arm.gravity().z())),
        tau(arm.nq()),
        qdd_out(arm.nq()),
        M(arm.nq(), arm.nq()) {
    Rng rng(7);
    const Eigen::VectorXd lo = arm.lower_limits(), hi = arm.upper_limits();
    for (int k = 0; k < 256; ++k) {
      Eigen::VectorXd q(arm.nq());
      for (int i = 0; i < arm.nq(); ++i) q(i) = rng.uniform(lo(i), hi(i));
      pool.push_back(q);
      KDL::JntArray qk(kdl.getNrOfJoints());
      qk.data = q;
      kdl_pool.push_back(qk);
      Eigen::VectorXd v(arm.nq()), a(arm.nq());
      for (int i = 0; i < arm.nq(); ++i) {
        v(i) = rng.uniform(-1, 1);
        a(i) = rng.uniform(-2, 2);
      }
      vpool.push_back(v);
      apool.push_back(a);
      KDL::JntArray vk(kdl.getNrOfJoints()), ak(kdl.getNrOfJoints());
      vk.data = v;
      ak.data = a;
      kdl_vpool.push_back(vk);
      kdl_apool.push_back(ak);
    }
    tau_pool.resize(256);
    for (std::size_t k = 0; k < 256; ++k) {
      tau_pool[k].resize(arm.nq());
      rnea(arm, data, pool[k], vpool[k], apool[k], tau_pool[k]);
    }
  }
  Model<double> full, arm;
  Data<double> data;
  Chain chain;
  Eigen::MatrixXd J;
  std::vector<Eigen::VectorXd> pool;
  urdf::ModelInterfaceSharedPtr urdf_model;
  KDL::Chain kdl;
  KDL::ChainFkSolverPos_recursive kdl_fk;
  KDL::ChainJntToJacSolver kdl_jac;
  KDL::Jacobian kdl_J;
  KDL::ChainIdSolver_RNE kdl_rne;
  std::vector<KDL::JntArray> kdl_pool, kdl_vpool, kdl_apool;
  std::vector<Eigen::VectorXd> vpool, apool, tau_pool;
  Eigen::VectorXd tau, qdd_out;
  Eigen::MatrixXd M;
};

Fixture& fixture(int i) {
  static std::vector<std::unique_ptr<Fixture>> f;
  if (f.empty())
    for (const auto& c : arm_cases()) f.push_back(std::make_unique<Fixture>(c));
  return *f[static_cast<std::size_t>(i)];
}

void BM_motiongen_FK(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t k = 0;
  for (auto _ : st) {
    forward_kinematics(f.arm, f.data, f.pool[k++ & 255]);
    benchmark::DoNotOptimize(f.data.X_W_frame.back().p.data());
  }
  st.SetLabel(arm_cases()[static_cast<std::size_t>(st.range(0))].label);
}

// The inner-loop variant: the same sweep without the argument checks (asserted in debug builds).
void BM_motiongen_FK_unchecked(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t k = 0;
  for (auto _ : st) {
    forward_kinematics_unchecked(f.arm, f.data, f.pool[k++ & 255]);
    benchmark::DoNotOptimize(f.data.X_W_frame.back().p.data());
  }
  st.SetLabel(arm_cases()[static_cast<std::size_t>(st.range(0))].label);
}

void BM_KDL_FK(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t k = 0;
  KDL::Frame F;
  for (auto _ : st) {
    f.kdl_fk.JntToCart(f.kdl_pool[k++ & 255], F);
    benchmark::DoNotOptimize(F.p.data);
  }
  st.SetLabel(arm_cases()[static_cast<std::size_t>(st.range(0))].label);
}

// FK + Jacobian: what a caller needs from scratch at a new configuration (KDL's JntToJac
// computes its own FK internally).
void BM_motiongen_FK_Jacobian(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t k = 0;
  for (auto _ : st) {
    forward_kinematics(f.arm, f.data, f.pool[k++ & 255]);
    chain_jacobian(f.arm, f.data, f.chain, f.J);
    benchmark::DoNotOptimize(f.J.data());
  }
  st.SetLabel(arm_cases()[static_cast<std::size_t>(st.range(0))].label);
}

void BM_KDL_Jacobian(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t k = 0;
  for (auto _ : st) {
    f.kdl_jac.JntToJac(f.kdl_pool[k++ & 255], f.kdl_J);
    benchmark::DoNotOptimize(f.kdl_J.data.data());
  }
  st.SetLabel(arm_cases()[static_cast<std::size_t>(st.range(0))].label);
}

// The Jacobian alone, after FK has run (the IK loop computes FK anyway for the pose error).
void BM_motiongen_Jacobian_after_FK(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  forward_kinematics(f.arm, f.data, f.pool[0]);
  for (auto _ : st) {
    chain_jacobian(f.arm, f.data, f.chain, f.J);
    benchmark::DoNotOptimize(f.J.data());
  }
  st.SetLabel(arm_cases()[static_cast<std::size_t>(st.range(0))].label);
}

// All 25 links and frames of the two-arm Baxter in one sweep.
void BM_motiongen_FK_FullBaxter(benchmark::State& st) {
  auto& f = fixture(0);
  Data<double> d(f.full);
  Rng rng(8);
  std::vector<Eigen::VectorXd> pool;
  for (int k = 0; k < 256; ++k) {
    Eigen::VectorXd q(f.full.nq());
    for (int i = 0; i < f.full.nq(); ++i) q(i) = rng.uniform(f.full.limits(i).lower, f.full.limits(i).upper);
    pool.push_back(q);
  }
  std::size_t k = 0;
  for (auto _ : st) {
    forward_kinematics(f.full, d, pool[k++ & 255]);
    benchmark::DoNotOptimize(d.X_W_frame.back().p.data());
  }
}

void BM_motiongen_RNEA(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t k = 0;
  for (auto _ : st) {
    const std::size_t i = k++ & 255;
    rnea(f.arm, f.data, f.pool[i], f.vpool[i], f.apool[i], f.tau);
    benchmark::DoNotOptimize(f.tau.data());
  }
  st.SetLabel(arm_cases()[static_cast<std::size_t>(st.range(0))].label);
}

void BM_KDL_RNE(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  const unsigned n = f.kdl.getNrOfJoints();
  KDL::JntArray tau(n);
  KDL::Wrenches fext(f.kdl.getNrOfSegments(), KDL::Wrench::Zero());
  std::size_t k = 0;
  for (auto _ : st) {
    const std::size_t i = k++ & 255;
    f.kdl_rne.CartToJnt(f.kdl_pool[i], f.kdl_vpool[i], f.kdl_apool[i], fext, tau);
    benchmark::DoNotOptimize(tau.data.data());
  }
  // Agreement with motiongen over the pool, on the friction-free model KDL describes.
  ModelBuilder<double> b(f.arm);
  const Model<double> frictionless = b.clear_friction().build();
  Data<double> d(frictionless);
  Eigen::VectorXd t(frictionless.nq());
  double max_diff = 0;
  for (std::size_t i = 0; i < 256; ++i) {
    rnea(frictionless, d, f.pool[i], f.vpool[i], f.apool[i], t);
    f.kdl_rne.CartToJnt(f.kdl_pool[i], f.kdl_vpool[i], f.kdl_apool[i], fext, tau);
    max_diff = std::max(max_diff, (t - tau.data).lpNorm<Eigen::Infinity>());
  }
  st.counters["max_abs_diff_Nm"] = max_diff;
  st.SetLabel(arm_cases()[static_cast<std::size_t>(st.range(0))].label);
}

void BM_motiongen_ABA(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t k = 0;
  for (auto _ : st) {
    const std::size_t i = k++ & 255;
    aba(f.arm, f.data, f.pool[i], f.vpool[i], f.tau_pool[i], f.qdd_out);
    benchmark::DoNotOptimize(f.qdd_out.data());
  }
  st.SetLabel(arm_cases()[static_cast<std::size_t>(st.range(0))].label);
}

void BM_motiongen_CRBA(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t k = 0;
  for (auto _ : st) {
    crba(f.arm, f.data, f.pool[k++ & 255], f.M);
    benchmark::DoNotOptimize(f.M.data());
  }
  st.SetLabel(arm_cases()[static_cast<std::size_t>(st.range(0))].label);
}

void BM_motiongen_gravity(benchmark::State& st) {
  auto& f = fixture(static_cast<int>(st.range(0)));
  std::size_t k = 0;
  for (auto _ : st) {
    gravity_torques(f.arm, f.data, f.pool[k++ & 255], f.tau);
    benchmark::DoNotOptimize(f.tau.data());
  }
  st.SetLabel(arm_cases()[static_cast<std::size_t>(st.range(0))].label);
}

void arms(benchmark::internal::Benchmark* b) {
  for (std::size_t i = 0; i < arm_cases().size(); ++i) b->Arg(static_cast<int>(i));
}

}  // namespace

BENCHMARK(BM_motiongen_FK)->Apply(arms);
BENCHMARK(BM_motiongen_FK_unchecked)->Apply(arms);
BENCHMARK(BM_KDL_FK)->Apply(arms);
BENCHMARK(BM_motiongen_FK_Jacobian)->Apply(arms);
BENCHMARK(BM_KDL_Jacobian)->Apply(arms);
BENCHMARK(BM_motiongen_Jacobian_after_FK)->Apply(arms);
BENCHMARK(BM_motiongen_FK_FullBaxter);
BENCHMARK(BM_motiongen_RNEA)->Apply(arms);
BENCHMARK(BM_KDL_RNE)->Apply(arms);
BENCHMARK(BM_motiongen_ABA)->Apply(arms);
BENCHMARK(BM_motiongen_CRBA)->Apply(arms);
BENCHMARK(BM_motiongen_gravity)->Apply(arms);
BENCHMARK_MAIN();
