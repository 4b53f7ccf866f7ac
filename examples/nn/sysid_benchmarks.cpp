// Validation of motiongen::nn on real measured system-identification benchmarks (issue 6):
// dynoNet's paper architectures (Forgione & Piga 2021) built from motiongen's layers, trained with
// Adam on the simulation-error MSE, scored on the official test splits beside dynoNet's figures.
//
//   EMPS            G(1->20, 3rd order: n_b=4, n_a=3, n_k=1) -> F(20->20 tanh->1) -> integrator
//                   test: RMSE in mm from sample 20 of DATA_EMPS_PULSES (official), fit %
//   Bouc-Wen        G(1->8, 3rd) -> F(8->20->4) -> G(4->4, 3rd) -> F(4->20->1)  +  G(1->1, 2nd)
//                   trained on the 5 periods of train.h5 as a batch of 5 sequences (first 300
//                   steps of each excluded: the model starts at rest); the test multisine is one
//                   steady-state period, so it is simulated twice and the second period is scored
//   Cascaded tanks  Wiener-Hammerstein G(1->4) -> F(4->20->4) -> G(4->1), steady-state initial
//                   state (the records start from an unknown steady level); the last quarter of
//                   the estimation record is a validation window for early stopping (the set is
//                   small and overfits); RMSE from sample 5 (Beintema's loader)
// The data stay outside the repository: --data DIR (or $MOTIONGEN_DATA_DIR); a missing folder
// exits with code 77 so ctest reports SKIPPED.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/plot.hpp"
#include "motiongen/core/parallel.hpp"
#include "motiongen/nn/loss.hpp"
#include "motiongen/nn/models.hpp"
#include "motiongen/nn/network.hpp"
#include "motiongen/nn/optimizer.hpp"
#include "motiongen/nn/standardize.hpp"
#include "motiongen/nn/training.hpp"
#include "sysid/data.hpp"

namespace {

using namespace motiongen;
using namespace motiongen::nn;
namespace fs = std::filesystem;
namespace sysid = motiongen::examples::sysid;
double g_lr_override = 0.0;  // --lr
std::string g_emps_model = "paper";  // --emps-model
std::string g_bw_model = "batched";  // --bw-model
bool g_float = false;                // --float (dynoNet's EMPS protocol in float32, as dynoNet trains)
std::string g_init_params;           // --init-params (dynoNet's protocols: start from these parameters)
int g_shards = 1, g_threads = 1;     // --shards, --threads (data-parallel training of a batch)
using S = double;  // EMPS's 24,841 steps through an integrator: double, as the issue asks

MatrixX<S> row_of(const std::vector<double>& v, std::size_t n = 0) {
  if (n == 0) n = v.size();
  MatrixX<S> m(1, static_cast<Index>(n));
  for (std::size_t k = 0; k < n; ++k) m(0, static_cast<Index>(k)) = v[k];
  return m;
}

/// Initializes a dynoNet-protocol model from `opt.seed`, or, with --init-params, from the file's
/// parameter vector (a CSV with one column `value`, in Network::params() order: each block's
/// parameters in turn, an LTI block's b[o][i][k] then a[o][i][j], a Linear block's W column-major
/// then b), such as examples/nn/export_dynonet_init.py writes from dynoNet's own random draws.
template <class Net>
void init_network(Net& net, std::uint64_t seed) {
  Rng rng(seed);
  net.init(rng);
  if (g_init_params.empty()) return;
  const fs::path p = g_init_params;
  const auto& v = sysid::column(sysid::read_csv(p), "value", p);
  check(static_cast<Index>(v.size()) == net.param_size(), p.string(), ": ", v.size(),
        " parameters, but the model has ", net.param_size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    check(std::isfinite(v[k]), p.string(), ": parameter ", k, " (data row ", k + 1, ") is not a finite number");
    net.params()(static_cast<Index>(k)) = static_cast<typename Net::Scalar>(v[k]);
  }
  std::printf("  initial parameters from %s (%zu values)\n", p.string().c_str(), v.size());
}

/// Time-major batch of B consecutive chunks of length T: column t*B + b = sample b*T + t.
MatrixX<S> chunks(const MatrixX<S>& x, Index T, Index B) {
  MatrixX<S> out(1, T * B);
  for (Index b = 0; b < B; ++b)
    for (Index t = 0; t < T; ++t) out(0, t * B + b) = x(0, b * T + t);
  return out;
}

struct Result {
  std::string name;
  Index params = 0;
  long iterations = 0;
  double train_seconds = 0, fit_train_initial = 0, fit_train = 0, fit_test = 0, rmse_test = 0;
  std::string rmse_unit;
  bool stable = true;
  std::string published, published_rmse;
  std::vector<double> loss_history;
};

/// Trains `net` on (u, y) with shape `s`, the loss excluding the first `skip` steps of each
/// sequence and normalized by the target's variance; returns losses, one per iteration.
/// With val_from < T, steps [val_from, T) are a validation window left out of the loss: the
/// parameters with the best validation loss are kept (early stopping, patience in iterations).
/// With --shards K > 1 the batch's sequences are cut into K fixed contiguous slices, each with its
/// own workspace and gradient, run on --threads threads and reduced in slice order: the result
/// depends on K (the order of the sums), never on the thread count. A single sequence has nothing
/// to cut (K is then 1).
template <class Net>
std::vector<double> train(Net& net, const MatrixX<S>& u, const MatrixX<S>& y, Shape s, Index skip, long iters, double lr,
                          double& seconds, Index val_from = -1, int patience = 200) {
  if (val_from < 0) val_from = s.steps;
  EarlyStopping stop(patience);
  VectorX<S> best = net.params();
  const double var = (y.array() - y.mean()).square().mean();
  const Index n_valid = (val_from - skip) * s.batch;
  if (g_lr_override > 0) lr = g_lr_override;
  Adam<S> adam(net.param_size());
  const VectorX<S> mask = net.trainable_mask();
  // Slices of the batch: sequences [b0, b0 + nb) as their own time-major (u, y) pair.
  const int K = static_cast<int>(std::min<Index>(g_shards, s.batch));
  struct Slice {
    std::optional<typename Net::Workspace> ws;
    MatrixX<S> u, y, yhat, dy;
    VectorX<S> grad;
    Index nb = 0;
    double loss = 0.0, val = 0.0;
  };
  std::vector<Slice> slices(static_cast<std::size_t>(K));
  for (int k = 0; k < K; ++k) {
    auto& sl = slices[static_cast<std::size_t>(k)];
    const Index b0 = ThreadPool::block_begin(s.batch, K, k);
    sl.nb = ThreadPool::block_begin(s.batch, K, k + 1) - b0;
    const Shape sk{s.steps, sl.nb};
    sl.ws.emplace(net.make_workspace(sk));
    sl.u.resize(1, sk.cols());
    sl.y.resize(1, sk.cols());
    for (Index t = 0; t < s.steps; ++t)
      for (Index j = 0; j < sl.nb; ++j) {
        sl.u(0, t * sl.nb + j) = u(0, t * s.batch + b0 + j);
        sl.y(0, t * sl.nb + j) = y(0, t * s.batch + b0 + j);
      }
    sl.yhat.resize(1, sk.cols());
    sl.dy.resize(1, sk.cols());
    sl.grad = VectorX<S>::Zero(net.param_size());
  }
  ThreadPool pool(std::max(1, std::min(g_threads, K)));
  // Forward, loss and dL/dy of one slice (the loss normalized by the whole batch's count).
  auto forward_loss = [&](Slice& sl, const MatrixX<S>& us, const MatrixX<S>& ys) {
    net.layer().forward(net.params(), us, sl.yhat, *sl.ws);
    sl.loss = sl.val = 0.0;
    for (Index j = 0; j < sl.yhat.cols(); ++j) {
      const Index t = j / sl.nb;
      const bool in = t >= skip && t < val_from;
      const double e = sl.yhat(0, j) - ys(0, j);
      if (t >= val_from) sl.val += e * e;
      sl.loss += in ? e * e : 0.0;
      sl.dy(0, j) = in ? 2.0 * e / (var * static_cast<double>(n_valid)) : 0.0;
    }
  };
  std::vector<double> hist;
  Stopwatch sw;
  for (long it = 0; it < iters; ++it) {
    double loss = 0, val = 0;
    if (K == 1) {
      forward_loss(slices[0], u, y);
      loss = slices[0].loss;
      val = slices[0].val;
    } else {
      pool.run(K, [&](Index k, int) {
        auto& sl = slices[static_cast<std::size_t>(k)];
        forward_loss(sl, sl.u, sl.y);
      });
      for (const auto& sl : slices) loss += sl.loss, val += sl.val;  // in slice order
    }
    loss /= var * static_cast<double>(n_valid);
    hist.push_back(loss);
    if (val_from < s.steps) {
      if (stop.update(val)) best = net.params();
      if (stop.should_stop()) break;
    }
    if (K == 1) {
      net.zero_grad();
      net.backward(*slices[0].ws, slices[0].dy);
    } else {
      pool.run(K, [&](Index k, int) {
        auto& sl = slices[static_cast<std::size_t>(k)];
        sl.grad.setZero();
        net.layer().backward(net.params(), *sl.ws, sl.dy, no_input_grad<S>(), 0, sl.grad);
      });
      net.grads() = slices[0].grad;
      for (std::size_t k = 1; k < slices.size(); ++k) net.grads() += slices[k].grad;
    }
    clip_grad_norm(net.grads(), 10.0);
    adam.step(net.params(), net.grads(), it < iters * 4 / 5 ? lr : lr * 0.2, &mask);
    if (iters >= 10 && (it + 1) % (iters / 10) == 0)
      std::printf("  %s\n", progress_line(it + 1, iters, loss, std::nan(""), sw.seconds()).c_str());
  }
  seconds = sw.seconds();
  if (val_from < s.steps) {
    net.params() = best;
    std::printf("  early stopping: best validation at iteration %d of %zu\n", stop.best_epoch(), hist.size());
  }
  return hist;
}

template <class Net>
MatrixX<S> simulate(const Net& net, const MatrixX<S>& u, Shape s) {
  auto ws = net.make_workspace(s);
  MatrixX<S> y(1, s.cols());
  net.forward(u, y, ws);
  return y;
}

template <class Net>
bool all_stable(const Net& net) {
  bool ok = true;
  for (const auto& r : stability_report(net.layer(), net.params())) {
    std::printf("  stability: %s\n", r.message.c_str());
    ok = ok && r.stable;
  }
  return ok;
}

// Writes the test record and the model's simulation as CSV (sample, time in s with sample time
// `ts`, measured and simulated output), for plot_sysid_benchmarks.py.
void write_series(const fs::path& p, const MatrixX<S>& y, const MatrixX<S>& yhat, double ts) {
  std::ofstream f(p);
  f << "k,t_s,y,y_hat\n";
  f.precision(10);
  for (Index k = 0; k < y.cols(); ++k)
    f << k << "," << static_cast<double>(k) * ts << "," << y(0, k) << "," << yhat(0, k) << "\n";
}

double g_lti_init = 0.01;  // --lti-init (dynoNet: 0.01)
Lti<S> g(Index in, Index out, Index nb, Index na, Index nk = 0, InitialState ic = InitialState::kRest) {
  return Lti<S>(in, out, nb, na, nk, ic, g_lti_init);
}
Sequential<Linear<S>, Tanh<S>, Linear<S>> f_nn(Index in, Index hidden, Index out) {
  return Sequential(Linear<S>(in, hidden), Tanh<S>(hidden), Linear<S>(hidden, out));
}

template <class Model>
Result fit_emps(Model model, const MatrixX<S>& u, const MatrixX<S>& y, const MatrixX<S>& ut, const MatrixX<S>& yt,
                double ts, const examples::Options& opt, long iters) {
  Network net(std::move(model));
  Rng rng(opt.seed);
  net.init(rng);
  net.layer().template layer<0>().fit(net.params().head(2), u);
  const Shape s{u.cols(), 1}, st{ut.cols(), 1};
  Result r;
  r.name = "EMPS";
  r.params = net.param_size();
  r.fit_train_initial = fit_index<S>(simulate(net, u, s), y);
  r.loss_history = train(net, u, y, s, 0, iters, 1e-3, r.train_seconds);
  r.iterations = static_cast<long>(r.loss_history.size());
  r.fit_train = fit_index<S>(simulate(net, u, s), y);
  const MatrixX<S> yh = simulate(net, ut, st);
  r.fit_test = fit_index<S>(yh, yt);
  r.rmse_test = 1000.0 * rmse<S>(yh.rightCols(yh.cols() - 20), yt.rightCols(yt.cols() - 20));
  r.rmse_unit = "mm (test, from sample 20)";
  r.published = "96.8 % (dynoNet; possibly the training record)";
  r.published_rmse = "2.64 mm (dynoNet)";
  r.stable = all_stable(net);
  write_series(opt.out / "emps_test.csv", yt, yh, ts);
  return r;
}

// The loop of dynoNet's protocols: full-record Adam at a fixed learning rate, no clipping, no
// schedule. loss() runs after the forward pass into yh and fills dy; every 1,000 iterations (a
// tenth of a shorter run) fits() gives the (training, test) record fits after fresh forward passes
// into yh and yth, appended to `csv` and printed. Returns the training seconds without the logging.
template <class Net, class M, class LossFn, class FitFn>
double dynonet_loop(Net& net, const M& u, const M& ut, M& yh, M& yth, M& dy, typename Net::Workspace& ws,
                    typename Net::Workspace& wst, long iters, double lr, LossFn loss, FitFn fits, std::ofstream& csv,
                    const char* who, const char* test_name, std::vector<double>& history) {
  Adam<typename Net::Scalar> adam(net.param_size());
  Stopwatch sw;
  double seconds = 0.0;
  const long every = std::max(1L, std::min(1000L, iters / 10));
  for (long it = 0; it < iters; ++it) {
    net.forward(u, yh, ws);
    const double l = loss();
    check(std::isfinite(l), who, ": loss not finite at iteration ", it);
    history.push_back(l);
    net.zero_grad();
    net.backward(ws, dy);
    adam.step(net.params(), net.grads(), lr);
    if ((it + 1) % every == 0 || it + 1 == iters) {
      seconds += sw.seconds();
      net.forward(u, yh, ws);
      net.forward(ut, yth, wst);
      const auto [ft, fp] = fits();
      csv << it + 1 << ',' << seconds << ',' << l << ',' << ft << ',' << fp << '\n';
      std::printf("  %s  fit train record %.1f %%, %s %.1f %%\n",
                  progress_line(it + 1, iters, l, std::nan(""), seconds).c_str(), ft, test_name, fp);
      sw = Stopwatch();
    }
  }
  return seconds;
}

// dynoNet's own EMPS protocol, as its examples/EMPS/EMPS_train.py runs it: G1(1->10, n_b = n_a = 2,
// n_k = 1) -> F(10->20->5, tanh, PyTorch init) -> G2(5->1, 2, 2) -> cumsum * Ts, raw data (V in,
// m out), loss 10 * MSE over the whole record, Adam lr 1e-4 with no clipping and no schedule.
// dynoNet trains in float32; this runs in double. Every 1,000 iterations the fits on the training
// record (what dynoNet's EMPS_test.py actually scores) and on the pulses record are written to
// emps_dynonet_fits.csv.
template <class T>
Result run_emps_dynonet(const MatrixX<S>& u_d, const MatrixX<S>& y_d, const MatrixX<S>& ut_d, const MatrixX<S>& yt_d,
                        double ts, const examples::Options& opt, long iters) {
  const MatrixX<T> u = u_d.cast<T>(), y = y_d.cast<T>(), ut = ut_d.cast<T>(), yt = yt_d.cast<T>();
  Network net(Sequential(Lti<T>(1, 10, 2, 2, 1), Sequential(Linear<T>(10, 20), Tanh<T>(20), Linear<T>(20, 5)),
                         Lti<T>(5, 1, 2, 2), Lti<T>::integrator(1, ts)));
  init_network(net, opt.seed);
  const Shape s{u.cols(), 1}, st{ut.cols(), 1};
  auto ws = net.make_workspace(s);
  auto wst = net.make_workspace(st);
  MatrixX<T> yh(1, s.cols()), dy(1, s.cols()), yth(1, st.cols());
  // Fits and RMSE in double whatever T is.
  const auto fit = [](const MatrixX<T>& a, const MatrixX<S>& b) { return fit_index<S>(a.template cast<S>(), b); };
  const double lr = g_lr_override > 0 ? g_lr_override : 1e-4;
  Result r;
  r.name = std::is_same_v<T, float> ? "EMPS (dynoNet protocol, float)" : "EMPS (dynoNet protocol)";
  r.params = net.param_size();
  net.forward(u, yh, ws);
  r.fit_train_initial = fit(yh, y_d);
  std::ofstream fits(opt.out / "emps_dynonet_fits.csv");
  fits << "iteration,seconds,loss,fit_train_record,fit_pulses_record\n";
  r.train_seconds = dynonet_loop(
      net, u, ut, yh, yth, dy, ws, wst, iters, lr,
      [&] { const double l = 10.0 * static_cast<double>(mse_loss<T>(yh, y, dy)); dy *= T(10); return l; },
      [&] { return std::pair{fit(yh, y_d), fit(yth, yt_d)}; }, fits, "EMPS (dynoNet protocol)", "pulses record",
      r.loss_history);
  r.iterations = iters;
  net.forward(u, yh, ws);
  r.fit_train = fit(yh, y_d);
  net.forward(ut, yth, wst);
  r.fit_test = fit(yth, yt_d);
  const MatrixX<S> yth_d = yth.template cast<S>();
  r.rmse_test = 1000.0 * rmse<S>(yth_d.rightCols(yth.cols() - 20), yt_d.rightCols(yt.cols() - 20));
  r.rmse_unit = "mm (pulses record, from sample 20)";
  r.published = "96.8 % (dynoNet; on the training record)";
  r.published_rmse = "2.64 mm (dynoNet; training record)";
  r.stable = all_stable(net);
  write_series(opt.out / "emps_test.csv", yt_d, yth_d, ts);
  return r;
}

Result run_emps(const fs::path& dir, const examples::Options& opt, long iters) {
  const auto tr = sysid::read_csv(dir / "emps_train.csv"), te = sysid::read_csv(dir / "emps_test.csv");
  const MatrixX<S> u = row_of(sysid::column(tr, "vir", dir)), y = row_of(sysid::column(tr, "qm", dir));
  const MatrixX<S> ut = row_of(sysid::column(te, "vir", dir)), yt = row_of(sysid::column(te, "qm", dir));
  const auto& t = sysid::column(tr, "t", dir);
  const double ts = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  // Paper: G(1->20, 3rd order) -> F(20->1) -> integrator. The repository's script instead puts a
  // second G after F: G(1->10, 2nd) -> F(10->5) -> G(5->1, 2nd) -> integrator (--emps-model repo).
  if (g_emps_model == "dynonet")
    return g_float ? run_emps_dynonet<float>(u, y, ut, yt, ts, opt, iters) : run_emps_dynonet<S>(u, y, ut, yt, ts, opt, iters);
  if (g_emps_model == "repo")
    return fit_emps(Sequential(Standardize<S>(1), g(1, 10, 3, 2, 1), f_nn(10, 20, 5), g(5, 1, 3, 2),
                               Lti<S>::integrator(1, ts)),
                    u, y, ut, yt, ts, opt, iters);
  check(g_emps_model == "paper", "--emps-model must be 'paper', 'repo' or 'dynonet', got '", g_emps_model, "'");
  return fit_emps(Sequential(Standardize<S>(1), g(1, 20, 4, 3, 1), f_nn(20, 20, 1), Lti<S>::integrator(1, ts)), u, y,
                  ut, yt, ts, opt, iters);
}

// dynoNet's own Bouc-Wen protocol, as its examples/BW/BW_train.py and BW_test.py run it: the
// whole 40,960-sample training record as ONE sequence from rest, u / 50 and y / 0.0006 (its fixed
// scalers), G1(1->8, n_b = n_a = 3, n_k = 1) -> F1(8->10->4, tanh) -> G2(4->4, 3, 3) -> F2(4->10->1,
// tanh), plus G3(1->1, 2, 2, n_k = 1) in parallel, MSE from sample 300, Adam lr 2e-3 with no
// clipping and no schedule, 10,000 iterations; the test multisine simulated once from rest and
// scored from sample 300. In double here, float32 in dynoNet. Every 1,000 iterations the fits on
// the training record and on the test multisine go to bouc_wen_dynonet_fits.csv.
Result run_bouc_wen_dynonet(const MatrixX<S>& u_raw, const MatrixX<S>& y_raw, const MatrixX<S>& ut_raw,
                            const MatrixX<S>& yt_raw, const examples::Options& opt, long iters) {
  constexpr double kScaleU = 50.0, kScaleY = 0.0006;
  constexpr Index kSkip = 300;
  const MatrixX<S> u = u_raw / kScaleU, y = y_raw / kScaleY, ut = ut_raw / kScaleU, yt = yt_raw / kScaleY;
  using Branch1 = Sequential<Lti<S>, Sequential<Linear<S>, Tanh<S>, Linear<S>>, Lti<S>, Sequential<Linear<S>, Tanh<S>, Linear<S>>>;
  Network net(Sum(Branch1(g(1, 8, 3, 3, 1), f_nn(8, 10, 4), g(4, 4, 3, 3), f_nn(4, 10, 1)), g(1, 1, 2, 2, 1)));
  init_network(net, opt.seed);
  const Shape s{u.cols(), 1}, st{ut.cols(), 1};
  auto ws = net.make_workspace(s);
  auto wst = net.make_workspace(st);
  MatrixX<S> yh(1, s.cols()), dy(1, s.cols()), yth(1, st.cols());
  const Index lengths[1] = {s.cols()};
  const double lr = g_lr_override > 0 ? g_lr_override : 2e-3;
  const auto fit_from = [&](const MatrixX<S>& a, const MatrixX<S>& b) {
    return fit_index<S>(a.rightCols(a.cols() - kSkip), b.rightCols(b.cols() - kSkip));
  };
  Result r;
  r.name = "Bouc-Wen (dynoNet protocol)";
  r.params = net.param_size();
  net.forward(u, yh, ws);
  r.fit_train_initial = fit_from(yh, y);
  std::ofstream fits(opt.out / "bouc_wen_dynonet_fits.csv");
  fits << "iteration,seconds,loss,fit_train_record,fit_test_multisine\n";
  r.train_seconds = dynonet_loop(
      net, u, ut, yh, yth, dy, ws, wst, iters, lr, [&] { return masked_mse_loss<S>(yh, y, lengths, dy, kSkip); },
      [&] { return std::pair{fit_from(yh, y), fit_from(yth, yt)}; }, fits, "Bouc-Wen (dynoNet protocol)",
      "test multisine", r.loss_history);
  r.iterations = iters;
  net.forward(u, yh, ws);
  r.fit_train = fit_from(yh, y);
  net.forward(ut, yth, wst);
  r.fit_test = fit_from(yth, yt);
  r.rmse_test = kScaleY * rmse<S>(yth.rightCols(yth.cols() - kSkip), yt.rightCols(yt.cols() - kSkip));
  r.rmse_unit = "m (test multisine, from sample 300)";
  r.published = "93.2 % (dynoNet; test multisine)";
  r.published_rmse = "4.52e-5 m (dynoNet)";
  r.stable = all_stable(net);
  write_series(opt.out / "bouc_wen_test.csv", yt_raw, MatrixX<S>(yth * kScaleY), 1.0 / 750.0);
  return r;
}

Result run_bouc_wen(const fs::path& dir, const examples::Options& opt, long iters) {
  const auto tr = sysid::read_csv(dir / "bw_train_multisine.csv"), te = sysid::read_csv(dir / "bw_test_multisine.csv");
  const MatrixX<S> u = row_of(sysid::column(tr, "u", dir)), y = row_of(sysid::column(tr, "y", dir));
  const MatrixX<S> ut = row_of(sysid::column(te, "u", dir)), yt = row_of(sysid::column(te, "y", dir));
  if (g_bw_model == "dynonet") return run_bouc_wen_dynonet(u, y, ut, yt, opt, iters);
  check(g_bw_model == "batched", "--bw-model must be 'batched' or 'dynonet', got '", g_bw_model, "'");
  const Index P = 8192, B = u.cols() / P;
  using Branch1 = Sequential<Lti<S>, Sequential<Linear<S>, Tanh<S>, Linear<S>>, Lti<S>, Sequential<Linear<S>, Tanh<S>, Linear<S>>>;
  Network net(Sequential(Standardize<S>(1),
                         Sum(Branch1(g(1, 8, 4, 3), f_nn(8, 20, 4), g(4, 4, 4, 3), f_nn(4, 20, 1)), g(1, 1, 3, 2)),
                         Standardize<S>(1, Standardize<S>::Direction::kInverse)));
  Rng rng(opt.seed);
  net.init(rng);
  const Index n = net.param_size();
  net.layer().layer<0>().fit(net.params().head(2), u);
  net.layer().layer<2>().fit(net.params().tail(2), y);
  const Shape s{P, B}, st{2 * P, 1};
  const MatrixX<S> ub = chunks(u, P, B), yb = chunks(y, P, B);
  MatrixX<S> ut2(1, 2 * P);
  ut2 << ut, ut;
  Result r;
  r.name = "Bouc-Wen";
  r.params = n;
  r.iterations = iters;
  r.fit_train_initial = fit_index<S>(simulate(net, ub, s), yb);
  r.loss_history = train(net, ub, yb, s, 300, iters, 5e-3, r.train_seconds);
  r.iterations = static_cast<long>(r.loss_history.size());
  r.fit_train = fit_index<S>(simulate(net, ub, s), yb);
  const MatrixX<S> yh = simulate(net, ut2, st).rightCols(P);
  r.fit_test = fit_index<S>(yh, yt);
  r.rmse_test = rmse<S>(yh, yt);
  r.rmse_unit = "m (test multisine)";
  r.published = "93.2 % (dynoNet)";
  r.published_rmse = "4.52e-5 m (dynoNet); PNLSS 1.87e-5, NFIR 16.3e-5";
  r.stable = all_stable(net);
  write_series(opt.out / "bouc_wen_test.csv", yt, yh, 1.0 / 750.0);  // the benchmark's 750 Hz
  return r;
}

Result run_tanks(const fs::path& dir, const examples::Options& opt, long iters) {
  const auto d = sysid::read_csv(dir / "dataBenchmark.csv");
  const MatrixX<S> u = row_of(sysid::column(d, "uEst", dir)), y = row_of(sysid::column(d, "yEst", dir));
  const MatrixX<S> ut = row_of(sysid::column(d, "uVal", dir)), yt = row_of(sysid::column(d, "yVal", dir));
  const auto ic = InitialState::kSteadyState;
  Network net(Sequential(Standardize<S>(1), g(1, 4, 3, 2, 0, ic), f_nn(4, 20, 4), g(4, 1, 3, 2, 0, ic),
                         Standardize<S>(1, Standardize<S>::Direction::kInverse)));
  Rng rng(opt.seed);
  net.init(rng);
  net.layer().layer<0>().fit(net.params().head(2), u);
  net.layer().layer<4>().fit(net.params().tail(2), y);
  const Shape s{u.cols(), 1};
  Result r;
  r.name = "Cascaded tanks";
  r.params = net.param_size();
  r.iterations = iters;
  r.fit_train_initial = fit_index<S>(simulate(net, u, s), y);
  // Last quarter of the estimation record = validation window for early stopping.
  r.loss_history = train(net, u, y, s, 0, iters, 5e-3, r.train_seconds, u.cols() * 3 / 4, 300);
  r.iterations = static_cast<long>(r.loss_history.size());
  r.fit_train = fit_index<S>(simulate(net, u, s), y);
  const MatrixX<S> yh = simulate(net, ut, s);
  r.fit_test = fit_index<S>(yh, yt);
  r.rmse_test = rmse<S>(yh.rightCols(yh.cols() - 5), yt.rightCols(yt.cols() - 5));
  r.rmse_unit = "V (test, from sample 5)";
  r.published = "- (no dynoNet result)";
  r.published_rmse = "0.34 V NL-SS; 0.18 V grey-box; 0.75 V BLA";
  r.stable = all_stable(net);
  write_series(opt.out / "cascaded_tanks_test.csv", yt, yh, 4.0);  // Ts = 4 s (dataBenchmark.csv)
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  auto opt = examples::parse_options(
      argc, argv, "sysid_benchmarks",
      "Trains dynoNet's benchmark architectures built from motiongen::nn on EMPS, Bouc-Wen and Cascaded Tanks\n"
      "and prints fit and RMSE on the official test splits beside dynoNet's published figures.",
      {{"data", "folder with emps/, bouc_wen/, cascaded_tanks/ (default $MOTIONGEN_DATA_DIR)", ""},
       {"iters", "Adam iterations per dataset (default: full EMPS 10000, Bouc-Wen 5000, tanks 2000; quick 600; smoke 200)", ""},
       {"datasets", "comma-separated subset of emps,bouc_wen,tanks", "emps,bouc_wen,tanks"},
       {"lr", "Adam learning rate for every dataset (default: per dataset)", ""},
       {"emps-model", "EMPS architecture: paper (G-F-integrator), repo (G-F-G-integrator), or dynonet (the repo's "
                      "model with dynoNet's whole protocol: raw data, 10 * MSE, lr 1e-4, no clipping; use --iters 50000)",
        "paper"},
       {"bw-model", "Bouc-Wen protocol: batched (5 periods as a batch of 5, standardized, lr 5e-3, clipping and a "
                    "schedule) or dynonet (dynoNet's BW_train.py: one 40,960-sample sequence, its scalers and model, "
                    "lr 2e-3; use --iters 10000)",
        "batched"},
       {"float", "with --emps-model dynonet: train in float32, as dynoNet does (default: double)", "false"},
       {"lti-init", "range of the uniform initialization of LTI coefficients", "0.01"},
       {"shards", "data-parallel training of a batch of sequences (motiongen's Bouc-Wen protocol: 5): cut it into "
                  "this many fixed slices, reduced in order (the result depends on it, not on --threads)", "1"},
       {"threads", "threads for the slices of --shards", "1"},
       {"init-params", "with --emps-model dynonet or --bw-model dynonet and one dataset: start from this parameter file "
                       "(CSV, one column 'value', in the network's parameter order) instead of the seed's draws, e.g. "
                       "dynoNet's own initial point from examples/nn/export_dynonet_init.py", ""}});
  g_lti_init = std::stod(opt.extra["lti-init"]);
  g_emps_model = opt.extra["emps-model"];
  g_bw_model = opt.extra["bw-model"];
  g_float = opt.extra["float"] == "true" || opt.extra["float"] == "1";
  if (opt.extra["float"] != "true" && opt.extra["float"] != "false" && opt.extra["float"] != "1" && opt.extra["float"] != "0") {
    std::cerr << "sysid_benchmarks: --float takes true or false, got '" << opt.extra["float"] << "'\n";
    return 2;
  }
  const std::string which = "," + opt.extra["datasets"] + ",";
  auto wanted = [&](const char* name) { return which.find(std::string(",") + name + ",") != std::string::npos; };
  g_init_params = opt.extra["init-params"];
  g_shards = std::stoi(opt.extra["shards"]);
  g_threads = std::stoi(opt.extra["threads"]);
  if (g_shards < 1 || g_threads < 1) {
    std::cerr << "sysid_benchmarks: --shards and --threads must be at least 1, got " << g_shards << " and " << g_threads
              << "\n";
    return 2;
  }
  if (!g_init_params.empty()) {
    const bool emps = opt.extra["datasets"] == "emps" && g_emps_model == "dynonet";
    const bool bw = opt.extra["datasets"] == "bouc_wen" && g_bw_model == "dynonet";
    if (!emps && !bw) {
      std::cerr << "sysid_benchmarks: --init-params needs one dynoNet protocol: --datasets emps --emps-model dynonet, "
                   "or --datasets bouc_wen --bw-model dynonet (got --datasets "
                << opt.extra["datasets"] << ")\n";
      return 2;
    }
  }
  g_lr_override = opt.extra["lr"].empty() ? 0.0 : std::stod(opt.extra["lr"]);
  fs::path data = opt.extra["data"];
  if (data.empty()) {
    const char* env = std::getenv("MOTIONGEN_DATA_DIR");
    if (env != nullptr) data = env;
  }
  if (data.empty() || !fs::is_directory(data / "emps") || !fs::is_directory(data / "bouc_wen")) {
    std::cerr << "sysid_benchmarks: data folder '" << data.string()
              << "' with emps/ and bouc_wen/ not found (pass --data DIR or set MOTIONGEN_DATA_DIR); skipping\n";
    return 77;
  }
  const long forced = opt.extra["iters"].empty() ? 0L : std::stol(opt.extra["iters"]);
  auto iters_for = [&](long full) { return forced > 0 ? forced : opt.pick(full, 600L, 200L); };
  std::vector<Result> results;
  try {
    if (wanted("emps")) {
      std::printf("EMPS (%ld iterations)\n", iters_for(10000));
      results.push_back(run_emps(data / "emps", opt, iters_for(10000)));
    }
    if (wanted("bouc_wen")) {
      std::printf("Bouc-Wen (%ld iterations)\n", iters_for(5000));
      results.push_back(run_bouc_wen(data / "bouc_wen", opt, iters_for(5000)));
    }
    if (wanted("tanks") && fs::is_directory(data / "cascaded_tanks")) {
      std::printf("Cascaded tanks (at most %ld iterations)\n", iters_for(2000));
      results.push_back(run_tanks(data / "cascaded_tanks", opt, iters_for(2000)));
    }
  } catch (const Error& e) {
    std::cerr << "sysid_benchmarks: " << e.what() << "\n";
    return 1;
  }

  std::printf("\n| dataset | params | iterations | train time [s] | fit train [%%] (init) | fit test [%%] | RMSE test | published fit | published RMSE |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  nlohmann::json j;
  j["example"] = "sysid_benchmarks";
  j["mode"] = examples::to_string(opt.mode);
  j["seed"] = opt.seed;
  if (!g_init_params.empty()) j["init_params"] = g_init_params;
  j["shards"] = g_shards;
  j["threads"] = g_threads;
  j["datasets"] = nlohmann::json::array();
  for (const auto& r : results) {
    std::printf("| %s | %lld | %ld | %.1f | %.1f (%.1f) | %.1f | %.3g %s | %s | %s |\n", r.name.c_str(),
                static_cast<long long>(r.params), r.iterations, r.train_seconds, r.fit_train, r.fit_train_initial,
                r.fit_test, r.rmse_test, r.rmse_unit.c_str(), r.published.c_str(), r.published_rmse.c_str());
    j["datasets"].push_back({{"name", r.name}, {"params", r.params}, {"iterations", r.iterations},
                             {"train_seconds", r.train_seconds}, {"fit_train_initial", r.fit_train_initial},
                             {"fit_train", r.fit_train}, {"fit_test", r.fit_test}, {"rmse_test", r.rmse_test},
                             {"rmse_unit", r.rmse_unit}, {"published_fit", r.published},
                             {"published_rmse", r.published_rmse}, {"stable", r.stable},
                             {"final_loss", r.loss_history.empty() ? 0.0 : r.loss_history.back()}});
    const std::string stem = r.name.substr(0, r.name.find(' '));
    std::ofstream h(opt.out / (stem + "_loss.csv"));
    h << "iteration,loss\n";
    for (std::size_t k = 0; k < r.loss_history.size(); ++k) h << k << "," << r.loss_history[k] << "\n";
  }
  {
    std::ofstream f(opt.out / "summary.json");
    f << j.dump(2) << "\n";
  }
  // The smoke run (ctest) asserts a well-formed summary where training ran and improved the fit.
  std::ifstream back(opt.out / "summary.json");
  const auto s = nlohmann::json::parse(back, nullptr, false);
  bool ok = !s.is_discarded() && s.contains("datasets") && !s["datasets"].empty();
  if (ok)
    for (const auto& d : s["datasets"]) {
      const double fi = d.value("fit_train_initial", NAN), ff = d.value("fit_train", NAN);
      ok = ok && std::isfinite(fi) && std::isfinite(ff) && ff > fi && d.value("iterations", 0L) > 0;
    }
  std::printf("\nsummary: %s (%s)\n", (opt.out / "summary.json").string().c_str(), ok ? "ok" : "CHECK FAILED");
  std::printf("Wrote <dataset>_test.csv (test record and simulation) and <dataset>_loss.csv (training loss)\n");
  const bool figures_ok = examples::run_plot_script("nn/plot_sysid_benchmarks.py", opt.out);
  return ok && figures_ok ? 0 : 1;
}
