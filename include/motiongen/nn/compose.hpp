// Compile-time composition of layers: Sequential stacks, parallel branches whose outputs are
// concatenated (Concat) or summed (Sum), Identity (to pass the input beside a branch), and
// Frozen (parameter freezing).
//
// Enough for the thesis's models (ch. 2.4: FIN-DWH is Sequential(Concat(Identity, FIN),
// Concat(branch, branch)) with FIN frozen during the second training stage) and dynoNet's
// benchmark models (Bouc-Wen sums two branches). Every composite is itself a Layer: its
// parameter slice is its children's slices back to back, in order; its workspace holds the
// children's workspaces and every intermediate activation and gradient, sized once.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

#include "motiongen/nn/layer.hpp"

namespace motiongen::nn {

namespace detail {

// Calls f.template operator()<I>() for I = 0 .. N-1 (or N-1 .. 0): the composites' loop over
// their children, unrolled at compile time.
template <std::size_t N, class F>
void for_each_index(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) { (f.template operator()<I>(), ...); }(std::make_index_sequence<N>{});
}
template <std::size_t N, class F>
void for_each_index_reverse(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) { (f.template operator()<N - 1 - I>(), ...); }(std::make_index_sequence<N>{});
}

}  // namespace detail

namespace detail {

template <class L>
concept HasVisit = requires(const L& l) { l.visit(Index{0}, [](const auto&, Index) {}); };

template <class... Ls> using FirstScalar = typename std::tuple_element_t<0, std::tuple<Ls...>>::Scalar;

// Whether every child fits its workspace for shape s (a child that cannot reshape never does),
// and the reshape of all children: shared by Sequential and the parallel composites.
template <class... Ls, class... Ws>
bool children_fit(const std::tuple<Ls...>& layers, const std::tuple<Ws...>& ws, Shape s) {
  return [&]<std::size_t... I>(std::index_sequence<I...>) {
    auto one = [&]<std::size_t J>() {
      if constexpr (Reshapable<std::tuple_element_t<J, std::tuple<Ls...>>>) return std::get<J>(layers).fits(std::get<J>(ws), s);
      else return false;
    };
    return (one.template operator()<I>() && ...);
  }(std::index_sequence_for<Ls...>{});
}
template <class... Ls, class... Ws>
void reshape_children(const std::tuple<Ls...>& layers, std::tuple<Ws...>& ws, Shape s) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    auto one = [&]<std::size_t J>() {
      if constexpr (Reshapable<std::tuple_element_t<J, std::tuple<Ls...>>>) std::get<J>(layers).reshape(std::get<J>(ws), s);
    };
    (one.template operator()<I>(), ...);
  }(std::index_sequence_for<Ls...>{});
}

template <class... Ls>
std::string describe_all(const char* name, const std::tuple<Ls...>& layers) {
  std::string s = std::string(name) + "(";
  std::apply([&](const auto&... l) {
    bool first = true;
    ((s += (first ? "" : ","), s += l.describe(), first = false), ...);
  }, layers);
  return s + ")";
}

}  // namespace detail

/// Calls f(leaf, offset) for every non-composite layer inside `layer`, with the offset of the
/// leaf's slice in the flat parameter vector (composites forward to their children).
template <class L, class F>
void for_each_leaf(const L& layer, Index offset, F&& f) {
  if constexpr (detail::HasVisit<L>)
    layer.visit(offset, f);
  else
    f(layer, offset);
}

/// y = x.
template <class S = double>
class Identity {
 public:
  using Scalar = S;
  struct Workspace { Index cols = 0; };
  explicit Identity(Index n) : n_(n) { check(n > 0, "Identity: size must be positive, got ", n); }
  [[nodiscard]] Index input_size() const { return n_; }
  [[nodiscard]] Index output_size() const { return n_; }
  [[nodiscard]] Index param_size() const { return 0; }
  [[nodiscard]] Workspace make_workspace(Shape s) const { return {s.cols()}; }
  [[nodiscard]] bool fits(const Workspace&, Shape) const { return true; }
  void reshape(Workspace& ws, Shape s) const { ws.cols = s.cols(); }
  [[nodiscard]] std::string describe() const { return motiongen::detail::concat("Identity(", n_, ")"); }
  void init(ParamsOut<S>, Rng&) const {}
  void trainable(ParamsOut<S>) const {}
  void forward(ParamsIn<S> p, ConstMatRef<S> x, MatRef<S> y, Workspace& ws) const {
    detail::check_forward<S>("Identity", n_, n_, 0, ws.cols, p, x, y);
    y = x;
  }
  void backward(ParamsIn<S> p, Workspace& ws, ConstMatRef<S> dy, MatRef<S> dx, Index dx_row, ParamsOut<S> dp) const {
    detail::check_backward<S>("Identity", n_, n_, 0, ws.cols, p, dy, dx, dx_row, dp);
    if (dx.size() != 0) dx = dy.middleRows(dx_row, dx.rows());
  }

 private:
  Index n_;
};
static_assert(Layer<Identity<double>>);

/// Layers applied one after the other: y = L_n(... L_1(x)).
template <Layer... Ls>
class Sequential {
  static constexpr std::size_t kN = sizeof...(Ls);
  static_assert(kN >= 1, "Sequential needs at least one layer");

 public:
  using Scalar = detail::FirstScalar<Ls...>;
  static_assert((std::is_same_v<Scalar, typename Ls::Scalar> && ...), "Sequential: all layers need one Scalar");
  using S = Scalar;

  struct Workspace {
    std::tuple<typename Ls::Workspace...> layers;
    std::array<MatrixX<S>, kN - 1> acts;   // output of layer i (input of layer i+1)
    std::array<MatrixX<S>, kN - 1> grads;  // dL/d acts[i]
    Index cols = 0;
  };

  explicit Sequential(Ls... layers) : layers_(std::move(layers)...) {
    offsets_[0] = 0;
    each([&]<std::size_t I>() {
      const auto& l = std::get<I>(layers_);
      offsets_[I + 1] = offsets_[I] + l.param_size();
      if constexpr (I + 1 < kN) {
        const auto& next = std::get<I + 1>(layers_);
        check(l.output_size() == next.input_size(), "Sequential: layer ", I, " (", l.describe(), ") outputs ",
              l.output_size(), " features but layer ", I + 1, " (", next.describe(), ") takes ", next.input_size());
      }
    });
  }

  [[nodiscard]] Index input_size() const { return std::get<0>(layers_).input_size(); }
  [[nodiscard]] Index output_size() const { return std::get<kN - 1>(layers_).output_size(); }
  [[nodiscard]] Index param_size() const { return offsets_[kN]; }
  [[nodiscard]] std::string describe() const { return detail::describe_all("Sequential", layers_); }

  /// Number of layers.
  static constexpr std::size_t size() { return kN; }
  template <std::size_t I> [[nodiscard]] const auto& layer() const { return std::get<I>(layers_); }
  template <std::size_t I> [[nodiscard]] auto& layer() { return std::get<I>(layers_); }
  /// The last layer (e.g. an output Unstandardize) and the offset of its slice.
  [[nodiscard]] const auto& last() const { return std::get<kN - 1>(layers_); }
  [[nodiscard]] auto& last() { return std::get<kN - 1>(layers_); }
  [[nodiscard]] Index last_offset() const { return offsets_[kN - 1]; }
  /// Offset of layer I's slice inside this Sequential's slice.
  template <std::size_t I> [[nodiscard]] Index offset() const { return offsets_[I]; }

  [[nodiscard]] bool fits(const Workspace& ws, Shape s) const {
    if constexpr (kN > 1)
      if (s.cols() > ws.acts[0].cols()) return false;
    return detail::children_fit(layers_, ws.layers, s);
  }
  void reshape(Workspace& ws, Shape s) const {
    detail::reshape_children(layers_, ws.layers, s);
    ws.cols = s.cols();
  }

  [[nodiscard]] Workspace make_workspace(Shape shape) const {
    Workspace ws{std::apply([&](const auto&... l) { return std::make_tuple(l.make_workspace(shape)...); }, layers_),
                 {}, {}, shape.cols()};
    each([&]<std::size_t I>() {
      if constexpr (I + 1 < kN) {
        ws.acts[I].resize(std::get<I>(layers_).output_size(), shape.cols());
        ws.grads[I].resize(std::get<I>(layers_).output_size(), shape.cols());
      }
    });
    return ws;
  }

  void init(ParamsOut<S> p, Rng& rng) const {
    check_size(p.size(), param_size(), "Sequential::init parameter slice");
    each([&]<std::size_t I>() { std::get<I>(layers_).init(slice<I>(p), rng); });
  }
  void trainable(ParamsOut<S> m) const {
    check_size(m.size(), param_size(), "Sequential::trainable mask");
    each([&]<std::size_t I>() { std::get<I>(layers_).trainable(slice<I>(m)); });
  }

  void forward(ParamsIn<S> p, ConstMatRef<S> x, MatRef<S> y, Workspace& ws) const {
    check_size(p.size(), param_size(), "Sequential::forward parameter slice");
    check(y.rows() == output_size() && y.cols() == ws.cols, "Sequential: output is ", y.rows(), "x", y.cols(),
          ", expected ", output_size(), "x", ws.cols);
    each([&]<std::size_t I>() {
      const auto& l = std::get<I>(layers_);
      auto& lws = std::get<I>(ws.layers);
      if constexpr (kN == 1) l.forward(cslice<I>(p), x, y, lws);
      else if constexpr (I == 0) l.forward(cslice<I>(p), x, act<0>(ws), lws);
      else if constexpr (I + 1 == kN) l.forward(cslice<I>(p), act<I - 1>(ws), y, lws);
      else l.forward(cslice<I>(p), act<I - 1>(ws), act<I>(ws), lws);
    });
  }

  void backward(ParamsIn<S> p, Workspace& ws, ConstMatRef<S> dy, MatRef<S> dx, Index dx_row, ParamsOut<S> dp) const {
    check_size(p.size(), param_size(), "Sequential::backward parameter slice");
    check(dp.size() == 0 || dp.size() == param_size(), "Sequential: gradient slice has size ", dp.size(),
          ", expected ", param_size(), " (or 0)");
    each_reverse([&]<std::size_t I>() {
      const auto& l = std::get<I>(layers_);
      auto& lws = std::get<I>(ws.layers);
      auto g = dp.size() == 0 ? ParamsOut<S>(no_param_grad<S>()) : slice<I>(dp);
      if constexpr (kN == 1) l.backward(cslice<I>(p), lws, dy, dx, dx_row, g);
      else if constexpr (I + 1 == kN) l.backward(cslice<I>(p), lws, dy, grad<I - 1>(ws), 0, g);
      else if constexpr (I == 0) l.backward(cslice<I>(p), lws, grad<0>(ws), dx, dx_row, g);
      else l.backward(cslice<I>(p), lws, grad<I>(ws), grad<I - 1>(ws), 0, g);
    });
  }

  template <class F>
  void visit(Index offset, F&& f) const {
    each([&]<std::size_t I>() { for_each_leaf(std::get<I>(layers_), offset + offsets_[I], f); });
  }

 private:
  template <class F> static void each(F&& f) { detail::for_each_index<kN>(f); }
  template <class F> static void each_reverse(F&& f) { detail::for_each_index_reverse<kN>(f); }
  template <std::size_t I> auto slice(ParamsOut<S> p) const { return ParamsOut<S>(p.segment(offsets_[I], offsets_[I + 1] - offsets_[I])); }
  template <std::size_t I> auto cslice(const ParamsIn<S>& p) const { return ParamsIn<S>(p.segment(offsets_[I], offsets_[I + 1] - offsets_[I])); }
  // Layer I's output and its gradient for the workspace's current shape (the buffers may be wider).
  template <std::size_t I> static MatRef<S> act(Workspace& ws) { return ws.acts[I].leftCols(ws.cols); }
  template <std::size_t I> static MatRef<S> grad(Workspace& ws) { return ws.grads[I].leftCols(ws.cols); }

  std::tuple<Ls...> layers_;
  std::array<Index, kN + 1> offsets_{};
};

namespace detail {

/// Shared machinery of Concat and Sum: branches that all read the same input.
template <bool kSumOutputs, Layer... Ls>
class Parallel {
  static constexpr std::size_t kN = sizeof...(Ls);

 public:
  using Scalar = FirstScalar<Ls...>;
  static_assert((std::is_same_v<Scalar, typename Ls::Scalar> && ...), "parallel branches need one Scalar");
  using S = Scalar;

  struct Workspace {
    std::tuple<typename Ls::Workspace...> layers;
    MatrixX<S> dx_tmp;   // one branch's dL/dx before it is added
    MatrixX<S> y_tmp;    // one branch's output before it is added (Sum only)
    Index cols = 0;
  };

  explicit Parallel(Ls... layers) : layers_(std::move(layers)...) {
    const Index in = std::get<0>(layers_).input_size();
    const Index out0 = std::get<0>(layers_).output_size();
    offsets_[0] = 0;
    out_offsets_[0] = 0;
    each([&]<std::size_t I>() {
      const auto& l = std::get<I>(layers_);
      check(l.input_size() == in, name(), ": branch ", I, " (", l.describe(), ") takes ", l.input_size(),
            " features, branch 0 takes ", in);
      if constexpr (kSumOutputs)
        check(l.output_size() == out0, name(), ": branch ", I, " outputs ", l.output_size(), " features, branch 0 ", out0);
      offsets_[I + 1] = offsets_[I] + l.param_size();
      out_offsets_[I + 1] = out_offsets_[I] + (kSumOutputs ? 0 : l.output_size());
    });
  }

  [[nodiscard]] static const char* name() { return kSumOutputs ? "Sum" : "Concat"; }
  [[nodiscard]] Index input_size() const { return std::get<0>(layers_).input_size(); }
  [[nodiscard]] Index output_size() const { return kSumOutputs ? std::get<0>(layers_).output_size() : out_offsets_[kN]; }
  [[nodiscard]] Index param_size() const { return offsets_[kN]; }
  [[nodiscard]] std::string describe() const { return describe_all(name(), layers_); }
  template <std::size_t I> [[nodiscard]] const auto& branch() const { return std::get<I>(layers_); }
  template <std::size_t I> [[nodiscard]] auto& branch() { return std::get<I>(layers_); }
  template <std::size_t I> [[nodiscard]] Index offset() const { return offsets_[I]; }

  [[nodiscard]] bool fits(const Workspace& ws, Shape s) const {
    return (kN == 1 || s.cols() <= ws.dx_tmp.cols()) && children_fit(layers_, ws.layers, s);
  }
  void reshape(Workspace& ws, Shape s) const {
    reshape_children(layers_, ws.layers, s);
    ws.cols = s.cols();
  }

  [[nodiscard]] Workspace make_workspace(Shape shape) const {
    Workspace ws{std::apply([&](const auto&... l) { return std::make_tuple(l.make_workspace(shape)...); }, layers_),
                 MatrixX<S>(input_size(), kN > 1 ? shape.cols() : 0),
                 MatrixX<S>(kSumOutputs && kN > 1 ? output_size() : 0, kSumOutputs && kN > 1 ? shape.cols() : 0),
                 shape.cols()};
    return ws;
  }

  void init(ParamsOut<S> p, Rng& rng) const {
    check_size(p.size(), param_size(), "parallel init parameter slice");
    each([&]<std::size_t I>() { std::get<I>(layers_).init(p.segment(offsets_[I], offsets_[I + 1] - offsets_[I]), rng); });
  }
  void trainable(ParamsOut<S> m) const {
    check_size(m.size(), param_size(), "parallel trainable mask");
    each([&]<std::size_t I>() { std::get<I>(layers_).trainable(m.segment(offsets_[I], offsets_[I + 1] - offsets_[I])); });
  }

  void forward(ParamsIn<S> p, ConstMatRef<S> x, MatRef<S> y, Workspace& ws) const {
    check(p.size() == param_size(), name(), ": parameter slice has size ", p.size(), ", expected ", param_size());
    check(y.rows() == output_size() && y.cols() == ws.cols, name(), ": output is ", y.rows(), "x", y.cols(),
          ", expected ", output_size(), "x", ws.cols);
    each([&]<std::size_t I>() {
      const auto& l = std::get<I>(layers_);
      const ParamsIn<S> pi = p.segment(offsets_[I], offsets_[I + 1] - offsets_[I]);
      if constexpr (kSumOutputs) {
        if constexpr (I == 0) {
          l.forward(pi, x, y, std::get<I>(ws.layers));
        } else {
          auto yt = ws.y_tmp.leftCols(ws.cols);
          l.forward(pi, x, yt, std::get<I>(ws.layers));
          y += yt;
        }
      } else {
        l.forward(pi, x, y.middleRows(out_offsets_[I], l.output_size()), std::get<I>(ws.layers));
      }
    });
  }

  void backward(ParamsIn<S> p, Workspace& ws, ConstMatRef<S> dy, MatRef<S> dx, Index dx_row, ParamsOut<S> dp) const {
    check(p.size() == param_size(), name(), ": parameter slice has size ", p.size(), ", expected ", param_size());
    check(dy.rows() == output_size() && dy.cols() == ws.cols, name(), ": dL/dy is ", dy.rows(), "x", dy.cols(),
          ", expected ", output_size(), "x", ws.cols);
    check(dp.size() == 0 || dp.size() == param_size(), name(), ": gradient slice has size ", dp.size(),
          ", expected ", param_size(), " (or 0)");
    each([&]<std::size_t I>() {
      const auto& l = std::get<I>(layers_);
      const ParamsIn<S> pi = p.segment(offsets_[I], offsets_[I + 1] - offsets_[I]);
      auto g = dp.size() == 0 ? ParamsOut<S>(no_param_grad<S>()) : ParamsOut<S>(dp.segment(offsets_[I], offsets_[I + 1] - offsets_[I]));
      const ConstMatRef<S> dyi = [&]() -> ConstMatRef<S> {
        if constexpr (kSumOutputs) return dy;
        else return dy.middleRows(out_offsets_[I], l.output_size());
      }();
      if (dx.size() == 0 || I == 0) {
        l.backward(pi, std::get<I>(ws.layers), dyi, dx, dx_row, g);
      } else {
        auto tmp = ws.dx_tmp.topLeftCorner(dx.rows(), ws.cols);
        l.backward(pi, std::get<I>(ws.layers), dyi, tmp, dx_row, g);
        dx += tmp;
      }
    });
  }

  template <class F>
  void visit(Index offset, F&& f) const {
    each([&]<std::size_t I>() { for_each_leaf(std::get<I>(layers_), offset + offsets_[I], f); });
  }

 private:
  template <class F> static void each(F&& f) { detail::for_each_index<kN>(f); }

  std::tuple<Ls...> layers_;
  std::array<Index, kN + 1> offsets_{};
  std::array<Index, kN + 1> out_offsets_{};
};

}  // namespace detail

/// Parallel branches on the same input, outputs stacked: y = [L_1(x); L_2(x); ...].
template <Layer... Ls>
class Concat : public detail::Parallel<false, Ls...> {
 public:
  using detail::Parallel<false, Ls...>::Parallel;
};
template <class... Ls> Concat(Ls...) -> Concat<Ls...>;

/// Parallel branches on the same input, outputs added: y = L_1(x) + L_2(x) + ...
template <Layer... Ls>
class Sum : public detail::Parallel<true, Ls...> {
 public:
  using detail::Parallel<true, Ls...>::Parallel;
};
template <class... Ls> Sum(Ls...) -> Sum<Ls...>;

/// Freezes the parameters of L (they stay in the flat vector and in save files): backward skips
/// their gradient and trainable() reports 0, so optimizers leave them alone. Switchable, for
/// FIN_f-DWH (frozen) against FIN_u-DWH (updated), thesis ch. 2.5-2.6.
template <Layer L>
class Frozen {
 public:
  using Scalar = typename L::Scalar;
  using S = Scalar;
  using Workspace = typename L::Workspace;

  explicit Frozen(L inner, bool frozen = true) : inner_(std::move(inner)), frozen_(frozen) {}

  [[nodiscard]] const L& inner() const { return inner_; }
  [[nodiscard]] bool frozen() const { return frozen_; }
  void set_frozen(bool frozen) { frozen_ = frozen; }

  [[nodiscard]] Index input_size() const { return inner_.input_size(); }
  [[nodiscard]] Index output_size() const { return inner_.output_size(); }
  [[nodiscard]] Index param_size() const { return inner_.param_size(); }
  [[nodiscard]] Workspace make_workspace(Shape s) const { return inner_.make_workspace(s); }
  [[nodiscard]] bool fits(const Workspace& ws, Shape s) const {
    if constexpr (Reshapable<L>) return inner_.fits(ws, s);
    else return false;
  }
  void reshape(Workspace& ws, Shape s) const {
    if constexpr (Reshapable<L>) inner_.reshape(ws, s);
  }
  // Frozen or not is training state, not structure: a save file fits either variant.
  [[nodiscard]] std::string describe() const { return inner_.describe(); }
  void init(ParamsOut<S> p, Rng& rng) const { inner_.init(p, rng); }
  void trainable(ParamsOut<S> m) const {
    if (frozen_) m.setZero();
    else inner_.trainable(m);
  }
  void forward(ParamsIn<S> p, ConstMatRef<S> x, MatRef<S> y, Workspace& ws) const { inner_.forward(p, x, y, ws); }
  void backward(ParamsIn<S> p, Workspace& ws, ConstMatRef<S> dy, MatRef<S> dx, Index dx_row, ParamsOut<S> dp) const {
    if (frozen_) inner_.backward(p, ws, dy, dx, dx_row, no_param_grad<S>());
    else inner_.backward(p, ws, dy, dx, dx_row, dp);
  }
  template <class F>
  void visit(Index offset, F&& f) const { for_each_leaf(inner_, offset, f); }

 private:
  L inner_;
  bool frozen_;
};

}  // namespace motiongen::nn
