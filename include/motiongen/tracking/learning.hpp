// Supervised reference correction (thesis ch. 2.4-2.5): the training data of FIN and of the
// reference-correction models, a training loop for the static and the sequence models of
// nn/models.hpp, and the corrected reference a trained model produces.
//
// Inputs (eq. 2.8), one column per step t = 0..N-2 of a trajectory with M joints:
//   x(t) = [q(t); q̇(t); q̈(t); q(t+1); q̇(t+1); q̈(t+1)]   (6M = 42)
// Targets, 2M = 14:
//   FIN (one-step prediction): x from the reference, y(t) = [q_o(t+1); q̇_o(t+1)] observed;
//   reference correction, with the data inverted (hindsight, "HER" in the thesis): x from the
//   observation (what was achieved, taken as the goal), y(t) = [q_r(t+1); q̇_r(t+1)] (what was
//   commanded to achieve it).
// At run time the corrected command for t+1 is the model's output on x built from the desired
// reference; the correction (the command less the reference) is then smoothed by the zero-phase
// Savitzky-Golay filter (window 21, order 2) per joint, positions and velocities, before the
// command goes to the plant.
//
// Every model is wrapped as Standardize -> core -> Unstandardize with statistics fitted on the
// training set's inputs and targets, so it is saved with its normalization (nn/standardize.hpp).
// The loss is the MSE in standardized target units (positions and velocities weigh alike) plus
// L2 on the trainable parameters.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <optional>
#include <vector>

#include "motiongen/core/filters.hpp"
#include "motiongen/core/parallel.hpp"
#include "motiongen/nn/compose.hpp"
#include "motiongen/nn/loss.hpp"
#include "motiongen/nn/network.hpp"
#include "motiongen/nn/optimizer.hpp"
#include "motiongen/nn/standardize.hpp"
#include "motiongen/nn/training.hpp"
#include "motiongen/tracking/dataset.hpp"

namespace motiongen::tracking {

/// eq. 2.8: 6·dof x (N−1).
inline Eigen::MatrixXd step_inputs(const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd, const Eigen::MatrixXd& qdd) {
  const Index m = q.rows(), n = q.cols();
  check(n >= 2 && qd.rows() == m && qd.cols() == n && qdd.rows() == m && qdd.cols() == n,
        "step_inputs: q, qd and qdd must all be dof x N with N >= 2");
  Eigen::MatrixXd x(6 * m, n - 1);
  x.middleRows(0, m) = q.leftCols(n - 1);
  x.middleRows(m, m) = qd.leftCols(n - 1);
  x.middleRows(2 * m, m) = qdd.leftCols(n - 1);
  x.middleRows(3 * m, m) = q.rightCols(n - 1);
  x.middleRows(4 * m, m) = qd.rightCols(n - 1);
  x.middleRows(5 * m, m) = qdd.rightCols(n - 1);
  return x;
}

/// [q(t+1); q̇(t+1)] for t = 0..N−2: 2·dof x (N−1).
inline Eigen::MatrixXd next_states(const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd) {
  const Index m = q.rows(), n = q.cols();
  check(n >= 2 && qd.rows() == m && qd.cols() == n, "next_states: q and qd must both be dof x N with N >= 2");
  Eigen::MatrixXd y(2 * m, n - 1);
  y.topRows(m) = q.rightCols(n - 1);
  y.bottomRows(m) = qd.rightCols(n - 1);
  return y;
}

/// What the models output. kResidual (the default): the difference between the target next
/// state and the next state in the input, x's [q(t+1); q̇(t+1)] rows (the model learns the
/// correction, not the identity around it; a 42 -> 64 -> 32 -> 14 ReLU net reproduces the
/// identity only to a few 1e-2 rad, the size of the errors it is meant to remove). kAbsolute:
/// the next state itself. The thesis does not say which it used.
enum class Target { kResidual, kAbsolute };

/// The next-state rows of an eq. 2.8 input block: [q(t+1); q̇(t+1)].
inline Eigen::MatrixXd input_next_states(const Eigen::MatrixXd& x) {
  check(x.rows() % 6 == 0, "input_next_states: ", x.rows(), " rows are not 6 x dof");
  const Index m = x.rows() / 6;
  Eigen::MatrixXd y(2 * m, x.cols());
  y.topRows(m) = x.middleRows(3 * m, m);
  y.bottomRows(m) = x.middleRows(4 * m, m);
  return y;
}

/// One (x, y) sequence per record.
struct SupervisedData {
  std::vector<Eigen::MatrixXd> x, y;
  Index columns() const {
    Index n = 0;
    for (const auto& s : x) n += s.cols();
    return n;
  }
};

namespace detail {
// x from one side of each record (eq. 2.8), y the other side's next state.
inline SupervisedData paired_data(const TrackingDataset& ds, std::span<const Index> records, bool inverted,
                                  Target target) {
  SupervisedData d;
  for (Index k : records) {
    const auto& r = ds.records.at(static_cast<std::size_t>(k));
    d.x.push_back(inverted ? step_inputs(r.q_o, r.qd_o, r.qdd_o) : step_inputs(r.q_r, r.qd_r, r.qdd_r));
    d.y.push_back(inverted ? next_states(r.q_r, r.qd_r) : next_states(r.q_o, r.qd_o));
    if (target == Target::kResidual) d.y.back() -= input_next_states(d.x.back());
  }
  return d;
}
}  // namespace detail

/// FIN's data: reference in, observed next state out.
inline SupervisedData forward_data(const TrackingDataset& ds, std::span<const Index> records,
                                   Target target = Target::kResidual) {
  return detail::paired_data(ds, records, false, target);
}

/// The inverted data of the correction models: observation in (as the goal), reference out.
inline SupervisedData inverted_data(const TrackingDataset& ds, std::span<const Index> records,
                                    Target target = Target::kResidual) {
  return detail::paired_data(ds, records, true, target);
}

/// Mean and standard deviation of each row over every column of every sequence.
struct Statistics {
  Eigen::VectorXd mean, scale;
};
inline Statistics row_statistics(const std::vector<Eigen::MatrixXd>& seqs) {
  check(!seqs.empty(), "row_statistics: no data");
  const Index rows = seqs.front().rows();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(rows), sq = Eigen::VectorXd::Zero(rows);
  double n = 0;
  for (const auto& s : seqs) {
    check(s.rows() == rows, "row_statistics: sequences of different sizes");
    sum += s.rowwise().sum();
    sq += s.array().square().matrix().rowwise().sum();
    n += static_cast<double>(s.cols());
  }
  Statistics st;
  st.mean = sum / n;
  st.scale = (sq / n - st.mean.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
  for (Index i = 0; i < rows; ++i)
    if (!(st.scale(i) > 1e-12)) st.scale(i) = 1.0;  // a constant feature passes through shifted only
  return st;
}

template <class Core>
using Standardized = nn::Sequential<nn::Standardize<double>, Core, nn::Standardize<double>>;

template <class Core>
Standardized<Core> standardized(Core core) {
  const Index in = core.input_size(), out = core.output_size();
  return Standardized<Core>(nn::Standardize<double>(in), std::move(core),
                            nn::Standardize<double>(out, nn::Standardize<double>::Direction::kInverse));
}

/// Writes the input and output statistics into a standardized network's parameters.
template <class Core>
void set_statistics(nn::Network<Standardized<Core>>& net, const Statistics& in, const Statistics& out) {
  auto& layer = net.layer();
  auto p = net.params();
  layer.template layer<0>().set_statistics(p.segment(layer.template offset<0>(), layer.template layer<0>().param_size()),
                                           in.mean, in.scale);
  layer.template layer<2>().set_statistics(p.segment(layer.template offset<2>(), layer.template layer<2>().param_size()),
                                           out.mean, out.scale);
  net.params() = p;
}

struct TrainOptions {
  double learning_rate = 1e-4;
  Index batch = 32;          // samples (static models) or sequences (sequence models)
  bool sequences = false;    // LTI and recurrent models see whole trajectories
  double l2 = 1e-6;          // λ of the L2 penalty on trainable parameters
  int patience = 15;         // epochs without a better validation loss before stopping
  int max_epochs = 100000;
  double time_budget_s = 0.0;   // wall-time stop, s (0: none); with it the result depends on the machine
  std::uint64_t seed = 1;
  // Data parallelism: every mini-batch is cut into `shards` fixed contiguous slices, each with
  // its own workspace and gradient buffer, and the gradients are summed in slice order; the
  // slices run on `threads` threads. The result depends on `shards`, never on `threads`.
  Index shards = 2;
  int threads = 1;
};

struct TrainReport {
  int epochs = 0, best_epoch = 0;
  double best_validation = 0.0, seconds = 0.0;
  std::vector<double> train_loss, validation_loss;  // per epoch
  bool stopped_early = false;                        // the validation loss stopped improving
};

namespace detail {

// Sum of squared errors in standardized target units over the valid columns; dL/dy of the
// mean over `count` entries (the whole batch's, when this is one shard of it) into dy.
inline double scaled_sse(const Eigen::MatrixXd& y, const Eigen::MatrixXd& target, const Eigen::VectorXd& scale,
                         std::span<const Index> lengths, Index steps, double count, Eigen::MatrixXd& dy) {
  const Index B = static_cast<Index>(lengths.size());
  double sum = 0.0;
  dy.setZero(y.rows(), y.cols());
  for (Index t = 0; t < steps; ++t)
    for (Index b = 0; b < B; ++b) {
      if (t >= lengths[static_cast<std::size_t>(b)]) continue;
      const Index c = t * B + b;
      const Eigen::ArrayXd e = (y.col(c) - target.col(c)).array() / scale.array();
      sum += e.square().sum();
      dy.col(c) = (2.0 * e / scale.array()).matrix();
    }
  dy /= count;
  return sum;
}

// Valid entries of a batch: outputs x the valid steps of its sequences.
inline double valid_entries(const SupervisedData& d, std::span<const Index> idx) {
  double n = 0.0;
  for (Index i : idx) n += static_cast<double>(d.x[static_cast<std::size_t>(i)].cols());
  return n * static_cast<double>(d.y.front().rows());
}

// Packs sequences (or, for static data, columns) idx into batch matrices.
inline void pack(const SupervisedData& d, std::span<const Index> idx, Index steps, Eigen::MatrixXd& x,
                 Eigen::MatrixXd& y, std::vector<Index>& lengths) {
  const Index B = static_cast<Index>(idx.size());
  x.setZero(d.x.front().rows(), steps * B);
  y.setZero(d.y.front().rows(), steps * B);
  lengths.assign(static_cast<std::size_t>(B), 0);
  for (Index b = 0; b < B; ++b) {
    const auto& sx = d.x[static_cast<std::size_t>(idx[static_cast<std::size_t>(b)])];
    const auto& sy = d.y[static_cast<std::size_t>(idx[static_cast<std::size_t>(b)])];
    for (Index t = 0; t < sx.cols(); ++t) {
      x.col(t * B + b) = sx.col(t);
      y.col(t * B + b) = sy.col(t);
    }
    lengths[static_cast<std::size_t>(b)] = sx.cols();
  }
}

// Static data as one-column sequences.
inline SupervisedData columns_of(const SupervisedData& d) {
  SupervisedData out;
  for (std::size_t s = 0; s < d.x.size(); ++s)
    for (Index c = 0; c < d.x[s].cols(); ++c) {
      out.x.emplace_back(d.x[s].col(c));
      out.y.emplace_back(d.y[s].col(c));
    }
  return out;
}

}  // namespace detail

/// Trains `net` (a Standardized model whose statistics are set) with Adam on `train`, early
/// stopping on `validation`; the parameters of the best validation epoch are kept.
/// progress(epoch, train_loss, validation_loss, seconds) is called after every epoch.
template <class L, class Progress>
TrainReport train(nn::Network<L>& net, const SupervisedData& train_set, const SupervisedData& validation_set,
                  const Eigen::VectorXd& target_scale, const TrainOptions& opt, Progress&& progress) {
  check(!train_set.x.empty() && !validation_set.x.empty(), "train: empty training or validation set");
  check(opt.batch >= 1 && opt.learning_rate > 0, "train: batch and learning rate must be positive");
  const SupervisedData tr = opt.sequences ? train_set : detail::columns_of(train_set);
  const SupervisedData va = opt.sequences ? validation_set : detail::columns_of(validation_set);
  Index steps = 1;
  for (const auto& s : tr.x) steps = std::max(steps, s.cols());
  Index val_steps = 1;
  for (const auto& s : va.x) val_steps = std::max(val_steps, s.cols());

  std::vector<Index> order(tr.x.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<Index>(k);
  nn::MiniBatches batches(order, opt.batch);
  Rng rng(opt.seed);
  nn::Adam<double> adam(net.param_size());
  const Eigen::VectorXd mask = net.trainable_mask();
  nn::EarlyStopping stopper(opt.patience);
  TrainReport report;
  nn::Stopwatch clock;

  Eigen::MatrixXd x, y, out, dy;
  std::vector<Index> lengths;
  std::vector<Index> val_idx(va.x.size());
  for (std::size_t k = 0; k < val_idx.size(); ++k) val_idx[k] = static_cast<Index>(k);
  auto ws_val = net.make_workspace(nn::Shape{val_steps, static_cast<Index>(val_idx.size())});
  Eigen::VectorXd best = net.params();

  auto validation_loss = [&] {
    detail::pack(va, val_idx, val_steps, x, y, lengths);
    out.resize(net.output_size(), x.cols());
    net.forward(x, out, ws_val);
    const double entries = detail::valid_entries(va, val_idx);
    return detail::scaled_sse(out, y, target_scale, lengths, val_steps, entries, dy) / entries;
  };

  // One slot per shard: a workspace made for the full batch (reshaped in place for the last,
  // partial one: nn::Network::reshape), buffers, gradient.
  check(opt.shards >= 1 && opt.threads >= 1, "train: shards and threads must be >= 1, got ", opt.shards, " and ",
        opt.threads);
  using Workspace = typename nn::Network<L>::Workspace;
  struct Shard {
    std::optional<Workspace> ws;
    Eigen::MatrixXd x, y, out, dy;
    std::vector<Index> lengths;
    Eigen::VectorXd grad;
    double sse = 0.0;
  };
  const Index K = opt.shards;
  auto shard_begin = [&](Index batch, Index k) {
    return ThreadPool::block_begin(batch, static_cast<int>(K), static_cast<int>(k));
  };
  auto shard_size = [&](Index batch, Index k) { return shard_begin(batch, k + 1) - shard_begin(batch, k); };
  std::vector<Shard> shards(static_cast<std::size_t>(K));
  for (Index k = 0; k < K; ++k) {
    auto& sh = shards[static_cast<std::size_t>(k)];
    sh.ws.emplace(net.make_workspace(nn::Shape{steps, std::max<Index>(shard_size(opt.batch, k), 1)}));
    sh.grad = Eigen::VectorXd::Zero(net.param_size());
  }
  ThreadPool pool(static_cast<int>(std::min<Index>(opt.threads, K)));

  for (int epoch = 1; epoch <= opt.max_epochs; ++epoch) {
    batches.start_epoch(rng);
    double sum = 0.0;
    Index count = 0;
    for (auto idx = batches.next(); !idx.empty(); idx = batches.next()) {
      const auto B = static_cast<Index>(idx.size());
      const double entries = detail::valid_entries(tr, idx);
      pool.run(K, [&](Index k, int) {
        auto& sh = shards[static_cast<std::size_t>(k)];
        const Index n = shard_size(B, k);
        sh.sse = 0.0;
        sh.grad.setZero();
        if (n == 0) return;
        detail::pack(tr, idx.subspan(static_cast<std::size_t>(shard_begin(B, k)), static_cast<std::size_t>(n)), steps,
                     sh.x, sh.y, sh.lengths);
        sh.out.resize(net.output_size(), sh.x.cols());
        auto& ws = *sh.ws;
        net.reshape(ws, nn::Shape{steps, n});  // in place: n <= the full batch's share
        net.layer().forward(net.params(), sh.x, sh.out, ws);
        sh.sse = detail::scaled_sse(sh.out, sh.y, target_scale, sh.lengths, steps, entries, sh.dy);
        net.layer().backward(net.params(), ws, sh.dy, nn::no_input_grad<double>(), 0, sh.grad);
      });
      // Reduced in shard order, whichever thread computed which shard.
      net.grads() = shards[0].grad;
      double sse = shards[0].sse;
      for (std::size_t k = 1; k < shards.size(); ++k) {
        net.grads() += shards[k].grad;
        sse += shards[k].sse;
      }
      sum += sse / entries;
      ++count;
      if (opt.l2 > 0) nn::l2_penalty(net.params(), opt.l2, net.grads(), &mask);
      adam.step(net.params(), net.grads(), opt.learning_rate, &mask);
    }
    const double val = validation_loss();
    report.train_loss.push_back(sum / static_cast<double>(count));
    report.validation_loss.push_back(val);
    report.epochs = epoch;
    if (stopper.update(val)) best = net.params();
    report.seconds = clock.seconds();
    progress(epoch, report.train_loss.back(), val, report.seconds);
    if (stopper.should_stop()) {
      report.stopped_early = true;
      break;
    }
    if (opt.time_budget_s > 0 && report.seconds > opt.time_budget_s) break;
  }
  net.params() = best;
  report.best_epoch = stopper.best_epoch();
  report.best_validation = stopper.best();
  return report;
}

/// The model's output on x (features x steps): one sequence for sequence models, independent
/// columns for static ones.
template <class L>
Eigen::MatrixXd predict(const nn::Network<L>& net, const Eigen::MatrixXd& x, bool sequence) {
  auto ws = net.make_workspace(sequence ? nn::Shape{x.cols(), 1} : nn::Shape{1, x.cols()});
  Eigen::MatrixXd y(net.output_size(), x.cols());
  net.forward(x, y, ws);
  return y;
}

/// The command a correction model gives for a desired reference (dof x N each): column 0 is the
/// reference's start, columns 1..N-1 the model's output, then the Savitzky-Golay filter
/// (window 21, order 2; skipped when the trajectory is shorter than the window) per joint: on the
/// correction (command − reference) for residual models, on the whole command for absolute ones.
struct Command {
  Eigen::MatrixXd q, qd;
};
template <class L>
Command corrected_command(const nn::Network<L>& net, bool sequence, const Eigen::MatrixXd& q_r,
                          const Eigen::MatrixXd& qd_r, const Eigen::MatrixXd& qdd_r, Target target = Target::kResidual,
                          int window = 21, int order = 2) {
  const Index m = q_r.rows(), n = q_r.cols();
  const Eigen::MatrixXd x = step_inputs(q_r, qd_r, qdd_r);
  Eigen::MatrixXd y = predict(net, x, sequence);
  if (target == Target::kResidual) y += input_next_states(x);
  check(y.rows() == 2 * m, "corrected_command: the model outputs ", y.rows(), " values per step, expected ", 2 * m);
  Command c;
  c.q.resize(m, n);
  c.qd.resize(m, n);
  c.q.col(0) = q_r.col(0);
  c.qd.col(0) = qd_r.col(0);
  c.q.rightCols(n - 1) = y.topRows(m);
  c.qd.rightCols(n - 1) = y.bottomRows(m);
  if (n >= window) {
    if (target == Target::kResidual) {
      // Only the correction is smoothed: filtering the whole command would also round the
      // reference's own velocity corners (on Baxter's trapezoid-timed references the filter
      // alone raised the velocity error by a third and the extra time from 0.51 to 0.72 s).
      c.q = q_r + savitzky_golay(c.q - q_r, window, order);
      c.qd = qd_r + savitzky_golay(c.qd - qd_r, window, order);
    } else {
      c.q = savitzky_golay(c.q, window, order);
      c.qd = savitzky_golay(c.qd, window, order);
    }
  }
  return c;
}

}  // namespace motiongen::tracking
