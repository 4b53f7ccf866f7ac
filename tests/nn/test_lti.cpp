// MIMO LTI layer (dynoNet G-block): forward against an independent direct-form IIR, finite-
// difference gradients for b, a and u over several (n_b, n_a, n_k) and MIMO sizes, steady-state
// initial condition, fixed integrator, stability report, no allocation.
#include <gtest/gtest.h>

#include <vector>

#include "alloc_counter.hpp"
#include "motiongen/nn/lti.hpp"
#include "nn_test_util.hpp"

namespace motiongen::nn {
namespace {

using test::gradient_errors;
using test::random_input;

/// Direct form I for one SISO pair and one sequence, written from the transfer function:
/// y[t] = sum_k bq[k] u[t-k] - sum_j aq[j] y[t-j], with bq = [0 x n_k, b] and aq = [1, a];
/// u before t = 0 is `u_past` and y before t = 0 is `y_past` (both 0 at rest).
std::vector<double> direct_form(const std::vector<double>& b, const std::vector<double>& a, Index n_k,
                                const std::vector<double>& u, double u_past = 0.0, double y_past = 0.0) {
  std::vector<double> bq(static_cast<std::size_t>(n_k), 0.0);
  bq.insert(bq.end(), b.begin(), b.end());
  std::vector<double> y(u.size());
  const auto T = static_cast<Index>(u.size());
  for (Index t = 0; t < T; ++t) {
    double acc = 0.0;
    for (Index k = 0; k < static_cast<Index>(bq.size()); ++k)
      acc += bq[static_cast<std::size_t>(k)] * (t - k >= 0 ? u[static_cast<std::size_t>(t - k)] : u_past);
    for (Index j = 1; j <= static_cast<Index>(a.size()); ++j)
      acc -= a[static_cast<std::size_t>(j - 1)] * (t - j >= 0 ? y[static_cast<std::size_t>(t - j)] : y_past);
    y[static_cast<std::size_t>(t)] = acc;
  }
  return y;
}

/// Reference MIMO response from the SISO direct form, summed over inputs.
MatrixX<double> reference_forward(const Lti<double>& l, const VectorX<double>& c, const MatrixX<double>& x, Shape s, bool steady) {
  MatrixX<double> y = MatrixX<double>::Zero(l.output_size(), s.cols());
  for (Index o = 0; o < l.output_size(); ++o)
    for (Index i = 0; i < l.input_size(); ++i) {
      std::vector<double> b, a;
      for (Index k = 0; k < l.n_b(); ++k) b.push_back(c(l.b_index(o, i, k)));
      for (Index j = 0; j < l.n_a(); ++j) a.push_back(c(l.a_index(o, i, j)));
      double sb = 0, sa = 1;
      for (double v : b) sb += v;
      for (double v : a) sa += v;
      for (Index bb = 0; bb < s.batch; ++bb) {
        std::vector<double> u;
        for (Index t = 0; t < s.steps; ++t) u.push_back(x(i, t * s.batch + bb));
        const double u0 = steady ? u[0] : 0.0;
        const auto yy = direct_form(b, a, l.n_k(), u, u0, steady ? sb / sa * u0 : 0.0);
        for (Index t = 0; t < s.steps; ++t) y(o, t * s.batch + bb) += yy[static_cast<std::size_t>(t)];
      }
    }
  return y;
}

/// Random coefficients with poles safely inside the unit circle (the gradient is then well scaled).
VectorX<double> stable_coefficients(const Lti<double>& l, std::uint64_t seed) {
  Rng rng(seed);
  VectorX<double> c(l.coeff_count());
  for (Index k = 0; k < c.size(); ++k) c(k) = rng.uniform(-0.5, 0.5);
  for (Index o = 0; o < l.output_size(); ++o)
    for (Index i = 0; i < l.input_size(); ++i)
      for (Index j = 0; j < l.n_a(); ++j) c(l.a_index(o, i, j)) = rng.uniform(-0.6, 0.6) / static_cast<double>(l.n_a());
  return c;
}

struct Config {
  Index in, out, nb, na, nk;
};
// Orders with compile-time kernels ((2,2), (3,2), (4,3), (2,1), (1,1)) and run-time ones
// ((1,0), (1,4), (5,2)); see nn/lti_kernels.hpp.
const Config kConfigs[] = {{1, 1, 1, 0, 0}, {1, 1, 2, 2, 0}, {3, 2, 3, 2, 1}, {2, 4, 4, 3, 2},
                           {2, 3, 2, 1, 0}, {4, 2, 1, 4, 3}, {2, 3, 1, 1, 1}, {1, 2, 5, 2, 0}};
using Lanes = Lti<double>::Lanes;
// Both lane mappings (batch lanes pad a batch to 8 doubles, output lanes pad the outputs), on a
// batch smaller than one lane group and on one that needs a partial second group (B = 19), and
// outputs past one group (O = 20).
const Lanes kLanes[] = {Lanes::kAuto, Lanes::kBatch, Lanes::kOutputs};

TEST(Lti, ForwardMatchesDirectFormIir) {
  std::vector<Config> configs(std::begin(kConfigs), std::end(kConfigs));
  configs.push_back({3, 20, 2, 2, 0});
  for (const auto& cf : configs)
    for (InitialState ic : {InitialState::kRest, InitialState::kSteadyState})
      for (Lanes lanes : kLanes)
        for (Shape s : {Shape{12, 3}, Shape{9, 19}, Shape{15, 1}}) {
          Lti<double> l(cf.in, cf.out, cf.nb, cf.na, cf.nk, ic);
          l.set_lanes(lanes);
          const VectorX<double> c = stable_coefficients(l, 3);
          const MatrixX<double> x = random_input(cf.in, s.cols(), 4);
          auto ws = l.make_workspace(s);
          EXPECT_EQ(ws.output_lanes, lanes == Lanes::kOutputs ||
                                         (lanes == Lanes::kAuto && cf.out * ((s.batch + 7) / 8 * 8) > s.batch * ((cf.out + 7) / 8 * 8)));
          MatrixX<double> y(cf.out, s.cols());
          l.forward(c, x, y, ws);
          const MatrixX<double> ref = reference_forward(l, c, x, s, ic == InitialState::kSteadyState);
          EXPECT_LT((y - ref).norm(), 1e-12 * (1 + ref.norm()))
              << l.describe() << " B=" << s.batch << " output lanes " << ws.output_lanes;
        }
}

// Time lanes (one long sequence cut into 32 chunks of doubles run as lanes, nn/lti_time.hpp):
// forward against the direct form, from rest and from steady state, on records whose chunks are
// as short as the lags allow (197 steps: 7 per chunk) and longer (1,000 and 2,500 steps, the
// last chunk padded); an integrator's pole at 1; gradients against finite differences.
TEST(Lti, TimeLanesMatchDirectFormAndFiniteDifferences) {
  std::vector<Config> configs(std::begin(kConfigs), std::end(kConfigs));
  configs.push_back({8, 1, 3, 3, 0});
  configs.push_back({4, 4, 3, 3, 1});
  for (const auto& cf : configs)
    for (InitialState ic : {InitialState::kRest, InitialState::kSteadyState})
      for (Index T : {197, 1000, 2500}) {
        Lti<double> l(cf.in, cf.out, cf.nb, cf.na, cf.nk, ic);
        l.set_lanes(Lanes::kTime);
        const Shape s{T, 1};
        const VectorX<double> c = stable_coefficients(l, 3);
        const MatrixX<double> x = random_input(cf.in, s.cols(), 4);
        auto ws = l.make_workspace(s);
        EXPECT_TRUE(ws.time_lanes);
        MatrixX<double> y(cf.out, s.cols());
        l.forward(c, x, y, ws);
        const MatrixX<double> ref = reference_forward(l, c, x, s, ic == InitialState::kSteadyState);
        EXPECT_LT((y - ref).norm(), 1e-12 * (1 + ref.norm())) << l.describe() << " T=" << T;
      }
  double worst = 0.0;
  for (const auto& cf : kConfigs)
    for (InitialState ic : {InitialState::kRest, InitialState::kSteadyState}) {
      Lti<double> l(cf.in, cf.out, cf.nb, cf.na, cf.nk, ic);
      l.set_lanes(Lanes::kTime);
      const VectorX<double> c = stable_coefficients(l, 8);
      const auto e = gradient_errors(l, Shape{197, 1}, c, random_input(cf.in, 197, 9));
      EXPECT_LT(e.params, 1e-6) << l.describe();
      EXPECT_LT(e.input, 1e-6) << l.describe();
      worst = std::max({worst, e.params, e.input});
    }
  std::printf("[lti time lanes] worst gradient relative error %.3g\n", worst);
  // The integrator (a = -1) over 5,000 steps: a running sum, exactly what the chunks must carry.
  auto integ = Lti<double>::integrator(1, 0.5);
  integ.set_lanes(Lanes::kTime);
  const MatrixX<double> u = random_input(1, 5000, 2);
  auto wsi = integ.make_workspace(Shape{5000, 1});
  MatrixX<double> yi(1, 5000);
  integ.forward(VectorX<double>(), u, yi, wsi);
  double cum = 0.0, err = 0.0;
  for (Index t = 0; t < 5000; ++t) {
    cum += 0.5 * u(0, t);
    err = std::max(err, std::abs(yi(0, t) - cum));
  }
  EXPECT_LT(err, 1e-11);
}

// Batch and time lanes agree on a long record (parameters and input gradients too); kAuto takes
// time lanes for one long sequence whose outputs fill at most half a vector, not for a batch or a
// short record; forcing them where they cannot work is an error naming why.
TEST(Lti, TimeLanesAgreeWithBatchLanesAndAreChosenForOneLongRecord) {
  for (Index T : {Index{4000}, Index{7777}}) {
    Lti<double> lb(3, 2, 3, 3, 1), lt(3, 2, 3, 3, 1);
    lb.set_lanes(Lanes::kBatch);
    lt.set_lanes(Lanes::kTime);
    const VectorX<double> c = stable_coefficients(lb, 11);
    const MatrixX<double> x = random_input(3, T, 12), dy = random_input(2, T, 13);
    auto wb = lb.make_workspace(Shape{T, 1});
    auto wt = lt.make_workspace(Shape{T, 1});
    MatrixX<double> yb(2, T), yt(2, T), dxb(3, T), dxt(3, T);
    VectorX<double> gb = VectorX<double>::Zero(c.size()), gt = VectorX<double>::Zero(c.size());
    lb.forward(c, x, yb, wb);
    lt.forward(c, x, yt, wt);
    lb.backward(c, wb, dy, dxb, 0, gb);
    lt.backward(c, wt, dy, dxt, 0, gt);
    EXPECT_LT((yb - yt).norm(), 1e-12 * yb.norm());
    EXPECT_LT((gb - gt).norm(), 1e-11 * gb.norm());
    EXPECT_LT((dxb - dxt).norm(), 1e-12 * dxb.norm());
  }
  const Index long_t = Lti<double>::kTimeLanesMinSteps;
  EXPECT_TRUE(Lti<double>(8, 1, 3, 3).make_workspace(Shape{long_t, 1}).time_lanes);
  EXPECT_FALSE(Lti<double>(8, 1, 3, 3).make_workspace(Shape{long_t - 1, 1}).time_lanes);
  EXPECT_FALSE(Lti<double>(8, 1, 3, 3).make_workspace(Shape{long_t, 2}).time_lanes);
  EXPECT_FALSE(Lti<double>(1, 8, 3, 3).make_workspace(Shape{long_t, 1}).time_lanes);  // 8 outputs fill 8 doubles
  EXPECT_TRUE(Lti<float>(1, 8, 3, 3).make_workspace(Shape{Lti<float>::kTimeLanesMinSteps, 1}).time_lanes);
  Lti<double> forced(1, 1, 2, 2, 1);
  forced.set_lanes(Lanes::kTime);
  EXPECT_THROW((void)forced.make_workspace(Shape{100, 2}), Error);  // a batch
  EXPECT_THROW((void)forced.make_workspace(Shape{60, 1}), Error);   // 2 steps per chunk < n_b + n_k = 3
  // Float time lanes against double, and no allocation in forward + backward.
  Lti<float> lf(4, 4, 3, 3, 1);
  lf.set_lanes(Lti<float>::Lanes::kTime);
  Lti<double> ld(4, 4, 3, 3, 1);
  ld.set_lanes(Lanes::kTime);
  const VectorX<double> c = stable_coefficients(ld, 5);
  const Index T = 9000;
  const MatrixX<double> x = random_input(4, T, 6), dy = random_input(4, T, 7);
  auto wd = ld.make_workspace(Shape{T, 1});
  auto wf = lf.make_workspace(Shape{T, 1});
  MatrixX<double> yd(4, T), dxd(4, T);
  MatrixX<float> yf(4, T), dxf(4, T);
  VectorX<double> gd = VectorX<double>::Zero(c.size());
  VectorX<float> gf = VectorX<float>::Zero(c.size());
  const VectorX<float> cf = c.cast<float>();
  const MatrixX<float> xf = x.cast<float>(), dyf = dy.cast<float>();
  {
    motiongen::test::AllocationCounter guard;
    ld.forward(c, x, yd, wd);
    ld.backward(c, wd, dy, dxd, 0, gd);
    lf.forward(cf, xf, yf, wf);
    lf.backward(cf, wf, dyf, dxf, 0, gf);
    EXPECT_EQ(guard.count(), 0u);
  }
  EXPECT_LT((yf.cast<double>() - yd).norm() / yd.norm(), 1e-5);
  EXPECT_LT((gf.cast<double>() - gd).norm() / gd.norm(), 1e-4);
  EXPECT_LT((dxf.cast<double>() - dxd).norm() / dxd.norm(), 1e-5);
}

TEST(Lti, SteadyStateMeansConstantInputGivesConstantOutput) {
  const Lti<double> l(2, 2, 3, 2, 1, InitialState::kSteadyState);
  const VectorX<double> c = stable_coefficients(l, 5);
  const Shape s{30, 2};
  MatrixX<double> x(2, s.cols());
  for (Index t = 0; t < s.steps; ++t) {
    x.col(t * 2) << 0.7, -1.2;
    x.col(t * 2 + 1) << 2.0, 0.1;
  }
  auto ws = l.make_workspace(s);
  MatrixX<double> y(2, s.cols());
  l.forward(c, x, y, ws);
  for (Index t = 1; t < s.steps; ++t) EXPECT_LT((y.middleCols(t * 2, 2) - y.leftCols(2)).norm(), 1e-12);
  // ... and equals the response after a long run-in from rest.
  const Lti<double> rest(2, 2, 3, 2, 1);
  const Shape long_s{400, 2};
  MatrixX<double> xl(2, long_s.cols());
  for (Index t = 0; t < long_s.steps; ++t) xl.middleCols(t * 2, 2) = x.leftCols(2);
  auto wsl = rest.make_workspace(long_s);
  MatrixX<double> yl(2, long_s.cols());
  rest.forward(c, xl, yl, wsl);
  EXPECT_LT((yl.rightCols(2) - y.leftCols(2)).norm(), 1e-9);
}

TEST(Lti, GradientsMatchFiniteDifferences) {
  double worst = 0.0;
  for (const auto& cf : kConfigs)
    for (InitialState ic : {InitialState::kRest, InitialState::kSteadyState})
      for (Lanes lanes : {Lanes::kBatch, Lanes::kOutputs})
        for (Shape s : {Shape{7, 3}, Shape{5, 10}}) {
          Lti<double> l(cf.in, cf.out, cf.nb, cf.na, cf.nk, ic);
          l.set_lanes(lanes);
          const VectorX<double> c = stable_coefficients(l, 8);
          const auto e = gradient_errors(l, s, c, random_input(cf.in, s.cols(), 9));
          EXPECT_LT(e.params, 1e-6) << l.describe() << " B=" << s.batch;
          EXPECT_LT(e.input, 1e-6) << l.describe() << " B=" << s.batch;
          worst = std::max({worst, e.params, e.input});
        }
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("[lti] worst gradient relative error %.3g\n", worst);
}

TEST(Lti, InputGradientSlice) {
  for (Lanes lanes : {Lanes::kBatch, Lanes::kOutputs}) {
    Lti<double> l(5, 3, 2, 2, 1, InitialState::kSteadyState);
    l.set_lanes(lanes);
    const VectorX<double> c = stable_coefficients(l, 2);
    const Shape s{10, 4};
    const MatrixX<double> x = random_input(5, s.cols(), 3);
    auto ws = l.make_workspace(s);
    MatrixX<double> y(3, s.cols());
    l.forward(c, x, y, ws);
    const MatrixX<double> dy = random_input(3, s.cols(), 4);
    MatrixX<double> full(5, s.cols()), part(2, s.cols());
    l.backward(c, ws, dy, full, 0, no_param_grad<double>());
    l.backward(c, ws, dy, part, 2, no_param_grad<double>());
    EXPECT_LT((full.middleRows(2, 2) - part).norm(), 1e-13);
    // The parameter gradient alone equals the one computed together with the input gradient.
    VectorX<double> g1 = VectorX<double>::Zero(c.size()), g2 = VectorX<double>::Zero(c.size());
    l.backward(c, ws, dy, no_input_grad<double>(), 0, g1);
    l.backward(c, ws, dy, full, 0, g2);
    EXPECT_LT((g1 - g2).norm(), 1e-13 * (1 + g1.norm()));
  }
}

TEST(Lti, InitializationIsDynoNets) {
  const Lti<double> l(56, 14, 2, 2);
  EXPECT_EQ(l.param_size(), 56 * 14 * 4);
  Rng rng(1);
  VectorX<double> p(l.param_size());
  l.init(p, rng);
  EXPECT_LE(p.cwiseAbs().maxCoeff(), 0.01);
  EXPECT_GT(p.cwiseAbs().maxCoeff(), 0.0099);
  EXPECT_TRUE(l.stability(p).stable);
  // The range alone, without spelling out n_k and the initial state.
  Lti<double> wide(2, 2, 2, 2);
  wide.set_init_range(0.2);
  EXPECT_EQ(wide.init_range(), 0.2);
  VectorX<double> pw(wide.param_size());
  wide.init(pw, rng);
  EXPECT_GT(pw.cwiseAbs().maxCoeff(), 0.05);
  EXPECT_LE(pw.cwiseAbs().maxCoeff(), 0.2);
  EXPECT_THROW(wide.set_init_range(-1.0), Error);
}

TEST(Lti, FixedIntegratorAndStabilityReport) {
  const auto integ = Lti<double>::integrator(2, 0.01);
  EXPECT_EQ(integ.param_size(), 0);
  const Shape s{50, 1};
  const MatrixX<double> x = random_input(2, 50, 1);
  auto ws = integ.make_workspace(s);
  MatrixX<double> y(2, 50);
  integ.forward(VectorX<double>(), x, y, ws);
  Eigen::VectorXd cum = Eigen::VectorXd::Zero(2);
  for (Index t = 0; t < 50; ++t) {
    cum += 0.01 * x.col(t);
    EXPECT_LT((y.col(t) - cum).norm(), 1e-13);
  }
  const auto rep = integ.stability(VectorX<double>());
  EXPECT_TRUE(rep.stable);
  EXPECT_TRUE(rep.fixed);
  EXPECT_NEAR(rep.max_pole_radius, 1.0, 1e-12);
  EXPECT_NE(rep.message.find("as intended"), std::string::npos) << rep.message;
  EXPECT_NE(integ.describe(), Lti<double>::integrator(2, 0.02).describe());
  // Gradient through a fixed block still reaches the input.
  const auto e = gradient_errors(integ, Shape{6, 2}, VectorX<double>(), random_input(2, 12, 3));
  EXPECT_LT(e.input, 1e-6);
  // An integrator has no steady state.
  const auto bad = Lti<double>::fixed(1, 1, VectorX<double>::Ones(1), -VectorX<double>::Ones(1), 1, 1, 0, InitialState::kSteadyState);
  auto wsb = bad.make_workspace(Shape{3, 1});
  MatrixX<double> yb(1, 3);
  EXPECT_THROW(bad.forward(VectorX<double>(), MatrixX<double>::Ones(1, 3), yb, wsb), Error);

  // A learned denominator with poles 2 and 0.5 (z^2 - 2.5 z + 1) is reported unstable, naming the pair.
  const Lti<double> l(2, 2, 1, 2);
  VectorX<double> c = VectorX<double>::Zero(l.param_size());
  c(l.a_index(1, 0, 0)) = -2.5;
  c(l.a_index(1, 0, 1)) = 1.0;
  const auto r = l.stability(c);
  EXPECT_FALSE(r.stable);
  EXPECT_NEAR(r.max_pole_radius, 2.0, 1e-12);
  EXPECT_EQ(r.worst_out, 1);
  EXPECT_EQ(r.worst_in, 0);
  // Third order via Durand-Kerner: (z - 0.9)(z^2 + 0.25) = z^3 - 0.9 z^2 + 0.25 z - 0.225.
  const double cubic[3] = {-0.9, 0.25, -0.225};
  EXPECT_NEAR(detail::max_root_radius(cubic, 3), 0.9, 1e-10);
  const double cubic2[3] = {-0.2, -1.0, 0.2};  // (z - 0.2)(z^2 - 1): radius 1
  EXPECT_NEAR(detail::max_root_radius(cubic2, 3), 1.0, 1e-10);
}

TEST(Lti, ForwardBackwardAllocateNothingAndFloatAgrees) {
  const Lti<double> l(56, 14, 2, 2, 0, InitialState::kSteadyState);
  const Lti<float> lf(56, 14, 2, 2, 0, InitialState::kSteadyState);
  const Shape s{90, 32};
  Rng rng(3);
  VectorX<double> c(l.param_size());
  l.init(c, rng);
  const MatrixX<double> x = random_input(56, s.cols(), 1);
  auto ws = l.make_workspace(s);
  MatrixX<double> y(14, s.cols()), dx(56, s.cols());
  const MatrixX<double> dy = random_input(14, s.cols(), 2);
  VectorX<double> g = VectorX<double>::Zero(c.size());
  {
    motiongen::test::AllocationCounter guard;
    l.forward(c, x, y, ws);
    l.backward(c, ws, dy, dx, 0, g);
    EXPECT_EQ(guard.count(), 0u);
  }
  auto wsf = lf.make_workspace(s);
  MatrixX<float> yf(14, s.cols());
  const VectorX<float> cf = c.cast<float>();
  const MatrixX<float> xf = x.cast<float>();
  lf.forward(cf, xf, yf, wsf);
  EXPECT_LT((yf.cast<double>() - y).norm() / y.norm(), 1e-5);
  // Float's gradients agree with double's to float precision (the kernels accumulate in S).
  MatrixX<float> dxf(56, s.cols());
  VectorX<float> gf = VectorX<float>::Zero(c.size());
  lf.backward(cf, wsf, dy.cast<float>(), dxf, 0, gf);
  EXPECT_LT((gf.cast<double>() - g).norm() / g.norm(), 1e-4);
  EXPECT_LT((dxf.cast<double>() - dx).norm() / dx.norm(), 1e-5);
}

}  // namespace
}  // namespace motiongen::nn
