// Benchmarks of the learning core's hot kernels (issue 6; shapes from the thesis and dynoNet-notes):
//   * LTI forward + backward, B = 32 sequences x T = 90 steps, 56 -> 14 channels, n_b = n_a = 2
//     (the DWH first block), float and double; dynoNet's PyTorch layer took ~150-225 ms CPU for
//     this shape with n_b = 3 (dynoNet-notes 3), so n_b = 3 is measured too;
//   * MLP 42 -> 64 -> 32 -> 14 forward + backward, batch 32;
//   * one Adam step on the FIN-DWH parameter vector (13,380 parameters);
//   * FIN-DWH inference for one 90-step trajectory (thesis: 0.085 s on an i7-6700HQ);
//   * the long single record: a WH model on 65,000 samples, dynoNet's Bouc-Wen model on 40,960;
//   * the core's multiply-add peak (BM_FmaPeak), the yardstick for the kernels' MAC/s counters.
#include <benchmark/benchmark.h>

#include "motiongen/nn/models.hpp"
#include "motiongen/nn/network.hpp"
#include "motiongen/nn/optimizer.hpp"

namespace {

using namespace motiongen;
using namespace motiongen::nn;

template <class S>
MatrixX<S> pool(Index rows, Index cols, std::uint64_t seed) {
  Rng rng(seed);
  MatrixX<S> m(rows, cols);
  rng.fill_normal(m);
  return m;
}

// One core's multiply-add peak, measured rather than assumed: independent FMA chains on 32-byte
// vectors, enough of them to hide the FMA latency, counted as scalar multiply-adds per second.
template <class S>
void BM_FmaPeak(benchmark::State& state) {
  using P = nn::detail::LanePack<S>;
  using V = typename P::V;
  constexpr int kChains = 12, kInner = 4096;
  V acc[kChains], m, c;
  for (int k = 0; k < kChains; ++k) P::splat(acc[k], S(1) + S(k) * S(1e-3));
  P::splat(m, S(0.9999));
  P::splat(c, S(1e-4));
  benchmark::DoNotOptimize(m);
  benchmark::DoNotOptimize(c);
  for (auto _ : state) {
    for (int r = 0; r < kInner; ++r)
      for (int k = 0; k < kChains; ++k) acc[k] = acc[k] * m + c;
    benchmark::DoNotOptimize(acc);
  }
  state.counters["MAC/s"] = benchmark::Counter(
      static_cast<double>(kInner) * kChains * P::kPer * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FmaPeak<float>)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FmaPeak<double>)->Unit(benchmark::kMicrosecond);

template <class S>
void BM_LtiForwardBackward(benchmark::State& state) {
  const Index n_b = state.range(0);
  const Lti<S> l(56, 14, n_b, 2);
  const Shape s{90, 32};
  Rng rng(1);
  VectorX<S> p(l.param_size()), g = VectorX<S>::Zero(l.param_size());
  l.init(p, rng);
  auto ws = l.make_workspace(s);
  const MatrixX<S> x = pool<S>(56, s.cols(), 2), dy = pool<S>(14, s.cols(), 3);
  MatrixX<S> y(14, s.cols()), dx(56, s.cols());
  for (auto _ : state) {
    l.forward(p, x, y, ws);
    l.backward(p, ws, dy, dx, 0, g);
    benchmark::DoNotOptimize(dx.data());
    benchmark::DoNotOptimize(g.data());
  }
  state.counters["MAC/s"] = benchmark::Counter(
      static_cast<double>(s.cols() * 56 * 14 * (3 * (n_b + 2))) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LtiForwardBackward<float>)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LtiForwardBackward<double>)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

template <class S>
void BM_MlpForwardBackward(benchmark::State& state) {
  Network net(make_mlp<S>());
  Rng rng(1);
  net.init(rng);
  auto ws = net.make_workspace(Shape{1, 32});
  const MatrixX<S> x = pool<S>(42, 32, 2), dy = pool<S>(14, 32, 3);
  MatrixX<S> y(14, 32);
  for (auto _ : state) {
    net.forward(x, y, ws);
    net.backward(ws, dy);
    benchmark::DoNotOptimize(net.grads().data());
  }
}
BENCHMARK(BM_MlpForwardBackward<float>)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MlpForwardBackward<double>)->Unit(benchmark::kMicrosecond);

template <class S>
void BM_AdamStep(benchmark::State& state) {
  const Index n = make_fin_dwh<S>().param_size();
  VectorX<S> p = pool<S>(n, 1, 1), g = pool<S>(n, 1, 2);
  Adam<S> adam(n);
  for (auto _ : state) {
    adam.step(p, g, 1e-4);
    benchmark::DoNotOptimize(p.data());
  }
}
BENCHMARK(BM_AdamStep<float>)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AdamStep<double>)->Unit(benchmark::kMicrosecond);

template <class S>
void BM_FinDwhInference90(benchmark::State& state) {
  Network net(make_fin_dwh<S>());
  Rng rng(1);
  net.init(rng);
  auto ws = net.make_workspace(Shape{90, 1});
  const MatrixX<S> x = pool<S>(42, 90, 2);
  MatrixX<S> y(14, 90);
  for (auto _ : state) {
    net.forward(x, y, ws);
    benchmark::DoNotOptimize(y.data());
  }
}
BENCHMARK(BM_FinDwhInference90<float>)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FinDwhInference90<double>)->Unit(benchmark::kMicrosecond);

// One training iteration (forward + backward from a fixed dL/dy) of a one-input, one-output model
// on one record of `steps` samples, timed by `state`: the long-record benchmarks below.
template <class Net>
void record_iterations(benchmark::State& state, Net& net, Index steps) {
  using S = typename Net::Scalar;
  Rng rng(1);
  net.init(rng);
  const Shape s{steps, 1};
  auto ws = net.make_workspace(s);
  const MatrixX<S> x = pool<S>(1, s.cols(), 2), dy = pool<S>(1, s.cols(), 3);
  MatrixX<S> y(1, s.cols());
  for (auto _ : state) {
    net.forward(x, y, ws);
    net.backward(ws, dy);
    benchmark::DoNotOptimize(net.grads().data());
  }
}

// dynoNet's EMPS model on the whole 24,841-step record (B = 1), one training iteration: the
// long-single-sequence case (dynoNet-notes 2: "1900 seconds" for its EMPS training run).
void BM_EmpsModelIteration(benchmark::State& state) {
  using S = double;
  Network net(Sequential(Lti<S>(1, 20, 4, 3, 1), Linear<S>(20, 20), Tanh<S>(20), Linear<S>(20, 1),
                         Lti<S>::integrator(1, 1e-3)));
  record_iterations(state, net, 24841);
}
BENCHMARK(BM_EmpsModelIteration)->Unit(benchmark::kMillisecond);

// dynoNet's repository EMPS model (examples/EMPS/EMPS_train.py; sysid_benchmarks --emps-model
// dynonet --float true) on the 24,841-step record in float32, as dynoNet trains it: G1(1->10, 2, 2,
// n_k = 1) -> F(10->20->5, tanh) -> G2(5->1, 2, 2) -> cumsum * Ts. benchmarks/nn/time_dynonet.py
// times dynoNet's own layers on the same shape.
template <class S>
void BM_EmpsDynonetIteration(benchmark::State& state) {
  Network net(Sequential(Lti<S>(1, 10, 2, 2, 1), Linear<S>(10, 20), Tanh<S>(20), Linear<S>(20, 5), Lti<S>(5, 1, 2, 2),
                         Lti<S>::integrator(1, 1e-3)));
  record_iterations(state, net, 24841);
}
BENCHMARK(BM_EmpsDynonetIteration<float>)->Unit(benchmark::kMillisecond);

// The long single record (issue 12): a Wiener-Hammerstein model G(1 -> 8, n_b = n_a = 3, n_k = 1)
// -> F(8 -> 16 -> 8, tanh) -> G(8 -> 1, 3, 3) on one 65,000-sample sequence (B = 1), forward +
// backward: the shape on which dynoNet's PyTorch code took 605 s for 10,000 iterations (60.5 ms
// per iteration, measured by the author; benchmarks/nn/time_dynonet.py times it here).
// Argument 0: the default lane mapping (time lanes where kAuto picks them); 1: output lanes, the
// mapping kAuto picked for batch 1 before time lanes existed (the baseline of the same run).
template <class S>
Lti<S> lanes(Lti<S> l, const benchmark::State& state) {
  if (state.range(0) == 1) l.set_lanes(Lti<S>::Lanes::kOutputs);
  return l;
}

template <class S>
void BM_LongRecordWH(benchmark::State& state) {
  Network net(Sequential(lanes(Lti<S>(1, 8, 3, 3, 1), state), Linear<S>(8, 16), Tanh<S>(16), Linear<S>(16, 8),
                         lanes(Lti<S>(8, 1, 3, 3), state)));
  record_iterations(state, net, 65000);
}
BENCHMARK(BM_LongRecordWH<float>)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LongRecordWH<double>)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// dynoNet's Bouc-Wen model (examples/BW/BW_train.py; sysid_benchmarks --bw-model dynonet) on its
// whole 40,960-sample training record as one sequence: G1(1->8, 3, 3, n_k = 1) -> F1(8->10->4) ->
// G2(4->4, 3, 3) -> F2(4->10->1), plus G3(1->1, 2, 2, n_k = 1); forward + backward.
template <class S>
void BM_BoucWenModelIteration(benchmark::State& state) {
  using F = Sequential<Linear<S>, Tanh<S>, Linear<S>>;
  Network net(Sum(Sequential(lanes(Lti<S>(1, 8, 3, 3, 1), state), F(Linear<S>(8, 10), Tanh<S>(10), Linear<S>(10, 4)),
                             lanes(Lti<S>(4, 4, 3, 3), state), F(Linear<S>(4, 10), Tanh<S>(10), Linear<S>(10, 1))),
                  lanes(Lti<S>(1, 1, 2, 2, 1), state)));
  record_iterations(state, net, 40960);
}
BENCHMARK(BM_BoucWenModelIteration<float>)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BoucWenModelIteration<double>)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
