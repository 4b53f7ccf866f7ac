// The thesis's models (ch. 2.4-2.6): parameter counts, whole-model gradients (including BPTT of
// the RNN), freezing of FIN inside FIN-DWH, stability report over a composed model.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "motiongen/nn/feedback.hpp"
#include "motiongen/nn/models.hpp"
#include "motiongen/nn/network.hpp"
#include "nn_test_util.hpp"

namespace motiongen::nn {
namespace {

using test::gradient_errors;
using test::random_input;
using test::random_params;

TEST(Models, ParameterCountsMatchTheThesis) {
  EXPECT_EQ(make_fin<double>().param_size(), 5294);
  EXPECT_EQ(make_mlp<double>().param_size(), 5294);
  EXPECT_EQ(make_dwh_branch<double>().param_size(), 4043);
  EXPECT_EQ(make_dwh<double>(56).param_size(), 8086);
  EXPECT_EQ(make_dwh<double>(42).param_size(), 6518);
  EXPECT_EQ(make_dwh_branch<double>(42).param_size(), 3259);
  EXPECT_EQ(make_fin_dwh<double>().param_size(), 5294 + 8086);
  EXPECT_EQ(make_rnn<double>().param_size(), 8476);  // thesis prints 7,772; see README
  const auto m = make_fin_dwh<double>();
  EXPECT_EQ(m.input_size(), 42);
  EXPECT_EQ(m.output_size(), 14);
}

// Gradients stay at small random points away from ReLU kinks; a T x B batch keeps the
// finite-difference cost (two forwards per parameter) small.
TEST(Models, DwhBranchGradient) {
  const auto branch = make_dwh_branch<double>(6, 4, 5, 3, 2, 2, InitialState::kSteadyState);
  Rng rng(1);
  VectorX<double> p(branch.param_size());
  rng.fill_uniform(p, -0.4, 0.4);
  const auto e = gradient_errors(branch, Shape{6, 2}, p, random_input(6, 12, 2));
  EXPECT_LT(e.params, 1e-6);
  EXPECT_LT(e.input, 1e-6);
}

TEST(Models, FinDwhWholeModelGradient) {
  const auto model = make_fin_dwh<double>(42, 7, /*freeze_fin=*/false);
  auto p = random_params(model, 3);
  // dynoNet's initialization (LTI coefficients in +-0.01): the input gradient is small but exact.
  for (const auto& r : stability_report(model, p)) EXPECT_TRUE(r.stable) << r.message;
  const auto e = gradient_errors(model, Shape{3, 2}, p, random_input(42, 6, 4));
  RecordProperty("params_error", std::to_string(e.params));
  std::printf("[fin-dwh] gradient relative error: params %.3g, input %.3g\n", e.params, e.input);
  EXPECT_LT(e.params, 1e-6);
  EXPECT_LT(e.input, 1e-6);
}

TEST(Models, FinFrozenInFinDwh) {
  Network net(make_fin_dwh<double>());
  Rng rng(5);
  net.init(rng);
  const VectorX<double> mask = net.trainable_mask();
  EXPECT_EQ(mask.head(5294).sum(), 0.0);
  EXPECT_EQ(mask.tail(8086).sum(), 8086.0);
  auto ws = net.make_workspace(Shape{5, 2});
  MatrixX<double> y(14, 10);
  net.forward(random_input(42, 10, 1), y, ws);
  net.zero_grad();
  net.backward(ws, MatrixX<double>::Ones(14, 10));
  EXPECT_EQ(net.grads().head(5294).norm(), 0.0);
  EXPECT_GT(net.grads().tail(8086).norm(), 0.0);
}

TEST(Models, RnnBackpropagationThroughTime) {
  const auto rnn = make_rnn<double>(5, 3, 4);
  const auto p = random_params(rnn, 6);
  const auto e = gradient_errors(rnn, Shape{5, 2}, p, random_input(5, 10, 7));
  std::printf("[rnn] BPTT gradient relative error: params %.3g, input %.3g\n", e.params, e.input);
  EXPECT_LT(e.params, 1e-6);
  EXPECT_LT(e.input, 1e-6);
  // The thesis-sized RNN too, on a short sequence.
  const auto big = make_rnn<double>();
  const auto pb = random_params(big, 8);
  const auto eb = gradient_errors(big, Shape{3, 1}, pb, random_input(42, 3, 9));
  EXPECT_LT(eb.params, 1e-6);
  EXPECT_LT(eb.input, 1e-6);
}

TEST(Models, CausalityMakesPaddingHarmless) {
  // Outputs at steps < L do not depend on inputs at steps >= L (LTI and RNN are causal), so a
  // ragged batch padded at the end is exact with a masked loss.
  const auto model = make_fin_dwh<double>();
  const auto rnn = make_rnn<double>();
  const auto p = random_params(model, 1);
  const auto pr = random_params(rnn, 2);
  MatrixX<double> x = random_input(42, 8 * 2, 3);
  auto ws = model.make_workspace(Shape{8, 2});
  auto wsr = rnn.make_workspace(Shape{8, 2});
  MatrixX<double> y1(14, 16), y2(14, 16), r1(14, 16), r2(14, 16);
  model.forward(p, x, y1, ws);
  rnn.forward(pr, x, r1, wsr);
  for (Index t = 5; t < 8; ++t) x.col(t * 2 + 1).setConstant(99.0);  // pad sequence 1 after 5 steps
  model.forward(p, x, y2, ws);
  rnn.forward(pr, x, r2, wsr);
  for (Index t = 0; t < 5; ++t) {
    EXPECT_EQ((y1.col(t * 2 + 1) - y2.col(t * 2 + 1)).norm(), 0.0);
    EXPECT_EQ((r1.col(t * 2 + 1) - r2.col(t * 2 + 1)).norm(), 0.0);
  }
}

TEST(Models, FinDwhAndRnnAllocateNothing) {
  Network net(make_fin_dwh<double>());
  Network rnn(make_rnn<double>());
  Rng rng(2);
  net.init(rng);
  rnn.init(rng);
  const Shape s{90, 4};
  auto ws = net.make_workspace(s);
  auto wsr = rnn.make_workspace(s);
  const MatrixX<double> x = random_input(42, s.cols(), 3);
  MatrixX<double> y(14, s.cols()), dx(42, s.cols());
  const MatrixX<double> dy = MatrixX<double>::Ones(14, s.cols());
  net.forward(x, y, ws);
  rnn.forward(x, y, wsr);
  motiongen::test::AllocationCounter guard;
  net.forward(x, y, ws);
  net.backward(ws, dy, dx);
  rnn.forward(x, y, wsr);
  rnn.backward(wsr, dy, dx);
  EXPECT_EQ(guard.count(), 0u);
}


// One workspace, made for the largest shape, serves smaller batches (the last partial batch) and
// fewer steps (inference on one trajectory) in place: Network::reshape reports true, allocates
// nothing, and forward + backward then give what a fresh workspace gives. Larger shapes are
// remade (false). Models: FIN-DWH (LTI batch and output lanes, Frozen, Concat), the RNN
// (Recurrent), a Sum with time lanes on a long record, and a feedback loop.
template <class Net>
void expect_reshape_matches_fresh(const Net& net, Shape big, const std::vector<Shape>& smaller, const char* what) {
  auto ws = net.make_workspace(big);
  const Index in = net.input_size(), out = net.output_size();
  for (const Shape& s : smaller) {
    const MatrixX<double> x = random_input(in, s.cols(), 5), dy = random_input(out, s.cols(), 6);
    MatrixX<double> y(out, s.cols()), dx(in, s.cols()), y_ref(out, s.cols()), dx_ref(in, s.cols());
    VectorX<double> g = VectorX<double>::Zero(net.param_size()), g_ref = g;
    bool in_place = false;
    {
      motiongen::test::AllocationCounter guard;
      in_place = net.reshape(ws, s);
      net.layer().forward(net.params(), x, y, ws);
      net.layer().backward(net.params(), ws, dy, dx, 0, g);
      EXPECT_EQ(guard.count(), 0u) << what << " T=" << s.steps << " B=" << s.batch;
    }
    EXPECT_TRUE(in_place) << what << " T=" << s.steps << " B=" << s.batch;
    auto fresh = net.make_workspace(s);
    net.layer().forward(net.params(), x, y_ref, fresh);
    net.layer().backward(net.params(), fresh, dy, dx_ref, 0, g_ref);
    EXPECT_LT((y - y_ref).norm(), 1e-12 * (1 + y_ref.norm())) << what << " T=" << s.steps << " B=" << s.batch;
    EXPECT_LT((dx - dx_ref).norm(), 1e-12 * (1 + dx_ref.norm())) << what;
    EXPECT_LT((g - g_ref).norm(), 1e-12 * (1 + g_ref.norm())) << what;
  }
  // A larger shape does not fit: the workspace is remade, and works.
  const Shape larger{big.steps, big.batch + 1};
  EXPECT_FALSE(net.reshape(ws, larger)) << what;
  MatrixX<double> y(out, larger.cols());
  net.layer().forward(net.params(), random_input(in, larger.cols(), 7), y, ws);
  EXPECT_TRUE(y.allFinite());
}

TEST(Models, WorkspacesReshapeInPlaceToSmallerShapes) {
  Rng rng(3);
  Network fin_dwh(make_fin_dwh<double>(42, 7, true, InitialState::kSteadyState));
  fin_dwh.init(rng);
  expect_reshape_matches_fresh(fin_dwh, Shape{30, 20}, {Shape{30, 7}, Shape{30, 20}, Shape{12, 1}, Shape{30, 9}},
                               "FIN-DWH");
  static_assert(Reshapable<decltype(make_fin_dwh<double>())>);
  Network rnn(make_rnn<double>());
  rnn.init(rng);
  expect_reshape_matches_fresh(rnn, Shape{15, 6}, {Shape{15, 3}, Shape{9, 1}}, "RNN");
  using F = Sequential<Linear<double>, Tanh<double>, Linear<double>>;
  Network sum(Sum(Sequential(Lti<double>(1, 4, 3, 3, 1), F(Linear<double>(4, 6), Tanh<double>(6), Linear<double>(6, 2)),
                             Lti<double>(2, 1, 2, 2)),
                  Lti<double>(1, 1, 2, 2, 1)));
  sum.init(rng);
  EXPECT_TRUE(std::get<0>(std::get<0>(sum.make_workspace(Shape{6000, 1}).layers).layers).time_lanes);
  expect_reshape_matches_fresh(sum, Shape{6000, 1}, {Shape{5000, 1}, Shape{2500, 1}}, "Sum with time lanes");
  Network loop(Feedback(Lti<double>(1, 1, 2, 2, 1), F(Linear<double>(1, 5), Tanh<double>(5), Linear<double>(5, 1))));
  loop.init(rng);
  expect_reshape_matches_fresh(loop, Shape{40, 5}, {Shape{40, 2}, Shape{25, 5}}, "Feedback");
}

}  // namespace
}  // namespace motiongen::nn
