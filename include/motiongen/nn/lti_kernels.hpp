// The LTI layer's inner kernels (lti.hpp): one lane group of independent SISO filters run over
// time, forward and adjoint. Not a public API; lti.hpp documents the mathematics.
//
// A lane group is kLanes<S> filters (64 bytes of scalars: 16 floats or 8 doubles, two AVX2
// vectors) advanced together, each lane with its own coefficients. The layer maps lanes either
// to 16 (8) sequences of the batch for one (out, in) pair (batch lanes), or to 16 (8) outputs of
// one input for one sequence (output lanes: one long record, single-trajectory inference), so
// the recurrence runs on full vectors in both shapes. The input of a lane is read as
// in[t * its + l] (its own value per lane) or in[t * its] (one value broadcast to all lanes).
//
// Orders the models use (n_b, n_a) = (1, 1), (2, 1), (2, 2), (3, 2), (3, 3), (4, 3), (4, 4) get
// kernels with compile-time orders, so the filter state and the gradient accumulators stay in
// registers; any other order runs the generic kernel, which reads its history from memory. Both
// are exercised by tests/nn/test_lti.cpp against an independent direct form.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>

#include "motiongen/core/types.hpp"

namespace motiongen::nn::detail {

template <class S> inline constexpr int kLanes = static_cast<int>(64 / sizeof(S));

// A lane group is two 32-byte vectors (GCC/Clang vector extensions, so the kernels vectorize
// whatever the auto-vectorizer decides; without AVX the compiler splits each into SSE halves).
// No function takes or returns a vector by value, so the calling convention never depends on
// whether a translation unit was built with AVX (GCC's -Wpsabi): vectors live in locals and
// move through these by-reference helpers.
template <class S>
struct LanePack {
  typedef S V __attribute__((vector_size(32)));
  static constexpr int kPer = static_cast<int>(32 / sizeof(S));  // scalars per vector
  static constexpr int kN = kLanes<S> / kPer;                     // vectors per group (2)
  static void load(V& v, const S* p) { std::memcpy(&v, p, sizeof v); }
  static void store(S* p, const V& v) { std::memcpy(p, &v, sizeof v); }
  static void splat(V& v, S s) {
    v = V{};
    v += s;
  }
  // v = p[0] broadcast (kBcast) or the vector at p.
  template <bool kBcast>
  static void input(V& v, const S* p) {
    if constexpr (kBcast) splat(v, p[0]);
    else load(v, p);
  }
  // p[0..kPer) += v.
  static void add_to(S* p, const V& v) {
    V t;
    load(t, p);
    t += v;
    store(p, t);
  }
  // One step's input gradient: dw added lane by lane, or (broadcast input) its lane sum to p[0].
  template <bool kBcast>
  static void add_input_grad(S* p, const V (&dw)[kN]) {
    if constexpr (kBcast) {
      V total = dw[0];
      for (int q = 1; q < kN; ++q) total += dw[q];
      p[0] += sum(total);
    } else {
      for (int q = 0; q < kN; ++q) add_to(p + q * kPer, dw[q]);
    }
  }
  static S sum(const V& v) {
    S r = 0;
    for (int q = 0; q < kPer; ++q) r += v[q];
    return r;
  }
};

/// One lane group's forward pass from rest:
///   y[t][l] = sum_k b[k][l] w[t - k - nk][l] - sum_j a[j-1][l] y[t - j][l]   (w = 0 before t = 0),
/// stored to out[t * ots + l] and added to acc[t * ats + l]. Coefficients are k-major lane
/// arrays: b[k * L + l], a[(j - 1) * L + l].
template <class S, int NB, int NA, bool kBcast>
void lti_forward_fixed(Index T, Index nk, const S* bl, const S* al, const S* in, Index its, S* out, Index ots, S* acc,
                       Index ats) {
  using P = LanePack<S>;
  using V = typename P::V;
  constexpr int N = P::kN, W = P::kPer, L = N * W;
  V b[NB][N], a[NA > 0 ? NA : 1][N], h[NA > 0 ? NA : 1][N];
  for (int k = 0; k < NB; ++k)
    for (int q = 0; q < N; ++q) P::load(b[k][q], bl + k * L + q * W);
  for (int j = 0; j < NA; ++j)
    for (int q = 0; q < N; ++q) {
      P::load(a[j][q], al + j * L + q * W);
      h[j][q] = V{};
    }
  auto step = [&](Index t, auto checked) {
    V v[N], x;
    for (int q = 0; q < N; ++q) v[q] = V{};
    for (int k = 0; k < NB; ++k) {
      const Index s = t - k - nk;
      if constexpr (decltype(checked)::value)
        if (s < 0) break;
      for (int q = 0; q < N; ++q) {
        P::template input<kBcast>(x, in + s * its + (kBcast ? 0 : q * W));
        v[q] += b[k][q] * x;
      }
    }
    // Oldest term first, so y[t-1] enters last: one FMA per step on the recurrence's chain.
    for (int j = NA - 1; j >= 0; --j)
      for (int q = 0; q < N; ++q) v[q] -= a[j][q] * h[j][q];
    for (int j = NA - 1; j >= 1; --j)
      for (int q = 0; q < N; ++q) h[j][q] = h[j - 1][q];
    if constexpr (NA > 0)
      for (int q = 0; q < N; ++q) h[0][q] = v[q];
    for (int q = 0; q < N; ++q) {
      P::store(out + t * ots + q * W, v[q]);
      P::add_to(acc + t * ats + q * W, v[q]);
    }
  };
  const Index warm = std::min<Index>(T, NB - 1 + nk);
  for (Index t = 0; t < warm; ++t) step(t, std::true_type{});
  for (Index t = warm; t < T; ++t) step(t, std::false_type{});
}

/// The same for run-time orders; the recurrence reads y[t - j] back from `out`.
template <class S, bool kBcast>
void lti_forward_generic(Index T, Index nb, Index na, Index nk, const S* bl, const S* al, const S* in, Index its,
                         S* out, Index ots, S* acc, Index ats) {
  using P = LanePack<S>;
  using V = typename P::V;
  constexpr int N = P::kN, W = P::kPer, L = N * W;
  for (Index t = 0; t < T; ++t) {
    V v[N], c, x;
    for (int q = 0; q < N; ++q) v[q] = V{};
    for (Index k = 0; k < nb; ++k) {
      const Index s = t - k - nk;
      if (s < 0) break;
      for (int q = 0; q < N; ++q) {
        P::load(c, bl + k * L + q * W);
        P::template input<kBcast>(x, in + s * its + (kBcast ? 0 : q * W));
        v[q] += c * x;
      }
    }
    for (Index j = std::min(na, t); j >= 1; --j)
      for (int q = 0; q < N; ++q) {
        P::load(c, al + (j - 1) * L + q * W);
        P::load(x, out + (t - j) * ots + q * W);
        v[q] -= c * x;
      }
    for (int q = 0; q < N; ++q) {
      P::store(out + t * ots + q * W, v[q]);
      P::add_to(acc + t * ats + q * W, v[q]);
    }
  }
}

/// Rows of zeros the adjoint scratch `z` needs after its T rows (lags reach past the end).
inline Index lti_z_padding(Index nb, Index na, Index nk) { return nb + nk + na; }

/// One lane group's adjoint. With g = dL/dy of the lanes (g[t * gts + l]):
///   z[t] = g[t] - sum_j a_j z[t + j]                         (reverse all-pole filter, z: T x L)
///   db[k] += sum_s z[s + k + nk] w[s],   da[j-1] -= sum_s z[s + j] y[s]
///   dw[s] = sum_k b_k z[s + k + nk]   -> du[s * duts + l] += dw (or, broadcast input, the lane sum)
/// `yc` is the group's stored forward output (T x L); db/da (k-major lane arrays) and du may be
/// null when not wanted. z must hold T + lti_z_padding rows.
template <class S, int NB, int NA, bool kBcast>
void lti_backward_fixed(Index T, Index nk, const S* bl, const S* al, const S* g, Index gts, const S* w, Index wts,
                        const S* yc, S* z, S* dbl, S* dal, S* du, Index duts) {
  using P = LanePack<S>;
  using V = typename P::V;
  constexpr int N = P::kN, W = P::kPer, L = N * W;
  // Three passes, each with few enough live vectors to stay in registers (one fused reverse
  // pass was measured slower: its 24 live vectors spill).
  {
    V a[NA > 0 ? NA : 1][N], h[NA > 0 ? NA : 1][N];
    for (int j = 0; j < NA; ++j)
      for (int q = 0; q < N; ++q) {
        P::load(a[j][q], al + j * L + q * W);
        h[j][q] = V{};
      }
    for (Index t = T - 1; t >= 0; --t) {
      V v[N];
      for (int q = 0; q < N; ++q) P::load(v[q], g + t * gts + q * W);
      for (int j = NA - 1; j >= 0; --j)
        for (int q = 0; q < N; ++q) v[q] -= a[j][q] * h[j][q];
      for (int j = NA - 1; j >= 1; --j)
        for (int q = 0; q < N; ++q) h[j][q] = h[j - 1][q];
      if constexpr (NA > 0)
        for (int q = 0; q < N; ++q) h[0][q] = v[q];
      for (int q = 0; q < N; ++q) P::store(z + t * L + q * W, v[q]);
    }
  }
  std::fill(z + T * L, z + (T + NB + nk + NA) * L, S(0));
  if (dbl != nullptr) {
    V db[NB][N], da[NA > 0 ? NA : 1][N], x, y, zv;
    for (int k = 0; k < NB; ++k)
      for (int q = 0; q < N; ++q) db[k][q] = V{};
    for (int j = 0; j < NA; ++j)
      for (int q = 0; q < N; ++q) da[j][q] = V{};
    for (Index s = 0; s < T; ++s) {
      const S* zs = z + (s + nk) * L;
      for (int q = 0; q < N; ++q) {
        P::template input<kBcast>(x, w + s * wts + (kBcast ? 0 : q * W));
        P::load(y, yc + s * L + q * W);
        for (int k = 0; k < NB; ++k) {
          P::load(zv, zs + k * L + q * W);
          db[k][q] += zv * x;
        }
        for (int j = 0; j < NA; ++j) {
          P::load(zv, z + (s + j + 1) * L + q * W);
          da[j][q] += zv * y;
        }
      }
    }
    for (int k = 0; k < NB; ++k)
      for (int q = 0; q < N; ++q) P::add_to(dbl + k * L + q * W, db[k][q]);
    for (int j = 0; j < NA; ++j)
      for (int q = 0; q < N; ++q) P::add_to(dal + j * L + q * W, -da[j][q]);
  }
  if (du != nullptr) {
    V b[NB][N], zv;
    for (int k = 0; k < NB; ++k)
      for (int q = 0; q < N; ++q) P::load(b[k][q], bl + k * L + q * W);
    for (Index s = 0; s < T; ++s) {
      const S* zs = z + (s + nk) * L;
      V dw[N];
      for (int q = 0; q < N; ++q) {
        dw[q] = V{};
        for (int k = 0; k < NB; ++k) {
          P::load(zv, zs + k * L + q * W);
          dw[q] += b[k][q] * zv;
        }
      }
      P::template add_input_grad<kBcast>(du + s * duts, dw);
    }
  }
}

/// The adjoint for run-time orders (history from z in memory, one pass per coefficient).
template <class S, bool kBcast>
void lti_backward_generic(Index T, Index nb, Index na, Index nk, const S* bl, const S* al, const S* g, Index gts,
                          const S* w, Index wts, const S* yc, S* z, S* dbl, S* dal, S* du, Index duts) {
  using P = LanePack<S>;
  using V = typename P::V;
  constexpr int N = P::kN, W = P::kPer, L = N * W;
  V c, x;
  for (Index t = T - 1; t >= 0; --t)
    for (int q = 0; q < N; ++q) {
      V v;
      P::load(v, g + t * gts + q * W);
      for (Index j = std::min(na, T - 1 - t); j >= 1; --j) {
        P::load(c, al + (j - 1) * L + q * W);
        P::load(x, z + (t + j) * L + q * W);
        v -= c * x;
      }
      P::store(z + t * L + q * W, v);
    }
  std::fill(z + T * L, z + (T + lti_z_padding(nb, na, nk)) * L, S(0));
  if (dbl != nullptr)
    for (int q = 0; q < N; ++q) {
      for (Index k = 0; k < nb; ++k) {
        V acc{};
        for (Index s = 0; s + k + nk < T; ++s) {
          P::load(c, z + (s + k + nk) * L + q * W);
          P::template input<kBcast>(x, w + s * wts + (kBcast ? 0 : q * W));
          acc += c * x;
        }
        P::add_to(dbl + k * L + q * W, acc);
      }
      for (Index j = 1; j <= na; ++j) {
        V acc{};
        for (Index s = 0; s + j < T; ++s) {
          P::load(c, z + (s + j) * L + q * W);
          P::load(x, yc + s * L + q * W);
          acc += c * x;
        }
        P::add_to(dal + (j - 1) * L + q * W, -acc);
      }
    }
  if (du != nullptr)
    for (Index s = 0; s < T; ++s) {
      V dw[N];
      for (int q = 0; q < N; ++q) {
        dw[q] = V{};
        for (Index k = 0; k < nb; ++k) {
          P::load(c, bl + k * L + q * W);
          P::load(x, z + (s + k + nk) * L + q * W);
          dw[q] += c * x;
        }
      }
      P::template add_input_grad<kBcast>(du + s * duts, dw);
    }
}

/// Dispatch on the orders: compile-time kernels for the common ones, the generic otherwise.
template <class S, bool kBcast>
struct LtiKernels {
  static constexpr int L = kLanes<S>;
  using Fwd = void (*)(Index, Index, const S*, const S*, const S*, Index, S*, Index, S*, Index);
  using Bwd = void (*)(Index, Index, const S*, const S*, const S*, Index, const S*, Index, const S*, S*, S*, S*, S*,
                       Index);
  Fwd fwd = nullptr;
  Bwd bwd = nullptr;

  static LtiKernels pick(Index nb, Index na) {
    LtiKernels k;
    auto set = [&]<int NB, int NA>() {
      if (nb == NB && na == NA) {
        k.fwd = &lti_forward_fixed<S, NB, NA, kBcast>;
        k.bwd = &lti_backward_fixed<S, NB, NA, kBcast>;
      }
    };
    set.template operator()<1, 1>();
    set.template operator()<2, 1>();
    set.template operator()<2, 2>();
    set.template operator()<3, 2>();
    set.template operator()<3, 3>();
    set.template operator()<4, 3>();
    set.template operator()<4, 4>();
    return k;
  }
};

}  // namespace motiongen::nn::detail
