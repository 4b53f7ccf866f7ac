// RunningMeanStd: per-entry running mean and variance of a stream of vectors, merged batch by
// batch with the parallel-variance formula (Chan, Golub & LeVeque 1979), in double whatever the
// networks' scalar, as rl_games keeps its statistics (rl-notes.md sec. 3.2).
//
// PPO normalizes observations with it ((x − mean) / sqrt(var + eps), clamped to ±clip) and its
// value targets (the critic learns returns in normalized units). A policy saved for deployment
// carries a frozen copy (rl/policy.hpp): the same statistics give the same actions.
#pragma once

#include <algorithm>
#include <cmath>

#include "motiongen/core/error.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::rl {

class RunningMeanStd {
 public:
  struct Options {
    double eps = 1e-5;   // added to the variance before the square root
    double clip = 5.0;   // normalized values are clamped to [-clip, clip] (rl_games' default)
  };

  explicit RunningMeanStd(Index n = 1) : RunningMeanStd(n, Options{}) {}
  RunningMeanStd(Index n, Options opt)
      : opt_(opt), mean_(Eigen::VectorXd::Zero(n)), var_(Eigen::VectorXd::Ones(n)) {
    check(n >= 1, "RunningMeanStd: size must be at least 1, got ", n);
    check(opt.eps > 0 && std::isfinite(opt.eps), "RunningMeanStd: eps must be positive and finite, got ", opt.eps);
    check(opt.clip > 0, "RunningMeanStd: clip must be positive (infinity for none), got ", opt.clip);
  }

  [[nodiscard]] Index size() const { return mean_.size(); }
  [[nodiscard]] const Eigen::VectorXd& mean() const { return mean_; }
  [[nodiscard]] const Eigen::VectorXd& var() const { return var_; }
  [[nodiscard]] double count() const { return count_; }
  [[nodiscard]] const Options& options() const { return opt_; }

  /// Merges a batch whose columns are samples (size() rows, at least one column).
  void update(const Eigen::Ref<const Eigen::MatrixXd>& batch) {
    check(batch.rows() == size(), "RunningMeanStd::update: batch has ", batch.rows(), " rows, expected ", size());
    check(batch.cols() >= 1, "RunningMeanStd::update: empty batch");
    check(batch.allFinite(), "RunningMeanStd::update: the batch holds a non-finite value");
    const double bc = static_cast<double>(batch.cols());
    const double total = count_ + bc;
    for (Index i = 0; i < size(); ++i) {
      const double bm = batch.row(i).mean();
      const double bv = (batch.row(i).array() - bm).square().sum() / bc;
      const double delta = bm - mean_[i];
      const double m2 = var_[i] * count_ + bv * bc + delta * delta * count_ * bc / total;
      mean_[i] += delta * bc / total;
      var_[i] = m2 / total;
    }
    count_ = total;
  }

  /// out = clamp((x − mean) / sqrt(var + eps), ±clip), columnwise; any scalar type for out.
  template <class In, class Out>
  void normalize(const Eigen::MatrixBase<In>& x, Eigen::MatrixBase<Out> const& out_const) const {
    auto& out = const_cast<Eigen::MatrixBase<Out>&>(out_const);
    check(x.rows() == size() && out.rows() == size() && out.cols() == x.cols(),
          "RunningMeanStd::normalize: sizes ", x.rows(), "x", x.cols(), " -> ", out.rows(), "x", out.cols(),
          ", statistics of size ", size());
    using S = typename Out::Scalar;
    for (Index j = 0; j < x.cols(); ++j)
      for (Index i = 0; i < size(); ++i) {
        const double z = (static_cast<double>(x(i, j)) - mean_[i]) / std::sqrt(var_[i] + opt_.eps);
        out(i, j) = static_cast<S>(std::clamp(z, -opt_.clip, opt_.clip));
      }
  }

  /// The inverse without the clamp: x = z · sqrt(var + eps) + mean (a normalized value back).
  [[nodiscard]] double denormalize(double z, Index i = 0) const { return z * std::sqrt(var_[i] + opt_.eps) + mean_[i]; }
  [[nodiscard]] double normalize_one(double x, Index i = 0) const { return (x - mean_[i]) / std::sqrt(var_[i] + opt_.eps); }

  /// Restores statistics saved with mean(), var() and count() (policy files, checkpoints).
  void set(const Eigen::VectorXd& mean, const Eigen::VectorXd& var, double count) {
    check_size(mean.size(), size(), "RunningMeanStd::set mean");
    check_size(var.size(), size(), "RunningMeanStd::set var");
    check(mean.allFinite() && var.allFinite() && (var.array() >= 0).all() && count >= 0 && std::isfinite(count),
          "RunningMeanStd::set: statistics must be finite with var >= 0 and count >= 0");
    mean_ = mean;
    var_ = var;
    count_ = count;
  }

 private:
  Options opt_;
  Eigen::VectorXd mean_, var_;
  double count_ = 0.0;
};

}  // namespace motiongen::rl
