// The allocation counter itself: it must see every kind of heap allocation a hot path could make,
// or the "allocates nothing" tests of the other modules prove nothing.
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "alloc_counter.hpp"

namespace motiongen::test {
namespace {

// Keeps the optimizer from removing an allocation whose result is unused.
template <class T>
void keep(T&& value) {
  asm volatile("" : : "g"(&value) : "memory");
}

TEST(AllocationCounter, CountsAtTheCAllocator) { EXPECT_TRUE(counts_c_allocations()); }

TEST(AllocationCounter, SeesAnEigenTemporary) {
  Eigen::VectorXd a = Eigen::VectorXd::Random(64), b = Eigen::VectorXd::Random(64);
  AllocationCounter guard(AllocationCounter::kCountOnly);
  Eigen::VectorXd c = a + b;  // Eigen's aligned_malloc -> std::malloc
  keep(c);
  EXPECT_GE(guard.count(), 1u);
}

TEST(AllocationCounter, SeesAnEigenMatrixProductTemporary) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(8, 8);
  Eigen::VectorXd x = Eigen::VectorXd::Random(8), y(8);
  AllocationCounter guard(AllocationCounter::kCountOnly);
  y = (A * A) * x;  // the inner product is evaluated into a temporary matrix
  keep(y);
  EXPECT_GE(guard.count(), 1u);
}

TEST(AllocationCounter, SeesStdContainersAndOperatorNew) {
  AllocationCounter guard(AllocationCounter::kCountOnly);
  std::vector<double> v(100, 1.0);
  keep(v);
  EXPECT_EQ(guard.count(), 1u);
  auto p = std::make_unique<std::string>(64, 'x');  // the string object and its buffer
  keep(p);
  EXPECT_EQ(guard.count(), 3u);
}

TEST(AllocationCounter, SeesCAllocationCalls) {
  AllocationCounter guard(AllocationCounter::kCountOnly);
  void* a = std::malloc(32);
  void* b = std::calloc(4, 8);
  void* c = std::realloc(a, 4096);
  void* d = std::aligned_alloc(64, 128);
  void* e = nullptr;
  ASSERT_EQ(posix_memalign(&e, 64, 256), 0);
  keep(b);
  keep(c);
  keep(d);
  keep(e);
  EXPECT_EQ(guard.count(), 5u);
  std::free(b);
  std::free(c);
  std::free(d);
  std::free(e);
  EXPECT_EQ(guard.count(), 5u);  // frees are not allocations
}

TEST(AllocationCounter, AllocationFreeCodeCountsZero) {
  Eigen::VectorXd a = Eigen::VectorXd::Random(64), b = Eigen::VectorXd::Random(64), c(64);
  AllocationCounter guard;
  c.noalias() = a + b;  // evaluated in place
  keep(c);
  EXPECT_EQ(guard.count(), 0u);
}

#if defined(EIGEN_RUNTIME_NO_MALLOC)
TEST(AllocationCounter, ForbidsEigenMallocInsideTheGuardOnly) {
  EXPECT_TRUE(Eigen::internal::is_malloc_allowed());
  {
    AllocationCounter guard;
    EXPECT_FALSE(Eigen::internal::is_malloc_allowed());
    {
      AllocationCounter nested(AllocationCounter::kCountOnly);
      EXPECT_FALSE(Eigen::internal::is_malloc_allowed());
    }
  }
  EXPECT_TRUE(Eigen::internal::is_malloc_allowed());
}
#endif

}  // namespace
}  // namespace motiongen::test
