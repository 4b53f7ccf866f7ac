// The diagonal Gaussian policy head: log-density, entropy, KL divergence and their gradients,
// per column of a batch, written out by hand (there is no autodiff in motiongen).
//
// For an action a ∈ Rⁿ with mean μ and log standard deviation ℓ (σ = e^ℓ):
//   log π(a)  = −½ Σ ((a − μ)/σ)² − Σ ℓ − ½ n log 2π
//   ∂/∂μ      = (a − μ)/σ²
//   ∂/∂ℓ      = ((a − μ)/σ)² − 1
//   H         = Σ ℓ + ½ n (1 + log 2π),           ∂H/∂ℓ = 1
//   KL(old‖new) = Σ ℓₙ − ℓₒ + (σₒ² + (μₒ − μₙ)²)/(2σₙ²) − ½   (closed form, as rl_games' policy_kl)
// PPO keeps the state-independent ℓ of thesis ch. 5.3 (a FreeVector beside the mean network).
#pragma once

#include <cmath>
#include <numbers>

#include "motiongen/core/types.hpp"

namespace motiongen::rl::gaussian {

inline constexpr double kLog2Pi = 1.8378770664093454836;  // log(2π)

template <class A, class M, class L>
double log_prob(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<M>& mu, const Eigen::MatrixBase<L>& log_std) {
  double s = 0.0;
  for (Index i = 0; i < a.size(); ++i) {
    const double ls = static_cast<double>(log_std[i]);
    const double z = (static_cast<double>(a[i]) - static_cast<double>(mu[i])) * std::exp(-ls);
    s += -0.5 * z * z - ls;
  }
  return s - 0.5 * static_cast<double>(a.size()) * kLog2Pi;
}

template <class L>
double entropy(const Eigen::MatrixBase<L>& log_std) {
  return log_std.template cast<double>().sum() + 0.5 * static_cast<double>(log_std.size()) * (1.0 + kLog2Pi);
}

template <class M0, class L0, class M1, class L1>
double kl(const Eigen::MatrixBase<M0>& mu_old, const Eigen::MatrixBase<L0>& ls_old, const Eigen::MatrixBase<M1>& mu_new,
          const Eigen::MatrixBase<L1>& ls_new) {
  double s = 0.0;
  for (Index i = 0; i < mu_old.size(); ++i) {
    const double lo = static_cast<double>(ls_old[i]), ln = static_cast<double>(ls_new[i]);
    const double d = static_cast<double>(mu_old[i]) - static_cast<double>(mu_new[i]);
    s += ln - lo + (std::exp(2 * lo) + d * d) / (2 * std::exp(2 * ln)) - 0.5;
  }
  return s;
}

/// Adds c · ∂log π/∂μ and c · ∂log π/∂ℓ into d_mu and d_log_std.
template <class A, class M, class L, class DM, class DL>
void add_log_prob_grad(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<M>& mu, const Eigen::MatrixBase<L>& log_std,
                       double c, Eigen::MatrixBase<DM> const& d_mu_const, Eigen::MatrixBase<DL> const& d_ls_const) {
  auto& d_mu = const_cast<Eigen::MatrixBase<DM>&>(d_mu_const);
  auto& d_ls = const_cast<Eigen::MatrixBase<DL>&>(d_ls_const);
  using S = typename DM::Scalar;
  for (Index i = 0; i < a.size(); ++i) {
    const double inv_var = std::exp(-2.0 * static_cast<double>(log_std[i]));
    const double diff = static_cast<double>(a[i]) - static_cast<double>(mu[i]);
    d_mu[i] += static_cast<S>(c * diff * inv_var);
    d_ls[i] += static_cast<S>(c * (diff * diff * inv_var - 1.0));
  }
}

}  // namespace motiongen::rl::gaussian
