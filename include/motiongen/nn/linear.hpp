// Linear (fully connected) layer y = W x + b, applied to every column of a batch or sequence.
//
// Used by every model of thesis ch. 2.4-2.6 (FIN, DWH, MLP, RNN) and dynoNet's static blocks.
// Parameter slice: W (out x in, column-major) followed by b (out). Initializations:
//   * kPyTorch (default): W and b ~ U(-1/sqrt(in), 1/sqrt(in)), what torch.nn.Linear does
//     (kaiming_uniform with a = sqrt(5) gives exactly that bound) and what dynoNet's static
//     networks and the thesis's models were trained from;
//   * kXavier: W ~ U(-sqrt(6/(in+out)), +), b = 0 (Glorot & Bengio 2010, for tanh/sigmoid);
//   * kHe: W ~ N(0, 2/in), b = 0 (He et al. 2015, for ReLU);
//   * kNormal: W ~ N(0, scale^2), b = bias (dynoNet's static blocks: N(0, 1e-3^2), b = 0);
//   * kConstant: W = scale, b = bias (tests, hand-made initial models).
#pragma once

#include <cmath>
#include <new>
#include <string>

#include "motiongen/nn/gemm.hpp"
#include "motiongen/nn/layer.hpp"

namespace motiongen::nn {

enum class Init { kPyTorch, kXavier, kHe, kNormal, kConstant };

template <class S = double>
class Linear {
 public:
  using Scalar = S;

  struct Workspace {
    Index cols = 0;
    ConstMatView<S> x{nullptr, 0, 0, Eigen::OuterStride<>(1)};  // forward's input, read by backward
    // Packing buffers of the three products (gemm.hpp): y = W x, dW += dy xᵀ, dx = Wᵀ dy.
    GemmBuffers<S> y_wx, dw_dyx, dx_wdy;
    Index capacity = 0;  // columns the buffers were sized for (Eigen's blocking serves any smaller product)
  };

  /// `scale` and `bias` are the kNormal / kConstant values (unused by the other initializations).
  Linear(Index in, Index out, Init init = Init::kPyTorch, double scale = 0.0, double bias = 0.0)
      : in_(in), out_(out), init_(init), scale_(scale), bias_(bias) {
    check(in > 0 && out > 0, "Linear: sizes must be positive, got ", in, "->", out);
    check(std::isfinite(scale) && std::isfinite(bias), "Linear: init scale and bias must be finite, got ", scale, ", ",
          bias);
    check(init != Init::kNormal || scale > 0, "Linear: Init::kNormal needs a standard deviation > 0, got ", scale);
  }
  /// W ~ N(0, stddev^2), b = bias: dynoNet's initialization of its static networks (1e-3, 0).
  static Linear normal(Index in, Index out, double stddev, double bias = 0.0) {
    return Linear(in, out, Init::kNormal, stddev, bias);
  }
  /// W = w everywhere, b = bias.
  static Linear constant(Index in, Index out, double w, double bias = 0.0) {
    return Linear(in, out, Init::kConstant, w, bias);
  }

  [[nodiscard]] Index input_size() const { return in_; }
  [[nodiscard]] Index output_size() const { return out_; }
  [[nodiscard]] Index param_size() const { return out_ * in_ + out_; }
  [[nodiscard]] Workspace make_workspace(Shape shape) const {
    const Index n = shape.cols();
    return Workspace{n, {nullptr, 0, 0, Eigen::OuterStride<>(1)}, GemmBuffers<S>(out_, n, in_),
                     GemmBuffers<S>(out_, in_, n), GemmBuffers<S>(in_, n, out_), n};
  }
  [[nodiscard]] bool fits(const Workspace& ws, Shape s) const { return s.cols() <= ws.capacity; }
  void reshape(Workspace& ws, Shape s) const {
    ws.cols = s.cols();
    new (&ws.x) ConstMatView<S>(nullptr, 0, 0, Eigen::OuterStride<>(1));  // no forward for this shape yet
  }
  [[nodiscard]] std::string describe() const { return motiongen::detail::concat("Linear(", in_, ",", out_, ")"); }

  void init(ParamsOut<S> p, Rng& rng) const {
    check_size(p.size(), param_size(), "Linear::init parameter slice");
    auto w = p.head(out_ * in_);
    auto b = p.tail(out_);
    const double fan_in = static_cast<double>(in_);
    switch (init_) {
      case Init::kPyTorch: {
        const double bound = 1.0 / std::sqrt(fan_in);
        for (Index i = 0; i < w.size(); ++i) w(i) = S(rng.uniform(-bound, bound));
        for (Index i = 0; i < b.size(); ++i) b(i) = S(rng.uniform(-bound, bound));
        break;
      }
      case Init::kXavier: {
        const double bound = std::sqrt(6.0 / (fan_in + static_cast<double>(out_)));
        for (Index i = 0; i < w.size(); ++i) w(i) = S(rng.uniform(-bound, bound));
        b.setZero();
        break;
      }
      case Init::kHe: {
        const double stddev = std::sqrt(2.0 / fan_in);
        for (Index i = 0; i < w.size(); ++i) w(i) = S(stddev * rng.normal());
        b.setZero();
        break;
      }
      case Init::kNormal:
        for (Index i = 0; i < w.size(); ++i) w(i) = S(scale_ * rng.normal());
        b.setConstant(S(bias_));
        break;
      case Init::kConstant:
        w.setConstant(S(scale_));
        b.setConstant(S(bias_));
        break;
    }
  }

  void forward(ParamsIn<S> p, ConstMatRef<S> x, MatRef<S> y, Workspace& ws) const {
    detail::check_forward<S>("Linear", in_, out_, param_size(), ws.cols, p, x, y);
    const Eigen::Map<const MatrixX<S>> w(p.data(), out_, in_);
    const auto b = p.tail(out_);
    ws.y_wx.assign(w, x, y);
    y.colwise() += b;
    new (&ws.x) ConstMatView<S>(x.data(), x.rows(), x.cols(), Eigen::OuterStride<>(x.outerStride()));
  }

  void backward(ParamsIn<S> p, Workspace& ws, ConstMatRef<S> dy, MatRef<S> dx, Index dx_row,
                ParamsOut<S> dp) const {
    detail::check_backward<S>("Linear", in_, out_, param_size(), ws.cols, p, dy, dx, dx_row, dp);
    check(ws.x.data() != nullptr, "Linear::backward: no forward pass recorded in this workspace");
    const Eigen::Map<const MatrixX<S>> w(p.data(), out_, in_);
    if (dp.size() != 0) {
      Eigen::Map<MatrixX<S>> dw(dp.data(), out_, in_);
      ws.dw_dyx.accumulate(dy, ws.x.transpose(), dw);
      dp.tail(out_) += dy.rowwise().sum();
    }
    if (dx.size() != 0) ws.dx_wdy.assign(w.middleCols(dx_row, dx.rows()).transpose(), dy, dx);
  }

  void trainable(ParamsOut<S> mask) const { mask.setOnes(); }

 private:
  Index in_, out_;
  Init init_;
  double scale_, bias_;
};

static_assert(Layer<Linear<double>>);
static_assert(Layer<Linear<float>>);

}  // namespace motiongen::nn
