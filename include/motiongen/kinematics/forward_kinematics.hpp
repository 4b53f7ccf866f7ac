// Forward kinematics of every link and named frame in one sweep over the tree.
//
// X_W_i = X_W_parent(i) · X_origin(i) · M_i(value_i), with M_i a rotation about (revolute,
// continuous) or a translation along (prismatic) the unit joint axis; links are stored parents
// first, so a single pass suffices. Axes along ±x/y/z of the joint frame (all of Baxter's, most
// URDFs') take a 2-D rotation update instead of a general one.
#pragma once

#include <cmath>

#include "motiongen/kinematics/chain.hpp"
#include "motiongen/kinematics/data.hpp"

namespace motiongen::kinematics {

namespace detail {

// R · Rot(axis kind a, angle (c, s)) for a coordinate axis a, without forming Rot.
template <class S>
inline void rotate_about_coordinate_axis(Matrix3<S>& R, int a, S c, S s) {
  const int i = (a + 1) % 3, j = (a + 2) % 3;
  const Vector3<S> ci = R.col(i), cj = R.col(j);
  R.col(i) = c * ci + s * cj;
  R.col(j) = c * cj - s * ci;
}

// Pose, joint value and world axis of link i from its parent's pose (already computed).
template <class S>
inline void update_link(const KinematicStep<S>& st, int i, Data<S>& data) {
  const Pose<S>& X_W_p = data.X_W_link[static_cast<std::size_t>(st.parent)];
  Pose<S>& X = data.X_W_link[static_cast<std::size_t>(i)];
  X.R.noalias() = X_W_p.R * st.R_origin;
  X.p.noalias() = X_W_p.R * st.p_origin;
  X.p += X_W_p.p;
  if (st.q_index < 0) {
    data.joint_value[static_cast<std::size_t>(i)] = S(0);
    data.axis_W[static_cast<std::size_t>(i)].setZero();
    return;
  }
  const S v = st.multiplier * data.q(st.q_index) + st.offset;
  data.joint_value[static_cast<std::size_t>(i)] = v;
  Vector3<S>& a_W = data.axis_W[static_cast<std::size_t>(i)];
  a_W.noalias() = X.R * st.axis;
  if (st.prismatic) {
    X.p += v * a_W;
    return;
  }
  const S c = std::cos(v), s = std::sin(v);
  if (st.axis_kind < 3) {
    rotate_about_coordinate_axis(X.R, st.axis_kind, c, s);
  } else {
    // Rodrigues: Rot(a, v) = c I + s [a]x + (1 - c) a aᵀ.
    const Vector3<S>& a = st.axis;
    const S t = S(1) - c;
    Matrix3<S> Ra;
    Ra << c + a.x() * a.x() * t, a.x() * a.y() * t - a.z() * s, a.x() * a.z() * t + a.y() * s,
        a.y() * a.x() * t + a.z() * s, c + a.y() * a.y() * t, a.y() * a.z() * t - a.x() * s,
        a.z() * a.x() * t - a.y() * s, a.z() * a.y() * t + a.x() * s, c + a.z() * a.z() * t;
    const Matrix3<S> R0 = X.R;
    X.R.noalias() = R0 * Ra;
  }
}

// Pose of frame f from its link's pose.
template <class S>
inline void update_frame(const Model<S>& model, int f, Data<S>& data) {
  const Frame<S>& fr = model.frames()[static_cast<std::size_t>(f)];
  const Pose<S>& X_W_l = data.X_W_link[static_cast<std::size_t>(fr.link)];
  Pose<S>& X = data.X_W_frame[static_cast<std::size_t>(f)];
  X.R.noalias() = X_W_l.R * fr.placement.R;
  X.p.noalias() = X_W_l.R * fr.placement.p;
  X.p += X_W_l.p;
}

// The sweep over every link and frame at data.q.
template <class S>
void fk_sweep(const Model<S>& model, Data<S>& data) {
  const int n = model.num_links();
  data.X_W_link[0] = Pose<S>{};
  data.axis_W[0].setZero();
  for (int i = 1; i < n; ++i) update_link(model.steps()[static_cast<std::size_t>(i)], i, data);
  for (int f = 0; f < n; ++f) data.X_W_frame[static_cast<std::size_t>(f)] = data.X_W_link[static_cast<std::size_t>(f)];
  for (int f = n; f < model.num_frames(); ++f) update_frame(model, f, data);
}

// The sweep along one chain at data.q.
template <class S>
void fk_chain_sweep(const Model<S>& model, Data<S>& data, const Chain& chain) {
  data.X_W_link[0] = Pose<S>{};
  data.axis_W[0].setZero();
  for (std::size_t k = 1; k < chain.path.size(); ++k)
    update_link(model.steps()[static_cast<std::size_t>(chain.path[k])], chain.path[k], data);
  update_frame(model, chain.tip_frame, data);
}

// What the checked entry points validate, as debug-build assertions for the unchecked ones.
template <class S, class Derived>
void assert_fk_arguments([[maybe_unused]] const Model<S>& model, [[maybe_unused]] const Data<S>& data,
                         [[maybe_unused]] const Eigen::MatrixBase<Derived>& q) {
  MOTIONGEN_ASSERT(data.nq == model.nq() && static_cast<int>(data.X_W_link.size()) == model.num_links() &&
                       static_cast<int>(data.X_W_frame.size()) == model.num_frames(),
                   "forward_kinematics_unchecked: Data was made for another model than '", model.name(), "'");
  MOTIONGEN_ASSERT(q.size() == model.nq(), "forward_kinematics_unchecked: q has size ", q.size(), ", expected ",
                   model.nq());
  MOTIONGEN_ASSERT(q.allFinite(), "forward_kinematics_unchecked: q is not finite");
}

}  // namespace detail

/// Computes the pose of every link and frame at configuration q (size nq). Allocation-free.
/// Throws Error on a Data made for another model, a wrong size of q or a non-finite entry.
template <class S, class Derived>
void forward_kinematics(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<Derived>& q) {
  check_data(model, data, "forward_kinematics");
  check_size(q.size(), model.nq(), "forward_kinematics: q");
  data.q = q;
  check_finite(data.q, "forward_kinematics: q");
  detail::fk_sweep(model, data);
}

/// forward_kinematics without the argument checks, for inner loops (a planner's rollouts, an RL
/// step, IK iterations) whose caller validated Data, the size of q and its finiteness once
/// outside the loop. In a debug build (MOTIONGEN_ASSERT) the same conditions are asserted; in a
/// release build a wrong argument is undefined behaviour. Results are identical to the checked
/// call's.
template <class S, class Derived>
void forward_kinematics_unchecked(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<Derived>& q) {
  detail::assert_fk_arguments(model, data, q);
  data.q = q;
  detail::fk_sweep(model, data);
}

/// FK along one chain only: the links from the root to the chain's tip and the tip frame (other
/// links and frames keep their previous values). What IK needs per iteration.
template <class S, class Derived>
void forward_kinematics(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<Derived>& q, const Chain& chain) {
  check_data(model, data, "forward_kinematics");
  check_size(q.size(), model.nq(), "forward_kinematics: q");
  check_size(static_cast<Eigen::Index>(chain.column_of.size()), model.nq(), "forward_kinematics: chain (made for another model)");
  data.q = q;
  check_finite(data.q, "forward_kinematics: q");
  detail::fk_chain_sweep(model, data, chain);
}

/// The chain FK without the argument checks (see forward_kinematics_unchecked above).
template <class S, class Derived>
void forward_kinematics_unchecked(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<Derived>& q,
                                  const Chain& chain) {
  detail::assert_fk_arguments(model, data, q);
  MOTIONGEN_ASSERT(static_cast<int>(chain.column_of.size()) == model.nq(),
                   "forward_kinematics_unchecked: chain made for another model");
  data.q = q;
  detail::fk_chain_sweep(model, data, chain);
}

/// Pose of frame f from the last forward_kinematics call.
template <class S>
const Pose<S>& frame_pose(const Model<S>& model, const Data<S>& data, int f) {
  check(f >= 0 && f < model.num_frames(), "frame_pose: frame index ", f, " out of range [0, ", model.num_frames(), ")");
  return data.X_W_frame[static_cast<std::size_t>(f)];
}

}  // namespace motiongen::kinematics
