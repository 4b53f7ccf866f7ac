// The models of thesis ch. 2.4-2.6, built from motiongen's layers, with the sizes the thesis uses
// as defaults (Baxter arm: M = 7 joints, 42 inputs [q, qd, qdd at t and t+1], 14 outputs).
//
//   FIN        42 -> 64 -> 32 -> 14, ReLU                                   5,294 parameters
//   DWH branch LTI(56 -> 14, nb=na=2) -> Linear(14 -> 32) -> ReLU
//              -> Linear(32 -> 7) -> LTI(7 -> 7, nb=na=2)                   4,043 (two: 8,086)
//   FIN-DWH    [x; FIN(x)] -> two DWH branches (positions, velocities)      5,294 + 8,086 = 13,380
//   DWH alone  the two branches on the 42 inputs                            2 x 3,259 = 6,518
//   MLP        as FIN                                                       5,294
//   RNN        cell on [x; h], h = 14: (42+h) -> 64 -> 32 -> 14 and
//              (42+h) -> 32 -> h, ReLU, BPTT                                8,476 (thesis: 7,772)
// The thesis's "a = 2, b = 2" are dynoNet's coefficient counts (n_a = n_b = 2). The RNN count
// with biases is 8,476; the thesis's 7,772 matches no bias placement of this structure (see
// include/motiongen/nn/README.md).
#pragma once

#include "motiongen/nn/activation.hpp"
#include "motiongen/nn/compose.hpp"
#include "motiongen/nn/linear.hpp"
#include "motiongen/nn/lti.hpp"
#include "motiongen/nn/recurrent.hpp"

namespace motiongen::nn {

template <class S> using Mlp3 = Sequential<Linear<S>, Relu<S>, Linear<S>, Relu<S>, Linear<S>>;
template <class S> using Mlp2 = Sequential<Linear<S>, Relu<S>, Linear<S>>;
template <class S> using DwhBranch = Sequential<Lti<S>, Linear<S>, Relu<S>, Linear<S>, Lti<S>>;
template <class S> using Dwh = Concat<DwhBranch<S>, DwhBranch<S>>;
template <class S> using FinDwh = Sequential<Concat<Identity<S>, Frozen<Mlp3<S>>>, Dwh<S>>;
template <class S> using RnnCell = Concat<Mlp3<S>, Mlp2<S>>;
template <class S> using Rnn = Recurrent<RnnCell<S>>;

/// in -> h1 -> h2 -> out with ReLU between (FIN and the MLP baseline).
template <class S = double>
Mlp3<S> make_mlp(Index in = 42, Index h1 = 64, Index h2 = 32, Index out = 14, Init init = Init::kPyTorch) {
  return Mlp3<S>(Linear<S>(in, h1, init), Relu<S>(h1), Linear<S>(h1, h2, init), Relu<S>(h2), Linear<S>(h2, out, init));
}

/// FIN: one-step future prediction (thesis ch. 2.4), 42 -> 64 -> 32 -> 14.
template <class S = double>
Mlp3<S> make_fin(Index in = 42, Index out = 14) { return make_mlp<S>(in, 64, 32, out); }

/// One DWH branch: LTI(in -> lti_out) -> Linear -> ReLU -> Linear -> LTI(out -> out).
template <class S = double>
DwhBranch<S> make_dwh_branch(Index in = 56, Index lti_out = 14, Index hidden = 32, Index out = 7, Index n_b = 2,
                             Index n_a = 2, InitialState initial = InitialState::kRest) {
  return DwhBranch<S>(Lti<S>(in, lti_out, n_b, n_a, 0, initial), Linear<S>(lti_out, hidden), Relu<S>(hidden),
                      Linear<S>(hidden, out), Lti<S>(out, out, n_b, n_a, 0, initial));
}

/// The DWH model: two identical independent branches (positions, velocities) on the same input.
template <class S = double>
Dwh<S> make_dwh(Index in = 42, Index joints = 7, InitialState initial = InitialState::kRest) {
  return Dwh<S>(make_dwh_branch<S>(in, 2 * joints, 32, joints, 2, 2, initial),
                make_dwh_branch<S>(in, 2 * joints, 32, joints, 2, 2, initial));
}

/// FIN-DWH: the DWH branches read [x; FIN(x)]; FIN is frozen (FIN_f-DWH) unless `freeze_fin`
/// is false (FIN_u-DWH). FIN's parameters are the first 5,294 of the flat vector.
template <class S = double>
FinDwh<S> make_fin_dwh(Index in = 42, Index joints = 7, bool freeze_fin = true,
                       InitialState initial = InitialState::kRest) {
  const Index fin_out = 2 * joints;
  return FinDwh<S>(Concat<Identity<S>, Frozen<Mlp3<S>>>(Identity<S>(in), Frozen<Mlp3<S>>(make_fin<S>(in, fin_out), freeze_fin)),
                   make_dwh<S>(in + fin_out, joints, initial));
}

/// The RNN baseline: a cell on [x_t; h_{t-1}] made of two ReLU MLPs, state size h.
template <class S = double>
Rnn<S> make_rnn(Index in = 42, Index out = 14, Index h = 14) {
  return Rnn<S>(RnnCell<S>(make_mlp<S>(in + h, 64, 32, out),
                           Mlp2<S>(Linear<S>(in + h, 32), Relu<S>(32), Linear<S>(32, h))),
                h);
}

static_assert(Layer<FinDwh<double>>);
static_assert(Layer<Rnn<double>>);

}  // namespace motiongen::nn
