// Shared helpers of the nn tests: finite-difference checks of a layer's parameter and input
// gradients for the scalar loss L = sum(W .* y) with a fixed random W (so dL/dy = W).
#pragma once

#include <vector>

#include <gtest/gtest.h>

#include "gradient_check.hpp"
#include "motiongen/nn/layer.hpp"

namespace motiongen::nn::test {

struct GradErrors {
  double params = 0.0;
  double input = 0.0;
};

/// Relative errors of the analytic parameter gradient (what backward added to a gradient that
/// starts at random values) and input gradient against central differences, over the whole
/// gradient.
template <Layer L>
GradErrors gradient_errors(const L& layer, Shape shape, const VectorX<double>& params, const MatrixX<double>& x,
                           std::uint64_t seed = 7, double h = 1e-6) {
  Rng rng(seed);
  MatrixX<double> w(layer.output_size(), shape.cols());
  rng.fill_normal(w);
  auto ws = layer.make_workspace(shape);
  MatrixX<double> y(layer.output_size(), shape.cols());
  auto loss = [&](const VectorX<double>& p, const MatrixX<double>& xx) {
    auto ws2 = layer.make_workspace(shape);
    MatrixX<double> yy(layer.output_size(), shape.cols());
    layer.forward(p, xx, yy, ws2);
    return (w.array() * yy.array()).sum();
  };
  layer.forward(params, x, y, ws);
  // dparams is documented as accumulated and dx as overwritten: start both at random values, so
  // a backward that overwrites dparams or adds into dx fails the check below.
  VectorX<double> g0(params.size());
  rng.fill_normal(g0);
  VectorX<double> g = g0;
  MatrixX<double> dx(x.rows(), x.cols());
  rng.fill_normal(dx);
  layer.backward(params, ws, w, dx, 0, g);
  GradErrors e;
  if (params.size() > 0) {
    const VectorX<double> g_num =
        motiongen::test::numerical_gradient([&](const Eigen::VectorXd& p) { return loss(p, x); }, params, h);
    e.params = motiongen::test::relative_error(g - g0, g_num);
  }
  const Eigen::VectorXd x_flat = Eigen::Map<const Eigen::VectorXd>(x.data(), x.size());
  const VectorX<double> dx_num = motiongen::test::numerical_gradient(
      [&](const Eigen::VectorXd& xf) {
        const MatrixX<double> xx = Eigen::Map<const MatrixX<double>>(xf.data(), x.rows(), x.cols());
        return loss(params, xx);
      },
      x_flat, h);
  e.input = motiongen::test::relative_error(Eigen::Map<const Eigen::VectorXd>(dx.data(), dx.size()), dx_num);
  return e;
}

template <Layer L>
VectorX<double> random_params(const L& layer, std::uint64_t seed) {
  Rng rng(seed);
  VectorX<double> p(layer.param_size());
  layer.init(p, rng);
  return p;
}

inline MatrixX<double> random_input(Index rows, Index cols, std::uint64_t seed, double scale = 1.0) {
  Rng rng(seed);
  MatrixX<double> x(rows, cols);
  rng.fill_normal(x);
  return x * scale;
}

/// Simulates y = G u for a SISO G from rest with the direct form (test-local, independent).
inline MatrixX<double> simulate(const std::vector<double>& b, const std::vector<double>& a, const MatrixX<double>& u, Shape s) {
  MatrixX<double> y = MatrixX<double>::Zero(1, s.cols());
  for (Index bb = 0; bb < s.batch; ++bb)
    for (Index t = 0; t < s.steps; ++t) {
      double acc = 0;
      for (std::size_t k = 0; k < b.size(); ++k)
        if (t - static_cast<Index>(k) >= 0) acc += b[k] * u(0, (t - static_cast<Index>(k)) * s.batch + bb);
      for (std::size_t j = 0; j < a.size(); ++j)
        if (t - 1 - static_cast<Index>(j) >= 0) acc -= a[j] * y(0, (t - 1 - static_cast<Index>(j)) * s.batch + bb);
      y(0, t * s.batch + bb) = acc;
    }
  return y;
}

}  // namespace motiongen::nn::test
