// Timing helpers for examples' timed tables: medians over repeated batches (shared, noisy machines
// make single runs and means unreliable; report medians and ratios measured in the same run).
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

namespace motiongen::examples {

/// Median over `repeats` batches of the time per call of fn(k) (k = call index), in nanoseconds.
template <class F>
double median_ns_per_call(F&& fn, int calls_per_batch, int repeats) {
  std::vector<double> per_call;
  per_call.reserve(static_cast<std::size_t>(repeats));
  int k = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < calls_per_batch; ++i) fn(k++);
    const auto t1 = std::chrono::steady_clock::now();
    per_call.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / calls_per_batch);
  }
  std::nth_element(per_call.begin(), per_call.begin() + repeats / 2, per_call.end());
  return per_call[static_cast<std::size_t>(repeats / 2)];
}

}  // namespace motiongen::examples
