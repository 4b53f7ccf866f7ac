// A feedback structure where feed-forward block models stall: a simulated Duffing oscillator
// (issue 12). The system, written here (no dataset), is a hardening spring in a loop:
//   x'' + 2 zeta w x' + w^2 x + k3 x^3 = w^2 u,    y = x,
// that is y = G(u - (k3 / w^2) y^3) with G the linear oscillator: an LTI block with the cubic in
// its return path. Three models of about the same size are fitted by simulation error on the same
// record and scored on a second record with another input realization:
//   linear     G(1->1, n_b = 3, n_a = 2, n_k = 1)
//   WH         G(1->8, 2nd order, n_k = 1) -> F(8->16->8, tanh) -> G(8->1, 2nd order)   (dynoNet's shape)
//   feedback   y = G(u - F(y)): G(1->1, n_b = 2, n_a = 2, n_k = 1), F(1->16->1, tanh)   (nn/feedback.hpp)
// Input: Gaussian noise through a 2nd-order low-pass (1 Hz), zero-order hold at Ts = 0.05 s; RK4
// with 20 sub-steps per sample. Data are standardized by the training record's std.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/plot.hpp"
#include "motiongen/nn/activation.hpp"
#include "motiongen/nn/feedback.hpp"
#include "motiongen/nn/linear.hpp"
#include "motiongen/nn/loss.hpp"
#include "motiongen/nn/lti.hpp"
#include "motiongen/nn/network.hpp"
#include "motiongen/nn/optimizer.hpp"
#include "motiongen/nn/training.hpp"

namespace {

using namespace motiongen;
using namespace motiongen::nn;
namespace fs = std::filesystem;
using S = double;

struct Duffing {
  double w = 2.0 * M_PI * 0.7, zeta = 0.15, k3 = 15.0, ts = 0.05;
  int substeps = 20;
};

// Band-limited input: white noise through two first-order low-passes at `cutoff_hz`, scaled to `std`.
std::vector<double> input_signal(Index n, double ts, double cutoff_hz, double std, Rng& rng) {
  const double alpha = 1.0 - std::exp(-2.0 * M_PI * cutoff_hz * ts);
  std::vector<double> u(static_cast<std::size_t>(n));
  double s1 = 0.0, s2 = 0.0;
  for (auto& v : u) {
    s1 += alpha * (rng.normal() - s1);
    s2 += alpha * (s1 - s2);
    v = s2;
  }
  double m = 0.0, q = 0.0;
  for (double v : u) m += v;
  m /= static_cast<double>(n);
  for (double v : u) q += (v - m) * (v - m);
  const double sd = std::sqrt(q / static_cast<double>(n));
  for (auto& v : u) v = (v - m) / sd * std;
  return u;
}

std::vector<double> simulate_duffing(const Duffing& d, const std::vector<double>& u) {
  std::vector<double> y(u.size());
  double x = 0.0, v = 0.0;
  const double h = d.ts / d.substeps;
  for (std::size_t k = 0; k < u.size(); ++k) {
    y[k] = x;  // sampled before the input of step k acts: the model's one step of delay
    auto f = [&](double xx, double vv) { return -2.0 * d.zeta * d.w * vv - d.w * d.w * xx - d.k3 * xx * xx * xx + d.w * d.w * u[k]; };
    for (int s = 0; s < d.substeps; ++s) {
      const double k1x = v, k1v = f(x, v);
      const double k2x = v + 0.5 * h * k1v, k2v = f(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
      const double k3x = v + 0.5 * h * k2v, k3v = f(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
      const double k4x = v + h * k3v, k4v = f(x + h * k3x, v + h * k3v);
      x += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
      v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  return y;
}

MatrixX<S> row(const std::vector<double>& v, double scale) {
  MatrixX<S> m(1, static_cast<Index>(v.size()));
  for (std::size_t k = 0; k < v.size(); ++k) m(0, static_cast<Index>(k)) = v[k] / scale;
  return m;
}

struct Fit {
  std::string name;
  Index params = 0;
  double seconds = 0, fit_train = 0, fit_test = 0, rmse_test = 0;
  std::vector<double> loss;
  MatrixX<S> y_test;
};

template <class L>
Fit fit_model(const std::string& name, L layer, const MatrixX<S>& u, const MatrixX<S>& y, const MatrixX<S>& ut,
              const MatrixX<S>& yt, double y_scale, long iters, double lr, std::uint64_t seed, bool progress) {
  Network net(std::move(layer));
  Rng rng(seed);
  net.init(rng);
  const Shape s{u.cols(), 1}, st{ut.cols(), 1};
  auto ws = net.make_workspace(s);
  MatrixX<S> yh(1, s.cols()), dy(1, s.cols());
  Adam<S> adam(net.param_size());
  Fit r;
  r.name = name;
  r.params = net.param_size();
  Stopwatch sw;
  for (long it = 0; it < iters; ++it) {
    net.forward(u, yh, ws);
    const double loss = mse_loss<S>(yh, y, dy);
    check(std::isfinite(loss), name, ": the simulation diverged at iteration ", it, " (loss ", loss, ")");
    r.loss.push_back(loss);
    net.zero_grad();
    net.backward(ws, dy);
    clip_grad_norm(net.grads(), 1.0);
    adam.step(net.params(), net.grads(), it < iters * 4 / 5 ? lr : 0.2 * lr);
    if (progress && iters >= 10 && (it + 1) % (iters / 10) == 0)
      std::printf("  %-9s %s\n", name.c_str(), progress_line(it + 1, iters, loss, std::nan(""), sw.seconds()).c_str());
  }
  r.seconds = sw.seconds();
  net.forward(u, yh, ws);
  r.fit_train = fit_index<S>(yh, y);
  auto wst = net.make_workspace(st);
  r.y_test.resize(1, st.cols());
  net.forward(ut, r.y_test, wst);
  r.fit_test = fit_index<S>(r.y_test, yt);
  r.rmse_test = rmse<S>(r.y_test, yt) * y_scale;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const auto opt = examples::parse_options(
      argc, argv, "duffing_feedback",
      "A simulated Duffing oscillator (a cubic spring in a loop) fitted by a linear model, a feed-forward\n"
      "Wiener-Hammerstein model and the feedback composite y = G(u - F(y)); fit on an unseen record.",
      {{"iters", "Adam iterations per model (default: full 10000, quick 2000, smoke 30)", ""},
       {"lr", "Adam learning rate (the last fifth of the iterations at a fifth of it)", "1e-2"}});
  try {
    const long iters = opt.extra.at("iters").empty() ? opt.pick(10000L, 2000L, 30L) : std::stol(opt.extra.at("iters"));
    const double lr = std::stod(opt.extra.at("lr"));
    check(iters >= 1 && lr > 0, "--iters and --lr must be positive");
    const Index n_train = opt.pick<Index>(3000, 3000, 400), n_test = opt.pick<Index>(1500, 1500, 200);
    const Duffing d;
    Rng rng(opt.seed);
    Rng r_train = rng.split(1), r_test = rng.split(2);
    const auto u_tr = input_signal(n_train, d.ts, 1.0, 1.0, r_train), u_te = input_signal(n_test, d.ts, 1.0, 1.0, r_test);
    const auto y_tr = simulate_duffing(d, u_tr), y_te = simulate_duffing(d, u_te);
    double ys = 0.0;
    for (double v : y_tr) ys += v * v;
    ys = std::sqrt(ys / static_cast<double>(y_tr.size()));
    const MatrixX<S> u = row(u_tr, 1.0), y = row(y_tr, ys), ut = row(u_te, 1.0), yt = row(y_te, ys);
    std::printf("Simulated Duffing oscillator (w = %.2f rad/s, zeta = %.2f, k3 = %.0f, Ts = %.2f s): %ld training and %ld "
                "test samples, output RMS %.3f\n",
                d.w, d.zeta, d.k3, d.ts, static_cast<long>(n_train), static_cast<long>(n_test), ys);

    std::vector<Fit> fits;
    const bool progress = isatty(fileno(stdout)) != 0;
    fits.push_back(fit_model("linear", Lti<S>(1, 1, 3, 2, 1), u, y, ut, yt, ys, iters, lr, opt.seed, progress));
    fits.push_back(fit_model("WH",
                             Sequential(Lti<S>(1, 8, 2, 2, 1), Linear<S>(8, 16), Tanh<S>(16), Linear<S>(16, 8),
                                        Lti<S>(8, 1, 2, 2)),
                             u, y, ut, yt, ys, iters, lr, opt.seed, progress));
    fits.push_back(fit_model("feedback",
                             Feedback(Lti<S>(1, 1, 2, 2, 1),
                                      Sequential(Linear<S>(1, 16), Tanh<S>(16), Linear<S>::normal(16, 1, 1e-3))),
                             u, y, ut, yt, ys, iters, lr, opt.seed, progress));

    std::printf("\n| model | params | iterations | train time [s] | fit train [%%] | fit test [%%] | RMSE test |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    nlohmann::json j;
    j["example"] = "duffing_feedback";
    j["mode"] = examples::to_string(opt.mode);
    j["seed"] = opt.seed;
    j["iterations"] = iters;
    j["system"] = {{"w", d.w}, {"zeta", d.zeta}, {"k3", d.k3}, {"ts", d.ts}, {"simulated", true}};
    for (const auto& f : fits) {
      std::printf("| %s | %ld | %ld | %.1f | %.1f | %.1f | %.4f |\n", f.name.c_str(), static_cast<long>(f.params), iters,
                  f.seconds, f.fit_train, f.fit_test, f.rmse_test);
      j["models"][f.name] = {{"params", f.params}, {"seconds", f.seconds}, {"fit_train", f.fit_train},
                             {"fit_test", f.fit_test}, {"rmse_test", f.rmse_test}};
    }
    fs::create_directories(opt.out);
    std::ofstream(opt.out / "summary.json") << j.dump(2) << "\n";
    std::ofstream test(opt.out / "duffing_test.csv");
    test << "k,t_s,u,y,linear,WH,feedback\n";
    for (Index k = 0; k < yt.cols(); ++k) {
      test << k << ',' << static_cast<double>(k) * d.ts << ',' << ut(0, k) << ',' << yt(0, k) * ys;
      for (const auto& f : fits) test << ',' << f.y_test(0, k) * ys;
      test << '\n';
    }
    std::ofstream loss(opt.out / "duffing_loss.csv");
    loss << "iteration,linear,WH,feedback\n";
    for (long it = 0; it < iters; ++it) {
      loss << it + 1;
      for (const auto& f : fits) loss << ',' << f.loss[static_cast<std::size_t>(it)];
      loss << '\n';
    }
    test.close();
    loss.close();
    // Every model must have learned something (its loss fell), and every figure must be finite.
    bool ok = true;
    for (const auto& f : fits)
      ok = ok && std::isfinite(f.fit_test) && std::isfinite(f.rmse_test) && f.loss.back() < f.loss.front();
    const bool figures = examples::run_plot_script("nn/plot_duffing_feedback.py", opt.out);
    std::printf("wrote %s (summary.json, duffing_test.csv, duffing_loss.csv, figures)%s\n", opt.out.string().c_str(),
                ok ? "" : "; CHECK FAILED: a model did not learn");
    return ok && figures ? 0 : 1;
  } catch (const Error& e) {
    std::cerr << "duffing_feedback: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
