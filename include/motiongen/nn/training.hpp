// Training utilities: seeded train/validation split, mini-batches over samples or sequences with
// a seeded shuffle, packing of ragged sequences into time-major batches, early stopping on the
// validation loss, and a one-line progress report.
//
// Thesis ch. 2.5-2.6: mini-batches of 24-48 samples (or trajectories), Adam, "until convergence"
// (here: early stopping). Everything stochastic takes an explicit Rng; same seed, same batches.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <span>
#include <string>
#include <vector>

#include "motiongen/nn/layer.hpp"

namespace motiongen::nn {

struct Split {
  std::vector<Index> train;
  std::vector<Index> validation;
};

/// Shuffles 0..n-1 with `rng` and puts round(val_fraction * n) indices into validation.
inline Split train_validation_split(Index n, double val_fraction, Rng& rng) {
  check(n > 0, "train_validation_split: need at least one sample, got ", n);
  check(val_fraction >= 0 && val_fraction < 1, "train_validation_split: val_fraction must lie in [0, 1), got ", val_fraction);
  std::vector<Index> idx(static_cast<std::size_t>(n));
  std::iota(idx.begin(), idx.end(), Index{0});
  rng.shuffle(idx.begin(), idx.end());
  const auto n_val = static_cast<std::size_t>(std::llround(val_fraction * static_cast<double>(n)));
  Split s;
  s.validation.assign(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(n_val));
  s.train.assign(idx.begin() + static_cast<std::ptrdiff_t>(n_val), idx.end());
  return s;
}

/// Mini-batches of indices: start_epoch(rng) reshuffles, next() hands out batches of
/// `batch_size` (the last one smaller unless drop_last). No allocation after construction.
class MiniBatches {
 public:
  MiniBatches(std::vector<Index> indices, Index batch_size, bool drop_last = false)
      : order_(std::move(indices)), batch_(batch_size), drop_last_(drop_last) {
    check(batch_size > 0, "MiniBatches: batch size must be positive, got ", batch_size);
    check(!order_.empty(), "MiniBatches: no indices");
  }
  void start_epoch(Rng& rng) {
    rng.shuffle(order_.begin(), order_.end());
    pos_ = 0;
  }
  /// The next batch, or an empty span at the end of the epoch.
  std::span<const Index> next() {
    const auto n = static_cast<Index>(order_.size());
    const Index left = n - pos_;
    if (left <= 0 || (drop_last_ && left < batch_)) return {};
    const Index take = std::min(batch_, left);
    std::span<const Index> s(order_.data() + pos_, static_cast<std::size_t>(take));
    pos_ += take;
    return s;
  }
  /// The current order (each start_epoch shuffles the previous one, so a resumed loop needs it).
  [[nodiscard]] const std::vector<Index>& order() const { return order_; }
  /// Restores a saved order: a permutation of this object's indices; the epoch restarts.
  void set_order(const std::vector<Index>& order) {
    std::vector<Index> a = order_, b = order;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    check(a == b, "MiniBatches::set_order: the saved order (", order.size(),
          " indices) is not a permutation of this object's ", order_.size(), " indices");
    order_ = order;
    pos_ = 0;
  }
  [[nodiscard]] Index batches_per_epoch() const {
    const auto n = static_cast<Index>(order_.size());
    return drop_last_ ? n / batch_ : (n + batch_ - 1) / batch_;
  }

 private:
  std::vector<Index> order_;
  Index batch_;
  bool drop_last_;
  Index pos_ = 0;
};

/// out(:, j) = data(:, idx[j]) for static samples (features x samples).
template <class S>
void gather_columns(ConstMatRef<S> data, std::span<const Index> idx, MatRef<S> out) {
  check(out.rows() == data.rows() && out.cols() == static_cast<Index>(idx.size()), "gather_columns: output is ",
        out.rows(), "x", out.cols(), ", expected ", data.rows(), "x", idx.size());
  for (std::size_t j = 0; j < idx.size(); ++j) {
    check(idx[j] >= 0 && idx[j] < data.cols(), "gather_columns: index ", idx[j], " outside 0..", data.cols() - 1);
    out.col(static_cast<Index>(j)) = data.col(idx[j]);
  }
}

/// Packs sequences seqs[idx[b]] (features x T_b each) into the time-major batch `out`
/// (features x (T*B), T = out.cols() / B), zero-padded after each sequence's end; writes the
/// lengths for masked_mse_loss.
template <class S>
void pack_sequences(const std::vector<MatrixX<S>>& seqs, std::span<const Index> idx, MatRef<S> out, std::span<Index> lengths) {
  const auto B = static_cast<Index>(idx.size());
  check(B > 0 && out.cols() % B == 0, "pack_sequences: ", out.cols(), " columns are not T * ", B, " sequences");
  check(static_cast<Index>(lengths.size()) == B, "pack_sequences: lengths has ", lengths.size(), " entries, expected ", B);
  const Index T = out.cols() / B;
  out.setZero();
  for (Index b = 0; b < B; ++b) {
    const Index k = idx[static_cast<std::size_t>(b)];
    check(k >= 0 && k < static_cast<Index>(seqs.size()), "pack_sequences: index ", k, " outside 0..", seqs.size() - 1);
    const MatrixX<S>& s = seqs[static_cast<std::size_t>(k)];
    check(s.rows() == out.rows(), "pack_sequences: sequence ", k, " has ", s.rows(), " features, expected ", out.rows());
    check(s.cols() <= T, "pack_sequences: sequence ", k, " has ", s.cols(), " steps, the batch only ", T);
    for (Index t = 0; t < s.cols(); ++t) out.col(t * B + b) = s.col(t);
    lengths[static_cast<std::size_t>(b)] = s.cols();
  }
}

/// Early stopping on the validation loss: update() returns true when the loss improved by more
/// than min_delta (keep those parameters); should_stop() after `patience` epochs without.
class EarlyStopping {
 public:
  explicit EarlyStopping(int patience, double min_delta = 0.0) : patience_(patience), min_delta_(min_delta) {
    check(patience >= 1, "EarlyStopping: patience must be >= 1, got ", patience);
  }
  bool update(double val_loss) {
    check(std::isfinite(val_loss), "EarlyStopping: validation loss is not finite (", val_loss, ")");
    ++epoch_;
    if (val_loss < best_ - min_delta_) {
      best_ = val_loss;
      best_epoch_ = epoch_;
      return true;
    }
    return false;
  }
  [[nodiscard]] bool should_stop() const { return epoch_ - best_epoch_ >= patience_; }
  [[nodiscard]] double best() const { return best_; }
  [[nodiscard]] int best_epoch() const { return best_epoch_; }
  [[nodiscard]] int epoch() const { return epoch_; }

  /// Progress so far (checkpoints); patience and min_delta stay the constructor's.
  struct State {
    double best = std::numeric_limits<double>::infinity();
    int epoch = 0, best_epoch = 0;
  };
  [[nodiscard]] State state() const { return {best_, epoch_, best_epoch_}; }
  void set_state(const State& st) {
    check(st.epoch >= 0 && st.best_epoch >= 0 && st.best_epoch <= st.epoch && !std::isnan(st.best),
          "EarlyStopping::set_state: inconsistent state (epoch ", st.epoch, ", best epoch ", st.best_epoch, ", best ",
          st.best, ")");
    best_ = st.best;
    epoch_ = st.epoch;
    best_epoch_ = st.best_epoch;
  }

 private:
  int patience_;
  double min_delta_;
  double best_ = std::numeric_limits<double>::infinity();
  int epoch_ = 0;
  int best_epoch_ = 0;
};

/// Wall-clock seconds since construction.
class Stopwatch {
 public:
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// "epoch   12/100  train 1.234e-03  val 2.345e-03  3.2 s, at most 23 s left" (val omitted when
/// NaN; with epochs = 0, no limit: "epoch   12  ...", no time left).
inline std::string progress_line(long epoch, long epochs, double train_loss, double val_loss, double seconds) {
  char buf[200];
  char total[32] = "";
  char left[48] = "";
  if (epochs > 0) {
    std::snprintf(total, sizeof total, "/%ld", epochs);
    // At the pace so far; early stopping can only end sooner.
    if (epoch > 0 && epoch < epochs)
      std::snprintf(left, sizeof left, ", at most %.0f s left",
                    seconds / static_cast<double>(epoch) * static_cast<double>(epochs - epoch));
  }
  if (std::isnan(val_loss))
    std::snprintf(buf, sizeof buf, "epoch %5ld%s  train %.4e  %.1f s%s", epoch, total, train_loss, seconds, left);
  else
    std::snprintf(buf, sizeof buf, "epoch %5ld%s  train %.4e  val %.4e  %.1f s%s", epoch, total, train_loss, val_loss,
                  seconds, left);
  return buf;
}

}  // namespace motiongen::nn
