// Central finite differences for gradient and Jacobian tests.
//
// relative_error(g, g_hat) = ||g - g_hat|| / max(||g||, ||g_hat||, 1e-12), the measure every
// gradient test in motiongen reports over the whole gradient.
#pragma once

#include <algorithm>
#include <functional>

#include <Eigen/Core>

namespace motiongen::test {

/// d f / d x by central differences, f: R^n -> R^m, returned as m x n.
inline Eigen::MatrixXd numerical_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                          const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  Eigen::VectorXd xp = x, xm = x;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    xp(i) = x(i) + h;
    xm(i) = x(i) - h;
    J.col(i) = (f(xp) - f(xm)) / (2 * h);
    xp(i) = x(i);
    xm(i) = x(i);
  }
  return J;
}

/// Gradient of a scalar function by central differences.
inline Eigen::VectorXd numerical_gradient(const std::function<double(const Eigen::VectorXd&)>& f,
                                          const Eigen::VectorXd& x, double h = 1e-6) {
  Eigen::VectorXd g(x.size());
  Eigen::VectorXd xp = x;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    xp(i) = x(i) + h;
    const double fp = f(xp);
    xp(i) = x(i) - h;
    const double fm = f(xp);
    xp(i) = x(i);
    g(i) = (fp - fm) / (2 * h);
  }
  return g;
}

template <class A, class B>
double relative_error(const Eigen::MatrixBase<A>& g, const Eigen::MatrixBase<B>& g_hat) {
  const double denom = std::max({g.norm(), g_hat.norm(), 1e-12});
  return (g - g_hat).norm() / denom;
}

}  // namespace motiongen::test
