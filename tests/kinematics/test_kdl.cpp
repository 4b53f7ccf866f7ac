// Cross-check against KDL (an independent implementation): FK and Jacobians of the Baxter arms,
// and of the vendor-style robot whose mimic joints KDL sees as independent joints.
#include <gtest/gtest.h>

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

struct ChainCase {
  std::string urdf;  // relative to the source tree
  std::string base, tip;
  std::vector<std::string> package_paths;
};

void PrintTo(const ChainCase& c, std::ostream* os) { *os << c.urdf << " " << c.base << " -> " << c.tip; }

std::string source_path(const std::string& rel) {
  if (rel.rfind("models/", 0) == 0) return std::string(MOTIONGEN_MODELS_DIR) + rel.substr(6);
  return std::string(MOTIONGEN_TEST_DATA_DIR) + "/" + rel;
}

class KdlCrossCheck : public ::testing::TestWithParam<ChainCase> {};

TEST_P(KdlCrossCheck, ForwardKinematicsAndJacobianAgree) {
  const ChainCase& c = GetParam();
  const std::string path = source_path(c.urdf);
  const auto urdf_model = urdf::parseURDFFile(path);
  ASSERT_TRUE(urdf_model) << path;
  std::vector<std::string> kdl_joints;
  const KDL::Chain chain = test::kdl_chain(*urdf_model, c.base, c.tip, &kdl_joints);
  KDL::ChainFkSolverPos_recursive kdl_fk(chain);
  KDL::ChainJntToJacSolver kdl_jac(chain);

  const Model<double> model = load_urdf_file(path, UrdfOptions{c.package_paths});
  Data<double> data(model);
  const Chain mg = make_chain(model, c.base, c.tip);
  const int tip = model.frame_index(c.tip);
  ASSERT_EQ(static_cast<unsigned>(chain.getNrOfJoints()), kdl_joints.size());

  Rng rng(11);
  const Eigen::VectorXd lo = model.lower_limits(), hi = model.upper_limits();
  Eigen::MatrixXd J_full(6, model.nq()), J_kdl_mapped(6, model.nq());
  double max_p = 0, max_R = 0, max_J = 0;
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd q(model.nq());
    for (int i = 0; i < model.nq(); ++i)
      q(i) = rng.uniform(std::isfinite(lo(i)) ? lo(i) : -M_PI, std::isfinite(hi(i)) ? hi(i) : M_PI);
    forward_kinematics(model, data, q);
    // KDL joint values: multiplier·q + offset for every moving joint (mimic ones included).
    KDL::JntArray qk(chain.getNrOfJoints());
    std::vector<int> kdl_link(kdl_joints.size());
    for (std::size_t j = 0; j < kdl_joints.size(); ++j) {
      int link = -1;
      for (int l = 1; l < model.num_links(); ++l)
        if (model.joint(l).name == kdl_joints[j]) link = l;
      ASSERT_GE(link, 0) << kdl_joints[j];
      kdl_link[j] = link;
      qk(static_cast<unsigned>(j)) = data.joint_value[link];
    }
    KDL::Frame F;
    ASSERT_GE(kdl_fk.JntToCart(qk, F), 0);
    // KDL works in the chain's base frame; motiongen in the root frame, world-aligned.
    const Pose<double>& X_W_base = data.X_W_link[static_cast<std::size_t>(model.link_index(c.base))];
    const Pose<double> X = X_W_base.inverse() * data.X_W_frame[tip];
    for (int r = 0; r < 3; ++r) {
      max_p = std::max(max_p, std::abs(F.p(r) - X.p(r)));
      for (int s = 0; s < 3; ++s) max_R = std::max(max_R, std::abs(F.M(r, s) - X.R(r, s)));
    }
    KDL::Jacobian Jk(chain.getNrOfJoints());
    ASSERT_GE(kdl_jac.JntToJac(qk, Jk), 0);
    // Map KDL's per-joint columns onto q: a mimic column adds, scaled, to its driver's.
    J_kdl_mapped.setZero();
    for (std::size_t j = 0; j < kdl_joints.size(); ++j)
      J_kdl_mapped.col(model.q_index(kdl_link[j])) += model.multiplier(kdl_link[j]) * Jk.data.col(static_cast<Eigen::Index>(j));
    frame_jacobian(model, data, tip, J_full);
    J_full.topRows<3>() = X_W_base.R.transpose() * J_full.topRows<3>();
    J_full.bottomRows<3>() = X_W_base.R.transpose() * J_full.bottomRows<3>();
    // Joints above the chain base (Centauro's torso yaw) are not in KDL's chain: compare the
    // chain's columns; every other column below the base is zero in both.
    for (int col = 0; col < model.nq(); ++col)
      if (mg.column_of[static_cast<std::size_t>(col)] >= 0 ||
          (model.joint_link(col) != model.link_index(c.base) && model.is_ancestor(model.link_index(c.base), model.joint_link(col))))
        max_J = std::max(max_J, (J_full.col(col) - J_kdl_mapped.col(col)).lpNorm<Eigen::Infinity>());
    Eigen::MatrixXd Jc(6, mg.size());
    chain_jacobian(model, data, mg, Jc);
    Jc.topRows<3>() = X_W_base.R.transpose() * Jc.topRows<3>();
    Jc.bottomRows<3>() = X_W_base.R.transpose() * Jc.bottomRows<3>();
    for (int col = 0; col < mg.size(); ++col)
      max_J = std::max(max_J, (Jc.col(col) - J_kdl_mapped.col(mg.q_indices[col])).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(max_p, 1e-12);
  EXPECT_LT(max_R, 1e-12);
  EXPECT_LT(max_J, 1e-12);
  RecordProperty("max_position_difference", std::to_string(max_p));
}

INSTANTIATE_TEST_SUITE_P(
    Robots, KdlCrossCheck,
    ::testing::Values(ChainCase{"models/baxter/baxter.urdf", "base", "left_hand", {}},
                      ChainCase{"models/baxter/baxter.urdf", "base", "right_hand", {}},
                      ChainCase{"models/baxter/baxter.urdf", "base", "left_gripper", {}},
                      ChainCase{"models/centauro/centauro.urdf", "torso_2", "arm1_7", {}},
                      ChainCase{"models/centauro/centauro.urdf", "base_link", "right_hand_tcp", {}},
                      ChainCase{"models/ur5e_sih/ur5e_sih.urdf", "base_link", "tool0", {}},
                      ChainCase{"models/ur5e_sih/ur5e_sih.urdf", "base_link", "if_tip", {}},
                      ChainCase{"models/ur5e_sih/ur5e_sih.urdf", "base_link", "th_tip", {}},
                      ChainCase{"vendor_robot/urdf/vendor_arm.urdf", "base_link", "tool0", {MOTIONGEN_TEST_DATA_DIR}},
                      ChainCase{"vendor_robot/urdf/vendor_arm.urdf", "base_link", "finger_right", {MOTIONGEN_TEST_DATA_DIR}}),
    [](const auto& info) {
      std::string n = info.param.urdf.substr(info.param.urdf.rfind('/') + 1) + "_" + info.param.tip;
      for (auto& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

}  // namespace
