// Datasets (recording, the file format and its errors), the eq. 2.8 inputs, the inverted data,
// and the corrected command (residual target, Savitzky-Golay filter in the loop).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "error_message.hpp"
#include "motiongen/nn/models.hpp"
#include "motiongen/tracking/learning.hpp"

namespace motiongen::tracking {
namespace {

using ::testing::HasSubstr;

// A small dataset with hand-made values: record r, joint j, sample t.
TrackingDataset tiny_dataset() {
  TrackingDataset ds;
  ds.dof = 2;
  ds.dt = 0.05;
  for (int r = 0; r < 2; ++r) {
    TrackingRecord rec;
    rec.max_speed = 0.6 + 0.2 * r;
    rec.payload_kg = 0.25 * r;
    rec.extra_time_s = 0.1 * r;
    const int n = 4 + r;
    for (Eigen::MatrixXd* m : {&rec.q_r, &rec.qd_r, &rec.qdd_r, &rec.q_o, &rec.qd_o, &rec.qdd_o}) m->resize(2, n);
    for (int t = 0; t < n; ++t)
      for (int j = 0; j < 2; ++j) {
        const double base = 100 * r + 10 * j + t;
        rec.q_r(j, t) = base;
        rec.qd_r(j, t) = base + 0.1;
        rec.qdd_r(j, t) = base + 0.2;
        rec.q_o(j, t) = base + 0.5;
        rec.qd_o(j, t) = base + 0.6;
        rec.qdd_o(j, t) = base + 0.7;
      }
    ds.records.push_back(rec);
  }
  return ds;
}

std::filesystem::path temp_file(const std::string& name) { return std::filesystem::temp_directory_path() / name; }

TEST(Dataset, RoundTripsExactly) {
  const auto ds = tiny_dataset();
  const auto path = temp_file("motiongen_test_dataset.mgtrack");
  save_dataset(path, ds);
  const auto back = load_dataset(path);
  ASSERT_EQ(back.records.size(), 2u);
  EXPECT_EQ(back.dof, 2);
  EXPECT_EQ(back.dt, 0.05);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(back.records[r].q_r, ds.records[r].q_r);
    EXPECT_EQ(back.records[r].qdd_o, ds.records[r].qdd_o);
    EXPECT_EQ(back.records[r].max_speed, ds.records[r].max_speed);
    EXPECT_EQ(back.records[r].payload_kg, ds.records[r].payload_kg);
    EXPECT_EQ(back.records[r].extra_time_s, ds.records[r].extra_time_s);
  }
  EXPECT_NEAR(back.duration_s(), 9 * 0.05, 1e-12);
  std::filesystem::remove(path);
}

TEST(Dataset, TruncatedCorruptForeignAndNewerFilesAreNamedErrors) {
  const auto bytes = encode_dataset(tiny_dataset());
  auto truncated = bytes;
  truncated.resize(bytes.size() - 20);
  EXPECT_THAT(test::error_message([&] { decode_dataset(truncated, "t.mgtrack"); }), HasSubstr("'t.mgtrack' is corrupt or truncated"));
  auto tiny = bytes;
  tiny.resize(5);
  EXPECT_THAT(test::error_message([&] { decode_dataset(tiny, "t.mgtrack"); }), HasSubstr("is truncated"));
  auto corrupt = bytes;
  corrupt[100] ^= 0x40;
  EXPECT_THAT(test::error_message([&] { decode_dataset(corrupt, "c.mgtrack"); }), HasSubstr("checksum mismatch"));
  auto foreign = bytes;
  foreign[0] = 'X';
  EXPECT_THAT(test::error_message([&] { decode_dataset(foreign, "f.bin"); }), HasSubstr("not a motiongen tracking dataset"));
  auto newer = bytes;
  newer[8] = 2;
  EXPECT_THAT(test::error_message([&] { decode_dataset(newer, "n.mgtrack"); }), HasSubstr("format version 2"));
  EXPECT_THAT(test::error_message([&] { load_dataset(temp_file("motiongen_no_such_file.mgtrack")); }), HasSubstr("cannot open"));
  // A record claiming more samples than the file holds, with a valid checksum over the lie.
  auto lying = bytes;
  lying.resize(lying.size() - 8);
  lying[32] = 0xFF;  // first record's N
  binary::put_uint<std::uint64_t>(lying, binary::fnv1a(lying.data(), lying.size()));
  EXPECT_THAT(test::error_message([&] { decode_dataset(lying, "l.mgtrack"); }), HasSubstr("more than the file holds"));
}

TEST(Learning, StepInputsAndNextStatesFollowEquation28) {
  const auto ds = tiny_dataset();
  const auto& r = ds.records[0];
  const auto x = step_inputs(r.q_r, r.qd_r, r.qdd_r);
  ASSERT_EQ(x.rows(), 12);
  ASSERT_EQ(x.cols(), 3);
  // Column t = 1, joint 1: q(1), qd(1), qdd(1) then q(2), qd(2), qdd(2).
  EXPECT_EQ(x(1, 1), 11.0);
  EXPECT_EQ(x(3, 1), 11.1);
  EXPECT_EQ(x(5, 1), 11.2);
  EXPECT_EQ(x(7, 1), 12.0);
  EXPECT_EQ(x(9, 1), 12.1);
  EXPECT_EQ(x(11, 1), 12.2);
  const auto y = next_states(r.q_o, r.qd_o);
  EXPECT_EQ(y(0, 0), 1.5);   // q_o(joint 0, t = 1)
  EXPECT_EQ(y(3, 2), 13.6);  // qd_o(joint 1, t = 3)
  EXPECT_EQ(input_next_states(x).col(1), Eigen::Vector4d(2.0, 12.0, 2.1, 12.1));
}

TEST(Learning, InvertedDataSwapsGoalAndCommand) {
  const auto ds = tiny_dataset();
  const std::vector<Index> both = {0, 1};
  const auto fwd = forward_data(ds, both, Target::kAbsolute), inv = inverted_data(ds, both, Target::kAbsolute);
  ASSERT_EQ(inv.x.size(), 2u);
  // Forward: reference in, observation out. Inverted: observation in, reference out.
  EXPECT_EQ(fwd.x[1], step_inputs(ds.records[1].q_r, ds.records[1].qd_r, ds.records[1].qdd_r));
  EXPECT_EQ(fwd.y[1], next_states(ds.records[1].q_o, ds.records[1].qd_o));
  EXPECT_EQ(inv.x[1], step_inputs(ds.records[1].q_o, ds.records[1].qd_o, ds.records[1].qdd_o));
  EXPECT_EQ(inv.y[1], next_states(ds.records[1].q_r, ds.records[1].qd_r));
  // Residual targets: the command minus the goal's next state (here -0.5 everywhere).
  const auto res = inverted_data(ds, both, Target::kResidual);
  EXPECT_TRUE(res.y[0].isApprox(Eigen::MatrixXd::Constant(4, 3, -0.5)));
  EXPECT_EQ(inv.columns(), 3 + 4);
}

TEST(Learning, CorrectedCommandAddsTheResidualAndFiltersOnlyTheCorrection) {
  // Zero weights: the network outputs its output statistics' mean, a constant correction.
  nn::Network net(standardized(nn::make_mlp<double>(12, 8, 8, 4)));
  net.params().setZero();
  Statistics in{Eigen::VectorXd::Zero(12), Eigen::VectorXd::Ones(12)}, out{Eigen::VectorXd::Zero(4), Eigen::VectorXd::Ones(4)};
  set_statistics(net, in, out);
  const Index n = 40;
  Eigen::MatrixXd q(2, n), qd(2, n), qdd = Eigen::MatrixXd::Zero(2, n);
  for (Index t = 0; t < n; ++t) {
    q(0, t) = 0.01 * t * t;
    q(1, t) = (t % 2) ? 1.0 : -1.0;  // a reference the filter would flatten
    qd(0, t) = 0.02 * t;
    qd(1, t) = 0.5 * q(1, t);
  }
  // No correction: the command is the reference, untouched by the filter.
  auto c = corrected_command(net, false, q, qd, qdd);
  EXPECT_LT((c.q - q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((c.qd - qd).cwiseAbs().maxCoeff(), 1e-12);
  // A constant correction of 0.1 from step 1 on: the filtered correction (0 at step 0, then 0.1)
  // is added to the reference; away from the start it is exactly 0.1.
  out.mean.setConstant(0.1);
  set_statistics(net, in, out);
  c = corrected_command(net, false, q, qd, qdd);
  Eigen::MatrixXd correction = Eigen::MatrixXd::Constant(2, n, 0.1);
  correction.col(0).setZero();
  EXPECT_LT((c.q - (q + savitzky_golay(correction, 21, 2))).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((c.q.middleCols(15, 20) - q.middleCols(15, 20)).maxCoeff(), 0.1 + 1e-9);
  EXPECT_GT((c.q.middleCols(15, 20) - q.middleCols(15, 20)).minCoeff(), 0.1 - 1e-9);
  // Absolute targets: the whole command is filtered ([q(0), 0.1, 0.1, ...] here).
  Eigen::MatrixXd absolute = Eigen::MatrixXd::Constant(2, n, 0.1);
  absolute.col(0) = q.col(0);
  c = corrected_command(net, false, q, qd, qdd, Target::kAbsolute);
  EXPECT_LT((c.q - savitzky_golay(absolute, 21, 2)).cwiseAbs().maxCoeff(), 1e-12);
  // Below the window nothing is filtered.
  const auto short_c = corrected_command(net, false, q.leftCols(10), qd.leftCols(10), qdd.leftCols(10), Target::kAbsolute);
  EXPECT_EQ(short_c.q.col(0), q.col(0));
  EXPECT_TRUE(short_c.q.rightCols(9).isConstant(0.1));
}

// Data-parallel training: each batch is cut into fixed shards, so one and two threads give the
// same parameters bit for bit (ragged sequences, a partial last batch smaller than the shards).
TEST(Learning, TrainingDoesNotDependOnTheThreadCount) {
  SupervisedData tr, va;
  Rng rng(4);
  for (int s = 0; s < 14; ++s) {
    const Index n = 6 + s % 4;
    Eigen::MatrixXd x(4, n), y(2, n);
    rng.fill_normal(x);
    for (Index t = 0; t < n; ++t) y.col(t) << std::tanh(x(0, t) + (t > 0 ? x(1, t - 1) : 0.0)), 0.5 * x(2, t) * x(3, t);
    (s < 11 ? tr : va).x.push_back(x);
    (s < 11 ? tr : va).y.push_back(y);
  }
  auto run = [&](int threads, Index shards) {
    nn::Network net(standardized(nn::Sequential(nn::Lti<double>(4, 3, 2, 2), nn::Linear<double>(3, 8),
                                                nn::Tanh<double>(8), nn::Linear<double>(8, 2))));
    Rng init(2);
    net.init(init);
    set_statistics(net, row_statistics(tr.x), row_statistics(tr.y));
    TrainOptions o;
    o.learning_rate = 3e-3;
    o.batch = 4;  // 11 sequences: batches of 4, 4 and 3
    o.sequences = true;
    o.max_epochs = 6;
    o.threads = threads;
    o.shards = shards;
    const auto report = train(net, tr, va, row_statistics(tr.y).scale, o, [](int, double, double, double) {});
    EXPECT_EQ(report.epochs, 6);
    return net.params();
  };
  const Eigen::VectorXd one = run(1, 2), two = run(2, 2);
  ASSERT_EQ(one.size(), two.size());
  for (Index k = 0; k < one.size(); ++k) ASSERT_EQ(one(k), two(k)) << "parameter " << k;
  const Eigen::VectorXd three_shards_one = run(1, 3), three_shards_two = run(2, 3);
  EXPECT_EQ(three_shards_one, three_shards_two);
  // The sharded gradient is the batch gradient up to rounding: the runs agree closely.
  const Eigen::VectorXd unsharded = run(1, 1);
  EXPECT_LT((unsharded - one).norm(), 1e-8 * (1.0 + one.norm()));
}

TEST(Learning, ErrorsNameTheProblem) {
  EXPECT_THAT(test::error_message([] { step_inputs(Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 3)); }),
              HasSubstr("dof x N"));
  EXPECT_THAT(test::error_message([] { input_next_states(Eigen::MatrixXd::Zero(7, 3)); }), HasSubstr("not 6 x dof"));
}

}  // namespace
}  // namespace motiongen::tracking
