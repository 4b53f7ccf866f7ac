// Losses, L2, optimizers, schedules, clipping, batching, early stopping, save/load. The learning
// (convergence) tests are in slow_learning.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <numeric>
#include <fstream>
#include <thread>
#include <vector>

#include "motiongen/nn/activation.hpp"
#include "motiongen/nn/checkpoint.hpp"
#include "motiongen/nn/loss.hpp"
#include "motiongen/nn/lti.hpp"
#include "motiongen/nn/models.hpp"
#include "motiongen/nn/network.hpp"
#include "motiongen/nn/optimizer.hpp"
#include "motiongen/nn/schedule.hpp"
#include "motiongen/nn/serialize.hpp"
#include "motiongen/nn/standardize.hpp"
#include "motiongen/nn/training.hpp"
#include "nn_test_util.hpp"

namespace motiongen::nn {
namespace {

using test::random_input;
using test::simulate;

TEST(Loss, MseAndMaskedMseGradients) {
  const MatrixX<double> y = random_input(3, 8, 1), target = random_input(3, 8, 2);
  MatrixX<double> dy(3, 8);
  const double l = mse_loss<double>(y, target, dy);
  EXPECT_NEAR(l, (y - target).squaredNorm() / 24.0, 1e-14);
  const Eigen::VectorXd yf = Eigen::Map<const Eigen::VectorXd>(y.data(), 24);
  auto f = [&](const Eigen::VectorXd& v) {
    return mse_loss<double>(Eigen::Map<const MatrixX<double>>(v.data(), 3, 8), target, no_input_grad<double>());
  };
  EXPECT_LT(motiongen::test::relative_error(Eigen::Map<Eigen::VectorXd>(dy.data(), 24),
                                            motiongen::test::numerical_gradient(f, yf)), 1e-8);
  // Two sequences of 4 steps, the second only 2 long: its last two columns do not count.
  const std::vector<Index> len{4, 2};
  const double lm = masked_mse_loss<double>(y, target, len, dy);
  double ref = 0;
  for (Index t = 0; t < 4; ++t) ref += (y.col(t * 2) - target.col(t * 2)).squaredNorm();
  for (Index t = 0; t < 2; ++t) ref += (y.col(t * 2 + 1) - target.col(t * 2 + 1)).squaredNorm();
  EXPECT_NEAR(lm, ref / (3 * 6), 1e-14);
  EXPECT_EQ(dy.col(5).norm() + dy.col(7).norm(), 0.0);
  auto fm = [&](const Eigen::VectorXd& v) {
    return masked_mse_loss<double>(Eigen::Map<const MatrixX<double>>(v.data(), 3, 8), target, len, no_input_grad<double>());
  };
  EXPECT_LT(motiongen::test::relative_error(Eigen::Map<Eigen::VectorXd>(dy.data(), 24),
                                            motiongen::test::numerical_gradient(fm, yf)), 1e-8);
  EXPECT_THROW(masked_mse_loss<double>(y, target, std::vector<Index>{5, 1}, dy), Error);
  EXPECT_THROW(mse_loss<double>(y, MatrixX<double>::Zero(3, 7), dy), Error);
  // A warm-up of 1 step drops t = 0 of both sequences as well (3 + 1 steps count).
  const double lw = masked_mse_loss<double>(y, target, len, dy, 1);
  double refw = 0;
  for (Index t = 1; t < 4; ++t) refw += (y.col(t * 2) - target.col(t * 2)).squaredNorm();
  refw += (y.col(3) - target.col(3)).squaredNorm();
  EXPECT_NEAR(lw, refw / (3 * 4), 1e-14);
  EXPECT_EQ(dy.col(0).norm() + dy.col(1).norm() + dy.col(5).norm(), 0.0);
  auto fw = [&](const Eigen::VectorXd& v) {
    return masked_mse_loss<double>(Eigen::Map<const MatrixX<double>>(v.data(), 3, 8), target, len, no_input_grad<double>(), 1);
  };
  EXPECT_LT(motiongen::test::relative_error(Eigen::Map<Eigen::VectorXd>(dy.data(), 24),
                                            motiongen::test::numerical_gradient(fw, yf)), 1e-8);
  EXPECT_THROW(masked_mse_loss<double>(y, target, len, dy, 4), Error);   // nothing left to count
  EXPECT_THROW(masked_mse_loss<double>(y, target, len, dy, -1), Error);
}

TEST(Loss, L2AndMetrics) {
  VectorX<double> p(3), g = VectorX<double>::Zero(3), mask(3);
  p << 1, -2, 3;
  mask << 1, 0, 1;
  EXPECT_DOUBLE_EQ(l2_penalty(p, 0.5, g, &mask), 0.5 * 10.0);
  EXPECT_DOUBLE_EQ(g(1), 0.0);
  EXPECT_DOUBLE_EQ(g(2), 3.0);
  MatrixX<double> y(1, 4), yh(1, 4);
  y << 1, 2, 3, 4;
  yh << 1, 2, 3, 4;
  EXPECT_DOUBLE_EQ(fit_index<double>(yh, y), 100.0);
  yh.setConstant(2.5);
  EXPECT_NEAR(fit_index<double>(yh, y), 0.0, 1e-12);
  EXPECT_NEAR(rmse<double>(yh, y), std::sqrt(1.25), 1e-14);
}

TEST(Optimizer, AdamFirstStepsByHand) {
  VectorX<double> p(2), g(2);
  p << 1.0, -1.0;
  g << 0.5, -2.0;
  Adam<double> adam(2);
  adam.step(p, g, 0.1);
  // Step 1 of bias-corrected Adam moves every coordinate by lr * sign(g) (up to eps).
  EXPECT_NEAR(p(0), 0.9, 1e-7);
  EXPECT_NEAR(p(1), -0.9, 1e-7);
  // Step 2 with the same gradient: m_hat = g, v_hat = g^2 again.
  adam.step(p, g, 0.1);
  EXPECT_NEAR(p(0), 0.8, 1e-7);
  // AdamW decays decoupled from the gradient; Adam's L2 goes through the moments.
  VectorX<double> pw = VectorX<double>::Constant(1, 2.0), zero = VectorX<double>::Zero(1);
  auto adamw = Adam<double>::adamw(1, 0.1);
  adamw.step(pw, zero, 0.5);
  EXPECT_NEAR(pw(0), 2.0 - 0.5 * 0.1 * 2.0, 1e-12);
  // Frozen entries never move, even under weight decay.
  VectorX<double> pm(2), mask(2);
  pm << 1.0, 1.0;
  mask << 0.0, 1.0;
  adamw.reset();
  auto adamw2 = Adam<double>::adamw(2, 0.1);
  adamw2.step(pm, VectorX<double>::Ones(2), 0.1, &mask);
  EXPECT_EQ(pm(0), 1.0);
  EXPECT_LT(pm(1), 1.0);
  Sgd<double> sgd(1, {0.9, 0.0});
  VectorX<double> ps = VectorX<double>::Zero(1);
  sgd.step(ps, VectorX<double>::Ones(1), 0.1);
  sgd.step(ps, VectorX<double>::Ones(1), 0.1);
  EXPECT_NEAR(ps(0), -0.1 - 0.19, 1e-14);
  EXPECT_THROW(adam.step(p, VectorX<double>::Ones(3), 0.1), Error);
}

// The vectorized step against the textbook per-element form (Kingma & Ba, alg. 1, with coupled
// L2 or decoupled decay and a trainable mask), over several steps and odd sizes.
TEST(Optimizer, AdamMatchesPerElementReference) {
  for (bool decoupled : {false, true})
    for (Index n : {1, 7, 37}) {
      Adam<double>::Options o;
      o.weight_decay = 0.03;
      o.decoupled = decoupled;
      Adam<double> adam(n, o);
      Rng rng(11);
      VectorX<double> p(n), m = VectorX<double>::Zero(n), v = VectorX<double>::Zero(n), mask(n);
      rng.fill_normal(p);
      for (Index k = 0; k < n; ++k) mask(k) = k % 3 == 1 ? 0.0 : 1.0;
      VectorX<double> ref = p;
      for (int t = 1; t <= 6; ++t) {
        VectorX<double> g(n);
        rng.fill_normal(g);
        const double lr = 1e-2 * t;
        adam.step(p, g, lr, t % 2 == 0 ? &mask : nullptr);
        for (Index k = 0; k < n; ++k) {
          if (t % 2 == 0 && mask(k) == 0.0) continue;
          double gk = g(k);
          if (decoupled) ref(k) -= lr * 0.03 * ref(k);
          else gk += 0.03 * ref(k);
          m(k) = 0.9 * m(k) + 0.1 * gk;
          v(k) = 0.999 * v(k) + 0.001 * gk * gk;
          const double mh = m(k) / (1 - std::pow(0.9, t)), vh = v(k) / (1 - std::pow(0.999, t));
          ref(k) -= lr * mh / (std::sqrt(vh) + 1e-8);
        }
        EXPECT_LT((p - ref).cwiseAbs().maxCoeff(), 1e-12) << "n=" << n << " step " << t;
      }
    }
}

TEST(Optimizer, ClippingAndSchedules) {
  VectorX<double> g(2);
  g << 3.0, 4.0;
  EXPECT_DOUBLE_EQ(clip_grad_norm(g, 1.0), 5.0);
  EXPECT_NEAR(g.norm(), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(clip_grad_norm(g, 2.0), 1.0);
  EXPECT_NEAR(g.norm(), 1.0, 1e-15);
  g << 30.0, 40.0;
  EXPECT_DOUBLE_EQ(clip_grad_norm(g, kNoClip), 50.0);  // "off": the norm, nothing scaled
  EXPECT_EQ(g(1), 40.0);
  EXPECT_THROW(clip_grad_norm(g, 0.0), Error);
  EXPECT_THROW(clip_grad_norm(g, std::nan("")), Error);
  EXPECT_DOUBLE_EQ(ConstantSchedule{2e-4}(12345), 2e-4);
  const TriangularCyclicSchedule tri{1e-4, 4e-4, 50};  // SAC chapter: 100-episode cycles
  EXPECT_DOUBLE_EQ(tri(0), 1e-4);
  EXPECT_NEAR(tri(25), 2.5e-4, 1e-18);
  EXPECT_DOUBLE_EQ(tri(50), 4e-4);
  EXPECT_NEAR(tri(75), 2.5e-4, 1e-18);
  EXPECT_DOUBLE_EQ(tri(100), 1e-4);
  EXPECT_DOUBLE_EQ(tri(150), 4e-4);
}

TEST(Training, SplitBatchesPackingEarlyStopping) {
  Rng a(3), b(3);
  const auto s1 = train_validation_split(100, 0.2, a);
  const auto s2 = train_validation_split(100, 0.2, b);
  EXPECT_EQ(s1.validation.size(), 20u);
  EXPECT_EQ(s1.train.size(), 80u);
  EXPECT_EQ(s1.train, s2.train);
  std::vector<int> seen(100, 0);
  for (auto k : s1.train) ++seen[static_cast<std::size_t>(k)];
  for (auto k : s1.validation) ++seen[static_cast<std::size_t>(k)];
  for (int c : seen) EXPECT_EQ(c, 1);
  MiniBatches mb(s1.train, 32);
  EXPECT_EQ(mb.batches_per_epoch(), 3);
  mb.start_epoch(a);
  Index total = 0, count = 0;
  for (auto batch = mb.next(); !batch.empty(); batch = mb.next()) {
    total += static_cast<Index>(batch.size());
    ++count;
  }
  EXPECT_EQ(total, 80);
  EXPECT_EQ(count, 3);
  MiniBatches mbd(s1.train, 32, true);
  EXPECT_EQ(mbd.batches_per_epoch(), 2);

  std::vector<MatrixX<double>> seqs{random_input(2, 3, 1), random_input(2, 5, 2)};
  MatrixX<double> packed(2, 5 * 2);
  std::vector<Index> lengths(2);
  const std::vector<Index> idx{0, 1};
  pack_sequences<double>(seqs, idx, packed, lengths);
  EXPECT_EQ(lengths[0], 3);
  EXPECT_EQ(lengths[1], 5);
  EXPECT_EQ((packed.col(2 * 2) - seqs[0].col(2)).norm(), 0.0);
  EXPECT_EQ((packed.col(4 * 2 + 1) - seqs[1].col(4)).norm(), 0.0);
  EXPECT_EQ(packed.col(4 * 2).norm(), 0.0);

  EarlyStopping es(2);
  EXPECT_TRUE(es.update(1.0));
  EXPECT_TRUE(es.update(0.5));
  EXPECT_FALSE(es.update(0.6));
  EXPECT_FALSE(es.should_stop());
  EXPECT_FALSE(es.update(0.7));
  EXPECT_TRUE(es.should_stop());
  EXPECT_EQ(es.best_epoch(), 2);
  const auto line = progress_line(3, 10, 1e-3, 2e-3, 1.25);
  EXPECT_NE(line.find("epoch     3/10"), std::string::npos) << line;
  EXPECT_NE(line.find("val 2.0000e-03"), std::string::npos) << line;
  EXPECT_NE(line.find("at most 3 s left"), std::string::npos) << line;  // 1.25 s / 3 epochs x 7 left
  const auto open_ended = progress_line(3, 0, 1e-3, std::nan(""), 1.25);
  EXPECT_NE(open_ended.find("epoch     3  train"), std::string::npos) << open_ended;
  EXPECT_EQ(open_ended.find("left"), std::string::npos) << open_ended;
}

// A training loop of the usual shape (shuffled mini-batches, input noise from the loop's Rng,
// Adam under a step schedule, early stopping with a snapshot), resumable from a checkpoint.
struct ResumableLoop {
  Network<Mlp2<double>> net{Mlp2<double>(Linear<double>(3, 16), Relu<double>(16), Linear<double>(16, 2))};
  Adam<double> adam{net.param_size(), Adam<double>::Options{0.9, 0.999, 1e-8, 1e-4, false}};
  Rng rng{5};
  MiniBatches batches;
  EarlyStopping stopping{50};
  std::uint64_t epoch = 0, step = 0;
  VectorX<double> best;
  MatrixX<double> x, y, xv, yv;

  ResumableLoop() : batches(iota(40), 8) {
    x = random_input(3, 40, 1);
    xv = random_input(3, 10, 2);
    auto f = [](const MatrixX<double>& in) {
      MatrixX<double> out(2, in.cols());
      out.row(0) = (in.row(0).array() * in.row(1).array()).matrix();
      out.row(1) = in.row(2).array().sin().matrix();
      return out;
    };
    y = f(x);
    yv = f(xv);
    Rng init(3);
    net.init(init);
  }
  static std::vector<Index> iota(Index n) {
    std::vector<Index> v(static_cast<std::size_t>(n));
    std::iota(v.begin(), v.end(), Index{0});
    return v;
  }
  void run(int epochs) {
    for (int e = 0; e < epochs; ++e, ++epoch) {
      batches.start_epoch(rng);
      for (auto b = batches.next(); !b.empty(); b = batches.next(), ++step) {
        const auto B = static_cast<Index>(b.size());
        MatrixX<double> xb(3, B), yb(2, B), out(2, B), dy(2, B);
        for (Index j = 0; j < B; ++j) {
          xb.col(j) = x.col(b[static_cast<std::size_t>(j)]);
          for (Index i = 0; i < 3; ++i) xb(i, j) += 0.01 * rng.normal();
          yb.col(j) = y.col(b[static_cast<std::size_t>(j)]);
        }
        auto ws = net.make_workspace(Shape{1, B});
        net.forward(xb, out, ws);
        mse_loss<double>(out, yb, dy);
        net.zero_grad();
        net.backward(ws, dy);
        adam.step(net.params(), net.grads(), 1e-2 / (1.0 + 0.01 * static_cast<double>(step)));
      }
      auto wsv = net.make_workspace(Shape{1, 10});
      MatrixX<double> outv(2, 10);
      net.forward(xv, outv, wsv);
      if (stopping.update(mse_loss<double>(outv, yv, no_input_grad<double>()))) best = net.params();
    }
  }
  [[nodiscard]] Checkpoint<double> checkpoint() const {
    return {net.params(), adam.state(), rng.state(), epoch, step, stopping.state(), batches.order(), best};
  }
  void restore(const Checkpoint<double>& c) {
    net.params() = c.params;
    adam.set_state(c.adam);
    rng.set_state(c.rng);
    epoch = c.epoch;
    step = c.step;
    stopping.set_state(c.stopping);
    batches.set_order(c.batch_order);
    best = c.best_params;
  }
};

TEST(Checkpoint, ResumedRunIsBitIdenticalToAnUninterruptedOne) {
  const auto dir = std::filesystem::temp_directory_path() / "motiongen_nn_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "resume.mgckp").string();
  ResumableLoop straight;
  straight.run(9);
  ResumableLoop first;
  first.run(4);
  save_checkpoint(path, first.net.layer(), first.checkpoint());
  ResumableLoop resumed;  // a fresh process would build the same objects, then load
  resumed.restore(load_checkpoint(path, resumed.net.layer()));
  resumed.run(5);
  ASSERT_EQ(resumed.net.params().size(), straight.net.params().size());
  for (Index k = 0; k < straight.net.params().size(); ++k)
    ASSERT_EQ(resumed.net.params()(k), straight.net.params()(k)) << "parameter " << k;
  EXPECT_EQ(resumed.step, straight.step);
  EXPECT_EQ(resumed.adam.steps(), straight.adam.steps());
  EXPECT_TRUE(resumed.rng.state() == straight.rng.state());
  EXPECT_EQ(resumed.stopping.best(), straight.stopping.best());
  EXPECT_EQ(resumed.best, straight.best);
  // Without the optimizer state (only the parameters), the continuation differs: the check can fail.
  ResumableLoop params_only;
  params_only.net.params() = first.net.params();
  params_only.rng.set_state(first.rng.state());
  params_only.batches.set_order(first.batches.order());
  params_only.step = first.step;
  params_only.run(5);
  EXPECT_GT((params_only.net.params() - straight.net.params()).norm(), 0.0);
}

TEST(Checkpoint, CorruptTruncatedAndMismatchedFilesAreClearErrors) {
  ResumableLoop loop;
  loop.run(1);
  const auto bytes = encode_checkpoint(loop.net.describe(), loop.checkpoint());
  const auto desc = loop.net.describe();
  const Index n = loop.net.param_size();
  auto message = [&](const std::vector<unsigned char>& b, const std::string& d, Index count) {
    try {
      decode_checkpoint<double>(b, d, count, "ck.mgckp");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(bytes, desc, n), "");
  auto flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  EXPECT_NE(message(flipped, desc, n).find("checksum"), std::string::npos);
  const std::vector<unsigned char> truncated(bytes.begin(), bytes.end() - 20);
  EXPECT_NE(message(truncated, desc, n).find("ck.mgckp"), std::string::npos);
  EXPECT_NE(message(bytes, "Sequential(Linear(3,17))", n).find("model mismatch"), std::string::npos);
  EXPECT_NE(message(std::vector<unsigned char>(40, 'x'), desc, n).find("not a motiongen training checkpoint"),
            std::string::npos);
  try {
    decode_checkpoint<float>(bytes, desc, n, "ck.mgckp");
    ADD_FAILURE() << "a double checkpoint loaded into a float run";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("double"), std::string::npos) << e.what();
  }
  // Options that differ from the optimizer's are named.
  auto c = loop.checkpoint();
  c.adam.options.beta2 = 0.99;
  EXPECT_THROW(loop.adam.set_state(c.adam), Error);
  // An order that is not a permutation of the batches' indices.
  std::vector<Index> bad = loop.batches.order();
  bad[0] = bad[1];
  EXPECT_THROW(loop.batches.set_order(bad), Error);
}

TEST(Serialize, RoundTripAndClearErrorsLeaveModelUnchanged) {
  const auto dir = std::filesystem::temp_directory_path() / "motiongen_nn_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "fin_dwh.mgnn").string();
  Network net(Sequential(Standardize<double>(42), make_fin_dwh<double>()));
  Rng rng(1);
  net.init(rng);
  net.layer().layer<0>().fit(net.params().head(84), random_input(42, 20, 3) * 5.0);
  save_params(path, net.layer(), net.params());
  VectorX<double> loaded;
  load_params(path, net.layer(), loaded);
  EXPECT_EQ((loaded - net.params()).norm(), 0.0);
  // float model from a double file (values converted).
  Sequential fnet(Standardize<float>(42), make_fin_dwh<float>());
  VectorX<float> pf;
  load_params(path, fnet, pf);
  EXPECT_LT((pf.cast<double>() - net.params()).norm() / net.params().norm(), 1e-7);

  std::ifstream in(path, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto write = [&](const std::vector<char>& b, const std::string& name) {
    const std::string p = (dir / name).string();
    std::ofstream o(p, std::ios::binary | std::ios::trunc);
    o.write(b.data(), static_cast<std::streamsize>(b.size()));
    return p;
  };
  auto expect_error = [&](const std::string& p, const std::string& words) {
    VectorX<double> keep = VectorX<double>::Constant(3, 7.0);
    try {
      load_params(p, net.layer(), keep);
      ADD_FAILURE() << "no error for " << p;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
    EXPECT_EQ(keep.size(), 3);  // unchanged
    EXPECT_EQ(keep(0), 7.0);
  };
  expect_error(write(std::vector<char>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 2)), "half"),
               "truncated");
  expect_error(write(std::vector<char>(bytes.begin(), bytes.end() - 3), "short"), "truncated");
  expect_error(write(std::vector<char>{'P', 'K', 3, 4, 0, 0, 0, 0, 1, 2}, "zip"), "not a motiongen parameter file");
  auto corrupt = bytes;
  corrupt[corrupt.size() / 2] = static_cast<char>(corrupt[corrupt.size() / 2] ^ 0x40);
  expect_error(write(corrupt, "corrupt"), "checksum");
  // Same parameter count, different structure.
  Sequential other(Standardize<double>(42), make_fin_dwh<double>());
  const std::string other_path = (dir / "mlp.mgnn").string();
  const auto mlp = make_mlp<double>();
  VectorX<double> pm = VectorX<double>::Zero(mlp.param_size());
  save_params(other_path, mlp, pm);
  expect_error(other_path, "model mismatch");
  expect_error((dir / "does_not_exist").string(), "cannot open");
  std::filesystem::remove_all(dir);
}


TEST(Network, ThreadsShareOneParameterVector) {
  // Parameters are read-only during forward; each thread owns a workspace.
  Network net(make_fin_dwh<double>());
  Rng rng(4);
  net.init(rng);
  const Shape s{20, 3};
  const MatrixX<double> x1 = random_input(42, s.cols(), 1), x2 = random_input(42, s.cols(), 2);
  MatrixX<double> y1(14, s.cols()), y2(14, s.cols()), r1(14, s.cols()), r2(14, s.cols());
  {
    auto ws = net.make_workspace(s);
    net.forward(x1, r1, ws);
    net.forward(x2, r2, ws);
  }
  auto run = [&](const MatrixX<double>& x, MatrixX<double>& y) {
    auto ws = net.make_workspace(s);
    for (int k = 0; k < 20; ++k) net.forward(x, y, ws);
  };
  std::thread a(run, std::cref(x1), std::ref(y1)), b(run, std::cref(x2), std::ref(y2));
  a.join();
  b.join();
  EXPECT_EQ((y1 - r1).norm(), 0.0);
  EXPECT_EQ((y2 - r2).norm(), 0.0);
}

TEST(Training, MlpWithMiniBatchesValidationAndEarlyStopping) {
  // y = [sin(2 x0) + 0.5 x1^2; x0 x1] on 600 samples; 20 % validation.
  const Index n = 600;
  const MatrixX<double> x = random_input(2, n, 1);
  MatrixX<double> y(2, n);
  for (Index j = 0; j < n; ++j) {
    y(0, j) = std::sin(2 * x(0, j)) + 0.5 * x(1, j) * x(1, j);
    y(1, j) = x(0, j) * x(1, j);
  }
  Rng rng(2);
  const auto split = train_validation_split(n, 0.2, rng);
  Network net(Sequential(Standardize<double>(2), Linear<double>(2, 32), Tanh<double>(32), Linear<double>(32, 32),
                         Tanh<double>(32), Linear<double>(32, 2)));
  net.init(rng);
  MatrixX<double> xt(2, static_cast<Index>(split.train.size()));
  gather_columns<double>(x, split.train, xt);
  net.layer().layer<0>().fit(net.params().head(4), xt);
  const Index batch = 32;
  MiniBatches batches(split.train, batch, /*drop_last=*/true);  // one workspace shape
  auto ws = net.make_workspace(Shape{1, batch});
  const auto nv = static_cast<Index>(split.validation.size());
  auto wsv = net.make_workspace(Shape{1, nv});
  MatrixX<double> xb(2, batch), yb(2, batch), yhat(2, batch), dy(2, batch);
  MatrixX<double> xv(2, nv), yv(2, nv), yhv(2, nv);
  gather_columns<double>(x, split.validation, xv);
  gather_columns<double>(y, split.validation, yv);
  Adam<double> adam(net.param_size());
  const VectorX<double> mask = net.trainable_mask();
  EarlyStopping stop(15, 1e-6);
  VectorX<double> best = net.params();
  Stopwatch sw;
  double first_val = 0;
  int epoch = 0;
  for (epoch = 1; epoch <= 400 && !stop.should_stop(); ++epoch) {
    batches.start_epoch(rng);
    double train_loss = 0;
    Index count = 0;
    for (auto idx = batches.next(); !idx.empty(); idx = batches.next()) {
      gather_columns<double>(x, idx, xb);
      gather_columns<double>(y, idx, yb);
      net.forward(xb, yhat, ws);
      train_loss += mse_loss<double>(yhat, yb, dy);
      ++count;
      net.zero_grad();
      net.backward(ws, dy);
      l2_penalty(net.params(), 1e-6, net.grads(), &mask);
      adam.step(net.params(), net.grads(), 3e-3, &mask);
    }
    net.forward(xv, yhv, wsv);
    const double val = mse_loss<double>(yhv, yv, no_input_grad<double>());
    if (epoch == 1) first_val = val;
    if (stop.update(val)) best = net.params();
    if (epoch % 50 == 0) std::printf("  %s\n", progress_line(epoch, 400, train_loss / count, val, sw.seconds()).c_str());
  }
  net.params() = best;
  std::printf("[learning] MLP regression: best validation MSE %.2e at epoch %d (first %.2e)\n", stop.best(),
              stop.best_epoch(), first_val);
  EXPECT_LT(stop.best(), 0.02 * first_val);
  EXPECT_LT(stop.best(), 2e-2);
}

TEST(Training, RaggedSequencesWithMaskedLoss) {
  // Sequences of 20-30 steps from a Wiener system (LTI -> tanh), learned by a DWH-style branch
  // on padded time-major batches; padded steps must not matter.
  Rng rng(5);
  std::vector<MatrixX<double>> inputs, targets;
  for (int k = 0; k < 24; ++k) {
    const Index len = 20 + static_cast<Index>(rng.uniform_index(11));
    MatrixX<double> u(2, len);
    rng.fill_uniform(u, -1.5, 1.5);
    const Shape s{len, 1};
    const MatrixX<double> v = simulate({0.5, 0.2}, {-0.6}, u.row(0), s) + simulate({0.3}, {-0.3}, u.row(1), s);
    inputs.push_back(u);
    targets.push_back(v.array().tanh().matrix());
  }
  const Index B = 8, T = 30;
  Network net(make_dwh_branch<double>(2, 3, 12, 1, 2, 2));
  net.init(rng);
  auto ws = net.make_workspace(Shape{T, B});
  MatrixX<double> xb(2, T * B), yb(1, T * B), yhat(1, T * B), dy(1, T * B);
  std::vector<Index> lengths(static_cast<std::size_t>(B)), lengths_y(static_cast<std::size_t>(B));
  std::vector<Index> all(24);
  std::iota(all.begin(), all.end(), Index{0});
  MiniBatches batches(all, B);
  Adam<double> adam(net.param_size());
  double first = 0, last = 0;
  for (int epoch = 0; epoch < 300; ++epoch) {
    batches.start_epoch(rng);
    double sum = 0;
    for (auto idx = batches.next(); !idx.empty(); idx = batches.next()) {
      pack_sequences<double>(inputs, idx, xb, lengths);
      pack_sequences<double>(targets, idx, yb, lengths_y);
      for (Index j = 0; j < xb.cols(); ++j)  // garbage in the padding must not leak into the loss
        if (j / B >= lengths[static_cast<std::size_t>(j % B)]) xb.col(j).setConstant(50.0);
      net.forward(xb, yhat, ws);
      sum += masked_mse_loss<double>(yhat, yb, lengths, dy);
      net.zero_grad();
      net.backward(ws, dy);
      adam.step(net.params(), net.grads(), 1e-2);
    }
    if (epoch == 0) first = sum / 3;
    last = sum / 3;
  }
  std::printf("[learning] ragged sequences: masked MSE %.2e -> %.2e\n", first, last);
  EXPECT_LT(last, 0.05 * first);
}

}  // namespace
}  // namespace motiongen::nn
