// Data and IkWorkspace hold Eigen decompositions whose status fields stay uninitialized until a
// first compute(): a fresh one copied or moved (a std::vector of per-thread buffers growing) read
// them, which UBSan reports as an invalid enum load (seen in the collision tests' per-thread
// scratch). Both now start factorized; this test copies fresh ones and runs under the sanitizers.
#include <vector>

#include <gtest/gtest.h>

#include "motiongen/kinematics/data.hpp"
#include "motiongen/kinematics/dynamics.hpp"
#include "motiongen/kinematics/ik.hpp"
#include "test_robots.hpp"

namespace motiongen::kinematics {
namespace {

TEST(Buffers, FreshDataAndIkWorkspaceCopyAndMove) {
  const Model<double> model = test::branching_tree();
  std::vector<Data<double>> data;
  std::vector<IkWorkspace<double>> ws;
  for (int k = 0; k < 9; ++k) {  // several reallocations: every element is moved or copied
    data.emplace_back(model);
    ws.emplace_back(model);
  }
  const Data<double> copy = data.front();
  const IkWorkspace<double> ws_copy = ws.back();
  EXPECT_EQ(copy.nq, model.nq());
  EXPECT_EQ(ws_copy.q.size(), model.nq());
  EXPECT_EQ(copy.llt.info(), Eigen::Success);
  EXPECT_EQ(ws_copy.llt.info(), Eigen::Success);
  EXPECT_EQ(ws_copy.eig.info(), Eigen::Success);
  // The copies are usable buffers: dynamics on a copied Data matches a fresh one.
  Data<double> a = copy, b(model);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nq(), 0.3), v = Eigen::VectorXd::Zero(model.nq());
  Eigen::VectorXd tau_a(model.nq()), tau_b(model.nq());
  rnea(model, a, q, v, v, tau_a);
  rnea(model, b, q, v, v, tau_b);
  EXPECT_EQ(tau_a, tau_b);
}

}  // namespace
}  // namespace motiongen::kinematics
