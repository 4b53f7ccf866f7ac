// Layers, composition, free vectors, standardization, freezing: finite-difference gradients,
// input-gradient slices and the no-allocation guarantee.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "motiongen/nn/activation.hpp"
#include "motiongen/nn/compose.hpp"
#include "motiongen/nn/free_vector.hpp"
#include "motiongen/nn/gemm.hpp"
#include "motiongen/nn/linear.hpp"
#include "motiongen/nn/network.hpp"
#include "motiongen/nn/standardize.hpp"
#include "nn_test_util.hpp"

namespace motiongen::nn {
namespace {

using ::testing::HasSubstr;
using test::gradient_errors;
using test::random_input;
using test::random_params;

constexpr double kTol = 1e-6;

TEST(Linear, GradientsMatchFiniteDifferences) {
  for (Init init : {Init::kPyTorch, Init::kXavier, Init::kHe}) {
    const Linear<double> layer(5, 3, init);
    const auto p = random_params(layer, 1);
    const auto e = gradient_errors(layer, Shape{1, 4}, p, random_input(5, 4, 2));
    EXPECT_LT(e.params, kTol);
    EXPECT_LT(e.input, kTol);
  }
}

TEST(Linear, InitializationBounds) {
  const Linear<double> layer(100, 50);
  const auto p = random_params(layer, 3);
  EXPECT_LE(p.cwiseAbs().maxCoeff(), 0.1 + 1e-12);  // 1/sqrt(100)
  EXPECT_GT(p.cwiseAbs().maxCoeff(), 0.09);
  const Linear<double> xavier(100, 50, Init::kXavier);
  const auto px = random_params(xavier, 3);
  EXPECT_LE(px.head(5000).cwiseAbs().maxCoeff(), std::sqrt(6.0 / 150.0));
  EXPECT_EQ(px.tail(50).norm(), 0.0);
  const Linear<double> he(100, 50, Init::kHe);
  const auto ph = random_params(he, 3);
  const double sd = std::sqrt(ph.head(5000).squaredNorm() / 5000.0);
  EXPECT_NEAR(sd, std::sqrt(0.02), 0.01);
  // dynoNet's static blocks: W ~ N(0, 1e-3^2), b = 0; and constant initial values.
  const auto dyno = Linear<double>::normal(100, 50, 1e-3);
  const auto pn = random_params(dyno, 4);
  EXPECT_NEAR(std::sqrt(pn.head(5000).squaredNorm() / 5000.0), 1e-3, 1e-4);
  EXPECT_EQ(pn.tail(50).norm(), 0.0);
  const auto pc = random_params(Linear<double>::constant(3, 2, 0.5, -1.0), 1);
  EXPECT_EQ(pc.head(6), VectorX<double>::Constant(6, 0.5));
  EXPECT_EQ(pc.tail(2), VectorX<double>::Constant(2, -1.0));
  EXPECT_THROW(Linear<double>(3, 2, Init::kNormal), Error);  // no standard deviation given
  EXPECT_THROW(Linear<double>::constant(3, 2, std::nan("")), Error);
}

TEST(Linear, ForwardIsAffineMap) {
  const Linear<double> layer(2, 2);
  VectorX<double> p(6);
  p << 1, 2, 3, 4, 0.5, -0.5;  // W = [1 3; 2 4] column-major, b = [0.5, -0.5]
  MatrixX<double> x(2, 1);
  x << 1, 1;
  MatrixX<double> y(2, 1);
  auto ws = layer.make_workspace(Shape{1, 1});
  layer.forward(p, x, y, ws);
  EXPECT_DOUBLE_EQ(y(0, 0), 4.5);
  EXPECT_DOUBLE_EQ(y(1, 0), 5.5);
}

template <class L>
void expect_activation_gradients(const L& layer, double scale = 1.0) {
  // Inputs away from 0 keep ReLU/ELU away from their kinks.
  MatrixX<double> x = random_input(layer.input_size(), 6, 11, scale);
  for (Index i = 0; i < x.size(); ++i)
    if (std::abs(x(i)) < 0.05) x(i) = 0.3;
  const auto e = gradient_errors(layer, Shape{2, 3}, VectorX<double>(), x);
  EXPECT_LT(e.input, kTol) << layer.describe();
}

TEST(Activation, GradientsMatchFiniteDifferences) {
  expect_activation_gradients(Relu<double>(4));
  expect_activation_gradients(Tanh<double>(4));
  expect_activation_gradients(Sigmoid<double>(4), 3.0);
  expect_activation_gradients(Softplus<double>(4), 3.0);
  expect_activation_gradients(Elu<double>(4, activation::Elu{0.7}));
  expect_activation_gradients(Affine<double>(4, activation::Affine{2.0, 1.0}));
}

TEST(Activation, ValuesAndExtremes) {
  EXPECT_DOUBLE_EQ(activation::Relu{}.value(-2.0), 0.0);
  EXPECT_DOUBLE_EQ(activation::Softplus{}.value(800.0), 800.0);
  EXPECT_NEAR(activation::Softplus{}.value(0.0), std::log(2.0), 1e-15);
  EXPECT_GT(activation::Softplus{}.value(-800.0), -1e-300);
  EXPECT_DOUBLE_EQ(activation::Sigmoid{}.value(-1000.0), 0.0);
  EXPECT_DOUBLE_EQ(activation::Sigmoid{}.value(1000.0), 1.0);
  EXPECT_NEAR(activation::Elu{}.value(-1.0), std::expm1(-1.0), 1e-15);
  // Constants are structure: they show in the description that save files check.
  EXPECT_NE(Affine<double>(4, {2.0, 1.0}).describe(), Affine<double>(4, {1.0, 1.0}).describe());
  EXPECT_NE(Elu<double>(4, {0.5}).describe(), Elu<double>(4).describe());
  EXPECT_EQ(Relu<double>(4).describe(), "ReLU(4)");
}

// The Tanh layer's vectorized path against std::tanh, contiguous and strided, in double and float,
// over tiny, moderate, large, negative and non-finite inputs, and a dense sweep across the switch
// between the series and the exp form at |x| = 0.1: within 5 ulp (double) / 4 ulp (float).
TEST(Activation, VectorizedTanhMatchesStdTanh) {
  const std::vector<double> values{0.0, -0.0, 1e-300, -1e-12, 1e-6, 0.3, -0.7, 1.0, 2.5, -6.0, 19.0, 30.0, -800.0,
                                   std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  const Index n = static_cast<Index>(values.size());
  MatrixX<double> x(n, 2);
  for (Index i = 0; i < n; ++i) x(i, 0) = values[static_cast<std::size_t>(i)], x(i, 1) = -0.5 * values[static_cast<std::size_t>(i)];
  const Tanh<double> t(n);
  auto ws = t.make_workspace(Shape{1, 2});
  MatrixX<double> y(n, 2);
  t.forward(VectorX<double>(), x, y, ws);
  MatrixX<double> big = MatrixX<double>::Zero(n + 3, 2);  // a strided output: a block of a taller matrix
  Eigen::Ref<MatrixX<double>, 0, Eigen::OuterStride<>> yb = big.topRows(n);
  t.forward(VectorX<double>(), x, yb, ws);
  for (Index j = 0; j < 2; ++j)
    for (Index i = 0; i < n; ++i) {
      const double ref = std::tanh(x(i, j));
      EXPECT_NEAR(y(i, j), ref, 5 * 2.23e-16 * std::max(1e-300, std::abs(ref)) + 1e-300) << x(i, j);
      EXPECT_EQ(std::signbit(y(i, j)), std::signbit(ref)) << x(i, j);
      EXPECT_EQ(yb(i, j), y(i, j));
      EXPECT_NEAR(ws.deriv(i, j), 1.0 - ref * ref, 1e-15);
    }
  MatrixX<double> nan_in = MatrixX<double>::Constant(n, 2, std::nan(""));
  t.forward(VectorX<double>(), nan_in, y, ws);
  EXPECT_TRUE(y.array().isNaN().all());
  const Tanh<float> tf(n);
  auto wsf = tf.make_workspace(Shape{1, 2});
  MatrixX<float> yf(n, 2);
  const MatrixX<float> xf = x.cast<float>();
  tf.forward(VectorX<float>(), xf, yf, wsf);
  for (Index i = 0; i < n; ++i)
    EXPECT_NEAR(yf(i, 0), std::tanh(xf(i, 0)), 4 * 1.2e-7f * std::max(1e-30f, std::abs(std::tanh(xf(i, 0))))) << xf(i, 0);
  // Sweep: 4,001 log-spaced magnitudes from 1e-8 to 40, both signs, one contiguous array.
  const Index m = 4001;
  MatrixX<double> xs(2, m);
  for (Index k = 0; k < m; ++k) {
    const double v = 1e-8 * std::pow(40.0 / 1e-8, static_cast<double>(k) / static_cast<double>(m - 1));
    xs(0, k) = v, xs(1, k) = -v;
  }
  const Tanh<double> t2(2);
  auto ws2 = t2.make_workspace(Shape{1, m});
  MatrixX<double> ys(2, m);
  t2.forward(VectorX<double>(), xs, ys, ws2);
  const Tanh<float> t2f(2);
  auto ws2f = t2f.make_workspace(Shape{1, m});
  const MatrixX<float> xsf = xs.cast<float>();
  MatrixX<float> ysf(2, m);
  t2f.forward(VectorX<float>(), xsf, ysf, ws2f);
  double worst = 0.0, worst_f = 0.0;
  for (Index k = 0; k < m; ++k)
    for (Index i = 0; i < 2; ++i) {
      const double ref = std::tanh(xs(i, k)), ref_f = std::tanh(static_cast<double>(xsf(i, k)));
      worst = std::max(worst, std::abs(ys(i, k) - ref) / std::abs(ref));
      worst_f = std::max(worst_f, std::abs(static_cast<double>(ysf(i, k)) - ref_f) / std::abs(ref_f));
    }
  EXPECT_LE(worst, 5 * 2.23e-16);
  EXPECT_LE(worst_f, 4 * 1.2e-7);
}

// The ELU layer's vectorized path against std::expm1 (alpha 1 and 0.5), double and float: a dense
// sweep across the switch between the series and the exp form at x = -0.1, positive inputs passed
// through, the derivative y + alpha below 0 and 1 above, NaN kept.
TEST(Activation, VectorizedEluMatchesStdExpm1) {
  const Index m = 4001;
  MatrixX<double> xs(2, m);
  for (Index k = 0; k < m; ++k) {
    const double v = 1e-9 * std::pow(60.0 / 1e-9, static_cast<double>(k) / static_cast<double>(m - 1));
    xs(0, k) = -v, xs(1, k) = v;
  }
  for (double alpha : {1.0, 0.5}) {
    const Elu<double> e(2, activation::Elu{alpha});
    auto ws = e.make_workspace(Shape{1, m});
    MatrixX<double> y(2, m);
    e.forward(VectorX<double>(), xs, y, ws);
    const Elu<float> ef(2, activation::Elu{alpha});
    auto wsf = ef.make_workspace(Shape{1, m});
    const MatrixX<float> xf = xs.cast<float>();
    MatrixX<float> yf(2, m);
    ef.forward(VectorX<float>(), xf, yf, wsf);
    double worst = 0.0, worst_f = 0.0;
    for (Index k = 0; k < m; ++k) {
      const double ref = alpha * std::expm1(xs(0, k)), ref_f = alpha * std::expm1(static_cast<double>(xf(0, k)));
      worst = std::max(worst, std::abs(y(0, k) - ref) / std::abs(ref));
      worst_f = std::max(worst_f, std::abs(static_cast<double>(yf(0, k)) - ref_f) / std::abs(ref_f));
      EXPECT_NEAR(ws.deriv(0, k), ref + alpha, 1e-15);
      EXPECT_EQ(y(1, k), xs(1, k));
      EXPECT_EQ(ws.deriv(1, k), 1.0);
    }
    EXPECT_LE(worst, 4 * 2.23e-16) << alpha;
    EXPECT_LE(worst_f, 4 * 1.2e-7) << alpha;
  }
  const Elu<double> e(3);
  auto ws = e.make_workspace(Shape{1, 1});
  MatrixX<double> x(3, 1), y(3, 1);
  x << std::nan(""), -std::numeric_limits<double>::infinity(), 0.0;
  e.forward(VectorX<double>(), x, y, ws);
  EXPECT_TRUE(std::isnan(y(0, 0)));
  EXPECT_EQ(y(1, 0), -1.0);
  EXPECT_EQ(y(2, 0), 0.0);
  EXPECT_EQ(ws.deriv(2, 0), 1.0);  // at the kink: the left piece's y + alpha = 1 as well
}

TEST(Compose, SequentialStackGradients) {
  Sequential net(Linear<double>(3, 8), Tanh<double>(8), Linear<double>(8, 6), Softplus<double>(6),
                 Linear<double>(6, 4, Init::kXavier), Sigmoid<double>(4), Linear<double>(4, 2), Elu<double>(2));
  static_assert(Layer<decltype(net)>);
  static_assert(decltype(net)::size() == 8);
  // The last layer and its slice without hard-coding the index.
  EXPECT_EQ(net.last().describe(), "ELU(2,alpha=1)");
  EXPECT_EQ(net.last_offset(), net.offset<7>());
  EXPECT_EQ(&net.last(), &net.layer<7>());
  const auto p = random_params(net, 5);
  const auto e = gradient_errors(net, Shape{3, 2}, p, random_input(3, 6, 6));
  EXPECT_LT(e.params, kTol);
  EXPECT_LT(e.input, kTol);
}

TEST(Compose, ConcatSumIdentityGradients) {
  // y = [x; MLP(x)] -> Sum(Linear, Sequential(Linear, Tanh)) -> Concat(Linear, Identity).
  Sequential net(Concat(Identity<double>(3), Sequential(Linear<double>(3, 5), Tanh<double>(5), Linear<double>(5, 2))),
                 Sum(Linear<double>(5, 4), Sequential(Linear<double>(5, 4), Tanh<double>(4))),
                 Concat(Linear<double>(4, 2), Identity<double>(4)));
  EXPECT_EQ(net.input_size(), 3);
  EXPECT_EQ(net.output_size(), 6);
  EXPECT_EQ(net.param_size(), (3 * 5 + 5) + (5 * 2 + 2) + 2 * (5 * 4 + 4) + (4 * 2 + 2));
  const auto p = random_params(net, 8);
  const auto e = gradient_errors(net, Shape{1, 5}, p, random_input(3, 5, 9));
  EXPECT_LT(e.params, kTol);
  EXPECT_LT(e.input, kTol);
}

TEST(Compose, InputGradientSliceMatchesFullGradient) {
  // A critic Q([s; a]): SAC needs dQ/da only.
  Sequential q(Linear<double>(7, 16), Relu<double>(16), Linear<double>(16, 1));
  Concat two(Sequential(Linear<double>(7, 4), Tanh<double>(4)), Linear<double>(7, 3));
  const auto p = random_params(q, 1);
  const auto p2 = random_params(two, 2);
  const MatrixX<double> x = random_input(7, 10, 3);
  for (int variant = 0; variant < 2; ++variant) {
    auto check_slice = [&](const auto& layer, const VectorX<double>& params) {
      auto ws = layer.make_workspace(Shape{1, 10});
      MatrixX<double> y(layer.output_size(), 10);
      layer.forward(params, x, y, ws);
      const MatrixX<double> dy = random_input(layer.output_size(), 10, 4);
      MatrixX<double> dx_full(7, 10), dx_slice(2, 10);
      layer.backward(params, ws, dy, dx_full, 0, no_param_grad<double>());
      layer.backward(params, ws, dy, dx_slice, 5, no_param_grad<double>());
      EXPECT_LT((dx_full.bottomRows(2) - dx_slice).norm(), 1e-12 * (1 + dx_full.norm()));
    };
    if (variant == 0) check_slice(q, p);
    else check_slice(two, p2);
  }
}

TEST(Compose, SizeMismatchIsAnError) {
  EXPECT_THROW(Sequential(Linear<double>(3, 4), Linear<double>(5, 2)), Error);
  EXPECT_THROW(Sum(Linear<double>(3, 4), Linear<double>(3, 2)), Error);
  EXPECT_THROW(Concat(Linear<double>(3, 4), Linear<double>(2, 2)), Error);
  const Linear<double> l(3, 2);
  auto ws = l.make_workspace(Shape{1, 4});
  const VectorX<double> p = VectorX<double>::Zero(l.param_size());
  MatrixX<double> y(2, 4);
  EXPECT_THROW(l.forward(p, MatrixX<double>::Zero(4, 4), y, ws), Error);      // wrong rows
  EXPECT_THROW(l.forward(p, MatrixX<double>::Zero(3, 5), y, ws), Error);      // wrong columns
  EXPECT_THROW(l.forward(VectorX<double>::Zero(3), MatrixX<double>::Zero(3, 4), y, ws), Error);
  try {
    Sequential(Linear<double>(3, 4), Linear<double>(5, 2));
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("outputs 4 features"), std::string::npos) << e.what();
  }
}

TEST(FreeVector, LogStdBesideMeanNetwork) {
  Concat policy(Sequential(Linear<double>(4, 8), Tanh<double>(8), Linear<double>(8, 2)), FreeVector<double>(4, 2, -0.5));
  const auto p = random_params(policy, 3);
  EXPECT_DOUBLE_EQ(p(p.size() - 1), -0.5);
  const auto e = gradient_errors(policy, Shape{1, 5}, p, random_input(4, 5, 4));
  EXPECT_LT(e.params, kTol);
  EXPECT_LT(e.input, kTol);
}

TEST(Standardize, ForwardInverseAndGradients) {
  const Standardize<double> st(3);
  const Standardize<double> inv(3, Standardize<double>::Direction::kInverse);
  MatrixX<double> data = random_input(3, 50, 5);
  data.row(0) = data.row(0) * 10.0 + Eigen::RowVectorXd::Constant(50, 4.0);
  data.row(2).setConstant(7.0);  // constant feature -> scale 1
  VectorX<double> p(6);
  Rng rng(1);
  st.init(p, rng);
  st.fit(p, data);
  MatrixX<double> z(3, 50), back(3, 50);
  auto ws = st.make_workspace(Shape{1, 50});
  st.forward(p, data, z, ws);
  EXPECT_NEAR(z.row(0).mean(), 0.0, 1e-12);
  EXPECT_NEAR((z.row(0).array() - z.row(0).mean()).square().mean(), 1.0, 1e-12);
  EXPECT_NEAR(z.row(2).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  inv.forward(p, z, back, ws);
  EXPECT_LT((back - data).norm(), 1e-10);
  const auto e = gradient_errors(st, Shape{1, 4}, p, random_input(3, 4, 6));
  EXPECT_LT(e.input, kTol);
  EXPECT_EQ(e.params, 1.0);  // frozen: analytic gradient is zero, numeric one is not
  const auto ei = gradient_errors(inv, Shape{1, 4}, p, random_input(3, 4, 6));
  EXPECT_LT(ei.input, kTol);
  VectorX<double> m(6);
  st.trainable(m);
  EXPECT_EQ(m.sum(), 0.0);
  VectorX<double> bad = VectorX<double>::Ones(3);
  bad(1) = 0.0;
  EXPECT_THROW(st.set_statistics(p, VectorX<double>::Zero(3), bad), Error);
}

TEST(Frozen, SkipsParameterGradientButPassesInputGradient) {
  Network net(Sequential(Frozen(Sequential(Linear<double>(3, 4), Relu<double>(4))), Linear<double>(4, 2)));
  Rng rng(2);
  net.init(rng);
  const VectorX<double> mask = net.trainable_mask();
  EXPECT_EQ(mask.head(16).sum(), 0.0);
  EXPECT_EQ(mask.tail(10).sum(), 10.0);
  auto ws = net.make_workspace(Shape{1, 3});
  MatrixX<double> y(2, 3), dx(3, 3);
  net.forward(random_input(3, 3, 1), y, ws);
  net.zero_grad();
  net.backward(ws, MatrixX<double>::Ones(2, 3), dx);
  EXPECT_EQ(net.grads().head(16).norm(), 0.0);
  EXPECT_GT(net.grads().tail(10).norm(), 0.0);
  EXPECT_GT(dx.norm(), 0.0);
  // Unfrozen (FIN_u-DWH): the same stack now trains all parameters.
  net.layer().layer<0>().set_frozen(false);
  EXPECT_EQ(net.trainable_mask().sum(), 26.0);
}

TEST(Network, ForwardBackwardAllocateNothing) {
  Network net(Sequential(Standardize<double>(6), Linear<double>(6, 64), Relu<double>(64), Linear<double>(64, 32),
                         Tanh<double>(32), Concat(Linear<double>(32, 14), FreeVector<double>(32, 3)),
                         Softplus<double>(17)));
  Rng rng(4);
  net.init(rng);
  const Shape shape{90, 32};
  auto ws = net.make_workspace(shape);
  const MatrixX<double> x = random_input(6, shape.cols(), 5);
  MatrixX<double> y(17, shape.cols()), dy = MatrixX<double>::Ones(17, shape.cols()), dx(2, shape.cols());
  net.forward(x, y, ws);  // warm-up (Eigen's GEMM blocking sizes are computed once)
  motiongen::test::AllocationCounter guard;
  for (int rep = 0; rep < 2; ++rep) {
    net.forward(x, y, ws);
    net.backward(ws, dy, dx, 4);
  }
  EXPECT_EQ(guard.count(), 0u);
}

// Large products: Eigen's GEMM would heap-allocate its packing buffers here (they exceed its
// 128 KiB stack limit); the workspace owns them instead (nn/gemm.hpp).
TEST(Linear, LargeForwardBackwardAllocatesNothing) {
  Linear<float> layer(256, 256);
  Rng rng(3);
  VectorX<float> p(layer.param_size()), g = VectorX<float>::Zero(layer.param_size());
  layer.init(p, rng);
  const Shape shape{1, 256};
  auto ws = layer.make_workspace(shape);
  EXPECT_TRUE(ws.y_wx.owns_buffers());
  MatrixX<float> x(256, 256), y(256, 256), dy(256, 256), dx(256, 256);
  rng.fill_normal(x);
  rng.fill_normal(dy);
  motiongen::test::AllocationCounter guard;
  layer.forward(p, x, y, ws);
  layer.backward(p, ws, dy, dx, 0, g);
  EXPECT_EQ(guard.count(), 0u);
}

TEST(GemmBuffers, OwnedBuffersGiveEigensProduct) {
  for (Index n : {3, 40, 300}) {
    const MatrixX<double> A = MatrixX<double>::Random(n + 1, n), B = MatrixX<double>::Random(n, n + 2);
    const MatrixX<double> C0 = MatrixX<double>::Random(n + 1, n + 2);
    GemmBuffers<double> buf(n + 1, n + 2, n);
    EXPECT_EQ(buf.owns_buffers(), n == 300) << n;
    MatrixX<double> C = C0;
    buf.accumulate(A, B, C, 0.5);
    EXPECT_LT((C - (C0 + 0.5 * A * B)).norm(), 1e-12 * (1.0 + C.norm())) << n;
    // Transposed operands, as Linear's backward passes them.
    const MatrixX<double> At = A.transpose(), Bt = B.transpose();
    MatrixX<double> D = C0;
    GemmBuffers<double>(n + 1, n + 2, n).accumulate(At.transpose(), Bt.transpose(), D);
    EXPECT_LT((D - (C0 + A * B)).norm(), 1e-12 * (1.0 + D.norm())) << n;
  }
  GemmBuffers<double> buf(300, 300, 300);
  MatrixX<double> A(300, 300), B(200, 300), C(300, 300);
  EXPECT_THAT([&] { buf.accumulate(A, B, C); }, testing::ThrowsMessage<Error>(HasSubstr("does not match")));
}

TEST(Network, FloatMatchesDouble) {
  Sequential nd(Linear<double>(4, 16), Tanh<double>(16), Linear<double>(16, 3));
  Sequential nf(Linear<float>(4, 16), Tanh<float>(16), Linear<float>(16, 3));
  const auto p = random_params(nd, 9);
  const VectorX<float> pf = p.cast<float>();
  const MatrixX<double> x = random_input(4, 8, 1);
  const MatrixX<float> xf = x.cast<float>();
  auto wsd = nd.make_workspace(Shape{1, 8});
  auto wsf = nf.make_workspace(Shape{1, 8});
  MatrixX<double> yd(3, 8);
  MatrixX<float> yf(3, 8);
  nd.forward(p, x, yd, wsd);
  nf.forward(pf, xf, yf, wsf);
  EXPECT_LT((yd - yf.cast<double>()).norm() / yd.norm(), 1e-5);
}

}  // namespace
}  // namespace motiongen::nn
