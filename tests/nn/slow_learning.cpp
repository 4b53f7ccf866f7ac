// Learning tests (label `slow`: seconds of training each, not run under the sanitizers): recover
// a known second-order system with one LTI layer; fit a simulated Wiener-Hammerstein system with
// dynoNet's G -> F -> G structure.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "motiongen/nn/activation.hpp"
#include "motiongen/nn/compose.hpp"
#include "motiongen/nn/linear.hpp"
#include "motiongen/nn/loss.hpp"
#include "motiongen/nn/lti.hpp"
#include "motiongen/nn/network.hpp"
#include "motiongen/nn/optimizer.hpp"
#include "nn_test_util.hpp"

namespace motiongen::nn {
namespace {

using test::random_input;
using test::simulate;

TEST(Learning, RecoversKnownSecondOrderSystem) {
  // G(q) = (0.2 + 0.1 q^-1) / (1 - 1.5 q^-1 + 0.7 q^-2): poles at radius sqrt(0.7).
  const std::vector<double> b_true{0.2, 0.1}, a_true{-1.5, 0.7};
  const Shape s{200, 4};
  const MatrixX<double> u = random_input(1, s.cols(), 1);
  const MatrixX<double> y = simulate(b_true, a_true, u, s);
  Network net(Lti<double>(1, 1, 2, 2));
  Rng rng(2);
  net.init(rng);
  auto ws = net.make_workspace(s);
  MatrixX<double> yhat(1, s.cols()), dy(1, s.cols());
  Adam<double> adam(net.param_size());
  double loss = 0;
  for (int it = 0; it < 3000; ++it) {
    net.forward(u, yhat, ws);
    loss = mse_loss<double>(yhat, y, dy);
    net.zero_grad();
    net.backward(ws, dy);
    adam.step(net.params(), net.grads(), it < 2000 ? 1e-2 : 1e-3);
  }
  const VectorX<double>& p = net.params();
  std::printf("[learning] 2nd order: b = %.5f %.5f, a = %.5f %.5f (true 0.2 0.1 -1.5 0.7), mse %.2e\n", p(0), p(1), p(2),
              p(3), loss);
  EXPECT_NEAR(p(0), 0.2, 1e-6);
  EXPECT_NEAR(p(1), 0.1, 1e-6);
  EXPECT_NEAR(p(2), -1.5, 1e-6);
  EXPECT_NEAR(p(3), 0.7, 1e-6);
  EXPECT_TRUE(net.layer().stability(p).stable);
}

TEST(Learning, FitsSimulatedWienerHammerstein) {
  // True system: G1 = 0.3 / (1 - 0.7 q^-1), static tanh(2 v), G2 = (0.4 + 0.2 q^-1) / (1 - 0.9 q^-1 + 0.2 q^-2).
  const Shape s{400, 2};
  auto make_signal = [&](std::uint64_t seed) {
    Rng r(seed);
    MatrixX<double> u(1, s.cols());
    // Piecewise-constant random levels: rich in amplitude, like a random-phase multisine is.
    for (Index bb = 0; bb < s.batch; ++bb) {
      double level = 0;
      for (Index t = 0; t < s.steps; ++t) {
        if (t % 8 == 0) level = r.uniform(-2.0, 2.0);
        u(0, t * s.batch + bb) = level;
      }
    }
    return u;
  };
  auto wh = [&](const MatrixX<double>& u) {
    MatrixX<double> v = simulate({0.3}, {-0.7}, u, s);
    v = v.array().unaryExpr([](double e) { return std::tanh(2.0 * e); });
    return simulate({0.4, 0.2}, {-0.9, 0.2}, v, s);
  };
  const MatrixX<double> u = make_signal(1), y = wh(u);
  const MatrixX<double> u_test = make_signal(2), y_test = wh(u_test);
  // dynoNet's WH structure: G(1 -> 4) -> F(4 -> 12 -> 4, tanh) -> G(4 -> 1).
  Network net(Sequential(Lti<double>(1, 4, 2, 2), Linear<double>(4, 12), Tanh<double>(12), Linear<double>(12, 4),
                         Lti<double>(4, 1, 3, 2)));
  Rng rng(3);
  net.init(rng);
  auto ws = net.make_workspace(s);
  MatrixX<double> yhat(1, s.cols()), dy(1, s.cols());
  Adam<double> adam(net.param_size());
  for (int it = 0; it < 2500; ++it) {
    net.forward(u, yhat, ws);
    mse_loss<double>(yhat, y, dy);
    net.zero_grad();
    net.backward(ws, dy);
    adam.step(net.params(), net.grads(), it < 2000 ? 1e-2 : 2e-3);
  }
  net.forward(u_test, yhat, ws);
  const double fit = fit_index<double>(yhat, y_test);
  std::printf("[learning] Wiener-Hammerstein: test fit %.2f %%, test RMSE %.3e (std %.3e)\n", fit,
              rmse<double>(yhat, y_test), std::sqrt((y_test.array() - y_test.mean()).square().mean()));
  EXPECT_GT(fit, 98.0);  // stated error: fit index above 98 % on a fresh test signal
  for (const auto& r : stability_report(net.layer(), net.params())) EXPECT_TRUE(r.stable) << r.message;
}

}  // namespace
}  // namespace motiongen::nn
