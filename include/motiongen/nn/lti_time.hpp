// Time lanes for the LTI layer (lti.hpp): one long sequence (a system-identification record of
// 10^4-10^5 samples at batch 1) filtered in parallel over time. Not a public API.
//
// With one sequence and few channels, neither batch lanes nor output lanes fill a vector: the
// recurrence then runs one scalar after another and is bound by the latency of its chain. Here
// the sequence is cut into R = 4 kLanes<S> consecutive chunks of tc steps (64 floats / 32
// doubles: four lane groups, so that independent vectors hide the multiply-add latency), and
// chunk c is lane c of every row: x(t) for t = c tc + tau lives at buf[tau R + c]; the last
// chunk is padded with zeros past the record's end.
//
// Per (out, in) pair, the forward pass of y = (B(q) q^-nk / A(q)) w is
//   1. the numerator (FIR) part v(t) = sum_k b_k w(t - k - nk), all rows at once;
//   2. the all-pole part y(t) = v(t) - sum_j a_j y(t - j) from rest in every chunk: each chunk's
//      last n_a values are its zero-state end state e_c;
//   3. the true state at each chunk's start, sequentially over the R chunks:
//      s_0 = 0 (rest), s_c = e_{c-1} + M s_{c-1}, with M = A^tc the companion matrix of a
//      raised to the chunk length (by repeated squaring, in double);
//   4. the all-pole part again, every chunk from its true start state s_c: the exact response.
// The adjoint (backward) runs the same all-pole filter in reverse time (dynoNet-notes 1.3:
// z(t) = g(t) - sum_j a_j z(t + j)) with the same two passes and the same M across chunks, then
// reduces the gradients over all rows (one pass over z per four lags): db_k = sum_t z(t) w(t - k - nk), da_j = -sum_t z(t) y(t - j),
// dw(s) = sum_k b_k z(s + k + nk). The results equal the sequential recurrence's to rounding
// (tests/nn/test_lti.cpp compares both with the direct form and finite differences).
#pragma once

#include <algorithm>
#include <cstring>

#include "motiongen/nn/lti_kernels.hpp"

namespace motiongen::nn::detail {

template <class S>
struct TimeLanes {
  using P = LanePack<S>;
  using V = typename P::V;
  static constexpr int W = P::kPer;
  static constexpr Index R = 4 * kLanes<S>;  // chunks = lanes of one row
  static constexpr int NV = static_cast<int>(R / W);  // vectors per row

  static constexpr Index kBlock = 8;  // steps per block of the layout transposes
  Index tc = 0;  // steps per chunk

  [[nodiscard]] Index padded() const { return tc * R; }
  [[nodiscard]] Index pos(Index t) const { return (t % tc) * R + t / tc; }
  /// x(t) of a buffer in this layout; 0 before the start and past the padded end.
  [[nodiscard]] S at(const S* buf, Index t) const { return t < 0 || t >= tc * R ? S(0) : buf[pos(t)]; }

  /// Chunk length for T steps, and whether the recurrence's lags fit in one chunk.
  static Index chunk_length(Index T) { return (T + R - 1) / R; }

  /// Channel ch's buffer (buf + ch * bs) gets x[t * ld + ch] - sub[ch] (sub may be null) for
  /// t < T and 0 in the padding. A blocked transpose: a few steps of every chunk at a time, all
  /// channels of a time step together, so reads and writes stay within a few cache lines.
  void to_chunks(const S* x, Index ld, Index channels, Index T, const S* sub, S* buf, Index bs) const {
    for (Index ch = 0; ch < channels; ++ch) std::fill(buf + ch * bs, buf + ch * bs + padded(), S(0));
    for (Index t0 = 0; t0 < tc; t0 += kBlock)
      for (Index c = 0; c < R; ++c)
        for (Index tau = t0, t = c * tc + t0; tau < std::min(tc, t0 + kBlock) && t < T; ++tau, ++t) {
          const S* xt = x + t * ld;
          S* b = buf + tau * R + c;
          for (Index ch = 0; ch < channels; ++ch) b[ch * bs] = xt[ch] - (sub != nullptr ? sub[ch] : S(0));
        }
  }
  /// The inverse: x[t * ld + ch] = buf_ch(t) + add[ch] (add may be null) for t < T.
  void from_chunks(const S* buf, Index bs, Index channels, Index T, const S* add, S* x, Index ld) const {
    for (Index t0 = 0; t0 < tc; t0 += kBlock)
      for (Index c = 0; c < R; ++c)
        for (Index tau = t0, t = c * tc + t0; tau < std::min(tc, t0 + kBlock) && t < T; ++tau, ++t) {
          S* xt = x + t * ld;
          const S* b = buf + tau * R + c;
          for (Index ch = 0; ch < channels; ++ch) xt[ch] = b[ch * bs] + (add != nullptr ? add[ch] : S(0));
        }
  }

  /// v(t) = sum_k b_k w(t - k - nk), w = 0 before t = 0.
  void fir(const S* b, Index nb, Index nk, const S* w, S* v) const {
    const Index dmax = nb - 1 + nk;
    for (Index tau = 0; tau < tc; ++tau) {
      S* row = v + tau * R;
      if (tau >= dmax) {
        V acc[NV], bk, x;
        for (int q = 0; q < NV; ++q) acc[q] = V{};
        for (Index k = 0; k < nb; ++k) {
          P::splat(bk, b[k]);
          const S* wr = w + (tau - k - nk) * R;
          for (int q = 0; q < NV; ++q) {
            P::load(x, wr + q * W);
            acc[q] += bk * x;
          }
        }
        for (int q = 0; q < NV; ++q) P::store(row + q * W, acc[q]);
      } else {
        for (Index c = 0; c < R; ++c) {
          S s = 0;
          for (Index k = 0; k < nb; ++k) s += b[k] * at(w, c * tc + tau - k - nk);
          row[c] = s;
        }
      }
    }
  }

  /// out(t) = in(t) - sum_j a_j out(t -+ j) (forward: t - j; kReverse: t + j) over every chunk,
  /// each from the history `init` (init[(j - 1) R + c] = the value j steps before the chunk's
  /// first processed step) or from rest (init = nullptr). in may equal out.
  template <bool kReverse>
  void allpole(Index na, const S* a, const S* in, S* out, const S* init) const {
    for (Index s = 0; s < tc; ++s) {
      const Index tau = kReverse ? tc - 1 - s : s;
      V v[NV], aj, x;
      for (int q = 0; q < NV; ++q) P::load(v[q], in + tau * R + q * W);
      for (Index j = na; j >= 1; --j) {  // oldest first: the latest value enters last
        const S* h = s >= j ? out + (kReverse ? tau + j : tau - j) * R : (init ? init + (j - s - 1) * R : nullptr);
        if (h == nullptr) continue;
        P::splat(aj, a[j - 1]);
        for (int q = 0; q < NV; ++q) {
          P::load(x, h + q * W);
          v[q] -= aj * x;
        }
      }
      for (int q = 0; q < NV; ++q) P::store(out + tau * R + q * W, v[q]);
    }
  }

  /// M = A^tc for the companion matrix A of x' = A x, x = (y(t-1), ..., y(t-na)):
  /// x'_1 = -sum_i a_i x_i, x'_j = x_{j-1}. scratch holds 2 na^2 doubles.
  void transition(Index na, const S* a, double* m, double* scratch) const {
    double* p = scratch;            // A^(2^k)
    double* tmp = scratch + na * na;
    auto mul = [na](const double* l, const double* r, double* o) {
      for (Index i = 0; i < na; ++i)
        for (Index j = 0; j < na; ++j) {
          double s = 0;
          for (Index k = 0; k < na; ++k) s += l[i * na + k] * r[k * na + j];
          o[i * na + j] = s;
        }
    };
    std::fill(p, p + na * na, 0.0);
    for (Index i = 0; i < na; ++i) p[i] = -static_cast<double>(a[i]);
    for (Index j = 1; j < na; ++j) p[j * na + j - 1] = 1.0;
    std::fill(m, m + na * na, 0.0);
    for (Index i = 0; i < na; ++i) m[i * na + i] = 1.0;
    for (Index e = tc; e > 0; e >>= 1) {
      if (e & 1) {
        mul(m, p, tmp);
        std::copy(tmp, tmp + na * na, m);
      }
      if (e > 1) {
        mul(p, p, tmp);
        std::copy(tmp, tmp + na * na, p);
      }
    }
  }

  /// True start states of every chunk from the zero-state pass `zs` and M:
  /// forward: st[(j-1) R + c] = y(c tc - j); s_0 = 0, s_c = e_{c-1} + M s_{c-1}, e = zs's last rows.
  /// kReverse: st[(j-1) R + c] = z((c+1) tc - 1 + j); s_{R-1} = 0, s_c = e_{c+1} + M s_{c+1},
  /// e = zs's first rows.
  template <bool kReverse>
  void start_states(Index na, const double* m, const S* zs, S* st) const {
    const Index first = kReverse ? R - 1 : 0;
    for (Index j = 0; j < na; ++j) st[j * R + first] = S(0);
    for (Index n = 1; n < R; ++n) {
      const Index c = kReverse ? R - 1 - n : n, prev = kReverse ? c + 1 : c - 1;
      for (Index j = 1; j <= na; ++j) {
        double s = static_cast<double>(zs[(kReverse ? j - 1 : tc - j) * R + prev]);
        for (Index i = 1; i <= na; ++i) s += m[(j - 1) * na + i - 1] * static_cast<double>(st[(i - 1) * R + prev]);
        st[(j - 1) * R + c] = static_cast<S>(s);
      }
    }
  }

  /// out[k] = sum_t z(t) x_k(t - lags[k]) for K lags at once (one pass over z; two vectors of a
  /// row at a time, so the 2K accumulators stay in registers).
  template <int K>
  void lag_dots(const S* z, const S* const* xs, const Index* lags, S* out) const {
    Index lmax = 0;
    for (int k = 0; k < K; ++k) lmax = std::max(lmax, std::min(lags[k], tc));
    for (int k = 0; k < K; ++k) out[k] = S(0);
    for (int qb = 0; qb < NV; qb += 2) {
      V acc[K][2], z0, z1, x;
      for (int k = 0; k < K; ++k) acc[k][0] = acc[k][1] = V{};
      for (Index tau = lmax; tau < tc; ++tau) {
        P::load(z0, z + tau * R + qb * W);
        P::load(z1, z + tau * R + (qb + 1) * W);
        for (int k = 0; k < K; ++k) {
          const S* xr = xs[k] + (tau - lags[k]) * R + qb * W;
          P::load(x, xr);
          acc[k][0] += z0 * x;
          P::load(x, xr + W);
          acc[k][1] += z1 * x;
        }
      }
      for (int k = 0; k < K; ++k) {
        acc[k][0] += acc[k][1];
        out[k] += P::sum(acc[k][0]);
      }
    }
    for (Index tau = 0; tau < lmax; ++tau)
      for (int k = 0; k < K; ++k)
        for (Index c = 0; c < R; ++c) out[k] += z[tau * R + c] * at(xs[k], c * tc + tau - lags[k]);
  }
  /// lag_dots for any number of lags, in groups of at most four.
  void lag_dots(const S* z, const S* const* xs, const Index* lags, Index n, S* out) const {
    for (Index k0 = 0; k0 < n; k0 += 4) {
      switch (std::min<Index>(4, n - k0)) {
        case 1: lag_dots<1>(z, xs + k0, lags + k0, out + k0); break;
        case 2: lag_dots<2>(z, xs + k0, lags + k0, out + k0); break;
        case 3: lag_dots<3>(z, xs + k0, lags + k0, out + k0); break;
        default: lag_dots<4>(z, xs + k0, lags + k0, out + k0); break;
      }
    }
  }

  /// du(s) += sum_k b_k z(s + k + nk) (z = 0 past the padded end).
  void adjoint_fir(const S* b, Index nb, Index nk, const S* z, S* du) const {
    const Index dmax = nb - 1 + nk;
    for (Index tau = 0; tau < tc; ++tau) {
      S* row = du + tau * R;
      if (tau + dmax < tc) {
        V acc[NV], bk, x;
        for (int q = 0; q < NV; ++q) P::load(acc[q], row + q * W);
        for (Index k = 0; k < nb; ++k) {
          P::splat(bk, b[k]);
          const S* zr = z + (tau + k + nk) * R;
          for (int q = 0; q < NV; ++q) {
            P::load(x, zr + q * W);
            acc[q] += bk * x;
          }
        }
        for (int q = 0; q < NV; ++q) P::store(row + q * W, acc[q]);
      } else {
        for (Index c = 0; c < R; ++c) {
          S s = 0;
          for (Index k = 0; k < nb; ++k) s += b[k] * at(z, c * tc + tau + k + nk);
          row[c] += s;
        }
      }
    }
  }

  /// acc(t) += y(t) over all rows.
  void accumulate(const S* y, S* acc) const {
    for (Index r = 0; r < padded(); r += W) {
      V a, x;
      P::load(a, acc + r);
      P::load(x, y + r);
      a += x;
      P::store(acc + r, a);
    }
  }
};

}  // namespace motiongen::nn::detail
