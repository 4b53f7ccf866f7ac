// Frozen per-feature standardization y = (x - mean) / scale, or its inverse y = x * scale + mean.
//
// The statistics live in the layer's slice of the flat parameter vector (mean, then scale), so a
// saved model carries the normalization it was trained with; trainable() reports them frozen and
// backward never produces a gradient for them. Put kForward at a model's input and kInverse at
// its output to train on standardized data and predict in physical units (thesis ch. 2.5 trains
// on joint positions, velocities and accelerations of very different scales).
#pragma once

#include <cmath>
#include <string>

#include "motiongen/nn/layer.hpp"

namespace motiongen::nn {

template <class S = double>
class Standardize {
 public:
  using Scalar = S;
  enum class Direction { kForward, kInverse };
  struct Workspace { Index cols = 0; };

  explicit Standardize(Index n, Direction dir = Direction::kForward) : n_(n), dir_(dir) {
    check(n > 0, "Standardize: size must be positive, got ", n);
  }

  [[nodiscard]] Index input_size() const { return n_; }
  [[nodiscard]] Index output_size() const { return n_; }
  [[nodiscard]] Index param_size() const { return 2 * n_; }
  [[nodiscard]] Direction direction() const { return dir_; }
  [[nodiscard]] Workspace make_workspace(Shape s) const { return {s.cols()}; }
  [[nodiscard]] bool fits(const Workspace&, Shape) const { return true; }
  void reshape(Workspace& ws, Shape s) const { ws.cols = s.cols(); }
  [[nodiscard]] std::string describe() const {
    return motiongen::detail::concat(dir_ == Direction::kForward ? "Standardize(" : "Unstandardize(", n_, ")");
  }

  /// Identity statistics (mean 0, scale 1) until set_statistics or fit is called.
  void init(ParamsOut<S> p, Rng&) const {
    check_size(p.size(), param_size(), "Standardize::init parameter slice");
    p.head(n_).setZero();
    p.tail(n_).setOnes();
  }
  void trainable(ParamsOut<S> m) const { m.setZero(); }

  /// Writes given statistics into the slice; every scale must be positive and finite.
  void set_statistics(ParamsOut<S> p, const Eigen::Ref<const VectorX<S>>& mean, const Eigen::Ref<const VectorX<S>>& scale) const {
    check_size(p.size(), param_size(), "Standardize parameter slice");
    check_size(mean.size(), n_, "Standardize mean");
    check_size(scale.size(), n_, "Standardize scale");
    check_finite(mean, "Standardize mean");
    for (Index i = 0; i < n_; ++i) check_positive(scale(i), motiongen::detail::concat("Standardize scale ", i));
    p.head(n_) = mean;
    p.tail(n_) = scale;
  }

  /// Mean and standard deviation of each row of `data` (features x samples); a constant
  /// feature (std below `min_scale`) gets scale 1 so it passes through shifted only.
  void fit(ParamsOut<S> p, ConstMatRef<S> data, S min_scale = S(1e-12)) const {
    check(data.rows() == n_ && data.cols() > 0, "Standardize::fit: data is ", data.rows(), "x", data.cols(),
          ", expected ", n_, " rows and at least one column");
    check_finite(data, "Standardize::fit data");
    const VectorX<S> mean = data.rowwise().mean();
    VectorX<S> scale(n_);
    for (Index i = 0; i < n_; ++i) {
      const S var = (data.row(i).array() - mean(i)).square().mean();
      const S sd = std::sqrt(var);
      scale(i) = sd > min_scale ? sd : S(1);
    }
    set_statistics(p, mean, scale);
  }

  void forward(ParamsIn<S> p, ConstMatRef<S> x, MatRef<S> y, Workspace& ws) const {
    detail::check_forward<S>("Standardize", n_, n_, param_size(), ws.cols, p, x, y);
    const auto mean = p.head(n_);
    const auto scale = p.tail(n_);
    if (dir_ == Direction::kForward)
      y.array() = (x.colwise() - mean).array().colwise() / scale.array();
    else
      y = (x.array().colwise() * scale.array()).matrix().colwise() + mean;
  }

  void backward(ParamsIn<S> p, Workspace& ws, ConstMatRef<S> dy, MatRef<S> dx, Index dx_row, ParamsOut<S> dp) const {
    detail::check_backward<S>("Standardize", n_, n_, param_size(), ws.cols, p, dy, dx, dx_row, dp);
    if (dx.size() == 0) return;
    const auto scale = p.tail(n_).segment(dx_row, dx.rows()).array();
    if (dir_ == Direction::kForward)
      dx.array() = dy.middleRows(dx_row, dx.rows()).array().colwise() / scale;
    else
      dx.array() = dy.middleRows(dx_row, dx.rows()).array().colwise() * scale;
  }

 private:
  Index n_;
  Direction dir_;
};

static_assert(Layer<Standardize<double>>);
static_assert(Layer<Standardize<float>>);

}  // namespace motiongen::nn
