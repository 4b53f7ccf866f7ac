// Feedback composite: an LTI block in a loop with a static nonlinearity in the return path,
//   e[t] = u[t] - F(y[t]),   y = G e,
// the structure of a Duffing-type system (y'' + c y' + k y + k3 y^3 = u is y = G(u - k3 y^3) with
// G the linear oscillator), which a feed-forward Wiener-Hammerstein chain cannot represent.
// dynoNet has no such block.
//
// G (in -> out channels) must delay its input by at least one step (n_k >= 1), so y[t] depends on
// e only up to t - 1 and the loop is computed step by step: y[t] from G's recursion, then F on
// y[t], then e[t]. F (out -> in) is any Layer applied to one time step of the batch (its
// workspace is per step). Both start at rest: y = e = 0 before t = 0.
//
// Parameters: G's coefficient slice (Lti's layout), then F's. Backward is back-propagation
// through time, one reverse pass:
//   ge_i[t]  = sum_{o,k} b_oik z_oi[t + k + n_k]             (dL/de[t]; only later z, as n_k >= 1)
//   gy[t]    = dL/dy[t] - J_F(y[t])^T ge[t]                   (F's backward at step t)
//   z_oi[t]  = gy_o[t] - sum_j a_oij z_oi[t + j]              (each pair's reverse all-pole filter)
// then dL/db_oik = sum_t z_oi[t] e_i[t-k-n_k], dL/da_oij = -sum_t z_oi[t] y_oi[t-j], dL/du = ge.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "motiongen/nn/layer.hpp"
#include "motiongen/nn/lti.hpp"

namespace motiongen::nn {

template <Layer F>
class Feedback {
 public:
  using Scalar = typename F::Scalar;
  using S = Scalar;

  struct Workspace {
    Index steps = 0, batch = 0;
    MatrixX<S> e;       // in x (T*B): the loop input u - F(y)
    MatrixX<S> y;       // out x (T*B): the output
    MatrixX<S> f;       // in x (T*B): F(y)
    MatrixX<S> ypair;   // (O*I) x (T*B): each pair's own response (its recursion and da)
    MatrixX<S> z;       // (O*I) x (T*B): each pair's adjoint
    MatrixX<S> ge;      // in x (T*B): dL/de
    MatrixX<S> gy;      // out x B: dL/dy at the current step
    MatrixX<S> mge;     // in x B: -dL/de at the current step (F's output gradient)
    std::vector<typename F::Workspace> fws;  // F's workspace per step
    bool has_forward = false;
  };

  Feedback(Lti<S> g, F f) : g_(std::move(g)), f_(std::move(f)) {
    check(g_.n_k() >= 1, "Feedback: the loop needs at least one step of delay in G (n_k >= 1), got n_k = ", g_.n_k());
    check(g_.initial_state() == InitialState::kRest, "Feedback: G must start at rest (the loop has no steady state)");
    check(f_.input_size() == g_.output_size() && f_.output_size() == g_.input_size(), "Feedback: F must map G's ",
          g_.output_size(), " outputs back to its ", g_.input_size(), " inputs, got ", f_.input_size(), " -> ",
          f_.output_size());
  }

  [[nodiscard]] Index input_size() const { return g_.input_size(); }
  [[nodiscard]] Index output_size() const { return g_.output_size(); }
  [[nodiscard]] Index param_size() const { return g_.param_size() + f_.param_size(); }
  [[nodiscard]] const Lti<S>& g() const { return g_; }
  [[nodiscard]] const F& f() const { return f_; }
  [[nodiscard]] std::string describe() const {
    return motiongen::detail::concat("Feedback(", g_.describe(), ",", f_.describe(), ")");
  }

  [[nodiscard]] Workspace make_workspace(Shape s) const {
    const Index n = s.cols(), I = g_.input_size(), O = g_.output_size();
    Workspace ws;
    ws.steps = s.steps;
    ws.batch = s.batch;
    ws.e.resize(I, n);
    ws.y.resize(O, n);
    ws.f.resize(I, n);
    ws.ypair.resize(O * I, n);
    ws.z.resize(O * I, n);
    ws.ge.resize(I, n);
    ws.gy.resize(O, s.batch);
    ws.mge.resize(I, s.batch);
    ws.fws.reserve(static_cast<std::size_t>(s.steps));
    for (Index t = 0; t < s.steps; ++t) ws.fws.push_back(f_.make_workspace(Shape{1, s.batch}));
    return ws;
  }
  // In place for at most the steps and batch the workspace was made for (each step's F too).
  [[nodiscard]] bool fits(const Workspace& ws, Shape s) const {
    return s.batch <= ws.gy.cols() && detail::steps_fit(f_, ws.fws, s);
  }
  void reshape(Workspace& ws, Shape s) const {
    ws.steps = s.steps;
    ws.batch = s.batch;
    ws.has_forward = false;
    detail::reshape_steps(f_, ws.fws, s);
  }

  void init(ParamsOut<S> p, Rng& rng) const {
    check_size(p.size(), param_size(), "Feedback::init parameter slice");
    g_.init(p.head(g_.param_size()), rng);
    f_.init(p.tail(f_.param_size()), rng);
  }
  void trainable(ParamsOut<S> m) const {
    check_size(m.size(), param_size(), "Feedback::trainable mask");
    g_.trainable(m.head(g_.param_size()));
    f_.trainable(m.tail(f_.param_size()));
  }
  template <class V>
  void visit(Index offset, V&& v) const {
    for_each_leaf(g_, offset, v);
    for_each_leaf(f_, offset + g_.param_size(), v);
  }

  void forward(ParamsIn<S> p, ConstMatRef<S> u, MatRef<S> y, Workspace& ws) const {
    const Index T = ws.steps, B = ws.batch, I = g_.input_size(), O = g_.output_size();
    detail::check_forward<S>("Feedback", I, O, param_size(), T * B, p, u, y);
    const S* c = g_.coefficients(p.head(g_.param_size()));
    const auto pf = p.tail(f_.param_size());
    const Index nb = g_.n_b(), na = g_.n_a(), nk = g_.n_k();
    for (Index t = 0; t < T; ++t) {
      auto yt = ws.y.middleCols(t * B, B);
      yt.setZero();
      for (Index o = 0; o < O; ++o)
        for (Index i = 0; i < I; ++i) {
          const Index pr = o * I + i;
          for (Index b = 0; b < B; ++b) {
            S v = 0;
            for (Index k = 0; k < nb && t - k - nk >= 0; ++k) v += c[g_.b_index(o, i, k)] * ws.e(i, (t - k - nk) * B + b);
            for (Index j = 1; j <= na && t - j >= 0; ++j) v -= c[g_.a_index(o, i, j - 1)] * ws.ypair(pr, (t - j) * B + b);
            ws.ypair(pr, t * B + b) = v;
            yt(o, b) += v;
          }
        }
      auto ft = ws.f.middleCols(t * B, B);
      f_.forward(pf, yt, ft, ws.fws[static_cast<std::size_t>(t)]);
      ws.e.middleCols(t * B, B) = u.middleCols(t * B, B) - ft;
    }
    y = ws.y.leftCols(T * B);
    ws.has_forward = true;
  }

  void backward(ParamsIn<S> p, Workspace& ws, ConstMatRef<S> dy, MatRef<S> dx, Index dx_row, ParamsOut<S> dp) const {
    const Index T = ws.steps, B = ws.batch, I = g_.input_size(), O = g_.output_size();
    detail::check_backward<S>("Feedback", I, O, param_size(), T * B, p, dy, dx, dx_row, dp);
    check(ws.has_forward, "Feedback::backward: no forward pass recorded in this workspace");
    const S* c = g_.coefficients(p.head(g_.param_size()));
    const auto pf = p.tail(f_.param_size());
    const bool want_p = dp.size() != 0;
    const Index nb = g_.n_b(), na = g_.n_a(), nk = g_.n_k();
    auto dpf = want_p ? ParamsOut<S>(dp.tail(f_.param_size())) : ParamsOut<S>(no_param_grad<S>());
    for (Index t = T - 1; t >= 0; --t) {
      // dL/de[t] from the pairs' later adjoints.
      auto get = ws.ge.middleCols(t * B, B);
      get.setZero();
      for (Index o = 0; o < O; ++o)
        for (Index i = 0; i < I; ++i)
          for (Index k = 0; k < nb && t + k + nk < T; ++k) {
            const S bk = c[g_.b_index(o, i, k)];
            get.row(i) += bk * ws.z.row(o * I + i).segment((t + k + nk) * B, B);
          }
      // Through F: e = u - F(y), so dL/dF = -dL/de.
      auto mge = ws.mge.leftCols(B);
      auto gy = ws.gy.leftCols(B);
      mge = -get;
      auto& fw = ws.fws[static_cast<std::size_t>(t)];
      f_.backward(pf, fw, mge, gy, 0, dpf);
      gy += dy.middleCols(t * B, B);
      for (Index o = 0; o < O; ++o)
        for (Index i = 0; i < I; ++i) {
          const Index pr = o * I + i;
          for (Index b = 0; b < B; ++b) {
            S v = gy(o, b);
            for (Index j = 1; j <= na && t + j < T; ++j) v -= c[g_.a_index(o, i, j - 1)] * ws.z(pr, (t + j) * B + b);
            ws.z(pr, t * B + b) = v;
          }
        }
    }
    if (want_p && g_.param_size() > 0) {
      auto dg = dp.head(g_.param_size());
      for (Index o = 0; o < O; ++o)
        for (Index i = 0; i < I; ++i) {
          const Index pr = o * I + i;
          for (Index k = 0; k < nb; ++k) {
            const Index lag = k + nk;
            if (lag >= T) break;
            dg(g_.b_index(o, i, k)) +=
                ws.z.row(pr).segment(lag * B, (T - lag) * B).dot(ws.e.row(i).segment(0, (T - lag) * B));
          }
          for (Index j = 1; j <= na && j < T; ++j)
            dg(g_.a_index(o, i, j - 1)) -=
                ws.z.row(pr).segment(j * B, (T - j) * B).dot(ws.ypair.row(pr).segment(0, (T - j) * B));
        }
    }
    if (dx.size() != 0) dx = ws.ge.block(dx_row, 0, dx.rows(), T * B);
  }

 private:
  Lti<S> g_;
  F f_;
};

}  // namespace motiongen::nn
