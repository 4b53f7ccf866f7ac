// Network<L>: a layer description together with its flat parameter and gradient vectors.
//
// DESIGN.md, "Layer / network". The network owns the two vectors; workspaces are made per batch
// shape and per thread by the caller (make_workspace), so inference on one thread and training on
// another, or several batches before one backward pass, all share one parameter vector.
// Optimizers, save/load and soft target updates are plain operations on params() and grads().
#pragma once

#include <utility>

#include "motiongen/nn/compose.hpp"
#include "motiongen/nn/layer.hpp"

namespace motiongen::nn {

template <Layer L>
class Network {
 public:
  using Scalar = typename L::Scalar;
  using S = Scalar;
  using Workspace = typename L::Workspace;

  explicit Network(L layer)
      : layer_(std::move(layer)), params_(VectorX<S>::Zero(layer_.param_size())), grads_(VectorX<S>::Zero(layer_.param_size())) {}

  /// Initializes every parameter from `rng` (each layer's own scheme).
  void init(Rng& rng) { layer_.init(params_, rng); }

  [[nodiscard]] const L& layer() const { return layer_; }
  /// Mutable access for runtime switches such as Frozen::set_frozen (not for resizing).
  [[nodiscard]] L& layer() { return layer_; }
  [[nodiscard]] VectorX<S>& params() { return params_; }
  [[nodiscard]] const VectorX<S>& params() const { return params_; }
  [[nodiscard]] VectorX<S>& grads() { return grads_; }
  [[nodiscard]] const VectorX<S>& grads() const { return grads_; }
  [[nodiscard]] Index param_size() const { return layer_.param_size(); }
  [[nodiscard]] Index input_size() const { return layer_.input_size(); }
  [[nodiscard]] Index output_size() const { return layer_.output_size(); }
  [[nodiscard]] std::string describe() const { return layer_.describe(); }

  [[nodiscard]] Workspace make_workspace(Shape shape) const { return layer_.make_workspace(shape); }
  /// ws switched to `shape`: in place when its buffers fit (a smaller batch or fewer steps; true,
  /// no allocation), else remade (false). See Reshapable in layer.hpp.
  bool reshape(Workspace& ws, Shape shape) const { return reshape_workspace(layer_, ws, shape); }

  void forward(ConstMatRef<S> x, MatRef<S> y, Workspace& ws) const { layer_.forward(params_, x, y, ws); }

  /// Accumulates dL/dparams into grads(); writes dL/dx rows [dx_row, dx_row + dx.rows()) unless
  /// dx is empty.
  void backward(Workspace& ws, ConstMatRef<S> dy, MatRef<S> dx, Index dx_row = 0) {
    layer_.backward(params_, ws, dy, dx, dx_row, grads_);
  }
  /// Backward without an input gradient.
  void backward(Workspace& ws, ConstMatRef<S> dy) { layer_.backward(params_, ws, dy, no_input_grad<S>(), 0, grads_); }

  void zero_grad() { grads_.setZero(); }

  /// 1 for every parameter an optimizer may change, 0 for frozen ones.
  [[nodiscard]] VectorX<S> trainable_mask() const {
    VectorX<S> m(param_size());
    layer_.trainable(m);
    return m;
  }

 private:
  L layer_;
  VectorX<S> params_;
  VectorX<S> grads_;
};

}  // namespace motiongen::nn
