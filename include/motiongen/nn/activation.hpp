// Element-wise activations: ReLU, Tanh, Sigmoid, Softplus, ELU, and a fixed affine map.
//
// ReLU is the non-linearity of all thesis models (ch. 2.6); tanh that of dynoNet's static blocks;
// sigmoid, softplus and the fixed affine map build the Beta-policy heads of the SAC chapter
// (softplus + 1, or 10 * sigmoid; rl-notes.md). The derivative is evaluated during forward and
// kept in the workspace, so backward is one element-wise product. At a kink (ReLU at 0, ELU at 0)
// the derivative of the right-hand piece is used, as PyTorch does for ReLU (0 at 0).
#pragma once

#include <algorithm>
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
  // Whole arrays at once, vectorized (the static blocks of a long-record model spend most of their
  // time here: libm's scalar expm1 took 19 % of a Bouc-Wen iteration). float: Eigen's vectorized
  // rational tanh. double: with e = exp(-2|x|) (Eigen's vectorized exp),
  //   tanh|x| = (1 - e) / (1 + e)                               for |x| >= 0.1,
  //   tanh x  = x (1 - x^2/3 + 2x^4/15 - ... + 21844 x^12/6081075)  for |x| < 0.1
  // (Taylor series to x^13; the next term is below 2e-17 relative there), so 1 - e never cancels
  // badly: within 5 ulp of std::tanh (tested), -0 and NaN kept, +-1 for |x| beyond exp's range.
  // y and d are the scratch (no temporary); x must not alias them.
  template <class X, class Y, class D>
  void block(const X& x, Y&& y, D&& d) const {
    using S = typename std::decay_t<X>::Scalar;
    if constexpr (std::is_same_v<S, float>) {
      y = x.tanh();
    } else {
      d = (S(-2) * x.abs()).exp();
      y = (S(1) - d) / (S(1) + d);  // tanh|x|
      d = x.square();
      const S c1 = S(-1) / S(3), c2 = S(2) / S(15), c3 = S(-17) / S(315), c4 = S(62) / S(2835),
              c5 = S(-1382) / S(155925), c6 = S(21844) / S(6081075);
      d = x * (S(1) + d * (c1 + d * (c2 + d * (c3 + d * (c4 + d * (c5 + d * c6))))));
      y = (x.abs() < S(0.1)).select(d, (x < S(0)).select(-y, y));
    }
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
  // Whole arrays at once, vectorized (PPO's 512-wide ELU layers spent most of a policy
  // evaluation in libm's scalar expm1). float: Eigen's vectorized expm1. double (Eigen 3.4 has no
  // vectorized double expm1): e^x − 1 through Eigen's vectorized exp for x <= −0.1, and above that
  // the Taylor series of expm1 to x^10 (next term < 3e-16 relative), so the subtraction never
  // cancels badly. Within 4 ulp of std::expm1 (tested); NaN stays NaN. Each step is its own
  // statement in a form Eigen 3.4 vectorizes (measured: a select between a constant and an
  // expression, or an exp inside a select, runs one scalar at a time, 20-30x slower).
  template <class X, class Y, class D>
  void block(const X& x, Y&& y, D&& d) const {
    using S = typename std::decay_t<X>::Scalar;
    const S a = S(alpha);
    d = (x > S(0)).select(S(0), x);  // the negative part (NaN kept)
    if constexpr (std::is_same_v<S, float>) {
      y = d.expm1();
    } else {
      y = d.exp() - S(1);
      d = d * (S(1) + d * (S(1) / S(2) + d * (S(1) / S(6) + d * (S(1) / S(24) + d * (S(1) / S(120) +
          d * (S(1) / S(720) + d * (S(1) / S(5040) + d * (S(1) / S(40320) + d * (S(1) / S(362880) +
          d * (S(1) / S(3628800)))))))))));
      y = (x > S(-0.1)).select(d, y);
    }
    y *= a;
    y = (x > S(0)).select(x, y);
    d = y + a;
    d = (x > S(0)).select(S(1), d);
  }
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
    MatrixX<S> deriv;  // f'(x), filled by forward; its first `cols` columns are in use
    Index cols = 0;
  };

  explicit Elementwise(Index n, Fn fn = {}) : n_(n), fn_(fn) {
    check(n > 0, Fn::kName, ": size must be positive, got ", n);
  }

  [[nodiscard]] Index input_size() const { return n_; }
  [[nodiscard]] Index output_size() const { return n_; }
  [[nodiscard]] Index param_size() const { return 0; }
  [[nodiscard]] Workspace make_workspace(Shape shape) const {
    return Workspace{MatrixX<S>(n_, shape.cols()), shape.cols()};
  }
  [[nodiscard]] bool fits(const Workspace& ws, Shape s) const { return s.cols() <= ws.deriv.cols(); }
  void reshape(Workspace& ws, Shape s) const { ws.cols = s.cols(); }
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
    detail::check_forward<S>(Fn::kName, n_, n_, 0, ws.cols, p, x, y);
    if constexpr (requires { fn_.block(x.col(0).array(), y.col(0).array(), ws.deriv.col(0).array()); }) {
      using A = Eigen::Array<S, Eigen::Dynamic, 1>;
      if (x.data() != y.data()) {
        if (x.outerStride() == n_ && y.outerStride() == n_) {
          // Contiguous: n x cols entries in chunks that stay in L1 across the block's passes (one
          // pass per expression over a long record's megabytes was memory-bound).
          const Index m = n_ * x.cols();
          for (Index k0 = 0; k0 < m; k0 += kChunk) {
            const Index c = std::min(kChunk, m - k0);
            fn_.block(Eigen::Map<const A>(x.data() + k0, c), Eigen::Map<A>(y.data() + k0, c),
                      Eigen::Map<A>(ws.deriv.data() + k0, c));
          }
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
    detail::check_backward<S>(Fn::kName, n_, n_, 0, ws.cols, p, dy, dx, dx_row, dp);
    if (dx.size() != 0)
      dx.array() = dy.middleRows(dx_row, dx.rows()).array() * ws.deriv.block(dx_row, 0, dx.rows(), ws.cols).array();
  }

 private:
  static constexpr Index kChunk = 512;  // entries: 3 arrays x 4 KiB (double) in L1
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
