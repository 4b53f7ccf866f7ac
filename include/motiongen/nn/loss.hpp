// Losses and metrics: MSE (optionally masked over ragged time-major batches), L2 regularization,
// and the system-identification figures dynoNet reports (fit index, RMSE).
//
// Thesis ch. 2.5 trains every model on the MSE with L2 regularization; trajectories of 60-90
// steps are batched time-major (column t*B + b) and padded to the longest, with per-sequence
// lengths: the masked loss ignores padded columns and averages over the valid ones only.
#pragma once

#include <cmath>
#include <span>

#include "motiongen/nn/layer.hpp"

namespace motiongen::nn {

/// mean((y - target)^2) over all entries; writes dL/dy into `dy` unless it is empty.
template <class S>
S mse_loss(ConstMatRef<S> y, ConstMatRef<S> target, MatRef<S> dy) {
  check_shape(target.rows(), target.cols(), y.rows(), y.cols(), "mse_loss target");
  check(y.size() > 0, "mse_loss: empty prediction");
  if (dy.size() != 0) check_shape(dy.rows(), dy.cols(), y.rows(), y.cols(), "mse_loss dL/dy");
  const S n = static_cast<S>(y.size());
  S sum = 0;
  for (Index j = 0; j < y.cols(); ++j)
    for (Index i = 0; i < y.rows(); ++i) {
      const S e = y(i, j) - target(i, j);
      sum += e * e;
      if (dy.size() != 0) dy(i, j) = S(2) * e / n;
    }
  return sum / n;
}

/// MSE over the valid steps of a time-major batch of `lengths.size()` sequences: column t*B + b
/// counts iff warmup <= t < lengths[b]. dL/dy is 0 on the other columns. `warmup` skips the first
/// steps of every sequence (a simulation-error loss from an unknown initial state; the official
/// EMPS protocol skips 20 samples).
template <class S>
S masked_mse_loss(ConstMatRef<S> y, ConstMatRef<S> target, std::span<const Index> lengths, MatRef<S> dy,
                  Index warmup = 0) {
  check_shape(target.rows(), target.cols(), y.rows(), y.cols(), "masked_mse_loss target");
  const auto B = static_cast<Index>(lengths.size());
  check(B > 0 && y.cols() % B == 0, "masked_mse_loss: ", y.cols(), " columns are not a whole number of steps of ", B,
        " sequences");
  const Index T = y.cols() / B;
  check(warmup >= 0, "masked_mse_loss: warm-up must be >= 0 steps, got ", warmup);
  Index valid = 0;
  for (Index b = 0; b < B; ++b) {
    const Index len = lengths[static_cast<std::size_t>(b)];
    check(len >= 0 && len <= T, "masked_mse_loss: length of sequence ", b, " is ", len, ", batch has ", T, " steps");
    valid += std::max<Index>(0, len - warmup);
  }
  check(valid > 0, "masked_mse_loss: no step counts (every sequence is no longer than the warm-up of ", warmup,
        " steps)");
  if (dy.size() != 0) check_shape(dy.rows(), dy.cols(), y.rows(), y.cols(), "masked_mse_loss dL/dy");
  const S n = static_cast<S>(valid * y.rows());
  S sum = 0;
  for (Index t = 0; t < T; ++t)
    for (Index b = 0; b < B; ++b) {
      const Index j = t * B + b;
      const bool in = t >= warmup && t < lengths[static_cast<std::size_t>(b)];
      for (Index i = 0; i < y.rows(); ++i) {
        const S e = in ? y(i, j) - target(i, j) : S(0);
        sum += e * e;
        if (dy.size() != 0) dy(i, j) = S(2) * e / n;
      }
    }
  return sum / n;
}

/// lambda * ||params||^2 over trainable entries (mask 1); adds its gradient into `grads`.
template <class S>
S l2_penalty(const VectorX<S>& params, S lambda, VectorX<S>& grads, const VectorX<S>* mask = nullptr) {
  check_size(grads.size(), params.size(), "l2_penalty gradient");
  if (mask != nullptr) check_size(mask->size(), params.size(), "l2_penalty mask");
  S sum = 0;
  for (Index k = 0; k < params.size(); ++k) {
    const S m = mask != nullptr ? (*mask)(k) : S(1);
    sum += m * params(k) * params(k);
    grads(k) += S(2) * lambda * m * params(k);
  }
  return lambda * sum;
}

/// Root-mean-square error over all entries.
template <class S>
double rmse(ConstMatRef<S> y, ConstMatRef<S> target) {
  check_shape(target.rows(), target.cols(), y.rows(), y.cols(), "rmse target");
  check(y.size() > 0, "rmse: empty input");
  return std::sqrt((y - target).template cast<double>().squaredNorm() / static_cast<double>(y.size()));
}

/// dynoNet's fit index 100 (1 - ||y - y_hat|| / ||y - mean(y)||) in percent, per output row and
/// averaged over rows (dynoNet's own metric is only correct for one channel).
template <class S>
double fit_index(ConstMatRef<S> y_hat, ConstMatRef<S> y) {
  check_shape(y_hat.rows(), y_hat.cols(), y.rows(), y.cols(), "fit_index prediction");
  check(y.cols() > 1, "fit_index: need at least two samples");
  double total = 0.0;
  for (Index i = 0; i < y.rows(); ++i) {
    const auto yr = y.row(i).template cast<double>();
    const double mean = yr.mean();
    const double den = (yr.array() - mean).matrix().norm();
    check(den > 0, "fit_index: output row ", i, " is constant");
    total += 100.0 * (1.0 - (yr - y_hat.row(i).template cast<double>()).norm() / den);
  }
  return total / static_cast<double>(y.rows());
}

}  // namespace motiongen::nn
