// A free parameter vector that belongs to no layer, as a layer: y(:, j) = v for every column j.
//
// PPO's state-independent log-std and similar learned constants (rl-notes.md) live in the same
// flat parameter vector as the network they go with, so Adam, save/load and soft target updates
// treat them like any other parameter. Compose with Concat to append them to a network's output:
// Concat(mean_network, FreeVector(obs, act)) outputs [mean; log_std]. The input is ignored, so
// its gradient is zero.
#pragma once

#include <string>

#include "motiongen/nn/layer.hpp"

namespace motiongen::nn {

template <class S = double>
class FreeVector {
 public:
  using Scalar = S;
  struct Workspace { Index cols = 0; };

  /// `in` is the size of the (ignored) input, `n` the length of v, `init_value` v's start value.
  FreeVector(Index in, Index n, S init_value = S(0)) : in_(in), n_(n), init_value_(init_value) {
    check(in > 0 && n > 0, "FreeVector: sizes must be positive, got ", in, "->", n);
  }

  [[nodiscard]] Index input_size() const { return in_; }
  [[nodiscard]] Index output_size() const { return n_; }
  [[nodiscard]] Index param_size() const { return n_; }
  [[nodiscard]] Workspace make_workspace(Shape s) const { return {s.cols()}; }
  [[nodiscard]] bool fits(const Workspace&, Shape) const { return true; }
  void reshape(Workspace& ws, Shape s) const { ws.cols = s.cols(); }
  [[nodiscard]] std::string describe() const { return motiongen::detail::concat("FreeVector(", in_, ",", n_, ")"); }

  void init(ParamsOut<S> p, Rng&) const {
    check_size(p.size(), n_, "FreeVector::init parameter slice");
    p.setConstant(init_value_);
  }
  void trainable(ParamsOut<S> m) const { m.setOnes(); }

  void forward(ParamsIn<S> p, ConstMatRef<S> x, MatRef<S> y, Workspace& ws) const {
    detail::check_forward<S>("FreeVector", in_, n_, n_, ws.cols, p, x, y);
    y.colwise() = p;
  }

  void backward(ParamsIn<S> p, Workspace& ws, ConstMatRef<S> dy, MatRef<S> dx, Index dx_row, ParamsOut<S> dp) const {
    detail::check_backward<S>("FreeVector", in_, n_, n_, ws.cols, p, dy, dx, dx_row, dp);
    if (dp.size() != 0) dp += dy.rowwise().sum();
    if (dx.size() != 0) dx.setZero();
  }

 private:
  Index in_, n_;
  S init_value_;
};

static_assert(Layer<FreeVector<double>>);

}  // namespace motiongen::nn
