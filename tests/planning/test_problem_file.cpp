// problem_file.hpp and problem.hpp: every field of problem format version 1, the round trip, one
// test per kind of malformed problem (each asserting that the message names the file and the
// field path), and the shipped Centauro problem checked against the Centauro model.
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_message.hpp"

#include "motiongen/kinematics/limits_file.hpp"
#include "motiongen/kinematics/model_builder.hpp"
#include "motiongen/kinematics/urdf.hpp"
#include "motiongen/planning/costs.hpp"  // beside problem.hpp: the two may not share a type name
#include "motiongen/planning/problem_file.hpp"

namespace motiongen::planning {
namespace {

namespace fs = std::filesystem;
using motiongen::test::error_message;
using ::testing::AllOf;
using ::testing::HasSubstr;
using Json = nlohmann::ordered_json;

const fs::path kModelsDir = fs::path(MOTIONGEN_MODELS_DIR);
const fs::path kProblemsDir = kModelsDir / ".." / "planning" / "problems";
constexpr const char* kName = "unit_problem.json";

// A valid problem with every optional field; each error test breaks one thing. Paths are
// relative to the models folder (the base directory the tests parse with).
Json valid_document() {
  return Json::parse(R"({
    "format_version": 1,
    "scene": {
      "name": "unit",
      "region": {"min": [-0.5, -1, -0.7], "max": [1.5, 1, 1.3]},
      "resolution": 0.02,
      "objects": [{"name": "shelf", "shape": "box", "size": [0.4, 0.9, 0.04], "pose": {"xyz": [0.85, 0, -0.09]}}]
    },
    "robot": {
      "problem_format_version": 1,
      "urdf": "centauro/centauro.urdf",
      "limits": "centauro/centauro.limits",
      "locked": {"torso_yaw": 0.0},
      "joints": ["j_arm1_1", "j_arm1_2", "j_arm1_3", "j_arm1_4", "j_arm1_5", "j_arm1_6", "j_arm1_7",
                 "j_arm2_1", "j_arm2_2", "j_arm2_3", "j_arm2_4", "j_arm2_5", "j_arm2_6", "j_arm2_7"],
      "tip_frames": ["left_hand_tcp", "right_hand_tcp"],
      "note": "Centauro, torso held"
    },
    "start": {
      "q": [0.1, 0.5, 0.2, -0.8, 0.3, 0.1, 0.0, 0.1, -0.5, 0.2, -0.8, 0.3, 0.1, 0.0],
      "note": "near home"
    },
    "goal": {
      "tip_poses": [{"xyz": [0.7, 0.3, 0.1], "rpy": [0.1, -0.2, 0.3]},
                    {"xyz": [0.7, -0.3, 0.1], "quaternion": [0.7071068, 0, 0.7071068, 0]}],
      "ik_seed": {"j_arm2_7": 0.0, "j_arm1_1": 0.1, "j_arm1_2": 0.5, "j_arm1_3": 0.2, "j_arm1_4": -0.8,
                  "j_arm1_5": 0.3, "j_arm1_6": 0.1, "j_arm1_7": 0.0, "j_arm2_1": 0.1, "j_arm2_2": -0.5,
                  "j_arm2_3": 0.2, "j_arm2_4": -0.8, "j_arm2_5": 0.3, "j_arm2_6": 0.1}
    },
    "planner": {
      "keyframes": 12, "rollouts": 8, "reuse_best": 4, "max_iterations": 300, "time_limit_s": 30,
      "noise_stddev": 0.15, "noise_decay": 0.98, "h": 8, "initial": "cartesian_line",
      "check_delta": 0.03, "validation_delta": 0.004, "duration_initial_s": 2.5,
      "seed": 18446744073709551615, "threads": 2, "note": "thesis settings",
      "costs": {
        "obstacle": "minimum_distance", "obstacle_weight": 0.9, "limits_weight": 0.5,
        "orientation_weight": 0.25, "duration_weight": 0.75, "torque_weight": 0,
        "obstacle_distance_max": 0.12, "infeasible_cost": 500,
        "orientation": [{"frame": "left_hand_tcp", "axis_tip": [0, 0, 1], "axis_world": [0, 0, 1],
                         "tolerance_rad": 0.2}]
      }
    }
  })");
}

PlanningProblem parse(const Json& doc) {
  return parse_problem(doc.dump(2), kName, kModelsDir);
}

// The message of parsing `doc`, which must name the file and the field.
std::string parse_error(const Json& doc) {
  return error_message([&] { parse(doc); });
}

void expect_field_error(const Json& doc, const std::string& field, const std::string& detail = "") {
  const std::string msg = parse_error(doc);
  EXPECT_THAT(msg, AllOf(HasSubstr(kName), HasSubstr("field '" + field + "'"), HasSubstr(detail)))
      << msg;
}

const kinematics::Model<double>& centauro() {
  static const kinematics::Model<double> model = kinematics::with_acceleration_limits(
      kinematics::load_urdf_file(kModelsDir / "centauro" / "centauro.urdf"),
      kModelsDir / "centauro" / "centauro.limits");
  return model;
}

// ---- reading -----------------------------------------------------------------------------------

TEST(ProblemFile, ReadsEveryField) {
  const PlanningProblem p = parse(valid_document());
  EXPECT_EQ(p.file, fs::path(kName));
  EXPECT_EQ(p.scene.name, "unit");
  ASSERT_EQ(p.scene.objects.size(), 1u);
  EXPECT_EQ(p.robot.urdf,
            fs::absolute(kModelsDir / "centauro" / "centauro.urdf").lexically_normal());
  EXPECT_EQ(p.robot.limits,
            fs::absolute(kModelsDir / "centauro" / "centauro.limits").lexically_normal());
  ASSERT_EQ(p.robot.locked.size(), 1u);
  EXPECT_EQ(p.robot.locked[0].first, "torso_yaw");
  EXPECT_EQ(p.robot.locked[0].second, 0.0);
  ASSERT_EQ(p.robot.joints.size(), 14u);
  EXPECT_EQ(p.robot.joints[7], "j_arm2_1");
  EXPECT_EQ(p.robot.tip_frames, (std::vector<std::string>{"left_hand_tcp", "right_hand_tcp"}));
  EXPECT_EQ(p.robot.note, "Centauro, torso held");

  EXPECT_FALSE(p.start.from_tip_poses);
  ASSERT_EQ(p.start.q.size(), 14);
  EXPECT_DOUBLE_EQ(p.start.q(3), -0.8);
  EXPECT_DOUBLE_EQ(p.start.q(8), -0.5);
  EXPECT_EQ(p.start.note, "near home");

  EXPECT_TRUE(p.goal.from_tip_poses);
  EXPECT_EQ(p.goal.q.size(), 0);
  ASSERT_EQ(p.goal.tip_poses.size(), 2u);
  EXPECT_TRUE(p.goal.tip_poses[0].p.isApprox(Eigen::Vector3d(0.7, 0.3, 0.1)));
  EXPECT_TRUE(p.goal.tip_poses[0].R.isApprox(rpy_to_matrix(0.1, -0.2, 0.3), 1e-14));
  // The quaternion is a quarter turn about y (normalized from its rounded form).
  EXPECT_TRUE(p.goal.tip_poses[1].R.isApprox(
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix(), 1e-6));
  // The seed was given by name, out of order: it is stored in planning-joint order.
  ASSERT_EQ(p.goal.ik_seed.size(), 14);
  EXPECT_DOUBLE_EQ(p.goal.ik_seed(0), 0.1);
  EXPECT_DOUBLE_EQ(p.goal.ik_seed(13), 0.0);
  EXPECT_DOUBLE_EQ(p.goal.ik_seed(8), -0.5);

  const PlannerSpec& s = p.planner;
  EXPECT_EQ(s.keyframes, 12);
  EXPECT_EQ(s.rollouts, 8);
  EXPECT_EQ(s.reuse_best, 4);
  EXPECT_EQ(s.max_iterations, 300);
  EXPECT_EQ(s.time_limit_s, 30);
  EXPECT_EQ(s.noise_stddev, 0.15);
  EXPECT_EQ(s.noise_decay, 0.98);
  EXPECT_EQ(s.h, 8);
  EXPECT_EQ(s.initial, InitialTrajectory::kCartesianLine);
  EXPECT_EQ(s.check_delta, 0.03);
  EXPECT_EQ(s.validation_delta, 0.004);
  EXPECT_EQ(s.duration_initial_s, 2.5);
  EXPECT_EQ(s.seed, 18446744073709551615ull);
  EXPECT_EQ(s.threads, 2);
  EXPECT_EQ(s.note, "thesis settings");
  const CostSpec& c = p.costs;
  EXPECT_EQ(c.obstacle, ObstacleSeverity::kMinimumDistance);
  EXPECT_EQ(c.obstacle_weight, 0.9);
  EXPECT_EQ(c.limits_weight, 0.5);
  EXPECT_EQ(c.orientation_weight, 0.25);
  EXPECT_EQ(c.duration_weight, 0.75);
  EXPECT_EQ(c.torque_weight, 0.0);
  EXPECT_EQ(c.obstacle_distance_max, 0.12);
  EXPECT_EQ(c.infeasible_cost, 500);
  ASSERT_EQ(c.orientation.size(), 1u);
  EXPECT_EQ(c.orientation[0].frame, "left_hand_tcp");
  EXPECT_EQ(c.orientation[0].axis_world, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(c.orientation[0].tolerance_rad, 0.2);
}

TEST(ProblemFile, DefaultsWithoutPlannerSection) {
  Json doc = valid_document();
  doc.erase("planner");
  const PlanningProblem p = parse(doc);
  const PlannerSpec d;
  const CostSpec dc;
  EXPECT_EQ(p.planner.keyframes, d.keyframes);
  EXPECT_EQ(p.planner.rollouts, d.rollouts);
  EXPECT_EQ(p.planner.initial, InitialTrajectory::kJointLine);
  EXPECT_EQ(p.costs.obstacle, ObstacleSeverity::kOverlapVolume);
  EXPECT_EQ(p.costs.infeasible_cost, dc.infeasible_cost);
  EXPECT_TRUE(p.costs.orientation.empty());
}

TEST(ProblemFile, ConfigurationByName) {
  Json doc = valid_document();
  Json q = Json::object();
  for (int i = 13; i >= 0; --i)
    q[doc["robot"]["joints"][static_cast<std::size_t>(i)].get<std::string>()] = 0.01 * i;
  doc["start"]["q"] = q;
  const PlanningProblem p = parse(doc);
  for (int i = 0; i < 14; ++i) EXPECT_DOUBLE_EQ(p.start.q(i), 0.01 * i);
}

TEST(ProblemFile, RoundTrip) {
  const PlanningProblem a = parse(valid_document());
  const std::string text = to_json(a, kModelsDir);
  const PlanningProblem b = parse_problem(text, kName, kModelsDir);
  EXPECT_EQ(b.robot.urdf, a.robot.urdf);
  EXPECT_EQ(b.robot.limits, a.robot.limits);
  EXPECT_EQ(b.robot.locked, a.robot.locked);
  EXPECT_EQ(b.robot.joints, a.robot.joints);
  EXPECT_EQ(b.robot.tip_frames, a.robot.tip_frames);
  EXPECT_EQ(b.robot.note, a.robot.note);
  EXPECT_EQ(b.start.q, a.start.q);
  EXPECT_EQ(b.start.note, a.start.note);
  EXPECT_TRUE(b.goal.from_tip_poses);
  ASSERT_EQ(b.goal.tip_poses.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(b.goal.tip_poses[i].p, a.goal.tip_poses[i].p);
    EXPECT_TRUE(b.goal.tip_poses[i].R.isApprox(a.goal.tip_poses[i].R, 1e-14));
  }
  EXPECT_EQ(b.goal.ik_seed, a.goal.ik_seed);
  EXPECT_EQ(b.planner.keyframes, a.planner.keyframes);
  EXPECT_EQ(b.planner.reuse_best, a.planner.reuse_best);
  EXPECT_EQ(b.planner.noise_decay, a.planner.noise_decay);
  EXPECT_EQ(b.planner.initial, a.planner.initial);
  EXPECT_EQ(b.planner.validation_delta, a.planner.validation_delta);
  EXPECT_EQ(b.planner.duration_initial_s, a.planner.duration_initial_s);
  EXPECT_EQ(b.planner.seed, a.planner.seed);
  EXPECT_EQ(b.planner.threads, a.planner.threads);
  EXPECT_EQ(b.planner.note, a.planner.note);
  EXPECT_EQ(b.costs.obstacle, a.costs.obstacle);
  EXPECT_EQ(b.costs.obstacle_weight, a.costs.obstacle_weight);
  EXPECT_EQ(b.costs.torque_weight, a.costs.torque_weight);
  EXPECT_EQ(b.costs.obstacle_distance_max, a.costs.obstacle_distance_max);
  EXPECT_EQ(b.costs.infeasible_cost, a.costs.infeasible_cost);
  ASSERT_EQ(b.costs.orientation.size(), 1u);
  EXPECT_EQ(b.costs.orientation[0].frame, a.costs.orientation[0].frame);
  EXPECT_EQ(b.costs.orientation[0].axis_tip, a.costs.orientation[0].axis_tip);
  EXPECT_EQ(b.costs.orientation[0].tolerance_rad, a.costs.orientation[0].tolerance_rad);
  EXPECT_EQ(b.scene.name, a.scene.name);
  EXPECT_EQ(b.scene.objects[0].size, a.scene.objects[0].size);
  // The written file is still a scene file.
  EXPECT_EQ(collision::parse_scene(text, kName, kModelsDir).name, "unit");
}

TEST(ProblemFile, ToJsonChecksThePlainData) {
  PlanningProblem p = parse(valid_document());
  p.planner.rollouts = 0;
  EXPECT_THAT(error_message([&] { to_json(p); }),
              AllOf(HasSubstr(kName), HasSubstr("field 'planner.rollouts'"), HasSubstr("got 0")));
}

// ---- one test per kind of malformed problem -----------------------------------------------------

TEST(ProblemFileErrors, UnknownKey) {
  Json doc = valid_document();
  doc["robot"]["urdf_file"] = "x";
  expect_field_error(doc, "robot.urdf_file", "unknown field");
  doc = valid_document();
  doc["planner"]["costs"]["collision_weight"] = 1;
  expect_field_error(doc, "planner.costs.collision_weight", "unknown field");
  doc = valid_document();
  doc["goal"]["tip_poses"][1]["rotation"] = 1;
  expect_field_error(doc, "goal.tip_poses[1].rotation", "unknown field");
  doc = valid_document();
  doc["planner"]["costs"]["orientation"][0]["axis"] = Json::array({0, 0, 1});
  expect_field_error(doc, "planner.costs.orientation[0].axis", "unknown field");
}

TEST(ProblemFileErrors, DuplicateKey) {
  // Duplicate keys are caught by the whole-document parse, in the problem sections as well.
  std::string text = valid_document().dump(2);
  const std::string locked = "\"torso_yaw\": 0.0";
  text.replace(text.find(locked), locked.size(), locked + ", \"torso_yaw\": 0.1");
  const std::string msg = error_message([&] { parse_problem(text, kName, kModelsDir); });
  EXPECT_THAT(msg, AllOf(HasSubstr(kName), HasSubstr("field 'robot.locked.torso_yaw'"),
                         HasSubstr("duplicate key")));
}

TEST(ProblemFileErrors, WrongType) {
  Json doc = valid_document();
  doc["planner"]["keyframes"] = "12";
  expect_field_error(doc, "planner.keyframes", "must be an integer");
  doc["planner"]["keyframes"] = 12.5;
  expect_field_error(doc, "planner.keyframes", "must be an integer");
  doc = valid_document();
  doc["robot"]["joints"] = "j_arm1_1";
  expect_field_error(doc, "robot.joints", "must be an array");
  doc = valid_document();
  doc["start"]["q"][2] = "0.2";
  expect_field_error(doc, "start.q[2]", "must be a number");
  doc = valid_document();
  doc["robot"]["locked"] = Json::array({"torso_yaw"});
  expect_field_error(doc, "robot.locked", "must be an object");
  doc = valid_document();
  doc["planner"]["costs"]["obstacle"] = "sdf";
  expect_field_error(doc, "planner.costs.obstacle", "unknown obstacle cost 'sdf'");
  doc = valid_document();
  doc["planner"]["initial"] = "straight";
  expect_field_error(doc, "planner.initial", "unknown initial trajectory");
  doc = valid_document();
  doc["start"] = Json::array();
  expect_field_error(doc, "start", "must be an object");
}

TEST(ProblemFileErrors, WrongArraySize) {
  Json doc = valid_document();
  doc["goal"] = Json{{"q", doc["start"]["q"]}};
  doc["goal"]["q"].erase(13);
  // The message of the issue, word for word.
  expect_field_error(doc, "goal.q", "expected 14 values (the planning joints), got 13");
  doc = valid_document();
  doc["goal"]["tip_poses"][0]["xyz"] = Json::array({0.7, 0.3});
  expect_field_error(doc, "goal.tip_poses[0].xyz", "must be an array of 3 numbers");
  doc = valid_document();
  doc["goal"]["tip_poses"][1]["quaternion"] = Json::array({1, 0, 0});
  expect_field_error(doc, "goal.tip_poses[1].quaternion", "4 numbers");
  doc = valid_document();
  doc["planner"]["costs"]["orientation"][0]["axis_world"] = Json::array({0, 1});
  expect_field_error(doc, "planner.costs.orientation[0].axis_world", "3 numbers");
}

TEST(ProblemFileErrors, UnknownPlanningJointName) {
  Json doc = valid_document();
  doc["goal"]["ik_seed"].erase("j_arm2_7");
  doc["goal"]["ik_seed"]["j_arm3_7"] = 0.0;
  expect_field_error(doc, "goal.ik_seed.j_arm3_7", "unknown planning joint 'j_arm3_7'");
  doc = valid_document();
  doc["goal"]["ik_seed"]["torso_yaw"] = 0.0;
  expect_field_error(doc, "goal.ik_seed.torso_yaw", "is locked");
  doc = valid_document();
  doc["goal"]["ik_seed"].erase("j_arm2_7");
  expect_field_error(doc, "goal.ik_seed", "missing planning joint 'j_arm2_7'");
}

TEST(ProblemFileErrors, JointListedTwice) {
  Json doc = valid_document();
  doc["robot"]["joints"][13] = "j_arm1_1";
  expect_field_error(doc, "robot.joints[13]", "'j_arm1_1' is listed twice (also robot.joints[0])");
  doc = valid_document();
  doc["robot"]["tip_frames"][1] = "left_hand_tcp";
  expect_field_error(doc, "robot.tip_frames[1]", "listed twice");
}

TEST(ProblemFileErrors, LockedAndPlanningJointsOverlap) {
  Json doc = valid_document();
  doc["robot"]["locked"]["j_arm1_4"] = -0.5;
  expect_field_error(doc, "robot.locked.j_arm1_4", "is also a planning joint");
}

TEST(ProblemFileErrors, TipFrameCountMismatch) {
  Json doc = valid_document();
  doc["goal"]["tip_poses"].erase(1);
  expect_field_error(doc, "goal.tip_poses",
                     "expected 2 poses (one per tip frame in robot.tip_frames: left_hand_tcp, "
                     "right_hand_tcp), got 1");
}

TEST(ProblemFileErrors, NonUnitQuaternionAndAxis) {
  Json doc = valid_document();
  doc["goal"]["tip_poses"][1]["quaternion"] = Json::array({1, 0, 0.1, 0});
  expect_field_error(doc, "goal.tip_poses[1].quaternion", "unit norm");
  doc = valid_document();
  doc["planner"]["costs"]["orientation"][0]["axis_tip"] = Json::array({0, 0, 2});
  expect_field_error(doc, "planner.costs.orientation[0].axis_tip", "unit vector");
  doc = valid_document();
  doc["goal"]["tip_poses"][0]["quaternion"] = Json::array({1, 0, 0, 0});
  expect_field_error(doc, "goal.tip_poses[0]", "exactly one of 'rpy' or 'quaternion'");
}

TEST(ProblemFileErrors, OutOfRangeNumbers) {
  struct Case {
    std::function<void(Json&)> edit;
    std::string field, detail;
  };
  const std::vector<Case> cases = {
      {[](Json& d) { d["planner"]["keyframes"] = 0; }, "planner.keyframes", "[1, 100000], got 0"},
      {[](Json& d) { d["planner"]["rollouts"] = 0; }, "planner.rollouts", "got 0"},
      {[](Json& d) { d["planner"]["reuse_best"] = 9; }, "planner.reuse_best", "[0, 8], got 9"},
      {[](Json& d) { d["planner"]["max_iterations"] = -1; }, "planner.max_iterations", "got -1"},
      {[](Json& d) { d["planner"]["max_iterations"] = 1e10; }, "planner.max_iterations",
       "must be an integer"},
      {[](Json& d) { d["planner"]["max_iterations"] = 10000000000ll; }, "planner.max_iterations",
       "out of range"},
      {[](Json& d) { d["planner"]["threads"] = 0; }, "planner.threads", "got 0"},
      {[](Json& d) { d["planner"]["time_limit_s"] = 0; }, "planner.time_limit_s", "got 0"},
      {[](Json& d) { d["planner"]["noise_stddev"] = -0.1; }, "planner.noise_stddev", "got -0.1"},
      {[](Json& d) { d["planner"]["noise_decay"] = 1.5; }, "planner.noise_decay",
       "(0, 1], got 1.5"},
      {[](Json& d) { d["planner"]["h"] = 0; }, "planner.h", "got 0"},
      {[](Json& d) { d["planner"]["check_delta"] = 2; }, "planner.check_delta", "got 2"},
      {[](Json& d) { d["planner"]["validation_delta"] = 0.05; }, "planner.validation_delta",
       "(0, 0.03], got 0.05"},
      {[](Json& d) { d["planner"]["duration_initial_s"] = -1; }, "planner.duration_initial_s",
       "got -1"},
      {[](Json& d) { d["planner"]["seed"] = -1; }, "planner.seed", "[0, 2^64 - 1]"},
      {[](Json& d) { d["planner"]["costs"]["obstacle_weight"] = 1.2; },
       "planner.costs.obstacle_weight", "[0, 1], got 1.2"},
      {[](Json& d) { d["planner"]["costs"]["limits_weight"] = -0.1; },
       "planner.costs.limits_weight", "got -0.1"},
      {[](Json& d) { d["planner"]["costs"]["orientation_weight"] = 2; },
       "planner.costs.orientation_weight", "got 2"},
      {[](Json& d) { d["planner"]["costs"]["duration_weight"] = 2; },
       "planner.costs.duration_weight", "got 2"},
      {[](Json& d) { d["planner"]["costs"]["torque_weight"] = 2; }, "planner.costs.torque_weight",
       "got 2"},
      {[](Json& d) { d["planner"]["costs"]["obstacle_distance_max"] = 0; },
       "planner.costs.obstacle_distance_max", "got 0"},
      {[](Json& d) { d["planner"]["costs"]["infeasible_cost"] = 1; },
       "planner.costs.infeasible_cost", "> 1"},
      {[](Json& d) { d["planner"]["costs"]["orientation"][0]["tolerance_rad"] = 4; },
       "planner.costs.orientation[0].tolerance_rad", "got 4"},
  };
  for (const Case& c : cases) {
    Json doc = valid_document();
    c.edit(doc);
    expect_field_error(doc, c.field, c.detail);
  }
}

TEST(ProblemFileErrors, MissingRequiredSectionsAndFields) {
  for (const char* section : {"robot", "start", "goal"}) {
    Json doc = valid_document();
    doc.erase(section);
    expect_field_error(doc, section, "missing (a required section of a problem file)");
  }
  for (const char* key : {"problem_format_version", "urdf", "limits", "joints"}) {
    Json doc = valid_document();
    doc["robot"].erase(key);
    expect_field_error(doc, std::string("robot.") + key, "missing (required)");
  }
  Json doc = valid_document();
  doc["planner"]["costs"]["orientation"][0].erase("frame");
  expect_field_error(doc, "planner.costs.orientation[0].frame", "missing (required)");
  doc = valid_document();
  doc["start"].erase("q");
  expect_field_error(doc, "start", "exactly one of 'q'");
  doc = valid_document();
  doc["start"]["tip_poses"] = doc["goal"]["tip_poses"];
  expect_field_error(doc, "start", "exactly one of 'q'");
  doc = valid_document();
  doc["start"]["ik_seed"] = doc["start"]["q"];
  expect_field_error(doc, "start.ik_seed", "applies only to 'tip_poses'");
}

TEST(ProblemFileErrors, VersionAndFiles) {
  Json doc = valid_document();
  doc["robot"]["problem_format_version"] = 2;
  expect_field_error(doc, "robot.problem_format_version", "unsupported version 2");
  doc = valid_document();
  doc["robot"]["urdf"] = "centauro/centaur.urdf";
  expect_field_error(doc, "robot.urdf", "cannot read file 'centauro/centaur.urdf'");
  doc = valid_document();
  doc["robot"]["joints"] = Json::array();
  expect_field_error(doc, "robot.joints", "at least one");
  // The scene part is the scene reader's, with its messages.
  doc = valid_document();
  doc["scene"]["resolution"] = 0;
  EXPECT_THAT(parse_error(doc), AllOf(HasSubstr(kName), HasSubstr("field 'resolution'")));
}

// ---- against the model ------------------------------------------------------------------------

std::string model_error(const Json& doc, const kinematics::Model<double>& model) {
  const PlanningProblem p = parse(doc);
  return error_message([&] { check_problem_against_model(p, model); });
}

TEST(ProblemModel, ValidDocumentPassesWithFullAndLockedModel) {
  const PlanningProblem p = parse(valid_document());
  EXPECT_NO_THROW(check_problem_against_model(p, centauro()));
  const auto planning =
      kinematics::ModelBuilder<double>(centauro()).lock_joints(p.robot.locked).build();
  EXPECT_EQ(planning.nq(), 14);
  EXPECT_NO_THROW(check_problem_against_model(p, planning));
}

TEST(ProblemModel, ErrorsNameTheFileAndField) {
  Json doc = valid_document();
  doc["start"]["q"][1] = 0.0;  // j_arm1_2's range is [0.02, 3.431]
  EXPECT_THAT(model_error(doc, centauro()),
              AllOf(HasSubstr(kName), HasSubstr("field 'start.q'"),
                    HasSubstr("joint 'j_arm1_2' (entry 1) is 0"), HasSubstr("outside its limits")));
  doc = valid_document();
  doc["goal"]["ik_seed"]["j_arm2_4"] = 5.0;
  EXPECT_THAT(
      model_error(doc, centauro()),
      AllOf(HasSubstr(kName), HasSubstr("field 'goal.ik_seed'"), HasSubstr("joint 'j_arm2_4'")));
  doc = valid_document();
  doc["robot"]["locked"]["torso_yaw"] = 3.0;  // limits +-2.618
  EXPECT_THAT(model_error(doc, centauro()),
              AllOf(HasSubstr(kName), HasSubstr("field 'robot.locked.torso_yaw'"),
                    HasSubstr("outside the joint's limits")));
  doc = valid_document();
  doc["robot"]["tip_frames"][1] = "right_hand_tip";
  EXPECT_THAT(model_error(doc, centauro()),
              AllOf(HasSubstr(kName), HasSubstr("field 'robot.tip_frames[1]'"),
                    HasSubstr("no frame 'right_hand_tip'")));
  doc = valid_document();
  doc["planner"]["costs"]["orientation"][0]["frame"] = "left_palm";
  EXPECT_THAT(model_error(doc, centauro()),
              AllOf(HasSubstr(kName), HasSubstr("field 'planner.costs.orientation[0].frame'"),
                    HasSubstr("no frame 'left_palm'")));
  // A joint the URDF does not have.
  doc = valid_document();
  doc["robot"]["joints"][13] = "j_arm2_8";
  doc["goal"]["ik_seed"].erase("j_arm2_7");
  doc["goal"]["ik_seed"]["j_arm2_8"] = 0.0;
  EXPECT_THAT(model_error(doc, centauro()),
              AllOf(HasSubstr(kName), HasSubstr("field 'robot.joints[13]'"),
                    HasSubstr("has no joint 'j_arm2_8'")));
  // A joint of the model that is neither planned nor locked.
  doc = valid_document();
  doc["robot"]["locked"].erase("torso_yaw");
  EXPECT_THAT(model_error(doc, centauro()),
              AllOf(HasSubstr(kName), HasSubstr("field 'robot.joints'"),
                    HasSubstr("joint 'torso_yaw'"), HasSubstr("neither planned")));
}

// ---- the shipped problems ---------------------------------------------------------------------

TEST(ShippedProblems, ShelfEasyNeutralBottomLoadsAndMatchesCentauro) {
  const fs::path file = kProblemsDir / "shelf_easy_neutral_bottom.json";
  const PlanningProblem p = load_problem(file);
  EXPECT_EQ(p.scene.name, "shelf_easy");
  EXPECT_EQ(p.scene.objects.size(), 7u);
  EXPECT_EQ(p.robot.urdf,
            fs::absolute(kModelsDir / "centauro" / "centauro.urdf").lexically_normal());
  EXPECT_EQ(p.robot.joints.size(), 14u);
  EXPECT_EQ(p.robot.tip_frames, (std::vector<std::string>{"left_hand_tcp", "right_hand_tcp"}));
  EXPECT_EQ(p.robot.locked, (std::vector<std::pair<std::string, double>>{{"torso_yaw", 0.0}}));
  EXPECT_EQ(p.costs.obstacle, ObstacleSeverity::kOverlapVolume);
  // The scene part is the shipped shelf_easy scene.
  const collision::Scene<double> shelf =
      collision::load_scene(kModelsDir / ".." / "scenes" / "shelf_easy.json");
  ASSERT_EQ(p.scene.objects.size(), shelf.objects.size());
  for (std::size_t i = 0; i < shelf.objects.size(); ++i) {
    EXPECT_EQ(p.scene.objects[i].name, shelf.objects[i].name);
    EXPECT_EQ(p.scene.objects[i].size, shelf.objects[i].size);
    EXPECT_EQ(p.scene.objects[i].X_W_O.p, shelf.objects[i].X_W_O.p);
  }
  EXPECT_EQ(p.scene.region.min(), shelf.region.min());
  EXPECT_EQ(p.scene.region.max(), shelf.region.max());

  // The robot files it names build the planning model, and the problem passes the model checks.
  const auto full = kinematics::with_acceleration_limits(kinematics::load_urdf_file(p.robot.urdf),
                                                         p.robot.limits);
  EXPECT_NO_THROW(check_problem_against_model(p, full));
  const auto planning = kinematics::ModelBuilder<double>(full).lock_joints(p.robot.locked).build();
  EXPECT_EQ(planning.nq(), 14);
  EXPECT_NO_THROW(check_problem_against_model(p, planning));

  // Written relative to its folder, it reads back to the same problem.
  const std::string text = to_json(p, file.parent_path());
  const PlanningProblem back = parse_problem(text, file.string(), file.parent_path());
  EXPECT_EQ(back.robot.urdf, p.robot.urdf);
  EXPECT_EQ(back.start.q, p.start.q);
  EXPECT_EQ(back.goal.q, p.goal.q);
}

// The twelve shelf problem files are written from shelf_configurations.json with centauro_shelf's
// settings (make_shelf_problems.py): regenerating one without the other fails here.
TEST(ShippedProblems, ShelfProblemsMatchTheConfigurationsAndTheExperimentsSettings) {
  std::ifstream in(kProblemsDir / ".." / "shelf_configurations.json");
  ASSERT_TRUE(in) << "cannot open shelf_configurations.json";
  const Json configs = Json::parse(in);
  const char* names[] = {"neutral", "bottom", "top"};
  int files = 0;
  for (const char* task : {"easy", "hard"})
    for (const char* from : names)
      for (const char* to : names) {
        if (std::string(from) == to) continue;
        const fs::path file = kProblemsDir / (std::string("shelf_") + task + "_" + from + "_" + to + ".json");
        SCOPED_TRACE(file.string());
        const PlanningProblem p = load_problem(file);
        ++files;
        for (const auto& [spec, name] : {std::pair{&p.start, from}, std::pair{&p.goal, to}}) {
          const auto& q = configs.at(task).at(name);
          ASSERT_EQ(spec->q.size(), static_cast<Eigen::Index>(q.size()));
          for (Eigen::Index i = 0; i < spec->q.size(); ++i)
            EXPECT_EQ(spec->q(i), q[static_cast<std::size_t>(i)].get<double>()) << name << " joint " << i;
        }
        EXPECT_EQ(p.scene.name, std::string("shelf_") + task);
        EXPECT_EQ(p.planner.keyframes, 10);
        EXPECT_EQ(p.planner.noise_stddev, 0.2);
        EXPECT_EQ(p.planner.noise_decay, 1.0);
        EXPECT_EQ(p.costs.obstacle_distance_max, 0.07);
        EXPECT_EQ(p.costs.duration_weight, 0.5);
        EXPECT_EQ(p.costs.torque_weight, 0.5);
      }
  EXPECT_EQ(files, 12);
}

TEST(ShippedProblems, TheFormatDocumentsExampleReads) {
  // The example in problem_format.md is a real problem (paths as from examples/planning/problems).
  const fs::path doc =
      kModelsDir / ".." / ".." / "include" / "motiongen" / "planning" / "problem_format.md";
  std::ifstream in(doc);
  ASSERT_TRUE(in) << doc;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t begin = text.find("```json\n");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = text.find("```", begin + 8);
  const std::string example = text.substr(begin + 8, end - begin - 8);
  const PlanningProblem p = parse_problem(example, "problem_format.md", kProblemsDir);
  EXPECT_TRUE(p.goal.from_tip_poses);
  EXPECT_EQ(p.planner.threads, 2);
  EXPECT_NO_THROW(check_problem_against_model(p, centauro()));
}

}  // namespace
}  // namespace motiongen::planning
