// The OMPL call of ompl_baseline.hpp, in its own translation unit built without -march=native
// (see the header): only doubles and std types cross into the rest of the example.
#include "ompl_baseline.hpp"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace motiongen::examples::detail {

OmplRaw ompl_plan_raw(const std::vector<double>& lower, const std::vector<double>& upper,
                      const std::vector<double>& start, const std::vector<double>& goal,
                      const std::function<bool(const double*)>& is_valid, const OmplSettings& settings) {
  namespace ob = ompl::base;
  namespace og = ompl::geometric;
  OmplRaw r;
  const auto n = static_cast<unsigned int>(lower.size());
  try {
    // OMPL's console off (every message; failures come back through return values here).
    ompl::msg::noOutputHandler();
    // Before any RNG of this attempt exists (file comment).
    if (settings.seed != 0) ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(settings.seed));

    auto space = std::make_shared<ob::RealVectorStateSpace>(n);
    ob::RealVectorBounds bounds(n);
    for (unsigned int i = 0; i < n; ++i) {
      bounds.setLow(i, lower[i]);
      bounds.setHigh(i, upper[i]);
    }
    space->setBounds(bounds);
    og::SimpleSetup ss(space);
    ss.setStateValidityChecker([&](const ob::State* state) {
      return is_valid(state->as<ob::RealVectorStateSpace::StateType>()->values);
    });
    ss.getSpaceInformation()->setStateValidityCheckingResolution(settings.motion_check_resolution);

    if (settings.planner == "RRTConnect") {
      auto p = std::make_shared<og::RRTConnect>(ss.getSpaceInformation());
      p->setRange(settings.range);
      ss.setPlanner(p);
    } else {
      auto p = std::make_shared<og::KPIECE1>(ss.getSpaceInformation());
      p->setRange(settings.range);
      p->setGoalBias(settings.goal_bias);
      p->setBorderFraction(settings.border_fraction);
      p->setFailedExpansionCellScoreFactor(settings.failed_expansion_score_factor);
      p->setMinValidPathFraction(settings.min_valid_path_fraction);
      ss.setPlanner(p);
    }
    ob::ScopedState<ob::RealVectorStateSpace> s(space), g(space);
    for (unsigned int i = 0; i < n; ++i) {
      s[i] = start[i];
      g[i] = goal[i];
    }
    ss.setStartAndGoalStates(s, g);

    const ob::PlannerStatus status = ss.solve(settings.time_limit_s);
    r.plan_time_s = ss.getLastPlanComputationTime();
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      r.reason = std::string("ompl_plan: ") + settings.planner + ": " + status.asString() + " after " +
                 std::to_string(r.plan_time_s) + " s";
      return r;
    }
    if (settings.simplify) {
      ss.simplifySolution();
      r.simplify_time_s = ss.getLastSimplificationTime();
    }
    const og::PathGeometric& path = ss.getSolutionPath();
    r.path.resize(static_cast<std::size_t>(n) * path.getStateCount());
    for (std::size_t k = 0; k < path.getStateCount(); ++k) {
      const auto* v = path.getState(k)->as<ob::RealVectorStateSpace::StateType>();
      for (unsigned int i = 0; i < n; ++i) r.path[k * n + i] = v->values[i];
    }
    r.success = true;
  } catch (const std::exception& e) {
    r.success = false;
    r.path.clear();
    r.reason = std::string("ompl_plan: ") + e.what();
  }
  return r;
}

}  // namespace motiongen::examples::detail
