// The allocation-free claims of core/ (trajectory interpolation, the running low-pass filter),
// checked with the C-allocator counter.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "motiongen/core/filters.hpp"
#include "motiongen/core/trajectory.hpp"

namespace motiongen {
namespace {

TEST(AllocationFree, TrajectoryEvaluate) {
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(20, 0.0, 1.9);
  const Eigen::MatrixXd q = Eigen::MatrixXd::Random(7, 20);
  const JointTrajectory with_qd(times, q, Eigen::MatrixXd::Random(7, 20));
  const JointTrajectory without_qd(times, q);
  Eigen::VectorXd p(7), v(7), a(7);
  Eigen::MatrixXd cols(7, 2);
  test::AllocationCounter guard;
  for (double t : {0.0, 0.33, 1.2, 1.9}) {
    for (Interpolation m : {Interpolation::kLinear, Interpolation::kCubic}) {
      with_qd.evaluate(t, m, p);
      without_qd.evaluate(t, m, p, v);
      with_qd.evaluate(t, m, cols.col(1), v, a);  // a column of a matrix binds without a copy
    }
  }
  EXPECT_EQ(guard.count(), 0u);
}

TEST(AllocationFree, ButterworthFilter) {
  ButterworthLowPass f(7, 4.0, 20.0);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(7, 50);
  Eigen::VectorXd y(7);
  bool finite = true;
  test::AllocationCounter guard;
  f.reset(x.col(0));
  for (Index k = 0; k < x.cols(); ++k) {
    f.filter(x.col(k), y);
    finite = finite && f.filter(x.col(k)).allFinite();
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_TRUE(finite);
}

}  // namespace
}  // namespace motiongen
