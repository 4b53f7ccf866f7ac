// MIMO linear time-invariant layer (dynoNet's G-block; Forgione & Piga 2021, thesis ch. 2.3).
//
// For every output o and input i a SISO transfer function
//   G_oi(q) = q^-n_k (b_0 + b_1 q^-1 + ... + b_{n_b-1} q^-(n_b-1)) / (1 + a_1 q^-1 + ... + a_{n_a} q^-n_a),
// outputs summed over inputs: y_o = sum_i G_oi u_i. n_b and n_a COUNT coefficients as dynoNet's
// code does (numerator order n_b - 1; dynoNet issue #3), which is the convention of the thesis's
// "a = 2, b = 2". Parameter slice in dynoNet's layout: b[o][i][k] (O x I x n_b, row-major) then
// a[o][i][j-1] (O x I x n_a), so dynoNet's b_coeff/a_coeff tensors flatten into it unchanged.
// Initialization as dynoNet: every coefficient ~ U(-0.01, 0.01) (poles near the origin).
//
// Forward: the difference equation over time, one lane group of 16 floats (8 doubles) at a time
// (nn/lti_kernels.hpp): lanes are 16 sequences of the batch for one pair, or, when that fills
// fewer lanes (one long record, single-trajectory inference), 16 outputs of one input for one
// sequence. Each group's rest response is kept for backward. Initial state: at rest (dynoNet), or at steady state for each sequence's first input
// value (the input is taken as constant u[0] before t = 0, so a constant input gives a constant
// output from the first step; tracking feeds absolute joint angles). With u0 the first input,
//   y_oi = g_oi u0 + G_oi,rest (u - u0),  g_oi = G_oi(1) = sum(b) / (1 + sum(a)).
// Backward (adjoint form of dynoNet-notes 1.3, one reverse all-pole filter per pair):
//   z = flip((1/A) flip(dy_o)),  dL/db_k = sum z[t] w[t-k-n_k],  dL/da_j = -sum z[t] y~[t-j],
//   dL/dw[s] = sum_k b_k z[s+k+n_k], with w = u - u0 and y~ the rest response; plus the gain
//   path of the steady state. Padded steps after a sequence's end never reach earlier outputs
//   (causality), so ragged batches need only the masked loss.
//
// A fixed block (e.g. the discrete integrator b = [Ts], a = [-1] that ends dynoNet's EMPS model)
// keeps its coefficients in the layer, has no parameters, and its stability report says that a
// pole on the unit circle is intended. Unconstrained learned denominators can leave the unit
// circle (dynoNet-notes 4); stability() reports the largest pole radius and where it is.
#pragma once

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "motiongen/nn/compose.hpp"
#include "motiongen/nn/layer.hpp"
#include "motiongen/nn/lti_kernels.hpp"
#include "motiongen/nn/lti_time.hpp"

namespace motiongen::nn {

enum class InitialState { kRest, kSteadyState };

/// Stability of an LTI layer's denominators: the largest pole radius over all pairs.
struct LtiStability {
  bool stable = true;            // every pole strictly inside the unit circle (or intended, fixed)
  double max_pole_radius = 0.0;
  Index worst_out = 0, worst_in = 0;
  bool fixed = false;            // a fixed block: poles on the unit circle are by design
  std::string message;
};

namespace detail {

/// Largest |root| of z^n + c_1 z^(n-1) + ... + c_n (the poles of 1 + c_1 q^-1 + ... + c_n q^-n).
inline double max_root_radius(const double* c, Index n) {
  if (n == 0) return 0.0;
  if (n == 1) return std::abs(c[0]);
  if (n == 2) {
    const std::complex<double> disc = std::sqrt(std::complex<double>(c[0] * c[0] - 4.0 * c[1]));
    return std::max(std::abs((-c[0] + disc) / 2.0), std::abs((-c[0] - disc) / 2.0));
  }
  // Durand-Kerner (Weierstrass) iteration: simultaneous roots, fine for the small orders here.
  std::vector<std::complex<double>> r(static_cast<std::size_t>(n));
  const std::complex<double> seed(0.4, 0.9);
  double bound = 1.0;
  for (Index k = 0; k < n; ++k) bound = std::max(bound, 1.0 + std::abs(c[k]));
  for (Index k = 0; k < n; ++k) r[static_cast<std::size_t>(k)] = std::pow(seed, static_cast<double>(k)) * (0.5 * bound);
  auto p = [&](std::complex<double> z) {
    std::complex<double> v(1.0, 0.0);
    for (Index k = 0; k < n; ++k) v = v * z + c[k];
    return v;
  };
  for (int iter = 0; iter < 2000; ++iter) {
    double change = 0.0;
    for (Index k = 0; k < n; ++k) {
      std::complex<double> den(1.0, 0.0);
      for (Index m = 0; m < n; ++m)
        if (m != k) den *= r[static_cast<std::size_t>(k)] - r[static_cast<std::size_t>(m)];
      if (std::abs(den) < 1e-300) den = 1e-300;
      const std::complex<double> step = p(r[static_cast<std::size_t>(k)]) / den;
      r[static_cast<std::size_t>(k)] -= step;
      change = std::max(change, std::abs(step));
    }
    if (change < 1e-14 * bound) break;
  }
  double best = 0.0;
  for (const auto& z : r) best = std::max(best, std::abs(z));
  return best;
}

}  // namespace detail

template <class S = double>
class Lti {
 public:
  using Scalar = S;

  /// How lanes of the vectorized kernels map to the batch (lti_kernels.hpp, lti_time.hpp):
  /// sequences of one (out, in) pair, outputs of one input, or (one long sequence, batch 1) time
  /// chunks of one sequence. kAuto picks batch or output lanes, whichever fills more of a vector,
  /// and time lanes for one sequence of at least kTimeLanesMinSteps steps when neither fills half
  /// of one; the others force one (tests, benchmarks). Results agree to rounding whichever is used.
  enum class Lanes { kAuto, kBatch, kOutputs, kTime };
  static constexpr Index kTimeLanesMinSteps = 64 * detail::TimeLanes<S>::R;

  struct Workspace {
    Index steps = 0, batch = 0;
    bool output_lanes = false;  // lanes = outputs of one input (else: sequences of one pair)
    bool time_lanes = false;    // lanes = time chunks of the one sequence (lti_time.hpp)
    detail::TimeLanes<S> chunks;  // time lanes: chunk length
    Index bp = 0;               // batch padded to whole lane groups (batch lanes)
    Index op = 0;               // outputs padded to whole lane groups (output lanes)
    MatrixX<S> w;       // input minus base: (T*bp) x I (batch lanes) or (T*B) x I (output lanes)
    MatrixX<S> base;    // B x I: first input value per sequence (steady state) or 0 (rest)
    MatrixX<S> gain;    // O x I steady-state gains
    MatrixX<S> offset;  // B x O: steady-state output offset sum_i g_oi u0_i
    VectorX<S> ycomp;   // every lane group's rest response, T x lanes each (read by backward)
    MatrixX<S> yacc;    // summed output: (T*bp) x O (batch lanes) or op x (T*B) (output lanes)
    MatrixX<S> dyl;     // dL/dy in yacc's layout (padding stays zero)
    MatrixX<S> du;      // dL/dw in w's layout
    VectorX<S> z;       // adjoint scratch of one group: (T + padding) x lanes
    VectorX<S> lb, la;  // coefficient lanes of one group: n_b x lanes, n_a x lanes
    VectorX<S> gb, ga;  // gradient lanes of one group
    MatrixX<S> dbase;   // B x I
    MatrixX<S> sum_dy;  // B x O: dL/dy summed over time (steady-state gain path)
    VectorX<S> st;      // time lanes: chunk start states, n_a x R
    VectorX<double> trans;  // time lanes: A^tc and its scratch, 3 n_a^2
    std::vector<const S*> lag_src;  // time lanes: the n_b + n_a gradient dot products' operands,
    std::vector<Index> lag;         // their lags
    VectorX<S> lag_out;             // and their values
    bool has_forward = false;
  };

  /// A trainable block: `in` -> `out` channels, n_b numerator and n_a denominator coefficients.
  Lti(Index in, Index out, Index n_b, Index n_a, Index n_k = 0, InitialState initial = InitialState::kRest,
      double init_range = 0.01)
      : in_(in), out_(out), nb_(n_b), na_(n_a), nk_(n_k), initial_(initial), init_range_(init_range) {
    check(in > 0 && out > 0, "Lti: channel counts must be positive, got ", in, "->", out);
    check(n_b >= 1, "Lti: n_b counts numerator coefficients and must be >= 1, got ", n_b);
    check(n_a >= 0 && n_k >= 0, "Lti: n_a and n_k must be >= 0, got n_a=", n_a, " n_k=", n_k);
    check(init_range >= 0 && std::isfinite(init_range), "Lti: init_range must be finite and >= 0, got ", init_range);
  }

  /// A fixed (frozen, parameter-free) block with the given coefficients in the layout above.
  static Lti fixed(Index in, Index out, const VectorX<double>& b, const VectorX<double>& a, Index n_b, Index n_a,
                   Index n_k = 0, InitialState initial = InitialState::kRest) {
    Lti l(in, out, n_b, n_a, n_k, initial);
    check_size(b.size(), in * out * n_b, "Lti::fixed numerator coefficients");
    check_size(a.size(), in * out * n_a, "Lti::fixed denominator coefficients");
    check_finite(b, "Lti::fixed numerator coefficients");
    check_finite(a, "Lti::fixed denominator coefficients");
    l.fixed_.resize(b.size() + a.size());
    l.fixed_ << b.cast<S>(), a.cast<S>();
    l.is_fixed_ = true;
    return l;
  }

  /// Discrete integrator per channel, y[t] = y[t-1] + ts u[t] (dynoNet's cumsum * Ts), from rest.
  static Lti integrator(Index channels, double ts) {
    check_positive(ts, "Lti::integrator sample time");
    VectorX<double> b = VectorX<double>::Zero(channels * channels), a = VectorX<double>::Zero(channels * channels);
    for (Index c = 0; c < channels; ++c) {
      b(c * channels + c) = ts;
      a(c * channels + c) = -1.0;
    }
    return fixed(channels, channels, b, a, 1, 1);
  }

  [[nodiscard]] Index input_size() const { return in_; }
  [[nodiscard]] Index output_size() const { return out_; }
  [[nodiscard]] Index param_size() const { return is_fixed_ ? 0 : coeff_count(); }
  [[nodiscard]] Index coeff_count() const { return out_ * in_ * (nb_ + na_); }
  [[nodiscard]] Index n_b() const { return nb_; }
  [[nodiscard]] Index n_a() const { return na_; }
  [[nodiscard]] Index n_k() const { return nk_; }
  [[nodiscard]] bool is_fixed() const { return is_fixed_; }
  [[nodiscard]] InitialState initial_state() const { return initial_; }
  /// The coefficient vector (the parameter slice of a trainable block, the stored one of a fixed
  /// block), laid out as b_index / a_index say.
  [[nodiscard]] const S* coefficients(const ParamsIn<S>& p) const { return coeffs(p); }
  /// Position of b[o][i][k] and a[o][i][j-1] in the coefficient vector (= the parameter slice).
  [[nodiscard]] Index b_index(Index o, Index i, Index k) const { return (o * in_ + i) * nb_ + k; }
  [[nodiscard]] Index a_index(Index o, Index i, Index j) const { return out_ * in_ * nb_ + (o * in_ + i) * na_ + j; }

  // A fixed block's coefficients are structure (not saved as parameters), so they are part of
  // its description: a file saved with another integrator sample time is refused on load.
  [[nodiscard]] std::string describe() const {
    std::string s = motiongen::detail::concat(is_fixed_ ? "LtiFixed(" : "Lti(", in_, ",", out_, ",nb=", nb_, ",na=",
                                              na_, ",nk=", nk_, initial_ == InitialState::kRest ? ",rest" : ",steady");
    if (is_fixed_) {
      s += ",coeffs=[";
      for (Index k = 0; k < fixed_.size(); ++k) s += motiongen::detail::concat(k ? " " : "", static_cast<double>(fixed_(k)));
      s += "]";
    }
    return s + ")";
  }

  /// Range of the uniform initialization U(-r, r) (dynoNet: 0.01); returns *this.
  Lti& set_init_range(double r) {
    check(r >= 0 && std::isfinite(r), "Lti: init_range must be finite and >= 0, got ", r);
    init_range_ = r;
    return *this;
  }
  [[nodiscard]] double init_range() const { return init_range_; }

  /// Forces a lane mapping (see Lanes); returns *this.
  Lti& set_lanes(Lanes lanes) {
    lanes_ = lanes;
    return *this;
  }
  [[nodiscard]] Lanes lanes() const { return lanes_; }

  [[nodiscard]] Workspace make_workspace(Shape s) const {
    constexpr Index L = detail::kLanes<S>;
    const Index T = s.steps, B = s.batch, n = s.cols();
    auto round_up = [](Index v) { return (v + L - 1) / L * L; };
    Workspace ws;
    ws.steps = T;
    ws.batch = B;
    ws.bp = round_up(B);
    ws.op = round_up(out_);
    // Output lanes when they fill more of each vector than batch lanes would; time lanes for one
    // long sequence when neither fills half of one.
    ws.output_lanes = lanes_ == Lanes::kOutputs ||
                      (lanes_ == Lanes::kAuto && out_ * ws.bp > B * ws.op);
    ws.time_lanes = lanes_ == Lanes::kTime ||
                    (lanes_ == Lanes::kAuto && B == 1 && T >= kTimeLanesMinSteps && 2 * out_ <= ws.op);
    if (ws.time_lanes) {
      ws.output_lanes = false;
      ws.chunks.tc = detail::TimeLanes<S>::chunk_length(T);
      check(B == 1, "Lti: time lanes filter one sequence (batch 1), got a batch of ", B);
      check(ws.chunks.tc >= std::max<Index>({na_, nb_ + nk_, 1}), "Lti: time lanes need at least ",
            std::max<Index>({na_, nb_ + nk_, 1}), " steps per chunk of ", detail::TimeLanes<S>::R, " chunks, got ", T,
            " steps");
      const Index tp = ws.chunks.padded();
      ws.w = MatrixX<S>::Zero(tp, in_);
      ws.du = MatrixX<S>::Zero(tp, in_);
      ws.base = MatrixX<S>::Zero(B, in_);
      ws.gain = MatrixX<S>::Zero(out_, in_);
      ws.offset = MatrixX<S>::Zero(B, out_);
      ws.ycomp.resize(out_ * in_ * tp);
      ws.yacc = MatrixX<S>::Zero(tp, out_);
      ws.dyl = MatrixX<S>::Zero(tp, out_);
      ws.z.resize(2 * tp);
      ws.st.resize(std::max<Index>(na_, 1) * detail::TimeLanes<S>::R);
      ws.trans.resize(3 * std::max<Index>(na_, 1) * std::max<Index>(na_, 1));
      ws.lag_src.resize(static_cast<std::size_t>(nb_ + na_));
      ws.lag.resize(static_cast<std::size_t>(nb_ + na_));
      ws.lag_out.resize(nb_ + na_);
      ws.dbase.resize(B, in_);
      ws.sum_dy.resize(B, out_);
      return ws;
    }
    const Index rows = ws.output_lanes ? n : T * ws.bp;
    ws.w = MatrixX<S>::Zero(rows, in_);
    ws.du = MatrixX<S>::Zero(rows, in_);
    ws.base = MatrixX<S>::Zero(B, in_);
    ws.gain = MatrixX<S>::Zero(out_, in_);
    ws.offset = MatrixX<S>::Zero(B, out_);
    const Index groups = ws.output_lanes ? in_ * (ws.op / L) * B : out_ * in_ * (ws.bp / L);
    ws.ycomp.resize(groups * T * L);
    if (ws.output_lanes) {
      ws.yacc = MatrixX<S>::Zero(ws.op, n);
      ws.dyl = MatrixX<S>::Zero(ws.op, n);
    } else {
      ws.yacc = MatrixX<S>::Zero(T * ws.bp, out_);
      ws.dyl = MatrixX<S>::Zero(T * ws.bp, out_);
    }
    ws.z.resize((T + detail::lti_z_padding(nb_, na_, nk_)) * L);
    ws.lb.resize(nb_ * L);
    ws.la.resize(std::max<Index>(na_, 1) * L);
    ws.gb.resize(nb_ * L);
    ws.ga.resize(std::max<Index>(na_, 1) * L);
    ws.dbase.resize(B, in_);
    ws.sum_dy.resize(B, out_);
    return ws;
  }

  /// Whether ws's buffers hold shape s in the lane mapping ws was made with (which a reshaped
  /// workspace keeps; time lanes need batch 1 and enough steps per chunk).
  [[nodiscard]] bool fits(const Workspace& ws, Shape s) const {
    constexpr Index L = detail::kLanes<S>;
    const Index T = s.steps, B = s.batch;
    if (B > ws.base.rows()) return false;
    const Index zpad = detail::lti_z_padding(nb_, na_, nk_);
    if (ws.time_lanes) {
      const Index tc = detail::TimeLanes<S>::chunk_length(T), tp = tc * detail::TimeLanes<S>::R;
      return B == 1 && tc >= std::max<Index>({na_, nb_ + nk_, 1}) && tp <= ws.w.rows() &&
             out_ * in_ * tp <= ws.ycomp.size() && 2 * tp <= ws.z.size();
    }
    if (ws.output_lanes)
      return T * B <= ws.w.rows() && T * B <= ws.yacc.cols() && in_ * ws.op * B * T <= ws.ycomp.size() &&
             (T + zpad) * L <= ws.z.size();
    const Index bp = (B + L - 1) / L * L;
    return T * bp <= ws.w.rows() && T * bp <= ws.yacc.rows() && out_ * in_ * bp * T <= ws.ycomp.size() &&
           (T + zpad) * L <= ws.z.size();
  }
  /// Switches ws to shape s in place (fits(ws, s) must hold); no allocation.
  void reshape(Workspace& ws, Shape s) const {
    constexpr Index L = detail::kLanes<S>;
    check(fits(ws, s), "Lti::reshape: the workspace's buffers do not hold ", s.steps, " steps x ", s.batch,
          " sequences");
    if (s.steps == ws.steps && s.batch == ws.batch) return;  // already this shape
    ws.steps = s.steps;
    ws.batch = s.batch;
    if (ws.time_lanes) ws.chunks.tc = detail::TimeLanes<S>::chunk_length(s.steps);
    else if (!ws.output_lanes) ws.bp = (s.batch + L - 1) / L * L;
    // Padded lanes must read zero in the new layout (their gradient terms are summed over lanes).
    ws.w.setZero();
    ws.dyl.setZero();
    ws.has_forward = false;
  }

  void init(ParamsOut<S> p, Rng& rng) const {
    check_size(p.size(), param_size(), "Lti::init parameter slice");
    for (Index k = 0; k < p.size(); ++k) p(k) = S(rng.uniform(-init_range_, init_range_));
  }
  void trainable(ParamsOut<S> m) const { m.setOnes(); }

  void forward(ParamsIn<S> p, ConstMatRef<S> x, MatRef<S> y, Workspace& ws) const {
    constexpr Index L = detail::kLanes<S>;
    const Index T = ws.steps, B = ws.batch, n = T * B;
    detail::check_forward<S>("Lti", in_, out_, param_size(), n, p, x, y);
    const S* c = coeffs(p);
    const bool steady = initial_ == InitialState::kSteadyState;
    if (steady) {
      ws.base.topRows(B) = x.leftCols(B).transpose();
      for (Index o = 0; o < out_; ++o)
        for (Index i = 0; i < in_; ++i) {
          S sb = 0, sa = 1;
          for (Index k = 0; k < nb_; ++k) sb += c[b_index(o, i, k)];
          for (Index j = 0; j < na_; ++j) sa += c[a_index(o, i, j)];
          check(std::abs(sa) > S(1e-6), "Lti: steady-state initial condition undefined for pair (out ", o, ", in ", i,
                "): 1 + sum(a) = ", static_cast<double>(sa), " (a pole at 1, e.g. an integrator, has no steady state)");
          ws.gain(o, i) = sb / sa;
        }
      ws.offset.topRows(B).noalias() = ws.base.topRows(B) * ws.gain.transpose();
    }
    if (ws.time_lanes) {
      forward_time(c, x, y, ws);
      ws.has_forward = true;
      return;
    }
    // w = u - u0 in the kernels' layout (rows t * stride + b; padded lanes stay zero).
    const Index stride = ws.output_lanes ? B : ws.bp;
    {
      const S* xd = x.data();
      const Index ld = x.outerStride();
      for (Index i = 0; i < in_; ++i) {
        S* wc = ws.w.col(i).data();
        const S* u0 = ws.base.col(i).data();
        for (Index t = 0; t < T; ++t)
          for (Index b = 0; b < B; ++b) wc[t * stride + b] = xd[(t * B + b) * ld + i] - u0[b];
      }
    }
    ws.yacc.setZero();
    S* lb = ws.lb.data();
    S* la = ws.la.data();
    if (!ws.output_lanes) {
      const auto k = detail::LtiKernels<S, false>::pick(nb_, na_);
      const Index C = ws.bp / L;
      for (Index o = 0; o < out_; ++o)
        for (Index i = 0; i < in_; ++i) {
          broadcast_lanes(c, o, i, lb, la);
          for (Index g = 0; g < C; ++g) {
            const S* in = ws.w.col(i).data() + g * L;
            S* out = ws.ycomp.data() + ((o * in_ + i) * C + g) * T * L;
            S* acc = ws.yacc.col(o).data() + g * L;
            if (k.fwd) k.fwd(T, nk_, lb, la, in, ws.bp, out, L, acc, ws.bp);
            else detail::lti_forward_generic<S, false>(T, nb_, na_, nk_, lb, la, in, ws.bp, out, L, acc, ws.bp);
          }
        }
      S* yd = y.data();
      const Index ld = y.outerStride();
      for (Index o = 0; o < out_; ++o) {
        const S* yc = ws.yacc.col(o).data();
        const S* off = ws.offset.col(o).data();
        for (Index t = 0; t < T; ++t)
          for (Index b = 0; b < B; ++b) yd[(t * B + b) * ld + o] = yc[t * ws.bp + b] + off[b];
      }
    } else {
      const auto k = detail::LtiKernels<S, true>::pick(nb_, na_);
      const Index G = ws.op / L;
      for (Index i = 0; i < in_; ++i)
        for (Index g = 0; g < G; ++g) {
          output_lanes(c, g * L, i, lb, la);
          for (Index b = 0; b < B; ++b) {
            const S* in = ws.w.col(i).data() + b;
            S* out = ws.ycomp.data() + ((i * G + g) * B + b) * T * L;
            S* acc = ws.yacc.data() + b * ws.op + g * L;
            if (k.fwd) k.fwd(T, nk_, lb, la, in, B, out, L, acc, B * ws.op);
            else detail::lti_forward_generic<S, true>(T, nb_, na_, nk_, lb, la, in, B, out, L, acc, B * ws.op);
          }
        }
      S* yd = y.data();
      const Index ld = y.outerStride();
      for (Index t = 0; t < T; ++t)
        for (Index b = 0; b < B; ++b) {
          const S* ya = ws.yacc.data() + (t * B + b) * ws.op;
          S* yo = yd + (t * B + b) * ld;
          for (Index o = 0; o < out_; ++o) yo[o] = ya[o] + ws.offset(b, o);
        }
    }
    ws.has_forward = true;
  }

  void backward(ParamsIn<S> p, Workspace& ws, ConstMatRef<S> dy, MatRef<S> dx, Index dx_row, ParamsOut<S> dp) const {
    constexpr Index L = detail::kLanes<S>;
    const Index T = ws.steps, B = ws.batch, n = T * B;
    detail::check_backward<S>("Lti", in_, out_, param_size(), n, p, dy, dx, dx_row, dp);
    check(ws.has_forward, "Lti::backward: no forward pass recorded in this workspace");
    const bool want_p = dp.size() != 0 && !is_fixed_;
    const bool want_x = dx.size() != 0;
    if (!want_p && !want_x) return;
    const Index i_lo = want_x ? dx_row : 0, i_hi = want_x ? dx_row + dx.rows() : 0;
    const S* c = coeffs(p);
    const bool steady = initial_ == InitialState::kSteadyState;
    if (want_x) ws.du.middleCols(i_lo, i_hi - i_lo).setZero();
    S* lb = ws.lb.data();
    S* la = ws.la.data();
    S* gb = want_p ? ws.gb.data() : nullptr;
    S* ga = want_p ? ws.ga.data() : nullptr;
    S* z = ws.z.data();
    auto clear_grad_lanes = [&] {
      ws.gb.setZero();
      ws.ga.setZero();
    };
    if (ws.time_lanes) {
      backward_time(c, ws, dy, want_p, want_x, i_lo, i_hi, dp);
    } else if (!ws.output_lanes) {
      const S* gd = dy.data();
      const Index ld = dy.outerStride();
      for (Index o = 0; o < out_; ++o) {
        S* gc = ws.dyl.col(o).data();
        for (Index t = 0; t < T; ++t)
          for (Index b = 0; b < B; ++b) gc[t * ws.bp + b] = gd[(t * B + b) * ld + o];
      }
      const auto k = detail::LtiKernels<S, false>::pick(nb_, na_);
      const Index C = ws.bp / L;
      for (Index o = 0; o < out_; ++o)
        for (Index i = 0; i < in_; ++i) {
          const bool x_here = want_x && i >= i_lo && i < i_hi;
          if (!want_p && !x_here) continue;
          broadcast_lanes(c, o, i, lb, la);
          if (want_p) clear_grad_lanes();
          for (Index g = 0; g < C; ++g) {
            const S* gy = ws.dyl.col(o).data() + g * L;
            const S* w = ws.w.col(i).data() + g * L;
            const S* yc = ws.ycomp.data() + ((o * in_ + i) * C + g) * T * L;
            S* du = x_here ? ws.du.col(i).data() + g * L : nullptr;
            if (k.bwd) k.bwd(T, nk_, lb, la, gy, ws.bp, w, ws.bp, yc, z, gb, ga, du, ws.bp);
            else
              detail::lti_backward_generic<S, false>(T, nb_, na_, nk_, lb, la, gy, ws.bp, w, ws.bp, yc, z, gb, ga,
                                                        du, ws.bp);
          }
          if (want_p) {
            for (Index kk = 0; kk < nb_; ++kk) dp(b_index(o, i, kk)) += ws.gb.segment(kk * L, L).sum();
            for (Index j = 0; j < na_; ++j) dp(a_index(o, i, j)) += ws.ga.segment(j * L, L).sum();
          }
        }
    } else {
      ws.dyl.topLeftCorner(out_, n) = dy;
      const auto k = detail::LtiKernels<S, true>::pick(nb_, na_);
      const Index G = ws.op / L;
      for (Index i = 0; i < in_; ++i) {
        const bool x_here = want_x && i >= i_lo && i < i_hi;
        if (!want_p && !x_here) continue;
        for (Index g = 0; g < G; ++g) {
          output_lanes(c, g * L, i, lb, la);
          if (want_p) clear_grad_lanes();
          for (Index b = 0; b < B; ++b) {
            const S* gy = ws.dyl.data() + b * ws.op + g * L;
            const S* w = ws.w.col(i).data() + b;
            const S* yc = ws.ycomp.data() + ((i * G + g) * B + b) * T * L;
            S* du = x_here ? ws.du.col(i).data() + b : nullptr;
            if (k.bwd) k.bwd(T, nk_, lb, la, gy, B * ws.op, w, B, yc, z, gb, ga, du, B);
            else
              detail::lti_backward_generic<S, true>(T, nb_, na_, nk_, lb, la, gy, B * ws.op, w, B, yc, z, gb, ga,
                                                       du, B);
          }
          if (want_p)
            for (Index l = 0; l < L && g * L + l < out_; ++l) {
              const Index o = g * L + l;
              for (Index kk = 0; kk < nb_; ++kk) dp(b_index(o, i, kk)) += ws.gb(kk * L + l);
              for (Index j = 0; j < na_; ++j) dp(a_index(o, i, j)) += ws.ga(j * L + l);
            }
        }
      }
    }
    if (steady) {
      auto sum_dy = ws.sum_dy.topRows(B);
      sum_dy.setZero();
      for (Index t = 0; t < T; ++t) sum_dy += dy.middleCols(t * B, B).transpose();
      if (want_p)
        for (Index o = 0; o < out_; ++o)
          for (Index i = 0; i < in_; ++i) {
            // y += g * u0 at every step: dL/dg = sum_b sum_dy(b, o) u0(b), g = sum(b) / (1 + sum(a)).
            const S dg = ws.sum_dy.col(o).head(B).dot(ws.base.col(i).head(B));
            S sa = 1;
            for (Index j = 0; j < na_; ++j) sa += c[a_index(o, i, j)];
            for (Index kk = 0; kk < nb_; ++kk) dp(b_index(o, i, kk)) += dg / sa;
            for (Index j = 0; j < na_; ++j) dp(a_index(o, i, j)) -= dg * ws.gain(o, i) / sa;
          }
    }
    if (!want_x) return;
    if (ws.time_lanes) {
      input_grad_time(ws, dx, i_lo, i_hi);
      return;
    }
    const Index stride = ws.output_lanes ? B : ws.bp;
    if (steady) {
      // w = u - u0 at every step and u0 is the first step's input; the gain path adds g u0.
      ws.dbase.topRows(B).noalias() = ws.sum_dy.topRows(B) * ws.gain;
      for (Index i = i_lo; i < i_hi; ++i)
        for (Index t = 0; t < T; ++t) ws.dbase.col(i).head(B) -= ws.du.col(i).segment(t * stride, B);
    }
    S* xd = dx.data();
    const Index ld = dx.outerStride();
    for (Index i = i_lo; i < i_hi; ++i) {
      const S* dw = ws.du.col(i).data();
      for (Index t = 0; t < T; ++t)
        for (Index b = 0; b < B; ++b) xd[(t * B + b) * ld + i - i_lo] = dw[t * stride + b];
      if (steady)
        for (Index b = 0; b < B; ++b) xd[b * ld + i - i_lo] += ws.dbase(b, i);
    }
  }

  /// Largest pole radius over all pairs; `margin` demands radius < 1 - margin for "stable".
  [[nodiscard]] LtiStability stability(ParamsIn<S> p, double margin = 0.0) const {
    check_size(p.size(), param_size(), "Lti::stability parameter slice");
    const S* c = coeffs(p);
    LtiStability r;
    r.fixed = is_fixed_;
    std::vector<double> a(static_cast<std::size_t>(na_));
    for (Index o = 0; o < out_; ++o)
      for (Index i = 0; i < in_; ++i) {
        for (Index j = 0; j < na_; ++j) a[static_cast<std::size_t>(j)] = static_cast<double>(c[a_index(o, i, j)]);
        // A pair with a zero numerator contributes nothing (the off-diagonal of a fixed block).
        bool zero_b = true;
        for (Index k = 0; k < nb_; ++k) zero_b = zero_b && c[b_index(o, i, k)] == S(0);
        if (zero_b && is_fixed_) continue;
        const double rad = detail::max_root_radius(a.data(), na_);
        if (rad > r.max_pole_radius) {
          r.max_pole_radius = rad;
          r.worst_out = o;
          r.worst_in = i;
        }
      }
    if (is_fixed_) {
      r.stable = true;
      r.message = motiongen::detail::concat(describe(), ": fixed block, largest pole radius ", r.max_pole_radius,
                                            r.max_pole_radius >= 1.0 - 1e-12 ? " (on the unit circle, as intended)" : "");
    } else {
      r.stable = r.max_pole_radius < 1.0 - margin;
      r.message = motiongen::detail::concat(describe(), ": largest pole radius ", r.max_pole_radius, " at (out ",
                                            r.worst_out, ", in ", r.worst_in, ")", r.stable ? ", stable" : ", UNSTABLE");
    }
    return r;
  }

 private:
  const S* coeffs(const ParamsIn<S>& p) const { return is_fixed_ ? fixed_.data() : p.data(); }

  // Time lanes (lti_time.hpp), batch 1: w, yacc, dyl, du and every pair's response in the chunk
  // layout; the base/offset of the steady-state start as in the other mappings.
  void forward_time(const S* c, ConstMatRef<S> x, MatRef<S> y, Workspace& ws) const {
    const auto& tl = ws.chunks;
    const Index T = ws.steps, tp = tl.padded();
    tl.to_chunks(x.data(), x.outerStride(), in_, T, ws.base.data(), ws.w.data(), ws.w.rows());  // base: 1 x I
    ws.yacc.setZero();
    S* z0 = ws.z.data();
    for (Index o = 0; o < out_; ++o)
      for (Index i = 0; i < in_; ++i) {
        const S* b = c + b_index(o, i, 0);
        const S* a = c + a_index(o, i, 0);
        S* yp = ws.ycomp.data() + (o * in_ + i) * tp;
        tl.fir(b, nb_, nk_, ws.w.col(i).data(), yp);
        if (na_ > 0) {
          tl.template allpole<false>(na_, a, yp, z0, nullptr);
          tl.transition(na_, a, ws.trans.data(), ws.trans.data() + na_ * na_);
          tl.template start_states<false>(na_, ws.trans.data(), z0, ws.st.data());
          tl.template allpole<false>(na_, a, yp, yp, ws.st.data());
        }
        tl.accumulate(yp, ws.yacc.col(o).data());
      }
    tl.from_chunks(ws.yacc.data(), ws.yacc.rows(), out_, T, ws.offset.data(), y.data(), y.outerStride());
  }

  void backward_time(const S* c, Workspace& ws, ConstMatRef<S> dy, bool want_p, bool want_x, Index i_lo, Index i_hi,
                     ParamsOut<S> dp) const {
    const auto& tl = ws.chunks;
    const Index T = ws.steps, tp = tl.padded();
    tl.to_chunks(dy.data(), dy.outerStride(), out_, T, nullptr, ws.dyl.data(), ws.dyl.rows());
    S* z0 = ws.z.data();
    S* zt = ws.z.data() + tp;
    for (Index o = 0; o < out_; ++o)
      for (Index i = 0; i < in_; ++i) {
        const bool x_here = want_x && i >= i_lo && i < i_hi;
        if (!want_p && !x_here) continue;
        const S* b = c + b_index(o, i, 0);
        const S* a = c + a_index(o, i, 0);
        const S* g = ws.dyl.col(o).data();
        const S* z = g;
        if (na_ > 0) {
          tl.template allpole<true>(na_, a, g, z0, nullptr);
          tl.transition(na_, a, ws.trans.data(), ws.trans.data() + na_ * na_);
          tl.template start_states<true>(na_, ws.trans.data(), z0, ws.st.data());
          tl.template allpole<true>(na_, a, g, zt, ws.st.data());
          z = zt;
        }
        if (want_p) {
          // db_k = sum_t z(t) w(t - k - nk), da_j = -sum_t z(t) y(t - j): one pass over z per four lags.
          const S* yp = ws.ycomp.data() + (o * in_ + i) * tp;
          const Index nl = nb_ + na_;
          const S** xs = ws.lag_src.data();
          Index* lags = ws.lag.data();
          for (Index k = 0; k < nb_; ++k) xs[k] = ws.w.col(i).data(), lags[k] = k + nk_;
          for (Index j = 1; j <= na_; ++j) xs[nb_ + j - 1] = yp, lags[nb_ + j - 1] = j;
          S* d = ws.lag_out.data();
          tl.lag_dots(z, xs, lags, nl, d);
          for (Index k = 0; k < nb_; ++k) dp(b_index(o, i, k)) += d[k];
          for (Index j = 1; j <= na_; ++j) dp(a_index(o, i, j - 1)) -= d[nb_ + j - 1];
        }
        if (x_here) tl.adjoint_fir(b, nb_, nk_, z, ws.du.col(i).data());
      }
  }
  // dL/dx from the chunk layout's dL/dw; the steady-state start adds dL/du0 to the first step.
  void input_grad_time(Workspace& ws, MatRef<S> dx, Index i_lo, Index i_hi) const {
    const auto& tl = ws.chunks;
    tl.from_chunks(ws.du.data() + i_lo * ws.du.rows(), ws.du.rows(), i_hi - i_lo, ws.steps, nullptr, dx.data(),
                   dx.outerStride());
    if (initial_ == InitialState::kSteadyState) {
      // w = u - u0 at every step (u0 = the first step's input); the gain path adds g u0.
      for (Index i = i_lo; i < i_hi; ++i)
        dx(i - i_lo, 0) += ws.sum_dy.row(0).dot(ws.gain.col(i)) - ws.du.col(i).sum();
    }
  }

  // Coefficient lanes of pair (o, i) repeated over all lanes (batch lanes).
  void broadcast_lanes(const S* c, Index o, Index i, S* lb, S* la) const {
    constexpr Index L = detail::kLanes<S>;
    for (Index k = 0; k < nb_; ++k) std::fill(lb + k * L, lb + (k + 1) * L, c[b_index(o, i, k)]);
    for (Index j = 0; j < na_; ++j) std::fill(la + j * L, la + (j + 1) * L, c[a_index(o, i, j)]);
  }
  // Coefficient lanes of pairs (o0 + l, i), zero past the last output (output lanes).
  void output_lanes(const S* c, Index o0, Index i, S* lb, S* la) const {
    constexpr Index L = detail::kLanes<S>;
    for (Index l = 0; l < L; ++l) {
      const Index o = o0 + l;
      for (Index k = 0; k < nb_; ++k) lb[k * L + l] = o < out_ ? c[b_index(o, i, k)] : S(0);
      for (Index j = 0; j < na_; ++j) la[j * L + l] = o < out_ ? c[a_index(o, i, j)] : S(0);
    }
  }

  Index in_, out_, nb_, na_, nk_;
  InitialState initial_;
  double init_range_;
  bool is_fixed_ = false;
  Lanes lanes_ = Lanes::kAuto;
  VectorX<S> fixed_;
};

static_assert(Layer<Lti<double>>);
static_assert(Layer<Lti<float>>);

/// Stability reports of every LTI block inside a (composed) layer, in order.
template <Layer L>
std::vector<LtiStability> stability_report(const L& layer, const VectorX<typename L::Scalar>& params, double margin = 0.0) {
  check_size(params.size(), layer.param_size(), "stability_report parameters");
  std::vector<LtiStability> out;
  for_each_leaf(layer, 0, [&](const auto& leaf, Index offset) {
    if constexpr (requires { leaf.stability(params.segment(0, 0), margin); })
      out.push_back(leaf.stability(params.segment(offset, leaf.param_size()), margin));
  });
  return out;
}

}  // namespace motiongen::nn
