// Learning-rate schedules as pure functions of a counter the caller supplies (step, epoch or
// episode), so they compose with any training loop and are reproducible.
//
// Constant (thesis ch. 2.5-2.6: Adam with a fixed rate) and triangular cyclic (Smith 2017; the SAC
// chapter steps the rate between 1e-4 and 4e-4 once per episode over cycles of 100 episodes).
#pragma once

#include <cmath>
#include <cstdint>

#include "motiongen/core/error.hpp"

namespace motiongen::nn {

struct ConstantSchedule {
  double lr = 1e-3;
  [[nodiscard]] double operator()(std::int64_t /*counter*/) const { return lr; }
};

/// Rises linearly from `low` to `high` over `half_cycle` counts, falls back over the next
/// `half_cycle`, and repeats (counter 0 gives `low`, counter half_cycle gives `high`).
struct TriangularCyclicSchedule {
  double low = 1e-4;
  double high = 4e-4;
  std::int64_t half_cycle = 50;

  [[nodiscard]] double operator()(std::int64_t counter) const {
    check(half_cycle > 0, "TriangularCyclicSchedule: half_cycle must be positive, got ", half_cycle);
    check(counter >= 0, "TriangularCyclicSchedule: counter must be >= 0, got ", counter);
    const std::int64_t pos = counter % (2 * half_cycle);
    const double frac = pos <= half_cycle ? static_cast<double>(pos) / static_cast<double>(half_cycle)
                                          : static_cast<double>(2 * half_cycle - pos) / static_cast<double>(half_cycle);
    return low + (high - low) * frac;
  }
};

}  // namespace motiongen::nn
