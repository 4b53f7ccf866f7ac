// The obstacle cost's measure of a collision's severity (thesis ch. 4.5.2's ablation), shared by
// the cost components (costs.hpp) and the problem files (problem.hpp).
#pragma once

namespace motiongen::planning {

enum class ObstacleSeverity {
  kPenetrationSum,   // "penetration_sum": Σ_b d_p,b over the spheres (m), the original STOMP's ("Ours")
  kMinimumDistance,  // "minimum_distance": the deepest penetration (m), STOMP-New's minimum distance
  kOverlapVolume,    // "overlap_volume": η, the worst-case overlap volume over the model's (eq. 4.5-4.6), "Ours-OV"
};

inline const char* to_string(ObstacleSeverity s) {
  switch (s) {
    case ObstacleSeverity::kPenetrationSum: return "penetration_sum";
    case ObstacleSeverity::kMinimumDistance: return "minimum_distance";
    case ObstacleSeverity::kOverlapVolume: return "overlap_volume";
  }
  return "unknown";
}

}  // namespace motiongen::planning
