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
// Forward: the difference equation over time, vectorized across the B sequences of a time-major
// batch. Initial state: at rest (dynoNet), or at steady state for each sequence's first input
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

  struct Workspace {
    Index steps = 0, batch = 0;
    MatrixX<S> u;       // (T*B) x I: the input, one contiguous column per channel
    MatrixX<S> base;    // B x I: first input value per sequence (steady state) or 0 (rest)
    MatrixX<S> ycomp;   // (T*B) x (O*I): each pair's rest response to u - base
    MatrixX<S> yt;      // (T*B) x O
    MatrixX<S> gain;    // O x I steady-state gains
    MatrixX<S> dyt;     // (T*B) x O
    VectorX<S> z;       // T*B: adjoint of one pair
    MatrixX<S> dut;     // (T*B) x I
    MatrixX<S> dbase;   // B x I
    MatrixX<S> sum_dy;  // B x O: dL/dy summed over time (steady-state gain path)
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

  [[nodiscard]] Workspace make_workspace(Shape s) const {
    const Index n = s.cols();
    Workspace ws;
    ws.steps = s.steps;
    ws.batch = s.batch;
    ws.u.resize(n, in_);
    ws.base = MatrixX<S>::Zero(s.batch, in_);
    ws.ycomp.resize(n, out_ * in_);
    ws.yt.resize(n, out_);
    ws.gain = MatrixX<S>::Zero(out_, in_);
    ws.dyt.resize(n, out_);
    ws.z.resize(n);
    ws.dut.resize(n, in_);
    ws.dbase.resize(s.batch, in_);
    ws.sum_dy.resize(s.batch, out_);
    return ws;
  }

  void init(ParamsOut<S> p, Rng& rng) const {
    check_size(p.size(), param_size(), "Lti::init parameter slice");
    for (Index k = 0; k < p.size(); ++k) p(k) = S(rng.uniform(-init_range_, init_range_));
  }
  void trainable(ParamsOut<S> m) const { m.setOnes(); }

  void forward(ParamsIn<S> p, ConstMatRef<S> x, MatRef<S> y, Workspace& ws) const {
    const Index n = ws.steps * ws.batch;
    detail::check_forward<S>("Lti", in_, out_, param_size(), n, p, x, y);
    const S* c = coeffs(p);
    const Index T = ws.steps, B = ws.batch;
    ws.u = x.transpose();
    const bool steady = initial_ == InitialState::kSteadyState;
    if (steady) {
      ws.base = ws.u.topRows(B);
      for (Index o = 0; o < out_; ++o)
        for (Index i = 0; i < in_; ++i) {
          S sb = 0, sa = 1;
          for (Index k = 0; k < nb_; ++k) sb += c[b_index(o, i, k)];
          for (Index j = 0; j < na_; ++j) sa += c[a_index(o, i, j)];
          check(std::abs(sa) > S(1e-6), "Lti: steady-state initial condition undefined for pair (out ", o, ", in ", i,
                "): 1 + sum(a) = ", static_cast<double>(sa), " (a pole at 1, e.g. an integrator, has no steady state)");
          ws.gain(o, i) = sb / sa;
        }
    }
    for (Index o = 0; o < out_; ++o)
      for (Index i = 0; i < in_; ++i) {
        const S* bc = c + b_index(o, i, 0);
        const S* ac = c + a_index(o, i, 0);
        S* yc = ws.ycomp.col(o * in_ + i).data();
        // B = 1 (one long record, e.g. EMPS) gets a compile-time batch so the inner loops vanish.
        if (B == 1) filter_pair<1>(bc, ac, ws.u.col(i).data(), ws.base.col(i).data(), yc, T, 1, steady);
        else filter_pair<0>(bc, ac, ws.u.col(i).data(), ws.base.col(i).data(), yc, T, B, steady);
      }
    for (Index o = 0; o < out_; ++o) {
      auto yo = ws.yt.col(o);
      yo = ws.ycomp.col(o * in_);
      for (Index i = 1; i < in_; ++i) yo += ws.ycomp.col(o * in_ + i);
      if (steady)
        for (Index t = 0; t < T; ++t)
          for (Index i = 0; i < in_; ++i) yo.segment(t * B, B) += ws.gain(o, i) * ws.base.col(i);
    }
    y = ws.yt.transpose();
    ws.has_forward = true;
  }

  void backward(ParamsIn<S> p, Workspace& ws, ConstMatRef<S> dy, MatRef<S> dx, Index dx_row, ParamsOut<S> dp) const {
    const Index T = ws.steps, B = ws.batch, n = T * B;
    detail::check_backward<S>("Lti", in_, out_, param_size(), n, p, dy, dx, dx_row, dp);
    check(ws.has_forward, "Lti::backward: no forward pass recorded in this workspace");
    const bool want_p = dp.size() != 0 && !is_fixed_;
    const bool want_x = dx.size() != 0;
    if (!want_p && !want_x) return;
    const Index i_lo = want_x ? dx_row : 0, i_hi = want_x ? dx_row + dx.rows() : 0;
    const S* c = coeffs(p);
    const bool steady = initial_ == InitialState::kSteadyState;
    ws.dyt = dy.transpose();
    if (want_x) {
      ws.dut.middleCols(i_lo, i_hi - i_lo).setZero();
      ws.dbase.middleCols(i_lo, i_hi - i_lo).setZero();
    }
    if (steady) {
      ws.sum_dy.setZero();
      for (Index t = 0; t < T; ++t) ws.sum_dy += ws.dyt.middleRows(t * B, B);
    }
    S* z = ws.z.data();
    for (Index o = 0; o < out_; ++o)
      for (Index i = 0; i < in_; ++i) {
        const bool x_here = want_x && i >= i_lo && i < i_hi;
        if (!want_p && !x_here) continue;
        const S* bc = c + b_index(o, i, 0);
        const S* ac = c + a_index(o, i, 0);
        // Reverse all-pole filter: z[t] = dy[t] - sum_j a_j z[t + j].
        if (B == 1) reverse_all_pole<1>(ac, ws.dyt.col(o).data(), z, T, 1);
        else reverse_all_pole<0>(ac, ws.dyt.col(o).data(), z, T, B);
        const S* ui = ws.u.col(i).data();
        const S* u0 = ws.base.col(i).data();
        if (want_p) {
          S* db = dp.data() + b_index(o, i, 0);
          S* da = dp.data() + a_index(o, i, 0);
          for (Index k = 0; k < nb_; ++k) {
            const Index lag = k + nk_;
            if (lag >= T) break;
            S acc = 0;
            const Index len = (T - lag) * B;
            const S* zs = z + lag * B;
            for (Index m = 0; m < len; ++m) acc += zs[m] * ui[m];
            if (steady)
              for (Index t = lag; t < T; ++t)
                for (Index b = 0; b < B; ++b) acc -= z[t * B + b] * u0[b];
            db[k] += acc;
          }
          const S* yc = ws.ycomp.col(o * in_ + i).data();
          for (Index j = 1; j <= na_; ++j) {
            if (j >= T) break;
            S acc = 0;
            const Index len = (T - j) * B;
            const S* zs = z + j * B;
            for (Index m = 0; m < len; ++m) acc += zs[m] * yc[m];
            da[j - 1] -= acc;
          }
          if (steady) {
            // y += g * u0 at every step: dL/dg = sum_b sum_dy(b, o) u0(b).
            S dg = 0;
            for (Index b = 0; b < B; ++b) dg += ws.sum_dy(b, o) * u0[b];
            S sa = 1;
            for (Index j = 0; j < na_; ++j) sa += ac[j];
            for (Index k = 0; k < nb_; ++k) db[k] += dg / sa;
            for (Index j = 0; j < na_; ++j) da[j] -= dg * ws.gain(o, i) / sa;
          }
        }
        if (x_here) {
          S* du = ws.dut.col(i).data();
          for (Index k = 0; k < nb_; ++k) {
            const Index lag = k + nk_;
            if (lag >= T) break;
            const S bk = bc[k];
            const Index len = (T - lag) * B;
            const S* zs = z + lag * B;
            for (Index m = 0; m < len; ++m) du[m] += bk * zs[m];
          }
          if (steady)
            for (Index b = 0; b < B; ++b) ws.dbase(b, i) += ws.gain(o, i) * ws.sum_dy(b, o);
        }
      }
    if (!want_x) return;
    if (steady)
      for (Index i = i_lo; i < i_hi; ++i) {
        // w = u - u0 at every step, and u0 is the first step's input.
        for (Index t = 0; t < T; ++t) ws.dbase.col(i) -= ws.dut.col(i).segment(t * B, B);
        ws.dut.col(i).head(B) += ws.dbase.col(i);
      }
    dx = ws.dut.middleCols(i_lo, i_hi - i_lo).transpose();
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

  // Rest response of one pair to w = u - u0 (u0 = 0 at rest); kB > 0 fixes the batch size.
  template <int kB>
  void filter_pair(const S* bc, const S* ac, const S* ui, const S* u0, S* yc, Index T, Index b_dyn, bool steady) const {
    const Index B = kB > 0 ? Index{kB} : b_dyn;
    for (Index t = 0; t < T; ++t) {
      S* yt = yc + t * B;
      for (Index b = 0; b < B; ++b) yt[b] = S(0);
      for (Index k = 0; k < nb_; ++k) {
        const Index s = t - k - nk_;
        if (s < 0) break;
        const S bk = bc[k];
        const S* us = ui + s * B;
        if (steady)
          for (Index b = 0; b < B; ++b) yt[b] += bk * (us[b] - u0[b]);
        else
          for (Index b = 0; b < B; ++b) yt[b] += bk * us[b];
      }
      for (Index j = 1; j <= na_ && j <= t; ++j) {
        const S aj = ac[j - 1];
        const S* yp = yc + (t - j) * B;
        for (Index b = 0; b < B; ++b) yt[b] -= aj * yp[b];
      }
    }
  }

  // z[t] = g[t] - sum_j a_j z[t + j], backwards in time.
  template <int kB>
  void reverse_all_pole(const S* ac, const S* g, S* z, Index T, Index b_dyn) const {
    const Index B = kB > 0 ? Index{kB} : b_dyn;
    for (Index t = T - 1; t >= 0; --t) {
      S* zt = z + t * B;
      for (Index b = 0; b < B; ++b) zt[b] = g[t * B + b];
      for (Index j = 1; j <= na_ && t + j < T; ++j) {
        const S aj = ac[j - 1];
        const S* zn = z + (t + j) * B;
        for (Index b = 0; b < B; ++b) zt[b] -= aj * zn[b];
      }
    }
  }

  Index in_, out_, nb_, na_, nk_;
  InitialState initial_;
  double init_range_;
  bool is_fixed_ = false;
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
