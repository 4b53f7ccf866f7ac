// Counts heap allocations so tests can prove a hot path allocates nothing.
//
// Every test executable links tests/support/alloc_counter.cpp, which replaces the global
// operator new/delete with counting versions (they forward to malloc/free, so ASan still sees
// every allocation). Usage:
//   motiongen::test::AllocationCounter guard;
//   forward_kinematics(model, data, q);
//   EXPECT_EQ(guard.count(), 0);
#pragma once

#include <cstddef>

namespace motiongen::test {

std::size_t allocation_count();  // allocations on this thread since it started

class AllocationCounter {
 public:
  AllocationCounter() : start_(allocation_count()) {}
  [[nodiscard]] std::size_t count() const { return allocation_count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace motiongen::test
