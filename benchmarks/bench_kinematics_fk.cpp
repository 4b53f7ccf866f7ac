// FK and Jacobian: motiongen beside KDL (Debian's orocos-kdl) on the same chains, same run.
//
// Fixture-style: models and solvers are built once; inputs come from a seeded pool of 256 random
// in-limit configurations. For each arm, "Arm" models hold the base -> hand path only, so both
// libraries compute the same links; "FullBaxter" computes all 25 links and frames of both arms.
#include <benchmark/benchmark.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <urdf_parser/urdf_parser.h>

#include "kdl_bridge.hpp"
#include "motiongen/core/rng.hpp"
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
        kdl_J(kdl.getNrOfJoints()) {
    Rng rng(7);
    const Eigen::VectorXd lo = arm.lower_limits(), hi = arm.upper_limits();
    for (int k = 0; k < 256; ++k) {
      Eigen::VectorXd q(arm.nq());
      for (int i = 0; i < arm.nq(); ++i) q(i) = rng.uniform(lo(i), hi(i));
      pool.push_back(q);
      KDL::JntArray qk(kdl.getNrOfJoints());
      qk.data = q;
      kdl_pool.push_back(qk);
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
  std::vector<KDL::JntArray> kdl_pool;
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

void arms(benchmark::internal::Benchmark* b) {
  for (std::size_t i = 0; i < arm_cases().size(); ++i) b->Arg(static_cast<int>(i));
}

}  // namespace

BENCHMARK(BM_motiongen_FK)->Apply(arms);
BENCHMARK(BM_KDL_FK)->Apply(arms);
BENCHMARK(BM_motiongen_FK_Jacobian)->Apply(arms);
BENCHMARK(BM_KDL_Jacobian)->Apply(arms);
BENCHMARK(BM_motiongen_Jacobian_after_FK)->Apply(arms);
BENCHMARK(BM_motiongen_FK_FullBaxter);
BENCHMARK_MAIN();
