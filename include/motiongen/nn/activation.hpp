// Element-wise activations: ReLU, Tanh, Sigmoid, Softplus, ELU, and a fixed affine map.
//
// ReLU is the non-linearity of all thesis models (ch. 2.6); tanh that of dynoNet's static blocks;
// sigmoid, softplus and the fixed affine map build the Beta-policy heads of the SAC chapter
// (softplus + 1, or 10 * sigmoid; rl-notes.md). The derivative is evaluated during forward and
// kept in the workspace, so backward is one element-wise product. At a kink (ReLU at 0, ELU at 0)
// the derivative of the right-hand piece is used, as PyTorch does for ReLU (0 at 0).
#pragma once

#include <cmath>
#include <string>
#include <type_traits>

#include "motiongen/nn/layer.hpp"

namespace motiongen::nn {

namespace activation {

struct Relu {
  static constexpr const char* kName = "ReLU";
  template <class S> S value(S x) const { return x > S(0) ? x : S(0); }
  template <class S> S deriv(S x, S) const { return x > S(0) ? S(1) : S(0); }
};
struct Tanh {
  static constexpr const char* kName = "Tanh";
  template <class S> S value(S x) const { return std::tanh(x); }
  template <class S> S deriv(S, S y) const { return S(1) - y * y; }
  // Whole arrays at once: tanh|x| = -e / (2 + e) with e = expm1(-2|x|), accurate near 0 and
  // without overflow for large |x|; libm's expm1 is cheaper than its tanh (EMPS model iteration
  // 14.8 -> 13.6 ms). Eigen's vectorized exp/log form of expm1 was slower here and wrong where
  // exp underflows. y and d are the scratch (no temporary); x must not alias them.
  template <class X, class Y, class D>
  void block(const X& x, Y&& y, D&& d) const {
    using S = typename std::decay_t<X>::Scalar;
    y = (S(-2) * x.abs()).expm1();  // e
    d = -y / (S(2) + y);            // tanh|x|
    y = (x < S(0)).select(-d, (x == S(0)).select(x, d));  // tanh(-0) = -0
    d = S(1) - y.square();
  }
};
struct Sigmoid {
  static constexpr const char* kName = "Sigmoid";
  template <class S> S value(S x) const {
    // Split by sign so exp never overflows.
    if (x >= S(0)) return S(1) / (S(1) + std::exp(-x));
    const S e = std::exp(x);
    return e / (S(1) + e);
  }
  template <class S> S deriv(S, S y) const { return y * (S(1) - y); }
};
struct Softplus {
  static constexpr const char* kName = "Softplus";
  // log(1 + e^x) without overflow for large x or loss of precision for very negative x.
  template <class S> S value(S x) const { return x > S(0) ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }
  template <class S> S deriv(S x, S) const { return Sigmoid{}.value(x); }
};
struct Elu {
  static constexpr const char* kName = "ELU";
  double alpha = 1.0;
  template <class S> S value(S x) const { return x > S(0) ? x : S(alpha) * std::expm1(x); }
  template <class S> S deriv(S x, S y) const { return x > S(0) ? S(1) : y + S(alpha); }
  [[nodiscard]] std::string describe_params() const { return motiongen::detail::concat(",alpha=", alpha); }
};
/// y = scale * x + offset with fixed constants (e.g. the "+1" after softplus in a Beta head).
struct Affine {
  static constexpr const char* kName = "Affine";
  double scale = 1.0;
  double offset = 0.0;
  template <class S> S value(S x) const { return S(scale) * x + S(offset); }
  template <class S> S deriv(S, S) const { return S(scale); }
  [[nodiscard]] std::string describe_params() const { return motiongen::detail::concat(",scale=", scale, ",offset=", offset); }
};

}  // namespace activation

/// A parameter-free layer applying Fn to every entry of its n x cols input.
template <class S, class Fn>
class Elementwise {
 public:
  using Scalar = S;

  struct Workspace {
    MatrixX<S> deriv;  // f'(x), filled by forward
  };

  explicit Elementwise(Index n, Fn fn = {}) : n_(n), fn_(fn) {
    check(n > 0, Fn::kName, ": size must be positive, got ", n);
  }

  [[nodiscard]] Index input_size() const { return n_; }
  [[nodiscard]] Index output_size() const { return n_; }
  [[nodiscard]] Index param_size() const { return 0; }
  [[nodiscard]] Workspace make_workspace(Shape shape) const { return Workspace{MatrixX<S>(n_, shape.cols())}; }
  // Constants of the function (ELU's alpha, the affine map) are structure: they go into save
  // files' model description so a file made for other constants is refused.
  [[nodiscard]] std::string describe() const {
    if constexpr (requires { fn_.describe_params(); })
      return motiongen::detail::concat(Fn::kName, "(", n_, fn_.describe_params(), ")");
    else
      return motiongen::detail::concat(Fn::kName, "(", n_, ")");
  }
  [[nodiscard]] const Fn& function() const { return fn_; }

  void init(ParamsOut<S>, Rng&) const {}
  void trainable(ParamsOut<S>) const {}

  void forward(ParamsIn<S> p, ConstMatRef<S> x, MatRef<S> y, Workspace& ws) const {
    detail::check_forward<S>(Fn::kName, n_, n_, 0, ws.deriv.cols(), p, x, y);
    if constexpr (requires { fn_.block(x.col(0).array(), y.col(0).array(), ws.deriv.col(0).array()); }) {
      using A = Eigen::Array<S, Eigen::Dynamic, 1>;
      if (x.data() != y.data()) {
        if (x.outerStride() == n_ && y.outerStride() == n_) {
          // Contiguous: one array of n x cols entries.
          const Index m = n_ * x.cols();
          fn_.block(Eigen::Map<const A>(x.data(), m), Eigen::Map<A>(y.data(), m), Eigen::Map<A>(ws.deriv.data(), m));
        } else {
          for (Index j = 0; j < x.cols(); ++j) fn_.block(x.col(j).array(), y.col(j).array(), ws.deriv.col(j).array());
        }
        return;
      }
    }
    for (Index j = 0; j < x.cols(); ++j)
      for (Index i = 0; i < n_; ++i) {
        const S xi = x(i, j);
        const S yi = fn_.value(xi);
        y(i, j) = yi;
        ws.deriv(i, j) = fn_.deriv(xi, yi);
      }
  }

  void backward(ParamsIn<S> p, Workspace& ws, ConstMatRef<S> dy, MatRef<S> dx, Index dx_row,
                ParamsOut<S> dp) const {
    detail::check_backward<S>(Fn::kName, n_, n_, 0, ws.deriv.cols(), p, dy, dx, dx_row, dp);
    if (dx.size() != 0)
      dx.array() = dy.middleRows(dx_row, dx.rows()).array() * ws.deriv.middleRows(dx_row, dx.rows()).array();
  }

 private:
  Index n_;
  Fn fn_;
};

template <class S = double> using Relu = Elementwise<S, activation::Relu>;
template <class S = double> using Tanh = Elementwise<S, activation::Tanh>;
template <class S = double> using Sigmoid = Elementwise<S, activation::Sigmoid>;
template <class S = double> using Softplus = Elementwise<S, activation::Softplus>;
template <class S = double> using Elu = Elementwise<S, activation::Elu>;
template <class S = double> using Affine = Elementwise<S, activation::Affine>;

static_assert(Layer<Relu<double>>);
static_assert(Layer<Tanh<float>>);
static_assert(Layer<Sigmoid<double>>);
static_assert(Layer<Softplus<double>>);
static_assert(Layer<Elu<double>>);
static_assert(Layer<Affine<double>>);

}  // namespace motiongen::nn
