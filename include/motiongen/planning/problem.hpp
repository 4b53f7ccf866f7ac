// A planning problem as plain data: the scene, the robot (URDF, limits, locked and planning
// joints, tip frames), the start and goal (a configuration, or tip poses for IK), the costs with
// their weights and the STOMP settings of thesis ch. 4 (STOMP-New's transition costs, ch. 4.3;
// the dual-arm shelf and closed-chain experiments, ch. 4.5).
//
// Needs Eigen only. check_problem validates the problem's own numbers and names, with the one
// range per field that the file reader (problem_file.hpp, JSON) also applies, and names the
// problem file and the field in every message. check_problem_against_model checks what needs
// the robot model: joint and frame names, the model's joints all planned or locked, and the
// configurations within the joint limits. Whether the start is free of collision and the goal
// reachable by IK is for the planner to decide (it has the collision model and the IK solver).
// The file format is problem_format.md beside this header.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "motiongen/collision/scene.hpp"
#include "motiongen/core/error.hpp"
#include "motiongen/core/pose.hpp"
#include "motiongen/kinematics/model.hpp"
#include "motiongen/planning/obstacle_severity.hpp"

namespace motiongen::planning {

enum class InitialTrajectory {
  kJointLine,      // "joint_line": linear in joint space from start to goal
  kCartesianLine,  // "cartesian_line": the tips move on straight lines (IK per keyframe)
};

inline const char* to_string(InitialTrajectory t) {
  switch (t) {
    case InitialTrajectory::kJointLine:
      return "joint_line";
    case InitialTrajectory::kCartesianLine:
      return "cartesian_line";
  }
  return "unknown";
}

/// The robot to plan for. The planning model is the URDF with the limits file applied and the
/// `locked` joints fixed (kinematics::ModelBuilder::lock_joints); `joints` orders q.
struct RobotSpec {
  std::filesystem::path urdf;  // resolved against the problem file's folder
  // Acceleration limits file (kinematics/limits_file.hpp), resolved likewise.
  std::filesystem::path limits;
  // Joint name and its fixed value (rad, or m for a prismatic joint); any finite value.
  std::vector<std::pair<std::string, double>> locked;
  std::vector<std::string> joints;  // planning joints, in the order of q; at least one, unique
  // Frames the tip poses and the Cartesian line refer to; unique, may be empty.
  std::vector<std::string> tip_frames;
  std::string note;  // free text, kept for the reader
};

/// A start or a goal: a configuration, or one pose per tip frame to be solved by IK.
struct EndpointSpec {
  bool from_tip_poses = false;
  Eigen::VectorXd q;                    // planning-joint order (set when given as a configuration)
  std::vector<Pose<double>> tip_poses;  // X_W_tip, one per RobotSpec::tip_frames, in that order
  Eigen::VectorXd ik_seed;  // optional (tip poses only); empty: the model's neutral configuration
  std::string note;
};

/// Keep a tip axis near a world direction (the orientation cost, e.g. a held glass upright).
struct OrientationSpec {
  std::string frame;
  Eigen::Vector3d axis_tip = Eigen::Vector3d::UnitZ();    // unit axis in the tip frame
  Eigen::Vector3d axis_world = Eigen::Vector3d::UnitZ();  // unit target direction in world
  double tolerance_rad = 0.0;  // in [0, pi]: the angle allowed between them
};

/// The cost components and their weights (each component is in [0, 1] when feasible and at
/// least `infeasible_cost` otherwise, DESIGN.md "Cost component").
struct CostSpec {
  ObstacleSeverity obstacle = ObstacleSeverity::kOverlapVolume;
  // Each in [0, 1]; 0 switches the component off.
  double obstacle_weight = 1.0, limits_weight = 1.0, orientation_weight = 1.0,
         duration_weight = 1.0, torque_weight = 1.0;
  double obstacle_distance_max = 0.1;  // m, > 0: d_max of eq. 4.7 (d_min is the scene's margins)
  double infeasible_cost = 1000.0;     // > 1: C >> 1, the cost of an infeasible transition
  std::vector<OrientationSpec> orientation;  // may be empty
};

/// STOMP's settings (thesis ch. 4.3; defaults as in its experiments).
struct PlannerSpec {
  int keyframes = 10;         // [1, 100000]: N optimized keyframes between the fixed start and goal
  int rollouts = 10;          // [1, 100000]: noisy trajectories per iteration
  int reuse_best = 5;         // [0, rollouts]: best rollouts of the last iteration kept
  int max_iterations = 500;   // [1, 100000000]
  double time_limit_s = 60;   // > 0, finite
  double noise_stddev = 0.2;  // > 0, finite: rad (m for prismatic joints) of the exploration noise
  double noise_decay = 0.99;  // (0, 1]: the noise's factor per iteration
  double h = 10.0;            // > 0, finite: rollout weights exp(-h (S - min) / (max - min))
  InitialTrajectory initial = InitialTrajectory::kJointLine;
  double check_delta = 0.02;        // (0, 1] m: largest sphere travel between the planner's checks
  double validation_delta = 0.005;  // (0, check_delta] m: the same for the exact validator
  double duration_initial_s = 0.0;  // >= 0, finite; 0: from the velocity limits
  std::uint64_t seed = 0;           // any
  int threads = 1;                  // [1, 1024]
  std::string note;
};

/// One planning problem, as problem_file.hpp reads it.
struct PlanningProblem {
  static constexpr int kFormatVersion = 1;  // of the problem sections (problem_format.md)

  std::filesystem::path file;  // the file it was read from, for messages ("" when built in code)
  collision::Scene<double> scene;
  RobotSpec robot;
  EndpointSpec start, goal;
  CostSpec costs;  // the file's planner.costs
  PlannerSpec planner;
};

// ---- checks ------------------------------------------------------------------------------------

namespace detail {

/// A number as JSON writes it (shortest round-trip form: 0.03, not 0.029999999999999999).
inline std::string format_number(double x) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof(buffer), x).ptr;
  return std::string(buffer, end);
}

/// The q index of an independent joint, or -1 (no such joint, or a fixed or mimic joint).
inline int q_index_or_none(const kinematics::Model<double>& model, const std::string& name) {
  for (int i = 0; i < model.nq(); ++i)
    if (model.joint_name(i) == name) return i;
  return -1;
}

/// "file.json: field 'planner.rollouts': " -- how every problem message starts.
inline std::string field_label(const PlanningProblem& p, std::string_view field) {
  return motiongen::detail::concat(p.file.empty() ? std::string("problem") : p.file.string(),
                                   ": field '", field, "': ");
}

inline void check_range(const PlanningProblem& p, std::string_view field, double x, double lo,
                        double hi) {
  check(std::isfinite(x) && x >= lo && x <= hi, field_label(p, field), "must be in [",
        format_number(lo), ", ", format_number(hi), "], got ", format_number(x));
}
inline void check_positive(const PlanningProblem& p, std::string_view field, double x, double hi) {
  check(std::isfinite(x) && x > 0 && x <= hi, field_label(p, field), "must be in (0, ",
        format_number(hi), "], got ", format_number(x));
}
inline void check_int(const PlanningProblem& p, std::string_view field, long long x, long long lo,
                      long long hi) {
  check(x >= lo && x <= hi, field_label(p, field), "must be an integer in [", lo, ", ", hi,
        "], got ", x);
}

inline bool is_unit(const Eigen::Vector3d& v) {
  return std::abs(v.norm() - 1) <= 1e-9;
}

inline void check_names(const PlanningProblem& p, const std::vector<std::string>& names,
                        std::string_view field) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    check(!names[i].empty(), field_label(p, motiongen::detail::concat(field, "[", i, "]")),
          "must not be empty");
    for (std::size_t k = 0; k < i; ++k)
      check(names[k] != names[i], field_label(p, motiongen::detail::concat(field, "[", i, "]")),
            "'", names[i], "' is listed twice (also ", field, "[", k, "])");
  }
}

inline void check_endpoint(const PlanningProblem& p, const EndpointSpec& e,
                           const std::string& name) {
  const auto n = static_cast<Eigen::Index>(p.robot.joints.size());
  if (!e.from_tip_poses) {
    check(e.q.size() == n, field_label(p, name + ".q"), "expected ", n,
          " values (the planning joints), got ", e.q.size());
    check_finite(e.q, field_label(p, name + ".q"), "not finite");
    return;
  }
  check(e.tip_poses.size() == p.robot.tip_frames.size(), field_label(p, name + ".tip_poses"),
        "expected ", p.robot.tip_frames.size(),
        " poses (one per tip frame in robot.tip_frames), got ", e.tip_poses.size());
  for (std::size_t i = 0; i < e.tip_poses.size(); ++i) {
    const std::string f = motiongen::detail::concat(name, ".tip_poses[", i, "]");
    check(e.tip_poses[i].p.allFinite() && e.tip_poses[i].R.allFinite(), field_label(p, f),
          "not finite");
    const Eigen::Matrix3d err =
        e.tip_poses[i].R.transpose() * e.tip_poses[i].R - Eigen::Matrix3d::Identity();
    check(err.norm() <= 1e-9 && e.tip_poses[i].R.determinant() > 0, field_label(p, f),
          "the rotation is not orthonormal");
  }
  if (e.ik_seed.size() > 0) {
    check(e.ik_seed.size() == n, field_label(p, name + ".ik_seed"), "expected ", n,
          " values (the planning joints), got ", e.ik_seed.size());
    check_finite(e.ik_seed, field_label(p, name + ".ik_seed"), "not finite");
  }
}

/// Joint limits of one configuration, against the model (by name).
inline void check_in_limits(const PlanningProblem& p, const kinematics::Model<double>& model,
                            const Eigen::VectorXd& q, const std::string& field) {
  for (std::size_t i = 0; i < p.robot.joints.size(); ++i) {
    const auto& l = model.limits(model.joint_index(p.robot.joints[i]));
    const double x = q(static_cast<Eigen::Index>(i));
    check(x >= l.lower && x <= l.upper, field_label(p, field), "joint '", p.robot.joints[i],
          "' (entry ", i, ") is ", format_number(x), ", outside its limits [",
          format_number(l.lower), ", ", format_number(l.upper), "] in model '", model.name(), "'");
  }
}

}  // namespace detail

/// Checks the problem's own names and numbers: every field in the range documented above and in
/// problem_format.md, sizes that match the planning joints and tip frames, no joint both locked
/// and planned. The scene is checked by collision::check_scene.
inline void check_problem(const PlanningProblem& p) {
  using detail::field_label;
  collision::check_scene(p.scene);
  const RobotSpec& r = p.robot;
  check(!r.urdf.empty(), field_label(p, "robot.urdf"), "must not be empty");
  check(!r.limits.empty(), field_label(p, "robot.limits"), "must not be empty");
  check(!r.joints.empty(), field_label(p, "robot.joints"), "must name at least one planning joint");
  detail::check_names(p, r.joints, "robot.joints");
  detail::check_names(p, r.tip_frames, "robot.tip_frames");
  std::vector<std::string> locked;
  for (const auto& [name, value] : r.locked) {
    locked.push_back(name);
    check(std::isfinite(value), field_label(p, "robot.locked." + name), "must be finite, got ",
          detail::format_number(value));
    for (const auto& j : r.joints)
      check(j != name, field_label(p, "robot.locked." + name), "joint '", name,
            "' is also a planning joint (robot.joints): a joint is either locked or planned");
  }
  detail::check_names(p, locked, "robot.locked");
  detail::check_endpoint(p, p.start, "start");
  detail::check_endpoint(p, p.goal, "goal");

  const PlannerSpec& s = p.planner;
  detail::check_int(p, "planner.keyframes", s.keyframes, 1, 100000);
  detail::check_int(p, "planner.rollouts", s.rollouts, 1, 100000);
  detail::check_int(p, "planner.reuse_best", s.reuse_best, 0, s.rollouts);
  detail::check_int(p, "planner.max_iterations", s.max_iterations, 1, 100000000);
  detail::check_int(p, "planner.threads", s.threads, 1, 1024);
  constexpr double kBig = 1e300;  // "finite": the ranges' open upper ends
  detail::check_positive(p, "planner.time_limit_s", s.time_limit_s, kBig);
  detail::check_positive(p, "planner.noise_stddev", s.noise_stddev, kBig);
  detail::check_positive(p, "planner.noise_decay", s.noise_decay, 1.0);
  detail::check_positive(p, "planner.h", s.h, kBig);
  detail::check_positive(p, "planner.check_delta", s.check_delta, 1.0);
  // The exact validator checks at least as densely as the planner, or it could miss what the
  // planner's own checks would have seen.
  detail::check_positive(p, "planner.validation_delta", s.validation_delta, s.check_delta);
  detail::check_range(p, "planner.duration_initial_s", s.duration_initial_s, 0.0, kBig);

  const CostSpec& c = p.costs;
  detail::check_range(p, "planner.costs.obstacle_weight", c.obstacle_weight, 0, 1);
  detail::check_range(p, "planner.costs.limits_weight", c.limits_weight, 0, 1);
  detail::check_range(p, "planner.costs.orientation_weight", c.orientation_weight, 0, 1);
  detail::check_range(p, "planner.costs.duration_weight", c.duration_weight, 0, 1);
  detail::check_range(p, "planner.costs.torque_weight", c.torque_weight, 0, 1);
  detail::check_positive(p, "planner.costs.obstacle_distance_max", c.obstacle_distance_max, kBig);
  check(std::isfinite(c.infeasible_cost) && c.infeasible_cost > 1,
        field_label(p, "planner.costs.infeasible_cost"),
        "must be finite and > 1 (feasible costs are in [0, 1]), got ",
        detail::format_number(c.infeasible_cost));
  for (std::size_t i = 0; i < c.orientation.size(); ++i) {
    const OrientationSpec& o = c.orientation[i];
    const std::string f = motiongen::detail::concat("planner.costs.orientation[", i, "]");
    check(!o.frame.empty(), field_label(p, f + ".frame"), "must not be empty");
    check(detail::is_unit(o.axis_tip), field_label(p, f + ".axis_tip"),
          "must be a unit vector, got norm ", detail::format_number(o.axis_tip.norm()));
    check(detail::is_unit(o.axis_world), field_label(p, f + ".axis_world"),
          "must be a unit vector, got norm ", detail::format_number(o.axis_world.norm()));
    detail::check_range(p, f + ".tolerance_rad", o.tolerance_rad, 0, 3.14159265358979323846);
  }
}

/// Checks the problem against the robot model: every planning joint, tip frame and orientation
/// frame exists; every joint of the model is planned or locked; the start and goal
/// configurations and IK seeds are within the joint limits. `model` is the URDF model before
/// locking (then the locked joints are checked too: they exist, their values within limits) or
/// the planning model after locking (then ModelBuilder::lock_joints has checked their names).
/// Not checked here (the planner's job, with its collision model and IK solver): that the start
/// and goal are free of collision and that tip poses are reachable.
inline void check_problem_against_model(const PlanningProblem& p,
                                        const kinematics::Model<double>& model) {
  using detail::field_label;
  check_problem(p);
  const RobotSpec& r = p.robot;
  for (std::size_t i = 0; i < r.joints.size(); ++i) {
    const std::string field = motiongen::detail::concat("robot.joints[", i, "]");
    check(model.has_joint(r.joints[i]), field_label(p, field), "model '", model.name(),
          "' has no joint '", r.joints[i], "'");
    check(detail::q_index_or_none(model, r.joints[i]) >= 0, field_label(p, field), "joint '",
          r.joints[i], "' of model '", model.name(),
          "' is fixed, locked or a mimic joint: it cannot be planned");
  }
  for (const auto& [name, value] : r.locked) {
    const int i = detail::q_index_or_none(model, name);
    if (i < 0) continue;  // a planning model: already locked (lock_joints checked the name)
    const auto& l = model.limits(i);
    check(value >= l.lower && value <= l.upper, field_label(p, "robot.locked." + name), "value ",
          detail::format_number(value), " is outside the joint's limits [",
          detail::format_number(l.lower), ", ", detail::format_number(l.upper), "] in model '",
          model.name(), "'");
  }
  // A joint that is neither planned nor locked would have no value in the planner's q.
  for (int i = 0; i < model.nq(); ++i) {
    const std::string& name = model.joint_name(i);
    bool known = false;
    for (const auto& j : r.joints) known = known || j == name;
    for (const auto& l : r.locked) known = known || l.first == name;
    check(known, field_label(p, "robot.joints"), "joint '", name, "' of model '", model.name(),
          "' is neither planned (robot.joints) nor locked (robot.locked)");
  }
  for (std::size_t i = 0; i < r.tip_frames.size(); ++i)
    check(model.has_frame(r.tip_frames[i]),
          field_label(p, motiongen::detail::concat("robot.tip_frames[", i, "]")), "model '",
          model.name(), "' has no frame '", r.tip_frames[i], "'");
  for (std::size_t i = 0; i < p.costs.orientation.size(); ++i) {
    const std::string& f = p.costs.orientation[i].frame;
    check(model.has_frame(f),
          field_label(p, motiongen::detail::concat("planner.costs.orientation[", i, "].frame")),
          "model '", model.name(), "' has no frame '", f, "'");
  }
  auto endpoint = [&](const EndpointSpec& e, const std::string& name) {
    if (!e.from_tip_poses) detail::check_in_limits(p, model, e.q, name + ".q");
    if (e.from_tip_poses && e.ik_seed.size() > 0)
      detail::check_in_limits(p, model, e.ik_seed, name + ".ik_seed");
  };
  endpoint(p.start, "start");
  endpoint(p.goal, "goal");
}

}  // namespace motiongen::planning
