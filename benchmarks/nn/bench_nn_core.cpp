// Benchmarks of the learning core's hot kernels (issue 6; shapes from the thesis and dynoNet-notes):
//   * LTI forward + backward, B = 32 sequences x T = 90 steps, 56 -> 14 channels, n_b = n_a = 2
//     (the DWH first block), float and double; dynoNet's PyTorch layer took ~150-225 ms CPU for
//     this shape with n_b = 3 (dynoNet-notes 3), so n_b = 3 is measured too;
//   * MLP 42 -> 64 -> 32 -> 14 forward + backward, batch 32;
//   * one Adam step on the FIN-DWH parameter vector (13,380 parameters);
//   * FIN-DWH inference for one 90-step trajectory (thesis: 0.085 s on an i7-6700HQ);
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

// dynoNet's EMPS model on the whole 24,841-step record (B = 1), one training iteration: the
// long-single-sequence case (dynoNet-notes 2: "1900 seconds" for its EMPS training run).
void BM_EmpsModelIteration(benchmark::State& state) {
  using S = double;
  Network net(Sequential(Lti<S>(1, 20, 4, 3, 1), Linear<S>(20, 20), Tanh<S>(20), Linear<S>(20, 1),
                         Lti<S>::integrator(1, 1e-3)));
  Rng rng(1);
  net.init(rng);
  const Shape s{24841, 1};
  auto ws = net.make_workspace(s);
  const MatrixX<S> x = pool<S>(1, s.cols(), 2), dy = pool<S>(1, s.cols(), 3);
  MatrixX<S> y(1, s.cols());
  for (auto _ : state) {
    net.forward(x, y, ws);
    net.backward(ws, dy);
    benchmark::DoNotOptimize(net.grads().data());
  }
}
BENCHMARK(BM_EmpsModelIteration)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
