// The feedback composite y = G(u - F(y)): forward against a hand-written loop, finite-difference
// gradients (parameters of G and F, and the input) for SISO and MIMO loops, clear errors.
#include <gtest/gtest.h>

#include "motiongen/nn/activation.hpp"
#include "motiongen/nn/feedback.hpp"
#include "motiongen/nn/linear.hpp"
#include "nn_test_util.hpp"

namespace motiongen::nn {
namespace {

using test::gradient_errors;
using test::random_input;

TEST(Feedback, ForwardMatchesTheLoopWrittenOut) {
  // G(q) = q^-1 (0.5 + 0.2 q^-1) / (1 - 0.6 q^-1 + 0.1 q^-2), F(y) = 0.3 y + 0.1, one sequence
  // at a time (B = 2 sequences in the batch).
  const Feedback fb(Lti<double>(1, 1, 2, 2, 1), Linear<double>::constant(1, 1, 0.3, 0.1));
  VectorX<double> p(fb.param_size());
  p << 0.5, 0.2, -0.6, 0.1, 0.3, 0.1;
  const Shape s{25, 2};
  const MatrixX<double> u = random_input(1, s.cols(), 3);
  auto ws = fb.make_workspace(s);
  MatrixX<double> y(1, s.cols());
  fb.forward(p, u, y, ws);
  for (Index b = 0; b < 2; ++b) {
    std::vector<double> e(25, 0.0), yy(25, 0.0);
    for (Index t = 0; t < 25; ++t) {
      const auto at = [&](const std::vector<double>& v, Index k) { return k >= 0 ? v[static_cast<std::size_t>(k)] : 0.0; };
      yy[static_cast<std::size_t>(t)] = 0.5 * at(e, t - 1) + 0.2 * at(e, t - 2) + 0.6 * at(yy, t - 1) - 0.1 * at(yy, t - 2);
      e[static_cast<std::size_t>(t)] = u(0, t * 2 + b) - (0.3 * yy[static_cast<std::size_t>(t)] + 0.1);
      EXPECT_NEAR(y(0, t * 2 + b), yy[static_cast<std::size_t>(t)], 1e-13) << "t=" << t << " b=" << b;
    }
  }
}

TEST(Feedback, GradientsMatchFiniteDifferences) {
  {
    const Feedback fb(Lti<double>(1, 1, 2, 2, 1),
                      Sequential(Linear<double>(1, 4), Tanh<double>(4), Linear<double>(4, 1)));
    VectorX<double> p = test::random_params(fb, 4);
    p.head(4) << 0.4, 0.1, -0.5, 0.06;  // a stable G
    const auto e = gradient_errors(fb, Shape{9, 3}, p, random_input(1, 27, 5));
    EXPECT_LT(e.params, 1e-6);
    EXPECT_LT(e.input, 1e-6);
  }
  {
    // MIMO: 2 inputs, 3 outputs, two steps of delay, F: 3 -> 5 -> 2.
    const Lti<double> g(2, 3, 2, 2, 2);
    const Feedback fb(g, Sequential(Linear<double>(3, 5), Tanh<double>(5), Linear<double>(5, 2)));
    VectorX<double> p = test::random_params(fb, 6);
    Rng rng(7);
    for (Index k = 0; k < g.param_size(); ++k) p(k) = rng.uniform(-0.3, 0.3);
    const auto e = gradient_errors(fb, Shape{8, 2}, p, random_input(2, 16, 8));
    EXPECT_LT(e.params, 1e-6);
    EXPECT_LT(e.input, 1e-6);
  }
}

TEST(Feedback, StructureAndErrors) {
  const Feedback fb(Lti<double>(1, 1, 2, 2, 1), Sequential(Linear<double>(1, 4), Tanh<double>(4), Linear<double>(4, 1)));
  static_assert(Layer<decltype(fb)>);
  EXPECT_EQ(fb.param_size(), 4 + 13);
  VectorX<double> p = test::random_params(fb, 1);
  const auto reports = stability_report(fb, p);
  ASSERT_EQ(reports.size(), 1u);  // G is found inside the loop
  EXPECT_TRUE(reports[0].stable);
  // No delay in the loop, a steady-state G, and mismatched sizes are refused with the reason.
  EXPECT_THROW(Feedback(Lti<double>(1, 1, 2, 2, 0), Linear<double>(1, 1)), Error);
  EXPECT_THROW(Feedback(Lti<double>(1, 1, 2, 2, 1, InitialState::kSteadyState), Linear<double>(1, 1)), Error);
  EXPECT_THROW(Feedback(Lti<double>(2, 1, 2, 2, 1), Linear<double>(1, 1)), Error);
  auto ws = fb.make_workspace(Shape{4, 1});
  EXPECT_THROW(fb.backward(p, ws, MatrixX<double>::Zero(1, 4), no_input_grad<double>(), 0, no_param_grad<double>()),
               Error);
}

}  // namespace
}  // namespace motiongen::nn
