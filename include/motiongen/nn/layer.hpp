// The Layer seam of motiongen::nn: what every layer and every composed network provides.
//
// DESIGN.md, "Layer / network": a network is one flat parameter vector, one flat gradient vector
// and a layer description. A layer sees its slice of the flat vector; every intermediate that
// backward needs lives in a caller-owned Workspace sized once for a batch, so one parameter
// vector can serve several batches and threads (one workspace each) and nothing allocates in
// forward or backward. Sequences are features x (T*B) matrices whose column t*B + b holds step t
// of sequence b (time-major); per-time-step layers treat all T*B columns as one batch.
//
// Gradient conventions, the same for every layer (hand-written backward, no autodiff):
//   * `dparams` is ACCUMULATED (+=), so several backward passes can sum into one gradient; an
//     empty `dparams` (size 0) means "no parameter gradient wanted" (frozen parts skip the work).
//   * `dx` is OVERWRITTEN with dL/dx for input rows [dx_row, dx_row + dx.rows()); an empty `dx`
//     (size 0) means "no input gradient wanted" (dynoNet's needs_input_grad). A row slice is what
//     SAC's actor update needs: dQ/da from a critic whose input is [s; a].
//   * `backward` reads the input `x` given to the matching `forward` again (layers keep a view,
//     not a copy): x must stay alive and unchanged until backward. Composites keep their own
//     intermediates in their workspace, so only the outermost input is the caller's concern.
#pragma once

#include <concepts>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "motiongen/core/error.hpp"
#include "motiongen/core/rng.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::nn {

// Matrices and vectors are core/types.hpp's MatrixX<S> and VectorX<S>, as everywhere else.
/// Read-only matrix argument (binds to matrices, Maps and row/column blocks without a copy).
template <class S> using ConstMatRef = Eigen::Ref<const MatrixX<S>, 0, Eigen::OuterStride<>>;
/// Writable matrix argument (binds to matrices, Maps and blocks; never copies).
template <class S> using MatRef = Eigen::Ref<MatrixX<S>, 0, Eigen::OuterStride<>>;
/// A layer's slice of the flat parameter vector (read-only) and of the gradient (writable).
template <class S> using ParamsIn = Eigen::Ref<const VectorX<S>>;
template <class S> using ParamsOut = Eigen::Ref<VectorX<S>>;
/// A view of a matrix that backward reads again (layers store this, not a copy).
template <class S> using ConstMatView = Eigen::Map<const MatrixX<S>, 0, Eigen::OuterStride<>>;

/// Shape of the batch a workspace is sized for: `steps` time steps of `batch` sequences
/// (columns = steps * batch). Static data is steps = 1, batch = number of samples.
struct Shape {
  Index steps = 1;
  Index batch = 1;
  [[nodiscard]] Index cols() const { return steps * batch; }
  friend bool operator==(const Shape&, const Shape&) = default;
};

/// "No input gradient wanted" for `dx`, "no parameter gradient wanted" for `dparams`.
template <class S>
Eigen::Map<MatrixX<S>> no_input_grad() {
  return Eigen::Map<MatrixX<S>>(nullptr, 0, 0);
}
template <class S>
Eigen::Map<VectorX<S>> no_param_grad() {
  return Eigen::Map<VectorX<S>>(nullptr, 0);
}

/// A layer: sizes, initialization, forward, backward into a workspace, a description for save
/// files, and which of its parameters an optimizer may change (0 = frozen, 1 = trainable).
template <class L>
concept Layer = requires(const L& layer, typename L::Workspace& ws, Shape shape,
                         ParamsIn<typename L::Scalar> params, ParamsOut<typename L::Scalar> out,
                         ConstMatRef<typename L::Scalar> x, MatRef<typename L::Scalar> y,
                         ConstMatRef<typename L::Scalar> dy, MatRef<typename L::Scalar> dx, Index dx_row,
                         Rng& rng) {
  typename L::Scalar;
  typename L::Workspace;
  { layer.input_size() } -> std::same_as<Index>;
  { layer.output_size() } -> std::same_as<Index>;
  { layer.param_size() } -> std::same_as<Index>;  // this layer's slice of the flat vector
  { layer.make_workspace(shape) } -> std::same_as<typename L::Workspace>;
  layer.init(out, rng);                           // writes initial parameters into its slice
  layer.forward(params, x, y, ws);                // y = f(x); keeps what backward needs in ws
  layer.backward(params, ws, dy, dx, dx_row, out);  // conventions documented above
  layer.trainable(out);                           // writes 1 (trainable) or 0 (frozen) per parameter
  { layer.describe() } -> std::convertible_to<std::string>;  // type and shapes, for save files
};

/// Optional: a layer whose workspace can take another shape in place. fits(ws, s) says whether
/// ws's buffers hold shape s (a smaller batch, fewer steps; every layer of a composite);
/// reshape(ws, s), called only when it fits, switches ws to s without allocating. A reshaped
/// workspace computes what a fresh one would, to rounding; an LTI block keeps the lane mapping
/// it was made with (make a fresh workspace for the mapping kAuto would pick for s).
template <class L>
concept Reshapable = Layer<L> && requires(const L& layer, typename L::Workspace& ws, const typename L::Workspace& cws,
                                          Shape shape) {
  { layer.fits(cws, shape) } -> std::same_as<bool>;
  layer.reshape(ws, shape);
};

namespace detail {
/// For layers that keep one workspace of `inner` per time step (Recurrent, Feedback): whether
/// the first s.steps of them hold one step of s.batch sequences, and their reshape.
template <class L>
bool steps_fit(const L& inner, const std::vector<typename L::Workspace>& per_step, Shape s) {
  if constexpr (!Reshapable<L>) {
    return false;
  } else {
    if (s.steps > static_cast<Index>(per_step.size())) return false;
    for (Index t = 0; t < s.steps; ++t)
      if (!inner.fits(per_step[static_cast<std::size_t>(t)], Shape{1, s.batch})) return false;
    return true;
  }
}
template <class L>
void reshape_steps(const L& inner, std::vector<typename L::Workspace>& per_step, Shape s) {
  if constexpr (Reshapable<L>)
    for (Index t = 0; t < s.steps; ++t) inner.reshape(per_step[static_cast<std::size_t>(t)], Shape{1, s.batch});
}
}  // namespace detail

/// ws for shape s: in place when the layer can reshape and ws's buffers fit s (returns true, no
/// allocation), else a fresh workspace (returns false).
template <Layer L>
bool reshape_workspace(const L& layer, typename L::Workspace& ws, Shape s) {
  if constexpr (Reshapable<L>) {
    if (layer.fits(ws, s)) {
      layer.reshape(ws, s);
      return true;
    }
  }
  // Workspaces hold views (Eigen maps) and are move-constructible but not assignable: rebuild in place.
  auto fresh = layer.make_workspace(s);
  std::destroy_at(&ws);
  std::construct_at(&ws, std::move(fresh));
  return false;
}

namespace detail {

/// Checks the common forward arguments of a layer with fixed input/output sizes.
template <class S>
void check_forward(const char* who, Index in, Index out, Index params, Index cols,
                   const ParamsIn<S>& p, const ConstMatRef<S>& x, const MatRef<S>& y) {
  check(p.size() == params, who, ": parameter slice has size ", p.size(), ", expected ", params);
  check(x.rows() == in && x.cols() == cols, who, ": input is ", x.rows(), "x", x.cols(), ", expected ", in,
        "x", cols, " (features x columns of the workspace)");
  check(y.rows() == out && y.cols() == cols, who, ": output is ", y.rows(), "x", y.cols(), ", expected ", out,
        "x", cols);
}

/// Checks the common backward arguments; returns whether dx and dparams are wanted.
template <class S>
void check_backward(const char* who, Index in, Index out, Index params, Index cols, const ParamsIn<S>& p,
                    const ConstMatRef<S>& dy, const MatRef<S>& dx, Index dx_row, const ParamsOut<S>& dp) {
  check(p.size() == params, who, ": parameter slice has size ", p.size(), ", expected ", params);
  check(dy.rows() == out && dy.cols() == cols, who, ": dL/dy is ", dy.rows(), "x", dy.cols(), ", expected ", out,
        "x", cols);
  if (dx.size() != 0)
    check(dx.cols() == cols && dx_row >= 0 && dx_row + dx.rows() <= in, who, ": dL/dx rows [", dx_row, ", ",
          dx_row + dx.rows(), ") x ", dx.cols(), " columns do not fit an input of ", in, "x", cols);
  check(dp.size() == 0 || dp.size() == params, who, ": gradient slice has size ", dp.size(), ", expected ",
        params, " (or 0 for none)");
}

inline std::string shape_string(Index a, Index b) { return motiongen::detail::concat(a, "->", b); }

}  // namespace detail

}  // namespace motiongen::nn
