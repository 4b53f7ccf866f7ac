// Pose<S>: a rigid transform stored as rotation matrix + translation.
//
// Composition costs one 3x3 product and one matrix-vector product, less than a 4x4 product, and
// the layout is what FK, Jacobians and sphere transforms read directly. Names follow the monogram
// convention of DESIGN.md: X_W_B is the pose of frame B in frame W, so X_W_C = X_W_B * X_B_C and
// p_W_Q = X_W_B * p_B_Q.
#pragma once

#include "motiongen/core/types.hpp"

namespace motiongen {

template <class S = double>
struct Pose {
  Matrix3<S> R = Matrix3<S>::Identity();
  Vector3<S> p = Vector3<S>::Zero();

  static Pose identity() { return Pose{}; }

  Pose operator*(const Pose& other) const { return Pose{R * other.R, R * other.p + p}; }

  template <class D>
  Vector3<S> operator*(const Eigen::MatrixBase<D>& point) const {
    return R * point + p;
  }

  Pose inverse() const { return Pose{R.transpose(), -(R.transpose() * p)}; }

  Eigen::Transform<S, 3, Eigen::Isometry> isometry() const {
    Eigen::Transform<S, 3, Eigen::Isometry> X = Eigen::Transform<S, 3, Eigen::Isometry>::Identity();
    X.linear() = R;
    X.translation() = p;
    return X;
  }

  template <class T>
  Pose<T> cast() const {
    return Pose<T>{R.template cast<T>(), p.template cast<T>()};
  }
};

template <class S>
Pose<S> make_pose(const Eigen::Transform<S, 3, Eigen::Isometry>& X) {
  return Pose<S>{X.linear(), X.translation()};
}

}  // namespace motiongen
