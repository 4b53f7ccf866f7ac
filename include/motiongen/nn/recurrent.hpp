// Recurrent<Cell>: runs a cell [x_t; h_{t-1}] -> [y_t; h_t] over a time-major sequence, with
// backpropagation through time.
//
// The thesis's RNN baseline (ch. 2.6) is such a cell built from ordinary layers: an MLP
// (42+h) -> 64 -> 32 -> 14 for the output beside an MLP (42+h) -> 32 -> h for the next hidden
// state, i.e. Concat(output MLP, state MLP) on the input [x_t; h_{t-1}]. The state starts at 0 for
// every sequence. Each step keeps its own cell workspace (sized for B columns), so backward can
// walk the steps in reverse and accumulate the shared parameters' gradient (BPTT).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "motiongen/nn/layer.hpp"

namespace motiongen::nn {

template <Layer Cell>
class Recurrent {
 public:
  using Scalar = typename Cell::Scalar;
  using S = Scalar;

  struct Workspace {
    Index steps = 0, batch = 0;
    std::vector<typename Cell::Workspace> cells;  // one per step
    MatrixX<S> cell_in;   // (nx + nh) x (T*B): [x_t; h_{t-1}] per step
    MatrixX<S> cell_out;  // (ny + nh) x (T*B): [y_t; h_t] per step
    MatrixX<S> d_out;     // (ny + nh) x B
    MatrixX<S> d_in;      // (nx + nh) x B
  };

  /// `state_size` of the cell's input and output rows are the hidden state (the last rows).
  Recurrent(Cell cell, Index state_size) : cell_(std::move(cell)), nh_(state_size) {
    check(state_size > 0, "Recurrent: state size must be positive, got ", state_size);
    check(cell_.input_size() > nh_ && cell_.output_size() > nh_, "Recurrent: cell ", cell_.describe(), " maps ",
          cell_.input_size(), " -> ", cell_.output_size(), " features; both must exceed the state size ", nh_);
  }

  [[nodiscard]] const Cell& cell() const { return cell_; }
  [[nodiscard]] Index state_size() const { return nh_; }
  [[nodiscard]] Index input_size() const { return cell_.input_size() - nh_; }
  [[nodiscard]] Index output_size() const { return cell_.output_size() - nh_; }
  [[nodiscard]] Index param_size() const { return cell_.param_size(); }
  [[nodiscard]] std::string describe() const {
    return motiongen::detail::concat("Recurrent(", cell_.describe(), ",state=", nh_, ")");
  }

  [[nodiscard]] Workspace make_workspace(Shape s) const {
    Workspace ws;
    ws.steps = s.steps;
    ws.batch = s.batch;
    ws.cells.reserve(static_cast<std::size_t>(s.steps));
    for (Index t = 0; t < s.steps; ++t) ws.cells.push_back(cell_.make_workspace(Shape{1, s.batch}));
    ws.cell_in.resize(cell_.input_size(), s.cols());
    ws.cell_out.resize(cell_.output_size(), s.cols());
    ws.d_out.resize(cell_.output_size(), s.batch);
    ws.d_in.resize(cell_.input_size(), s.batch);
    return ws;
  }
  // In place for at most the steps and batch the workspace was made for (each step's cell too).
  [[nodiscard]] bool fits(const Workspace& ws, Shape s) const {
    return s.batch <= ws.d_out.cols() && detail::steps_fit(cell_, ws.cells, s);
  }
  void reshape(Workspace& ws, Shape s) const {
    ws.steps = s.steps;
    ws.batch = s.batch;
    detail::reshape_steps(cell_, ws.cells, s);
  }

  void init(ParamsOut<S> p, Rng& rng) const { cell_.init(p, rng); }
  void trainable(ParamsOut<S> m) const { cell_.trainable(m); }

  void forward(ParamsIn<S> p, ConstMatRef<S> x, MatRef<S> y, Workspace& ws) const {
    const Index B = ws.batch, nx = input_size(), ny = output_size();
    detail::check_forward<S>("Recurrent", nx, ny, param_size(), ws.steps * B, p, x, y);
    for (Index t = 0; t < ws.steps; ++t) {
      auto in_t = ws.cell_in.middleCols(t * B, B);
      in_t.topRows(nx) = x.middleCols(t * B, B);
      if (t == 0) in_t.bottomRows(nh_).setZero();
      else in_t.bottomRows(nh_) = ws.cell_out.middleCols((t - 1) * B, B).bottomRows(nh_);
      cell_.forward(p, in_t, ws.cell_out.middleCols(t * B, B), ws.cells[static_cast<std::size_t>(t)]);
    }
    y = ws.cell_out.topLeftCorner(ny, ws.steps * B);
  }

  void backward(ParamsIn<S> p, Workspace& ws, ConstMatRef<S> dy, MatRef<S> dx, Index dx_row, ParamsOut<S> dp) const {
    const Index B = ws.batch, nx = input_size(), ny = output_size();
    detail::check_backward<S>("Recurrent", nx, ny, param_size(), ws.steps * B, p, dy, dx, dx_row, dp);
    auto d_out = ws.d_out.leftCols(B);
    auto d_in = ws.d_in.leftCols(B);
    d_in.bottomRows(nh_).setZero();  // dL/dh_{T-1} from later steps: none
    for (Index t = ws.steps - 1; t >= 0; --t) {
      d_out.topRows(ny) = dy.middleCols(t * B, B);
      d_out.bottomRows(nh_) = d_in.bottomRows(nh_);
      cell_.backward(p, ws.cells[static_cast<std::size_t>(t)], d_out, d_in, 0, dp);
      if (dx.size() != 0) dx.middleCols(t * B, B) = d_in.middleRows(dx_row, dx.rows());
    }
  }

 private:
  Cell cell_;
  Index nh_;
};

}  // namespace motiongen::nn
