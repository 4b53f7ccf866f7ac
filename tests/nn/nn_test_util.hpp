// Shared helpers of the nn tests: finite-difference checks of a layer's parameter and input
// gradients for the scalar loss L = sum(W .* y) with a fixed random W (so dL/dy = W).
#pragma once

#include <gtest/gtest.h>

#include "gradient_check.hpp"
#include "motiongen/nn/layer.hpp"

namespace motiongen::nn::test {

struct GradErrors {
  double params = 0.0;
  double input = 0.0;
};

/// Relative errors of the analytic parameter gradient and input gradient against central
/// differences, over the whole gradient.
template <Layer L>
GradErrors gradient_errors(const L& layer, Shape shape, const Vec<double>& params, const Mat<double>& x,
                           std::uint64_t seed = 7, double h = 1e-6) {
  Rng rng(seed);
  Mat<double> w(layer.output_size(), shape.cols());
  rng.fill_normal(w);
  auto ws = layer.make_workspace(shape);
  Mat<double> y(layer.output_size(), shape.cols());
  auto loss = [&](const Vec<double>& p, const Mat<double>& xx) {
    auto ws2 = layer.make_workspace(shape);
    Mat<double> yy(layer.output_size(), shape.cols());
    layer.forward(p, xx, yy, ws2);
    return (w.array() * yy.array()).sum();
  };
  layer.forward(params, x, y, ws);
  Vec<double> g = Vec<double>::Zero(params.size());
  Mat<double> dx(x.rows(), x.cols());
  layer.backward(params, ws, w, dx, 0, g);
  GradErrors e;
  if (params.size() > 0) {
    const Vec<double> g_num =
        motiongen::test::numerical_gradient([&](const Eigen::VectorXd& p) { return loss(p, x); }, params, h);
    e.params = motiongen::test::relative_error(g, g_num);
  }
  const Eigen::VectorXd x_flat = Eigen::Map<const Eigen::VectorXd>(x.data(), x.size());
  const Vec<double> dx_num = motiongen::test::numerical_gradient(
      [&](const Eigen::VectorXd& xf) {
        const Mat<double> xx = Eigen::Map<const Mat<double>>(xf.data(), x.rows(), x.cols());
        return loss(params, xx);
      },
      x_flat, h);
  e.input = motiongen::test::relative_error(Eigen::Map<const Eigen::VectorXd>(dx.data(), dx.size()), dx_num);
  return e;
}

template <Layer L>
Vec<double> random_params(const L& layer, std::uint64_t seed) {
  Rng rng(seed);
  Vec<double> p(layer.param_size());
  layer.init(p, rng);
  return p;
}

inline Mat<double> random_input(Index rows, Index cols, std::uint64_t seed, double scale = 1.0) {
  Rng rng(seed);
  Mat<double> x(rows, cols);
  rng.fill_normal(x);
  return x * scale;
}

}  // namespace motiongen::nn::test
