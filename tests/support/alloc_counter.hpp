// Counts heap allocations so tests can prove a hot path allocates nothing.
//
// Every test executable links tests/support/alloc_counter.cpp, which counts allocations at the C
// allocator, where everything ends up: std::malloc, calloc, realloc, aligned_alloc,
// posix_memalign and memalign (Eigen's dynamic matrices allocate through std::malloc, not
// operator new; operator new itself calls malloc). In plain builds the executable interposes
// those functions and forwards to glibc's __libc_* entry points; under AddressSanitizer, which
// owns the allocator, the count comes from the sanitizer's malloc hook instead. Usage:
//   motiongen::test::AllocationCounter guard;
//   forward_kinematics(model, data, q);
//   EXPECT_EQ(guard.count(), 0);
//
// The test executables are also built with EIGEN_RUNTIME_NO_MALLOC (as Pinocchio's tests are):
// a guard made with kForbidEigenMalloc (the default) switches Eigen's run-time malloc check off
// for its lifetime, so where eigen_assert is active (builds without NDEBUG, such as the sanitizer
// configuration) an Eigen allocation inside the guard aborts at the line that made it. A guard
// meant to see an allocation (the counter's own tests) is made with kCountOnly.
#pragma once

#include <cstddef>

namespace motiongen::test {

std::size_t allocation_count();  // allocations on this thread since it started

class AllocationCounter {
 public:
  enum Mode { kForbidEigenMalloc, kCountOnly };

  explicit AllocationCounter(Mode mode = kForbidEigenMalloc);
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  /// Allocations on this thread since the guard was made.
  [[nodiscard]] std::size_t count() const { return allocation_count() - start_; }

 private:
  std::size_t start_;
  bool restore_eigen_;
  bool eigen_was_allowed_;
};

/// True when allocations are counted at the C allocator (always, in the supported builds; a
/// build where neither interposition nor the sanitizer hook is available reports false so that
/// the counter's own tests fail loudly instead of passing on a counter that sees nothing).
bool counts_c_allocations();

}  // namespace motiongen::test
