// Scalar and matrix aliases used across motiongen.
//
// Eigen's own names are kept (Vector3<S> is Eigen::Matrix<S, 3, 1>); the aliases only save typing
// and fix the index type. Everything is column-major, as Eigen's default.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace motiongen {

using Index = Eigen::Index;

template <class S> using Vector3 = Eigen::Matrix<S, 3, 1>;
template <class S> using Vector6 = Eigen::Matrix<S, 6, 1>;
template <class S> using VectorX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S> using Matrix3 = Eigen::Matrix<S, 3, 3>;
template <class S> using Matrix6 = Eigen::Matrix<S, 6, 6>;
template <class S> using Matrix6X = Eigen::Matrix<S, 6, Eigen::Dynamic>;
template <class S> using Matrix3X = Eigen::Matrix<S, 3, Eigen::Dynamic>;
template <class S> using MatrixX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

}  // namespace motiongen
