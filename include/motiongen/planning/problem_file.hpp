// Planning problem files: a PlanningProblem (problem.hpp) read from and written to JSON. A
// problem file is a scene file (collision/scene_format.md, read by collision::parse_scene) whose
// reserved sections `robot`, `start`, `goal` and `planner` are filled as problem_format.md
// (beside this header) describes; examples/planning/problems/ has the thesis's problems.
//
// Strict like the scene reader, so that a typo never falls back to a default: unknown keys,
// wrong types, wrong array sizes, unknown or repeated joint names, joints both locked and
// planned, tip pose counts that do not match the tip frames, non-unit quaternions and axes,
// out-of-range numbers and missing required sections are errors naming the file and the field
// path (`goal.q`, `planner.costs.orientation[0].axis_tip`). Checks that need the robot model are
// check_problem_against_model (problem.hpp). Needs nlohmann/json (CMake target motiongen::scene).
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "motiongen/collision/scene_file.hpp"
#include "motiongen/core/so3.hpp"
#include "motiongen/planning/problem.hpp"

namespace motiongen::planning {

/// Reads a problem from JSON text. `name_for_messages` names the text in messages (usually its
/// path); the URDF, limits and mesh files are resolved against `base_dir`, by default the folder
/// of `name_for_messages`.
PlanningProblem parse_problem(const std::string& text, const std::string& name_for_messages,
                              const std::filesystem::path& base_dir = {});

/// Reads a problem file; its relative paths are relative to the file's folder.
PlanningProblem load_problem(const std::filesystem::path& path);

/// The problem as JSON text that parse_problem reads back to the same problem (poses as xyz +
/// rpy, configurations as arrays in planning-joint order). File paths are written as stored
/// (absolute after loading) or, when `relative_to` is given, relative to that folder.
std::string to_json(const PlanningProblem& problem, const std::filesystem::path& relative_to = {});

// ---- implementation ---------------------------------------------------------------------------

namespace detail {

using Json = nlohmann::ordered_json;

/// Reads the reserved sections into a PlanningProblem, naming the file and field path in every
/// message. Ranges are check_problem's, so the file and the plain data share one rule.
class ProblemReader {
 public:
  ProblemReader(std::string source, std::filesystem::path base)
      : source_(std::move(source)), base_(std::move(base)) {}

  void read(PlanningProblem& p) {
    const Json robot = section(p.scene.robot_json, "robot", true);
    read_robot(robot, p.robot);
    read_endpoint(section(p.scene.start_json, "start", true), "start", p.robot, p.start);
    read_endpoint(section(p.scene.goal_json, "goal", true), "goal", p.robot, p.goal);
    const Json planner = section(p.scene.planner_json, "planner", false);
    if (!planner.is_null()) read_planner(planner, p.planner, p.costs);
    check_problem(p);
  }

 private:
  Json section(const std::string& text, const char* name, bool required) const {
    if (text.empty()) {
      if (required) error(name, "missing (a required section of a problem file)");
      return Json();
    }
    Json j = Json::parse(text);  // the scene reader parsed the whole document: it is valid JSON
    if (!j.is_object()) error(name, "must be an object, got ", j.type_name());
    return j;
  }

  void read_robot(const Json& j, RobotSpec& r) const {
    check_keys(
        j, {"problem_format_version", "urdf", "limits", "locked", "joints", "tip_frames", "note"},
        "robot");
    const Json& version = require(j, "problem_format_version", "robot");
    if (!version.is_number_integer() || version.get<long long>() != PlanningProblem::kFormatVersion)
      error("robot.problem_format_version", "unsupported version ", version.dump(),
            " (this reader reads version ", PlanningProblem::kFormatVersion, ")");
    r.urdf = file(require(j, "urdf", "robot"), "robot.urdf");
    r.limits = file(require(j, "limits", "robot"), "robot.limits");
    r.joints = names(require(j, "joints", "robot"), "robot.joints");
    if (r.joints.empty()) error("robot.joints", "must name at least one planning joint");
    r.tip_frames = j.contains("tip_frames") ? names(j.at("tip_frames"), "robot.tip_frames")
                                            : std::vector<std::string>{};
    if (j.contains("locked")) {
      const Json& l = j.at("locked");
      if (!l.is_object())
        error("robot.locked", "must be an object {\"joint name\": value}, got ", l.type_name(), " ",
              l.dump());
      for (const auto& item : l.items()) {
        const std::string field = "robot.locked." + item.key();
        if (item.key().empty()) error(field, "a joint name must not be empty");
        for (const auto& name : r.joints)
          if (name == item.key())
            error(field, "joint '", name,
                  "' is also a planning joint (robot.joints): a joint is either locked or "
                  "planned");
        r.locked.emplace_back(item.key(), number(item.value(), field));
      }
    }
    if (j.contains("note")) r.note = string(j.at("note"), "robot.note");
  }

  void read_endpoint(const Json& j, const std::string& name, const RobotSpec& r,
                     EndpointSpec& e) const {
    check_keys(j, {"q", "tip_poses", "ik_seed", "note"}, name);
    if (j.contains("q") == j.contains("tip_poses"))
      error(name, "give exactly one of 'q' (a configuration) or 'tip_poses' (solved by IK)");
    if (j.contains("note")) e.note = string(j.at("note"), name + ".note");
    if (j.contains("q")) {
      if (j.contains("ik_seed")) error(name + ".ik_seed", "applies only to 'tip_poses'");
      e.q = configuration(j.at("q"), name + ".q", r);
      return;
    }
    e.from_tip_poses = true;
    const Json& poses = j.at("tip_poses");
    const std::string field = name + ".tip_poses";
    if (!poses.is_array()) error(field, "must be an array of poses, got ", poses.type_name());
    if (poses.size() != r.tip_frames.size())
      error(field, "expected ", r.tip_frames.size(),
            " poses (one per tip frame in robot.tip_frames: ", list(r.tip_frames), "), got ",
            poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i)
      e.tip_poses.push_back(pose(poses[i], field + "[" + std::to_string(i) + "]"));
    if (j.contains("ik_seed")) e.ik_seed = configuration(j.at("ik_seed"), name + ".ik_seed", r);
  }

  void read_planner(const Json& j, PlannerSpec& s, CostSpec& c) const {
    check_keys(j,
               {"keyframes", "rollouts", "reuse_best", "max_iterations", "time_limit_s",
                "noise_stddev", "noise_decay", "h", "initial", "check_delta", "validation_delta",
                "duration_initial_s", "seed", "threads", "costs", "note"},
               "planner");
    integer(j, "keyframes", "planner", s.keyframes);
    integer(j, "rollouts", "planner", s.rollouts);
    integer(j, "reuse_best", "planner", s.reuse_best);
    integer(j, "max_iterations", "planner", s.max_iterations);
    integer(j, "threads", "planner", s.threads);
    optional_number(j, "time_limit_s", "planner", s.time_limit_s);
    optional_number(j, "noise_stddev", "planner", s.noise_stddev);
    optional_number(j, "noise_decay", "planner", s.noise_decay);
    optional_number(j, "h", "planner", s.h);
    optional_number(j, "check_delta", "planner", s.check_delta);
    optional_number(j, "validation_delta", "planner", s.validation_delta);
    optional_number(j, "duration_initial_s", "planner", s.duration_initial_s);
    if (j.contains("initial")) {
      const std::string v = string(j.at("initial"), "planner.initial");
      if (v == "joint_line")
        s.initial = InitialTrajectory::kJointLine;
      else if (v == "cartesian_line")
        s.initial = InitialTrajectory::kCartesianLine;
      else
        error("planner.initial", "unknown initial trajectory '", v,
              "' (expected joint_line or cartesian_line)");
    }
    if (j.contains("seed")) {
      const Json& v = j.at("seed");
      if (!v.is_number_unsigned())
        error("planner.seed", "must be an integer in [0, 2^64 - 1], got ", v.type_name(), " ",
              v.dump());
      s.seed = v.get<std::uint64_t>();
    }
    if (j.contains("note")) s.note = string(j.at("note"), "planner.note");
    if (j.contains("costs")) read_costs(j.at("costs"), c);
  }

  void read_costs(const Json& j, CostSpec& c) const {
    const std::string at = "planner.costs";
    if (!j.is_object()) error(at, "must be an object, got ", j.type_name());
    check_keys(
        j,
        {"obstacle", "obstacle_weight", "limits_weight", "orientation_weight", "duration_weight",
         "torque_weight", "obstacle_distance_max", "infeasible_cost", "orientation"},
        at);
    if (j.contains("obstacle")) {
      const std::string v = string(j.at("obstacle"), at + ".obstacle");
      if (v == "penetration_sum")
        c.obstacle = ObstacleSeverity::kPenetrationSum;
      else if (v == "minimum_distance")
        c.obstacle = ObstacleSeverity::kMinimumDistance;
      else if (v == "overlap_volume")
        c.obstacle = ObstacleSeverity::kOverlapVolume;
      else
        error(at + ".obstacle", "unknown obstacle cost '", v,
              "' (expected penetration_sum, minimum_distance or overlap_volume)");
    }
    optional_number(j, "obstacle_weight", at, c.obstacle_weight);
    optional_number(j, "limits_weight", at, c.limits_weight);
    optional_number(j, "orientation_weight", at, c.orientation_weight);
    optional_number(j, "duration_weight", at, c.duration_weight);
    optional_number(j, "torque_weight", at, c.torque_weight);
    optional_number(j, "obstacle_distance_max", at, c.obstacle_distance_max);
    optional_number(j, "infeasible_cost", at, c.infeasible_cost);
    if (!j.contains("orientation")) return;
    const Json& list = j.at("orientation");
    if (!list.is_array()) error(at + ".orientation", "must be an array, got ", list.type_name());
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string f = at + ".orientation[" + std::to_string(i) + "]";
      const Json& o = list[i];
      if (!o.is_object()) error(f, "must be an object, got ", o.type_name());
      check_keys(o, {"frame", "axis_tip", "axis_world", "tolerance_rad"}, f);
      OrientationSpec oc;
      oc.frame = string(require(o, "frame", f), f + ".frame");
      if (oc.frame.empty()) error(f + ".frame", "must not be empty");
      oc.axis_tip = unit_vector(require(o, "axis_tip", f), f + ".axis_tip");
      oc.axis_world = unit_vector(require(o, "axis_world", f), f + ".axis_world");
      oc.tolerance_rad = number(require(o, "tolerance_rad", f), f + ".tolerance_rad");
      c.orientation.push_back(oc);
    }
  }

  // ---- composite fields ----

  /// An array in planning-joint order, or an object naming every planning joint once.
  Eigen::VectorXd configuration(const Json& v, const std::string& field, const RobotSpec& r) const {
    const auto n = r.joints.size();
    Eigen::VectorXd q(static_cast<Eigen::Index>(n));
    if (v.is_array()) {
      if (v.size() != n)
        error(field, "expected ", n, " values (the planning joints), got ", v.size());
      for (std::size_t i = 0; i < n; ++i)
        q(static_cast<Eigen::Index>(i)) = number(v[i], field + "[" + std::to_string(i) + "]");
      return q;
    }
    if (!v.is_object())
      error(field, "must be an array of ", n,
            " numbers (the planning joints in order) or an object "
            "{\"joint name\": value}, got ",
            v.type_name(), " ", v.dump());
    for (const auto& item : v.items()) {
      const auto it = std::find(r.joints.begin(), r.joints.end(), item.key());
      if (it == r.joints.end()) {
        for (const auto& l : r.locked)
          if (l.first == item.key())
            error(field + "." + item.key(), "joint '", item.key(),
                  "' is locked (robot.locked), not a planning joint");
        error(field + "." + item.key(), "unknown planning joint '", item.key(),
              "' (planning joints: ", list(r.joints), ")");
      }
      q(it - r.joints.begin()) = number(item.value(), field + "." + item.key());
    }
    for (const auto& name : r.joints)
      if (!v.contains(name))
        error(field, "missing planning joint '", name,
              "' (give every joint of robot.joints, or an array)");
    return q;
  }

  Pose<double> pose(const Json& p, const std::string& field) const {
    if (!p.is_object())
      error(field, "must be an object with 'xyz' and 'rpy' or 'quaternion', got ", p.type_name());
    check_keys(p, {"xyz", "rpy", "quaternion"}, field);
    Pose<double> X;
    X.p = vec3(require(p, "xyz", field), field + ".xyz");
    if (p.contains("rpy") == p.contains("quaternion"))
      error(field, "give exactly one of 'rpy' or 'quaternion'");
    if (p.contains("rpy")) {
      const Eigen::Vector3d rpy = vec3(p.at("rpy"), field + ".rpy");
      X.R = rpy_to_matrix(rpy(0), rpy(1), rpy(2));
      return X;
    }
    const Json& q = p.at("quaternion");
    const std::string qf = field + ".quaternion";
    if (!q.is_array() || q.size() != 4)
      error(qf, "must be an array of 4 numbers [w, x, y, z], got ", q.dump());
    Eigen::Vector4d wxyz;
    for (std::size_t k = 0; k < 4; ++k) wxyz(static_cast<Eigen::Index>(k)) = number(q[k], qf);
    // The scene reader's rule: written quaternions are rounded, so 1e-3 of unit norm, normalized.
    if (std::abs(wxyz.norm() - 1) > 1e-3)
      error(qf, "must have unit norm (within 1e-3), got norm ", format_number(wxyz.norm()));
    X.R = Eigen::Quaterniond(wxyz(0), wxyz(1), wxyz(2), wxyz(3)).normalized().toRotationMatrix();
    return X;
  }

  Eigen::Vector3d unit_vector(const Json& v, const std::string& field) const {
    const Eigen::Vector3d a = vec3(v, field);
    if (std::abs(a.norm() - 1) > 1e-3)
      error(field, "must be a unit vector (within 1e-3), got norm ", format_number(a.norm()));
    return a.normalized();
  }

  std::filesystem::path file(const Json& v, const std::string& field) const {
    namespace fs = std::filesystem;
    const std::string name = string(v, field);
    if (name.empty()) error(field, "must not be empty");
    const fs::path resolved =
        fs::absolute(fs::path(name).is_absolute() ? fs::path(name) : base_ / name)
            .lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec))
      error(field, "cannot read file '", name, "' (resolved to '", resolved.string(), "')");
    return resolved;
  }

  std::vector<std::string> names(const Json& v, const std::string& field) const {
    if (!v.is_array())
      error(field, "must be an array of names, got ", v.type_name(), " ", v.dump());
    std::vector<std::string> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string f = field + "[" + std::to_string(i) + "]";
      out.push_back(string(v[i], f));
      if (out.back().empty()) error(f, "must not be empty");
      for (std::size_t k = 0; k < i; ++k)
        if (out[k] == out[i])
          error(f, "'", out[i], "' is listed twice (also ", field, "[", k, "])");
    }
    return out;
  }

  // ---- typed fields ----

  const Json& require(const Json& obj, const char* key, const std::string& at) const {
    if (!obj.contains(key)) error(at + "." + key, "missing (required)");
    return obj.at(key);
  }
  double number(const Json& v, const std::string& field) const {
    if (!v.is_number()) error(field, "must be a number, got ", v.type_name(), " ", v.dump());
    const double x = v.get<double>();
    if (!std::isfinite(x)) error(field, "must be finite");
    return x;
  }
  void optional_number(const Json& obj, const char* key, const std::string& at, double& out) const {
    if (obj.contains(key)) out = number(obj.at(key), at + "." + key);
  }
  // Integers must be written as integers: 10.5 keyframes is a mistake, not 10.
  void integer(const Json& obj, const char* key, const std::string& at, int& out) const {
    if (!obj.contains(key)) return;
    const Json& v = obj.at(key);
    const std::string field = at + "." + key;
    if (!v.is_number_integer())
      error(field, "must be an integer, got ", v.type_name(), " ", v.dump());
    if (v.is_number_unsigned()
            ? v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max())
            : v.get<long long>() < std::numeric_limits<int>::min())
      error(field, "out of range, got ", v.dump());
    out = v.get<int>();
  }
  Eigen::Vector3d vec3(const Json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 3)
      error(field, "must be an array of 3 numbers, got ", v.dump());
    return {number(v[0], field), number(v[1], field), number(v[2], field)};
  }
  std::string string(const Json& v, const std::string& field) const {
    if (!v.is_string()) error(field, "must be a string, got ", v.type_name(), " ", v.dump());
    return v.get<std::string>();
  }
  void check_keys(const Json& obj, const std::vector<std::string>& allowed,
                  const std::string& at) const {
    for (const auto& item : obj.items())
      if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
        error(at + "." + item.key(), "unknown field (allowed in '", at, "': ", list(allowed), ")");
  }
  static std::string list(const std::vector<std::string>& keys) {
    std::string s;
    for (const auto& k : keys) s += (s.empty() ? "" : ", ") + k;
    return s;
  }

  template <class... Parts>
  [[noreturn]] void error(const std::string& field, const Parts&... parts) const {
    fail(source_, ": field '", field, "': ", parts...);
  }

  std::string source_;
  std::filesystem::path base_;
};

inline Json vector_json(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i) + 0.0);  // + 0: no "-0.0"
  return a;
}

inline Json vec3_json(const Eigen::Vector3d& v) {
  return Json::array({v(0) + 0.0, v(1) + 0.0, v(2) + 0.0});
}

inline std::string path_json(const std::filesystem::path& file,
                             const std::filesystem::path& relative_to) {
  if (relative_to.empty()) return file.generic_string();
  return file.lexically_relative(std::filesystem::absolute(relative_to).lexically_normal())
      .generic_string();
}

inline Json endpoint_json(const EndpointSpec& e) {
  Json j = Json::object();
  if (!e.from_tip_poses) {
    j["q"] = vector_json(e.q);
  } else {
    Json poses = Json::array();
    for (const Pose<double>& X : e.tip_poses)
      poses.push_back(Json{{"xyz", vec3_json(X.p)}, {"rpy", vec3_json(matrix_to_rpy(X.R))}});
    j["tip_poses"] = std::move(poses);
    if (e.ik_seed.size() > 0) j["ik_seed"] = vector_json(e.ik_seed);
  }
  if (!e.note.empty()) j["note"] = e.note;
  return j;
}

}  // namespace detail

inline PlanningProblem parse_problem(const std::string& text, const std::string& name_for_messages,
                                     const std::filesystem::path& base_dir) {
  const std::filesystem::path base =
      base_dir.empty() ? std::filesystem::path(name_for_messages).parent_path() : base_dir;
  PlanningProblem p;
  p.file = name_for_messages;
  // The scene reader checks the scene part, the JSON itself (syntax, duplicate keys anywhere,
  // overflowing numbers) and the top-level keys, and keeps the problem sections as text.
  p.scene = collision::parse_scene(text, name_for_messages, base);
  detail::ProblemReader(name_for_messages, base).read(p);
  return p;
}

inline PlanningProblem load_problem(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  check(static_cast<bool>(in), "cannot read problem file '", path.string(), "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_problem(text.str(), path.string(), path.parent_path());
}

inline std::string to_json(const PlanningProblem& p, const std::filesystem::path& relative_to) {
  using detail::Json;
  check_problem(p);
  const PlannerSpec& s = p.planner;
  const CostSpec& c = p.costs;

  Json robot;
  robot["problem_format_version"] = PlanningProblem::kFormatVersion;
  robot["urdf"] = detail::path_json(p.robot.urdf, relative_to);
  robot["limits"] = detail::path_json(p.robot.limits, relative_to);
  Json locked = Json::object();
  for (const auto& [name, value] : p.robot.locked) locked[name] = value + 0.0;
  robot["locked"] = std::move(locked);
  robot["joints"] = p.robot.joints;
  robot["tip_frames"] = p.robot.tip_frames;
  if (!p.robot.note.empty()) robot["note"] = p.robot.note;

  Json costs;
  costs["obstacle"] = to_string(c.obstacle);
  costs["obstacle_weight"] = c.obstacle_weight;
  costs["limits_weight"] = c.limits_weight;
  costs["orientation_weight"] = c.orientation_weight;
  costs["duration_weight"] = c.duration_weight;
  costs["torque_weight"] = c.torque_weight;
  costs["obstacle_distance_max"] = c.obstacle_distance_max;
  costs["infeasible_cost"] = c.infeasible_cost;
  Json orientation = Json::array();
  for (const OrientationSpec& o : c.orientation)
    orientation.push_back(Json{{"frame", o.frame},
                               {"axis_tip", detail::vec3_json(o.axis_tip)},
                               {"axis_world", detail::vec3_json(o.axis_world)},
                               {"tolerance_rad", o.tolerance_rad}});
  costs["orientation"] = std::move(orientation);

  Json planner;
  planner["keyframes"] = s.keyframes;
  planner["rollouts"] = s.rollouts;
  planner["reuse_best"] = s.reuse_best;
  planner["max_iterations"] = s.max_iterations;
  planner["time_limit_s"] = s.time_limit_s;
  planner["noise_stddev"] = s.noise_stddev;
  planner["noise_decay"] = s.noise_decay;
  planner["h"] = s.h;
  planner["initial"] = to_string(s.initial);
  planner["check_delta"] = s.check_delta;
  planner["validation_delta"] = s.validation_delta;
  planner["duration_initial_s"] = s.duration_initial_s;
  planner["seed"] = s.seed;
  planner["threads"] = s.threads;
  planner["costs"] = std::move(costs);
  if (!s.note.empty()) planner["note"] = s.note;

  // The scene writer owns the top level and the scene part; the sections go in as its text.
  collision::Scene<double> scene = p.scene;
  scene.robot_json = robot.dump();
  scene.start_json = detail::endpoint_json(p.start).dump();
  scene.goal_json = detail::endpoint_json(p.goal).dump();
  scene.planner_json = planner.dump();
  return collision::to_json(scene, relative_to);
}

}  // namespace motiongen::planning
