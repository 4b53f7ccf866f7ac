// Forward kinematics of every link and named frame in one sweep over the tree.
//
// X_W_i = X_W_parent(i) · X_origin(i) · M_i(value_i), with M_i a rotation about (revolute,
// continuous) or a translation along (prismatic) the unit joint axis; links are stored parents
// first, so a single pass suffices. Axes along ±x/y/z of the joint frame (all of Baxter's, most
// URDFs') take a 2-D rotation update instead of a general one.
#pragma once

#include <cmath>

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

}  // namespace detail

/// Computes the pose of every link and frame at configuration q (size nq). Allocation-free.
template <class S, class Derived>
void forward_kinematics(const Model<S>& model, Data<S>& data, const Eigen::MatrixBase<Derived>& q) {
  check_data(model, data, "forward_kinematics");
  check_size(q.size(), model.nq(), "forward_kinematics: q");
  data.q = q;
  check_finite(data.q, "forward_kinematics: q");
  const int n = model.num_links();
  data.X_W_link[0] = Pose<S>{};
  data.axis_W[0].setZero();
  for (int i = 1; i < n; ++i) {
    const Joint<S>& j = model.joint(i);
    const Pose<S>& X_W_p = data.X_W_link[static_cast<std::size_t>(model.parent(i))];
    Pose<S>& X = data.X_W_link[static_cast<std::size_t>(i)];
    X.R.noalias() = X_W_p.R * j.origin.R;
    X.p.noalias() = X_W_p.R * j.origin.p;
    X.p += X_W_p.p;
    const int qi = model.q_index(i);
    if (qi < 0) {
      data.joint_value[static_cast<std::size_t>(i)] = S(0);
      data.axis_W[static_cast<std::size_t>(i)].setZero();
      continue;
    }
    const S v = model.multiplier(i) * data.q(qi) + model.offset(i);
    data.joint_value[static_cast<std::size_t>(i)] = v;
    Vector3<S>& a_W = data.axis_W[static_cast<std::size_t>(i)];
    a_W.noalias() = X.R * j.axis;
    if (j.type == JointType::kPrismatic) {
      X.p += v * a_W;
      continue;
    }
    const S c = std::cos(v), s = std::sin(v);
    const int kind = model.axis_kind(i);
    if (kind < 3) {
      detail::rotate_about_coordinate_axis(X.R, kind, c, s);
    } else {
      // Rodrigues: Rot(a, v) = c I + s [a]x + (1 - c) a aᵀ.
      const Vector3<S>& a = j.axis;
      Matrix3<S> Ra;
      Ra << c + a.x() * a.x() * (1 - c), a.x() * a.y() * (1 - c) - a.z() * s, a.x() * a.z() * (1 - c) + a.y() * s,
          a.y() * a.x() * (1 - c) + a.z() * s, c + a.y() * a.y() * (1 - c), a.y() * a.z() * (1 - c) - a.x() * s,
          a.z() * a.x() * (1 - c) - a.y() * s, a.z() * a.y() * (1 - c) + a.x() * s, c + a.z() * a.z() * (1 - c);
      const Matrix3<S> R0 = X.R;
      X.R.noalias() = R0 * Ra;
    }
  }
  for (int f = 0; f < n; ++f) data.X_W_frame[static_cast<std::size_t>(f)] = data.X_W_link[static_cast<std::size_t>(f)];
  for (int f = n; f < model.num_frames(); ++f) {
    const Frame<S>& fr = model.frame(f);
    const Pose<S>& X_W_l = data.X_W_link[static_cast<std::size_t>(fr.link)];
    Pose<S>& X = data.X_W_frame[static_cast<std::size_t>(f)];
    X.R.noalias() = X_W_l.R * fr.placement.R;
    X.p.noalias() = X_W_l.R * fr.placement.p;
    X.p += X_W_l.p;
  }
}

/// Pose of frame f from the last forward_kinematics call.
template <class S>
const Pose<S>& frame_pose(const Model<S>& model, const Data<S>& data, int f) {
  check(f >= 0 && f < model.num_frames(), "frame_pose: frame index ", f, " out of range [0, ", model.num_frames(), ")");
  return data.X_W_frame[static_cast<std::size_t>(f)];
}

}  // namespace motiongen::kinematics
