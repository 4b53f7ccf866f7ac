// Signal filters of the tracking pipelines: zero-phase Savitzky-Golay smoothing of whole
// trajectories and a causal 2nd-order Butterworth low-pass for per-step actions.
//
// Thesis sec. 2.4: the corrected reference, available in full before execution, is smoothed per
// joint position and velocity with a zero-phase Savitzky-Golay filter, window 21, order 2
// (Savitzky & Golay 1964). Thesis sec. 3.4.1: the 20 Hz reference-correction actions are
// low-passed at 4 Hz while running, so that filter is causal, stateful and allocation-free.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/QR>

#include "motiongen/core/error.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen {

/// Which direction of a matrix is one signal. Trajectories are dof x N, so the default filters
/// each row (one joint over time).
enum class SignalLayout {
  kRowsAreSignals,     // x is channels x samples
  kColumnsAreSignals,  // x is samples x channels
};

/// Savitzky-Golay smoothing: each output is the value at that sample of the least-squares
/// polynomial of degree `order` through the `window` samples centred on it (zero phase, since
/// the window is symmetric). At the ends, where no centred window fits, the polynomial fitted to
/// the first (last) window is evaluated at the first (last) window/2 samples, as scipy's
/// savgol_filter(mode='interp') does; so any polynomial of degree <= order passes unchanged,
/// ends included.
class SavitzkyGolay {
 public:
  SavitzkyGolay(Index window, Index order) : window_(window), order_(order) {
    check(window >= 1 && window % 2 == 1, "SavitzkyGolay: window must be odd and positive, got ", window);
    check(order >= 0 && order < window, "SavitzkyGolay: order must be in [0, window) = [0, ", window, "), got ",
          order);
    // Hat matrix H = V (V^T V)^-1 V^T = Q Q^T of the Vandermonde matrix on positions scaled to
    // [-1, 1] (well conditioned); row i of H maps a window to its fitted value at position i.
    const Index half = window / 2;
    const double scale = half > 0 ? 1.0 / static_cast<double>(half) : 1.0;
    Eigen::MatrixXd vandermonde(window, order + 1);
    for (Index i = 0; i < window; ++i) {
      const double u = static_cast<double>(i - half) * scale;
      double power = 1.0;
      for (Index p = 0; p <= order; ++p, power *= u) vandermonde(i, p) = power;
    }
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(vandermonde);
    const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(window, order + 1);
    hat_ = q * q.transpose();
  }

  [[nodiscard]] Index window() const { return window_; }
  [[nodiscard]] Index order() const { return order_; }
  /// window x window; row i: weights giving the fitted value at window position i.
  [[nodiscard]] const Eigen::MatrixXd& fit_matrix() const { return hat_; }
  /// The convolution weights used away from the ends (the hat matrix's middle row).
  [[nodiscard]] Eigen::VectorXd coefficients() const { return hat_.row(window_ / 2).transpose(); }

  /// Smooths every signal of x (see SignalLayout); each must have at least `window` samples.
  [[nodiscard]] Eigen::MatrixXd apply(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                      SignalLayout layout = SignalLayout::kRowsAreSignals) const {
    check_finite(x, "SavitzkyGolay::apply: x");
    Eigen::MatrixXd y(x.rows(), x.cols());
    if (layout == SignalLayout::kRowsAreSignals) {
      check_length(x.cols());
      for (Index r = 0; r < x.rows(); ++r) smooth(x.row(r), y.row(r));
    } else {
      check_length(x.rows());
      for (Index c = 0; c < x.cols(); ++c) smooth(x.col(c), y.col(c));
    }
    return y;
  }

 private:
  void check_length(Index n) const {
    check(window_ <= n, "SavitzkyGolay: window ", window_, " is longer than the signal (", n, " samples)");
  }

  template <class In, class Out>
  void smooth(const In& x, Out y) const {
    const Index n = x.size(), w = window_, half = w / 2;
    for (Index i = 0; i < n; ++i) {
      // The window used for sample i and i's position inside it.
      const Index first = std::min(std::max<Index>(i - half, 0), n - w);
      const Index pos = i - first;
      double acc = 0.0;
      for (Index k = 0; k < w; ++k) acc += hat_(pos, k) * x(first + k);
      y(i) = acc;
    }
  }

  Index window_;
  Index order_;
  Eigen::MatrixXd hat_;
};

/// One-shot Savitzky-Golay smoothing; the thesis uses window 21, order 2.
[[nodiscard]] inline Eigen::MatrixXd savitzky_golay(const Eigen::Ref<const Eigen::MatrixXd>& x, Index window,
                                                    Index order,
                                                    SignalLayout layout = SignalLayout::kRowsAreSignals) {
  return SavitzkyGolay(window, order).apply(x, layout);
}

/// y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] - a1 y[n-1] - a2 y[n-2].
struct BiquadCoefficients {
  double b0, b1, b2, a1, a2;
};

/// Causal 2nd-order Butterworth low-pass, one independent channel per joint.
///
/// Designed by the bilinear transform with the cutoff pre-warped (K = tan(pi fc / fs)), so the
/// digital filter has exactly |H| = 1/sqrt(2) (-3 dB) at cutoff_hz and |H| = 1 at DC. Runs in
/// transposed direct form II; filter() allocates nothing once the filter exists.
class ButterworthLowPass {
 public:
  ButterworthLowPass(Index channels, double cutoff_hz, double sample_hz)
      : cutoff_hz_(cutoff_hz), sample_hz_(sample_hz) {
    check(channels >= 1, "ButterworthLowPass: channels must be at least 1, got ", channels);
    check_positive(sample_hz, "ButterworthLowPass: sample_hz");
    check_positive(cutoff_hz, "ButterworthLowPass: cutoff_hz");
    check(cutoff_hz < 0.5 * sample_hz, "ButterworthLowPass: cutoff_hz ", cutoff_hz,
          " must be below the Nyquist frequency ", 0.5 * sample_hz, " (sample_hz / 2)");
    const double k = std::tan(std::numbers::pi * cutoff_hz / sample_hz);
    const double k2 = k * k, sqrt2 = std::sqrt(2.0);
    const double norm = 1.0 / (1.0 + sqrt2 * k + k2);
    c_.b0 = k2 * norm;
    c_.b1 = 2.0 * c_.b0;
    c_.b2 = c_.b0;
    c_.a1 = 2.0 * (k2 - 1.0) * norm;
    c_.a2 = (1.0 - sqrt2 * k + k2) * norm;
    z1_ = Eigen::VectorXd::Zero(channels);
    z2_ = Eigen::VectorXd::Zero(channels);
    y_ = Eigen::VectorXd::Zero(channels);
  }

  [[nodiscard]] Index channels() const { return z1_.size(); }
  [[nodiscard]] double cutoff_hz() const { return cutoff_hz_; }
  [[nodiscard]] double sample_hz() const { return sample_hz_; }
  [[nodiscard]] const BiquadCoefficients& coefficients() const { return c_; }

  /// State as if x0 had been the input forever: the next output for input x0 is exactly x0.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& x0) {
    check_size(x0.size(), channels(), "ButterworthLowPass::reset: x0");
    check_finite(x0, "ButterworthLowPass::reset: x0");
    // Fixed point of the recursion with x = y = x0 (DC gain 1).
    z1_ = (1.0 - c_.b0) * x0;
    z2_ = (c_.b2 - c_.a2) * x0;
    y_ = x0;
  }
  /// Steady state at zero.
  void reset() {
    z1_.setZero();
    z2_.setZero();
    y_.setZero();
  }

  /// One step: filters sample x (size channels()) into y (may be x itself).
  void filter(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) {
    check_size(x.size(), channels(), "ButterworthLowPass::filter: x");
    check_size(y.size(), channels(), "ButterworthLowPass::filter: y");
    for (Index i = 0; i < channels(); ++i) {
      const double xi = x(i);
      const double yi = c_.b0 * xi + z1_(i);
      z1_(i) = c_.b1 * xi - c_.a1 * yi + z2_(i);
      z2_(i) = c_.b2 * xi - c_.a2 * yi;
      y_(i) = yi;
      y(i) = yi;
    }
  }
  /// One step; returns the filter's own output buffer (valid until the next call).
  const Eigen::VectorXd& filter(const Eigen::Ref<const Eigen::VectorXd>& x) {
    filter(x, y_);
    return y_;
  }
  /// The latest output.
  [[nodiscard]] const Eigen::VectorXd& output() const { return y_; }

 private:
  double cutoff_hz_;
  double sample_hz_;
  BiquadCoefficients c_{};
  Eigen::VectorXd z1_, z2_, y_;
};

}  // namespace motiongen
