// The OMPL baseline of the shelf experiment (thesis ch. 4.5.2): RRTConnect and KPIECE1 from OMPL
// 1.5 on the 14-DoF joint space with the joint limits as bounds, the caller's state validity
// check, then OMPL's path simplification. For comparisons only: OMPL is used in examples and
// benchmarks, never in include/motiongen (DESIGN.md).
//
// Parameters: the thesis's grid-searched values (RRTConnect range 3.3; KPIECE range 1.8, goal bias
// 0.4, border fraction 0.5, failed-expansion score factor 0.7, minimum valid path fraction 0.2).
// OMPL's RRTConnect has no goal bias (it grows both trees towards each other), so the thesis's
// "goal bias 0.4" for RRTConnect has nothing to set and `goal_bias` is read by KPIECE1 only.
//
// Motion checking: OMPL's DiscreteMotionValidator checks a motion every
// `motion_check_resolution` x (the space's largest extent) of joint-space distance. The default
// (1 %: about 0.15 rad on Centauro's 14 joints, up to ~15 cm of hand travel) lets simplified
// paths cut through the shelf's 4 cm boards, so the default here is 0.1 %.
//
// Determinism (OMPL 1.5.2, util/RandomNumbers.cpp): every ompl::RNG instance draws its seed from
// one process-wide seed generator when it is constructed. ompl::RNG::setSeed(s) re-seeds that
// generator, and the RNGs constructed after it (the state sampler, the planner's own RNG, the
// simplifier's, KPIECE's random projection) then draw a sequence determined by s. ompl_plan builds
// a fresh SimpleSetup and planner per call and calls setSeed(settings.seed) first, so a call with
// the same seed and inputs makes the same draws in any order within one process (checked on a
// 14-D toy problem: seeds 7, 8, 7 gave identical first and third paths for both planners, 8 a
// different one; ompl_shelf_check re-plans its first success with its seed). Caveats: OMPL logs "Random number generation already started" when setSeed
// follows the first RNG (harmless for fresh instances, so ompl_plan silences OMPL's console);
// seed 0 is ignored by OMPL, so 0 here means "do not seed" (OMPL's own time-based seed); and the
// planner's run still depends on wall-clock time through the time limit and, for hard problems,
// on how many samples fit in it. RNGs are not thread-safe to seed: one ompl_plan at a time.
//
// The OMPL call lives in its own shared library (ompl_baseline.cpp, built without -march=native,
// inline symbols hidden; CMakeLists.txt): libompl is built for SSE2, and Eigen memory that OMPL's
// inline code allocates with AVX-512's 64-byte alignment but the library frees (its projection
// matrices) corrupts the heap; inline Eigen functions would otherwise be merged across the binary.
// Only doubles and std types cross into that library.
#pragma once

#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <sstream>
#include <string>
#include <utility>

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace motiongen::examples {

struct OmplSettings {
  std::string planner = "RRTConnect";  // or "KPIECE1"
  double range = 3.3;                  // thesis: RRTConnect 3.3, KPIECE 1.8 (rad of joint-space distance)
  double goal_bias = 0.4;              // KPIECE1 only (RRTConnect has none)
  double border_fraction = 0.5, failed_expansion_score_factor = 0.7, min_valid_path_fraction = 0.2;  // KPIECE1
  double time_limit_s = 60;            // thesis: 60 s per attempt
  double motion_check_resolution = 0.001;  // fraction of the space's extent (file comment)
  bool simplify = true;                    // OMPL's simplifySolution after a solve
  std::uint64_t seed = 0;                  // ompl::RNG::setSeed before the attempt; 0: unseeded

  /// The thesis's KPIECE values (range 1.8, goal bias 0.4, the rest as the defaults above).
  static OmplSettings kpiece() {
    OmplSettings s;
    s.planner = "KPIECE1";
    s.range = 1.8;
    return s;
  }
};

struct OmplResult {
  bool success = false;
  std::string reason;  // why not, when !success
  double plan_time_s = 0, simplify_time_s = 0;
  Eigen::MatrixXd path;  // dof x n waypoints, start to goal (empty when !success)
};

namespace detail {

// The reason a problem cannot be given to OMPL, or "" when it can.
inline std::string ompl_input_problem(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                      const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                                      const OmplSettings& s) {
  std::ostringstream o;
  const Eigen::Index n = lower.size();
  if (n == 0) return "ompl_plan: no joints (lower is empty)";
  if (upper.size() != n || start.size() != n || goal.size() != n) {
    o << "ompl_plan: sizes differ: lower " << n << ", upper " << upper.size() << ", start " << start.size()
      << ", goal " << goal.size();
    return o.str();
  }
  const std::pair<const char*, const Eigen::VectorXd*> vs[] = {
      {"lower", &lower}, {"upper", &upper}, {"start", &start}, {"goal", &goal}};
  for (const auto& [name, v] : vs)
    for (Eigen::Index i = 0; i < n; ++i)
      if (!std::isfinite((*v)(i))) {
        o << "ompl_plan: " << name << "(" << i << ") is not finite (" << (*v)(i) << ")";
        return o.str();
      }
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(lower(i) < upper(i))) {
      o << "ompl_plan: joint " << i << ": lower " << lower(i) << " is not below upper " << upper(i);
      return o.str();
    }
  for (int k = 2; k < 4; ++k)
    for (Eigen::Index i = 0; i < n; ++i)
      if ((*vs[k].second)(i) < lower(i) || (*vs[k].second)(i) > upper(i)) {
        o << "ompl_plan: " << vs[k].first << "(" << i << ") = " << (*vs[k].second)(i) << " is outside [" << lower(i)
          << ", " << upper(i) << "]";
        return o.str();
      }
  if (s.planner != "RRTConnect" && s.planner != "KPIECE1") return "ompl_plan: unknown planner '" + s.planner + "' (RRTConnect, KPIECE1)";
  if (!(s.range > 0) || !std::isfinite(s.range)) return "ompl_plan: range must be positive and finite";
  if (!(s.time_limit_s > 0) || !std::isfinite(s.time_limit_s)) return "ompl_plan: time_limit_s must be positive";
  if (!(s.motion_check_resolution > 0 && s.motion_check_resolution <= 1))
    return "ompl_plan: motion_check_resolution must be in (0, 1]";
  if (!(s.goal_bias >= 0 && s.goal_bias <= 1)) return "ompl_plan: goal_bias must be in [0, 1]";
  if (s.seed > 0xffffffffULL) return "ompl_plan: seed must fit OMPL's 32-bit seed";
  return "";
}

}  // namespace detail

namespace detail {

/// What ompl_baseline.cpp returns: the path as dof-major doubles (waypoint k at k·dof).
struct OmplRaw {
  bool success = false;
  std::string reason;
  double plan_time_s = 0, simplify_time_s = 0;
  std::vector<double> path;
};

/// The OMPL call itself (ompl_baseline.cpp). Inputs were checked by ompl_plan.
__attribute__((visibility("default"))) OmplRaw ompl_plan_raw(const std::vector<double>& lower, const std::vector<double>& upper,
                      const std::vector<double>& start, const std::vector<double>& goal,
                      const std::function<bool(const double*)>& is_valid, const OmplSettings& settings);

inline std::vector<double> to_std(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace detail

/// Plans from `start` to `goal` inside [lower, upper] with OMPL (settings.planner), the states
/// judged by `is_valid(q)` (bool(const Eigen::VectorXd&)), and returns the (simplified) path. Bad
/// input, an invalid start or goal, a time-out or an OMPL exception give success = false with the
/// reason; nothing throws.
template <class Valid>
OmplResult ompl_plan(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const Eigen::VectorXd& start,
                     const Eigen::VectorXd& goal, Valid&& is_valid, const OmplSettings& settings) {
  OmplResult r;
  r.reason = detail::ompl_input_problem(lower, upper, start, goal, settings);
  if (!r.reason.empty()) return r;
  if (!is_valid(start) || !is_valid(goal)) {
    r.reason = std::string("ompl_plan: the ") + (is_valid(start) ? "goal" : "start") + " configuration is not valid";
    return r;
  }
  const Eigen::Index n = lower.size();
  Eigen::VectorXd q(n);  // reused: OMPL calls the checker from this thread only
  const std::function<bool(const double*)> check = [&](const double* x) {
    for (Eigen::Index i = 0; i < n; ++i) q(i) = x[i];
    return static_cast<bool>(is_valid(static_cast<const Eigen::VectorXd&>(q)));
  };
  detail::OmplRaw raw = detail::ompl_plan_raw(detail::to_std(lower), detail::to_std(upper), detail::to_std(start),
                                              detail::to_std(goal), check, settings);
  r.success = raw.success;
  r.reason = std::move(raw.reason);
  r.plan_time_s = raw.plan_time_s;
  r.simplify_time_s = raw.simplify_time_s;
  if (r.success) r.path = Eigen::Map<const Eigen::MatrixXd>(raw.path.data(), n, static_cast<Eigen::Index>(raw.path.size()) / n);
  return r;
}

}  // namespace motiongen::examples
