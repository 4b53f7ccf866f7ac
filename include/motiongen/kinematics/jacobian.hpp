// Frame Jacobians and manipulability.
//
// Convention (DESIGN.md): J is 6 x n with rows [v; ω] — the linear velocity of the frame's origin
// and the angular velocity, both in world-aligned axes (Pinocchio's LOCAL_WORLD_ALIGNED, KDL's
// ChainJntToJacSolver with the chain base as world). Column of a revolute joint with world axis a
// through point o: [a × (p − o); a]; prismatic: [a; 0]. A mimic joint's column, scaled by its
// multiplier, adds to its driver's. Call forward_kinematics first.
#pragma once

#include <cmath>

#include <Eigen/LU>

#include "motiongen/kinematics/chain.hpp"
#include "motiongen/kinematics/data.hpp"

namespace motiongen::kinematics {

namespace detail {

// Accumulates the Jacobian of the point p_W (attached to `link`) into J; col maps a q index to a
// column of J (identity when null), or -1 to skip it.
template <class S, class D>
void accumulate_point_jacobian(const Model<S>& model, const Data<S>& data, int link, const Vector3<S>& p_W,
                               const int* col, Eigen::MatrixBase<D>& J) {
  const KinematicStep<S>* steps = model.steps().data();
  for (int k = link; k > 0; k = steps[k].parent) {
    const KinematicStep<S>& st = steps[k];
    if (st.q_index < 0) continue;
    const int c = col ? col[st.q_index] : st.q_index;
    if (c < 0) continue;
    const Vector3<S>& a = data.axis_W[static_cast<std::size_t>(k)];
    if (st.prismatic) {
      J.template block<3, 1>(0, c) += st.multiplier * a;
    } else {
      const Vector3<S> r = p_W - data.X_W_link[static_cast<std::size_t>(k)].p;
      J.template block<3, 1>(0, c) += st.multiplier * a.cross(r);
      J.template block<3, 1>(3, c) += st.multiplier * a;
    }
  }
}

}  // namespace detail

/// Jacobian of frame f over all of q: J_out must be 6 x nq. Allocation-free.
template <class S, class D>
void frame_jacobian(const Model<S>& model, const Data<S>& data, int f, const Eigen::MatrixBase<D>& J_out) {
  check_data(model, data, "frame_jacobian");
  check(f >= 0 && f < model.num_frames(), "frame_jacobian: frame index ", f, " out of range [0, ", model.num_frames(),
        ")");
  check_shape(J_out.rows(), J_out.cols(), 6, model.nq(), "frame_jacobian: J");
  frame_jacobian_unchecked(model, data, f, J_out);
}

/// frame_jacobian without the argument checks, for inner loops whose caller validated Data, f
/// and the shape of J once (asserted in debug builds; see forward_kinematics_unchecked).
template <class S, class D>
void frame_jacobian_unchecked(const Model<S>& model, const Data<S>& data, int f, const Eigen::MatrixBase<D>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<D>&>(J_out);
  MOTIONGEN_ASSERT(data.nq == model.nq(), "frame_jacobian_unchecked: Data made for another model");
  MOTIONGEN_ASSERT(f >= 0 && f < model.num_frames(), "frame_jacobian_unchecked: frame index ", f, " out of range");
  MOTIONGEN_ASSERT(J.rows() == 6 && J.cols() == model.nq(), "frame_jacobian_unchecked: J is ", J.rows(), "x", J.cols());
  J.setZero();
  const Frame<S>& fr = model.frames()[static_cast<std::size_t>(f)];
  detail::accumulate_point_jacobian(model, data, fr.link, data.X_W_frame[static_cast<std::size_t>(f)].p, nullptr, J);
}

/// Jacobian of the chain's tip over the chain's joints: J_out must be 6 x chain.size().
template <class S, class D>
void chain_jacobian(const Model<S>& model, const Data<S>& data, const Chain& chain, const Eigen::MatrixBase<D>& J_out) {
  check_data(model, data, "chain_jacobian");
  check_size(static_cast<Eigen::Index>(chain.column_of.size()), model.nq(), "chain_jacobian: chain (made for another model)");
  check_shape(J_out.rows(), J_out.cols(), 6, chain.size(), "chain_jacobian: J");
  chain_jacobian_unchecked(model, data, chain, J_out);
}

/// chain_jacobian without the argument checks (asserted in debug builds), e.g. per IK iteration.
template <class S, class D>
void chain_jacobian_unchecked(const Model<S>& model, const Data<S>& data, const Chain& chain,
                              const Eigen::MatrixBase<D>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<D>&>(J_out);
  MOTIONGEN_ASSERT(data.nq == model.nq(), "chain_jacobian_unchecked: Data made for another model");
  MOTIONGEN_ASSERT(static_cast<int>(chain.column_of.size()) == model.nq(),
                   "chain_jacobian_unchecked: chain made for another model");
  MOTIONGEN_ASSERT(J.rows() == 6 && J.cols() == chain.size(), "chain_jacobian_unchecked: J is ", J.rows(), "x",
                   J.cols());
  J.setZero();
  const Frame<S>& fr = model.frames()[static_cast<std::size_t>(chain.tip_frame)];
  detail::accumulate_point_jacobian(model, data, fr.link, data.X_W_frame[static_cast<std::size_t>(chain.tip_frame)].p,
                                    chain.column_of.data(), J);
}

/// Jacobian of a point p_W rigidly attached to `link` (e.g. a collision sphere centre), 6 x nq.
template <class S, class D, class P>
void point_jacobian(const Model<S>& model, const Data<S>& data, int link, const Eigen::MatrixBase<P>& p_W,
                    const Eigen::MatrixBase<D>& J_out) {
  check_data(model, data, "point_jacobian");
  check(link >= 0 && link < model.num_links(), "point_jacobian: link index ", link, " out of range");
  check_size(p_W.size(), 3, "point_jacobian: p_W");
  check_shape(J_out.rows(), J_out.cols(), 6, model.nq(), "point_jacobian: J");
  point_jacobian_unchecked(model, data, link, p_W, J_out);
}

/// point_jacobian without the argument checks (asserted in debug builds), e.g. per sphere.
template <class S, class D, class P>
void point_jacobian_unchecked(const Model<S>& model, const Data<S>& data, int link, const Eigen::MatrixBase<P>& p_W,
                              const Eigen::MatrixBase<D>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<D>&>(J_out);
  MOTIONGEN_ASSERT(data.nq == model.nq(), "point_jacobian_unchecked: Data made for another model");
  MOTIONGEN_ASSERT(link >= 0 && link < model.num_links(), "point_jacobian_unchecked: link index ", link,
                   " out of range");
  MOTIONGEN_ASSERT(J.rows() == 6 && J.cols() == model.nq(), "point_jacobian_unchecked: J is ", J.rows(), "x",
                   J.cols());
  J.setZero();
  const Vector3<S> p = p_W;
  detail::accumulate_point_jacobian(model, data, link, p, nullptr, J);
}

/// Yoshikawa's manipulability sqrt(det(J Jᵀ)); 0 at singular configurations and when J has
/// fewer columns than rows.
template <class D>
typename D::Scalar manipulability(const Eigen::MatrixBase<D>& J) {
  using S = typename D::Scalar;
  if (J.cols() < J.rows()) return S(0);
  const S det = (J * J.transpose()).determinant();
  return det > S(0) ? std::sqrt(det) : S(0);
}

}  // namespace motiongen::kinematics
