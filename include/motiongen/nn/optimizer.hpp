// Optimizers on flat parameter vectors: SGD (with momentum), Adam (Kingma & Ba 2015, bias-
// corrected, optional L2 coupled into the gradient) and AdamW (Loshchilov & Hutter 2019,
// decoupled weight decay); gradient-norm clipping.
//
// Thesis ch. 2.5-2.6 trains with Adam (lr 1e-4 to 2e-4) on MSE + L2. The learning rate is an
// argument of every step, so schedules (schedule.hpp) are plain functions of a caller's counter.
// An optional trainable mask (Network::trainable_mask) keeps frozen parameters exactly fixed,
// also under weight decay. Steps allocate nothing.
#pragma once

#include <cmath>
#include <limits>

#include "motiongen/nn/layer.hpp"

namespace motiongen::nn {

/// clip_grad_norm's "no clipping": the norm is computed (and checked finite), grads untouched.
inline constexpr double kNoClip = std::numeric_limits<double>::infinity();

/// Scales `grads` so that its Euclidean norm is at most `max_norm` (kNoClip: never); returns the
/// norm before.
template <class S>
S clip_grad_norm(VectorX<S>& grads, S max_norm) {
  check(max_norm > S(0), "clip_grad_norm max_norm must be > 0 (kNoClip for none), got ", static_cast<double>(max_norm));
  const S norm = grads.norm();
  check(std::isfinite(static_cast<double>(norm)), "clip_grad_norm: gradient is not finite");
  if (norm > max_norm && std::isfinite(static_cast<double>(max_norm))) grads *= max_norm / norm;
  return norm;
}

namespace detail {
template <class S>
void check_step(const VectorX<S>& p, const VectorX<S>& g, const VectorX<S>* mask, Index n, double lr) {
  check(p.size() == n && g.size() == n, "optimizer: parameters (", p.size(), ") and gradient (", g.size(),
        ") must have the size the optimizer was made for (", n, ")");
  check(mask == nullptr || mask->size() == n, "optimizer: trainable mask has size ", mask ? mask->size() : 0,
        ", expected ", n);
  check(lr >= 0 && std::isfinite(lr), "optimizer: learning rate must be finite and >= 0, got ", lr);
}
}  // namespace detail

template <class S = double>
class Sgd {
 public:
  struct Options {
    double momentum = 0.0;
    double weight_decay = 0.0;  // L2 coupled into the gradient
  };
  explicit Sgd(Index n, Options opt = {}) : opt_(opt), velocity_(VectorX<S>::Zero(n)) {}

  void step(VectorX<S>& params, const VectorX<S>& grads, double lr, const VectorX<S>* mask = nullptr) {
    detail::check_step(params, grads, mask, velocity_.size(), lr);
    for (Index k = 0; k < params.size(); ++k) {
      if (mask != nullptr && (*mask)(k) == S(0)) continue;
      const S g = grads(k) + S(opt_.weight_decay) * params(k);
      velocity_(k) = S(opt_.momentum) * velocity_(k) + g;
      params(k) -= S(lr) * velocity_(k);
    }
  }
  void reset() { velocity_.setZero(); }

 private:
  Options opt_;
  VectorX<S> velocity_;
};

template <class S = double>
class Adam {
 public:
  struct Options {
    double beta1 = 0.9;
    double beta2 = 0.999;
    double eps = 1e-8;
    double weight_decay = 0.0;  // Adam: added to the gradient (L2); AdamW: decoupled
    bool decoupled = false;     // true = AdamW
  };

  explicit Adam(Index n, Options opt = {})
      : opt_(opt), m_(VectorX<S>::Zero(n)), v_(VectorX<S>::Zero(n)), g_(VectorX<S>::Zero(n)) {
    check(opt.beta1 >= 0 && opt.beta1 < 1 && opt.beta2 >= 0 && opt.beta2 < 1, "Adam: betas must lie in [0, 1), got ",
          opt.beta1, ", ", opt.beta2);
    check_positive(opt.eps, "Adam eps");
  }

  /// AdamW with decoupled weight decay `wd` (PyTorch's default 1e-2).
  static Adam adamw(Index n, double wd = 1e-2) {
    Options o;
    o.weight_decay = wd;
    o.decoupled = true;
    return Adam(n, o);
  }

  void step(VectorX<S>& params, const VectorX<S>& grads, double lr, const VectorX<S>* mask = nullptr) {
    detail::check_step(params, grads, mask, m_.size(), lr);
    ++t_;
    const double bc1 = 1.0 - std::pow(opt_.beta1, static_cast<double>(t_));
    const double bc2 = 1.0 - std::pow(opt_.beta2, static_cast<double>(t_));
    const S b1 = S(opt_.beta1), b2 = S(opt_.beta2), step = S(lr / bc1), sq = S(1.0 / std::sqrt(bc2));
    const S wd = S(opt_.weight_decay), eps = S(opt_.eps), decay = S(lr) * wd;
    // Whole-vector expressions (vectorized; the same arithmetic per element as the scalar form).
    auto p = params.array();
    auto m = m_.array();
    auto v = v_.array();
    if (opt_.decoupled) g_ = grads;
    else g_ = grads.array() + wd * p;
    const auto g = g_.array();
    if (mask == nullptr) {
      if (opt_.decoupled) p -= decay * p;
      m = b1 * m + (S(1) - b1) * g;
      v = b2 * v + ((S(1) - b2) * g) * g;
      p -= step * m / (v.sqrt() * sq + eps);
    } else {
      // Frozen entries keep their parameter and both moments.
      const auto on = mask->array() != S(0);
      if (opt_.decoupled) p = on.select(p - decay * p, p);
      m = on.select(b1 * m + (S(1) - b1) * g, m);
      v = on.select(b2 * v + ((S(1) - b2) * g) * g, v);
      p = on.select(p - step * m / (v.sqrt() * sq + eps), p);
    }
  }

  [[nodiscard]] long steps() const { return t_; }
  [[nodiscard]] const Options& options() const { return opt_; }
  void reset() {
    m_.setZero();
    v_.setZero();
    t_ = 0;
  }

  /// Moments and step count (checkpoints, nn/checkpoint.hpp).
  struct State {
    VectorX<S> m, v;
    long steps = 0;
    Options options;
  };
  [[nodiscard]] State state() const { return State{m_, v_, t_, opt_}; }
  /// Continues from a saved state; its size and options must be this optimizer's.
  void set_state(const State& st) {
    check(st.m.size() == m_.size() && st.v.size() == v_.size(), "Adam::set_state: moments of size ", st.m.size(),
          " and ", st.v.size(), ", the optimizer has ", m_.size(), " parameters");
    check(st.options.beta1 == opt_.beta1 && st.options.beta2 == opt_.beta2 && st.options.eps == opt_.eps &&
              st.options.weight_decay == opt_.weight_decay && st.options.decoupled == opt_.decoupled,
          "Adam::set_state: saved options (beta1 ", st.options.beta1, ", beta2 ", st.options.beta2, ", eps ",
          st.options.eps, ", weight decay ", st.options.weight_decay, st.options.decoupled ? " decoupled" : " coupled",
          ") differ from this optimizer's (", opt_.beta1, ", ", opt_.beta2, ", ", opt_.eps, ", ", opt_.weight_decay,
          opt_.decoupled ? " decoupled" : " coupled", ")");
    check(st.steps >= 0, "Adam::set_state: negative step count ", st.steps);
    check((st.m.array().isFinite()).all() && (st.v.array().isFinite() && st.v.array() >= S(0)).all(),
          "Adam::set_state: moments must be finite and the second moment >= 0");
    m_ = st.m;
    v_ = st.v;
    t_ = st.steps;
  }

 private:
  Options opt_;
  VectorX<S> m_, v_;
  VectorX<S> g_;  // the gradient with coupled L2 (scratch, sized once)
  long t_ = 0;
};

}  // namespace motiongen::nn
