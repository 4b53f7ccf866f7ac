// The debug tier of the unchecked inner-loop variants: with MOTIONGEN_ENABLE_ASSERTS (forced on
// in this TU; the test build is Release), forward_kinematics_unchecked, the unchecked Jacobians
// and rnea/crba_unchecked turn a wrong argument into a motiongen::Error naming it.
//
// One-definition rule: the macro changes the bodies of the inline templates that use it, so this
// TU instantiates them only with argument types no other TU uses (Eigen::Map views, float models
// are avoided too), and never includes a header whose non-template inline code asserts.
#define MOTIONGEN_ENABLE_ASSERTS
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "motiongen/kinematics/dynamics.hpp"
#include "motiongen/kinematics/jacobian.hpp"
#include "test_robots.hpp"

using namespace motiongen;
using namespace motiongen::kinematics;
using ::testing::HasSubstr;

namespace {

using ConstMap = Eigen::Map<const Eigen::VectorXd>;
using MatMap = Eigen::Map<Eigen::MatrixXd>;

TEST(AssertTier, UncheckedVariantsAssertTheirArguments) {
  static_assert(kAssertsEnabled);
  const auto model = test::branching_tree();  // nq = 4
  const auto other = test::planar_two_link();
  Data<double> data(model), wrong(other);
  std::vector<double> q4(4, 0.1), q3(3, 0.1), buf(6 * 4, 0.0), mbuf(16, 0.0);
  const ConstMap q(q4.data(), 4), q_short(q3.data(), 3);
  forward_kinematics_unchecked(model, data, q);  // valid: no throw
  EXPECT_THAT([&] { forward_kinematics_unchecked(model, data, q_short); },
              testing::ThrowsMessage<Error>(HasSubstr("forward_kinematics_unchecked: q has size 3, expected 4")));
  EXPECT_THAT([&] { forward_kinematics_unchecked(model, wrong, q); },
              testing::ThrowsMessage<Error>(HasSubstr("Data was made for another model")));
  std::vector<double> qn = q4;
  qn[2] = std::nan("");
  EXPECT_THAT([&] { forward_kinematics_unchecked(model, data, ConstMap(qn.data(), 4)); },
              testing::ThrowsMessage<Error>(HasSubstr("q is not finite")));
  MatMap J(buf.data(), 6, 4), J_small(buf.data(), 6, 3);
  frame_jacobian_unchecked(model, data, 1, J);
  EXPECT_THAT([&] { frame_jacobian_unchecked(model, data, 1, J_small); },
              testing::ThrowsMessage<Error>(HasSubstr("frame_jacobian_unchecked: J is 6x3")));
  EXPECT_THAT([&] { frame_jacobian_unchecked(model, data, 99, J); },
              testing::ThrowsMessage<Error>(HasSubstr("frame index 99 out of range")));
  const Chain arm = make_chain(model, "base", "tool_tip");
  EXPECT_THAT([&] { chain_jacobian_unchecked(model, data, arm, J); },
              testing::ThrowsMessage<Error>(HasSubstr("chain_jacobian_unchecked: J is 6x4")));
  MatMap M(mbuf.data(), 4, 4), M_small(mbuf.data(), 3, 3);
  crba_unchecked(model, data, q, M);
  EXPECT_THAT([&] { crba_unchecked(model, data, q, M_small); },
              testing::ThrowsMessage<Error>(HasSubstr("crba_unchecked: M is 3x3")));
  std::vector<double> tbuf(4, 0.0);
  Eigen::Map<Eigen::VectorXd> tau(tbuf.data(), 4);
  rnea_unchecked(model, data, q, q, q, tau);
  EXPECT_THAT([&] { rnea_unchecked(model, data, q, q_short, q, tau); },
              testing::ThrowsMessage<Error>(HasSubstr("rnea_unchecked: q, qd or qdd has the wrong size")));
}

}  // namespace
