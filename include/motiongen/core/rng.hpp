// Rng: the one seeded random engine of motiongen, with its own samplers.
//
// Results must not depend on the standard library's distribution implementations (libstdc++
// and libc++ differ), so uniform, normal, gamma and beta are written here: xoshiro256** as the
// engine (Blackman & Vigna 2018), seeded through SplitMix64; normals by Marsaglia's polar method;
// gammas by Marsaglia & Tsang (2000); betas as a ratio of gammas.
//
// split(stream) derives an independent engine from the seed and a stream number only, never from
// how many numbers were drawn, so one stream per thread or environment gives the same results
// whatever the thread count.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "motiongen/core/error.hpp"

namespace motiongen {

class Rng {
 public:
  using result_type = std::uint64_t;

  /// Engine seeded by `seed`; `stream` selects one of 2^64 independent sequences for that seed.
  explicit Rng(std::uint64_t seed = 0, std::uint64_t stream = 0) { reseed(seed, stream); }

  void reseed(std::uint64_t seed, std::uint64_t stream = 0) {
    // The key identifies (seed, stream); split() derives children from it.
    key_ = mix(mix(seed) ^ (stream * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull));
    std::uint64_t sm = key_;
    for (auto& word : s_) word = splitmix(sm);
    has_cached_normal_ = false;
  }

  /// The engine's whole state (checkpoints): an engine given it continues the same sequence.
  struct State {
    std::uint64_t s[4]{};
    std::uint64_t key = 0;
    double cached_normal = 0.0;
    bool has_cached_normal = false;
    friend bool operator==(const State&, const State&) = default;
  };
  [[nodiscard]] State state() const {
    State st;
    for (int k = 0; k < 4; ++k) st.s[k] = s_[k];
    st.key = key_;
    st.cached_normal = cached_normal_;
    st.has_cached_normal = has_cached_normal_;
    return st;
  }
  void set_state(const State& st) {
    check(st.s[0] != 0 || st.s[1] != 0 || st.s[2] != 0 || st.s[3] != 0,
          "Rng::set_state: an all-zero xoshiro state is invalid (the engine would only return 0)");
    for (int k = 0; k < 4; ++k) s_[k] = st.s[k];
    key_ = st.key;
    cached_normal_ = st.cached_normal;
    has_cached_normal_ = st.has_cached_normal;
  }

  /// An independent engine for sub-stream `stream`, a function of this engine's seed and
  /// `stream` only (not of its current position).
  [[nodiscard]] Rng split(std::uint64_t stream) const {
    Rng child;
    child.reseed(key_, stream + 1);
    return child;
  }

  // UniformRandomBitGenerator, so std::shuffle & co. accept it (their output is not portable;
  // use Rng::shuffle for reproducible results).
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }
  result_type operator()() { return next_u64(); }

  /// xoshiro256**.
  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  /// Uniform in (0, 1): never exactly 0, safe for log().
  double uniform_open() { return (static_cast<double>(next_u64() >> 12) + 0.5) * 0x1.0p-52; }

  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) {
    check(lo <= hi && std::isfinite(lo) && std::isfinite(hi), "Rng::uniform: need finite lo <= hi, got lo=", lo,
          " hi=", hi);
    return lo + (hi - lo) * uniform();
  }

  /// Uniform integer in [0, n), unbiased (Lemire 2019).
  std::uint64_t uniform_index(std::uint64_t n) {
    check(n > 0, "Rng::uniform_index: n must be positive, got 0");
    U128 m = static_cast<U128>(next_u64()) * n;
    auto low = static_cast<std::uint64_t>(m);
    if (low < n) {
      const std::uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        m = static_cast<U128>(next_u64()) * n;
        low = static_cast<std::uint64_t>(m);
      }
    }
    return static_cast<std::uint64_t>(m >> 64);
  }

  /// Standard normal by Marsaglia's polar method (the second variate is kept for the next call).
  double normal() {
    if (has_cached_normal_) {
      has_cached_normal_ = false;
      return cached_normal_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    cached_normal_ = v * f;
    has_cached_normal_ = true;
    return u * f;
  }

  double normal(double mean, double stddev) {
    check(stddev >= 0 && std::isfinite(stddev) && std::isfinite(mean),
          "Rng::normal: need finite mean and stddev >= 0, got mean=", mean, " stddev=", stddev);
    return mean + stddev * normal();
  }

  /// Gamma(shape, scale) by Marsaglia & Tsang; shape < 1 via the boost Gamma(shape+1)·U^(1/shape).
  double gamma(double shape, double scale = 1.0) {
    check(shape > 0 && std::isfinite(shape), "Rng::gamma: shape must be positive and finite, got ", shape);
    check(scale > 0 && std::isfinite(scale), "Rng::gamma: scale must be positive and finite, got ", scale);
    if (shape < 1.0) {
      const double u = uniform_open();
      return gamma(shape + 1.0, scale) * std::pow(u, 1.0 / shape);
    }
    const double d = shape - 1.0 / 3.0;
    const double c = 1.0 / std::sqrt(9.0 * d);
    for (;;) {
      double x, v;
      do {
        x = normal();
        v = 1.0 + c * x;
      } while (v <= 0.0);
      v = v * v * v;
      const double u = uniform_open();
      if (u < 1.0 - 0.0331 * (x * x) * (x * x)) return scale * d * v;
      if (std::log(u) < 0.5 * x * x + d * (1.0 - v + std::log(v))) return scale * d * v;
    }
  }

  /// Beta(a, b) as X / (X + Y) with X ~ Gamma(a), Y ~ Gamma(b).
  double beta(double a, double b) {
    check(a > 0 && std::isfinite(a) && b > 0 && std::isfinite(b),
          "Rng::beta: a and b must be positive and finite, got a=", a, " b=", b);
    const double x = gamma(a);
    const double y = gamma(b);
    const double sum = x + y;
    // Both underflow only for tiny a and b; then the mass sits at the ends, split by a/(a+b).
    if (sum == 0.0) return uniform() < a / (a + b) ? 1.0 : 0.0;
    return x / sum;
  }

  /// Fisher-Yates shuffle of [first, last), reproducible across standard libraries.
  template <class RandomIt>
  void shuffle(RandomIt first, RandomIt last) {
    const auto n = static_cast<std::uint64_t>(last - first);
    for (std::uint64_t i = n; i > 1; --i) {
      const auto j = uniform_index(i);
      using std::swap;
      swap(first[static_cast<std::ptrdiff_t>(i - 1)], first[static_cast<std::ptrdiff_t>(j)]);
    }
  }

  /// Fills `x` with standard normals.
  template <class Derived>
  void fill_normal(Eigen::DenseBase<Derived>& x) {
    for (Eigen::Index j = 0; j < x.cols(); ++j)
      for (Eigen::Index i = 0; i < x.rows(); ++i)
        x(i, j) = static_cast<typename Derived::Scalar>(normal());
  }

  /// Fills `x` with uniforms in [lo, hi).
  template <class Derived>
  void fill_uniform(Eigen::DenseBase<Derived>& x, double lo, double hi) {
    for (Eigen::Index j = 0; j < x.cols(); ++j)
      for (Eigen::Index i = 0; i < x.rows(); ++i)
        x(i, j) = static_cast<typename Derived::Scalar>(uniform(lo, hi));
  }

 private:
  __extension__ using U128 = unsigned __int128;  // GCC/Clang extension; -Wpedantic-clean

  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static constexpr std::uint64_t splitmix(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  static constexpr std::uint64_t mix(std::uint64_t x) {
    std::uint64_t s = x;
    return splitmix(s);
  }

  std::uint64_t s_[4]{};
  std::uint64_t key_ = 0;
  double cached_normal_ = 0.0;
  bool has_cached_normal_ = false;
};

}  // namespace motiongen
