// Downstream consumer of the learning core, built with the consumer's own flags (no
// -march=native, warnings as errors): the header-only nn code must compile cleanly for any target
// (its vector kernels pass no vector by value, so GCC's -Wpsabi has nothing to report) and train.
#include <cstdio>

#include <motiongen/nn/nn.hpp>

int main() {
  using namespace motiongen;
  using namespace motiongen::nn;
  Network net(make_fin_dwh<float>());
  Rng rng(1);
  net.init(rng);
  const Shape s{12, 5};
  auto ws = net.make_workspace(s);
  MatrixX<float> x(42, s.cols()), y(14, s.cols()), target = MatrixX<float>::Zero(14, s.cols()), dy(14, s.cols());
  rng.fill_normal(x);
  Adam<float> adam(net.param_size());
  const VectorX<float> mask = net.trainable_mask();
  float first = 0.0f, last = 0.0f;
  for (int it = 0; it < 20; ++it) {
    net.forward(x, y, ws);
    last = mse_loss<float>(y, target, dy);
    if (it == 0) first = last;
    net.zero_grad();
    net.backward(ws, dy);
    adam.step(net.params(), net.grads(), 1e-3, &mask);
  }
  std::printf("consumer_nn: FIN-DWH loss %.4g -> %.4g over 20 Adam steps\n", first, last);
  return last < first ? 0 : 1;
}
