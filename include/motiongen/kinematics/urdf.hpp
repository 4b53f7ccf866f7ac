// Model from URDF, parsed with urdfdom (link the motiongen::urdf component).
//
// Kept: revolute, continuous, prismatic and fixed joints; <mimic> (folded into its driver);
// position, velocity and effort limits; <dynamics damping friction>; inertials; every <collision>
// element as plain data (meshes are not read here: mesh.hpp). Ignored: <transmission>, <gazebo>,
// <visual>, materials. Rejected with an error naming the joint: floating and planar joints.
//
// urdfdom returns null on failure and prints its reason through console_bridge; the reason is
// captured during the parse and put, with the file name, into the motiongen::Error. urdfdom does
// not normalise axes; the builder does (and rejects a zero axis).
#pragma once

#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "motiongen/kinematics/model_builder.hpp"

namespace motiongen::kinematics {

struct UrdfOptions {
  /// Package roots for package:// mesh URIs (see mesh.hpp for the rule).
  std::vector<std::string> package_paths;
};

namespace detail {

// Collects console_bridge messages while installed (console_bridge's handler is process-global:
// parses are serialised by a mutex).
class UrdfMessageCapture final : public console_bridge::OutputHandler {
 public:
  UrdfMessageCapture() {
    previous_level_ = console_bridge::getLogLevel();
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
    console_bridge::useOutputHandler(this);
  }
  ~UrdfMessageCapture() override {
    console_bridge::restorePreviousOutputHandler();
    console_bridge::setLogLevel(previous_level_);
  }
  UrdfMessageCapture(const UrdfMessageCapture&) = delete;
  UrdfMessageCapture& operator=(const UrdfMessageCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors_ += (errors_.empty() ? "" : "; ") + text;
  }
  const std::string& errors() const { return errors_; }

 private:
  std::string errors_;
  console_bridge::LogLevel previous_level_{};
};

inline std::mutex& urdf_parse_mutex() {
  static std::mutex m;
  return m;
}

inline Pose<double> to_pose(const urdf::Pose& p) {
  Pose<double> X;
  X.p = Vector3<double>(p.position.x, p.position.y, p.position.z);
  X.R = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return X;
}

inline Model<double> model_from_urdf(const urdf::ModelInterface& urdf_model, const std::string& source,
                                     const std::string& source_directory, const UrdfOptions& options) {
  ModelBuilder<double> b(urdf_model.getName());
  b.set_mesh_search(source_directory, options.package_paths);

  // Depth-first from the root, so links and joints reach the builder parents first.
  std::vector<urdf::LinkConstSharedPtr> stack{urdf_model.getRoot()};
  check(stack.front() != nullptr, source, ": URDF has no root link");
  std::vector<std::pair<urdf::JointSharedPtr, std::string>> joints;
  while (!stack.empty()) {
    const auto link = stack.back();
    stack.pop_back();
    Inertia<double> in;
    if (link->inertial) {
      const auto& I = *link->inertial;
      const Pose<double> X = to_pose(I.origin);
      Matrix3<double> Ic;
      Ic << I.ixx, I.ixy, I.ixz, I.ixy, I.iyy, I.iyz, I.ixz, I.iyz, I.izz;
      in.mass = I.mass;
      in.com = X.p;
      in.inertia = X.R * Ic * X.R.transpose();  // inertial frame axes -> link axes
      check(I.mass >= 0, source, ": link '", link->name, "' has negative mass ", I.mass);
    }
    b.add_link(link->name, in);
    int k = 0;
    for (const auto& c : link->collision_array) {
      ++k;
      if (!c || !c->geometry) continue;
      CollisionElement<double> e;
      e.name = c->name.empty() ? link->name + "_" + std::to_string(k) : c->name;
      e.origin = to_pose(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::SPHERE:
          e.type = ShapeType::kSphere;
          e.size = {std::static_pointer_cast<urdf::Sphere>(c->geometry)->radius, 0, 0};
          break;
        case urdf::Geometry::BOX: {
          const auto& d = std::static_pointer_cast<urdf::Box>(c->geometry)->dim;
          e.type = ShapeType::kBox;
          e.size = {d.x, d.y, d.z};
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto cyl = std::static_pointer_cast<urdf::Cylinder>(c->geometry);
          e.type = ShapeType::kCylinder;
          e.size = {cyl->radius, cyl->length, 0};
          break;
        }
        case urdf::Geometry::MESH: {
          const auto mesh = std::static_pointer_cast<urdf::Mesh>(c->geometry);
          e.type = ShapeType::kMesh;
          e.size = {mesh->scale.x, mesh->scale.y, mesh->scale.z};
          e.mesh_uri = mesh->filename;
          break;
        }
        default: fail(source, ": collision element '", e.name, "' of link '", link->name, "' has an unknown shape");
      }
      b.add_collision(link->name, e);
    }
    // Joints keep urdfdom's child order; the stack is filled in reverse so the first child is
    // visited first.
    for (const auto& j : link->child_joints) joints.emplace_back(j, link->name);
    for (auto it = link->child_joints.rbegin(); it != link->child_joints.rend(); ++it)
      stack.push_back(urdf_model.getLink((*it)->child_link_name));
  }

  for (const auto& [uj, parent] : joints) {
    Joint<double> j;
    j.name = uj->name;
    j.origin = to_pose(uj->parent_to_joint_origin_transform);
    j.axis = Vector3<double>(uj->axis.x, uj->axis.y, uj->axis.z);
    switch (uj->type) {
      case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: j.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
      case urdf::Joint::FIXED: j.type = JointType::kFixed; break;
      case urdf::Joint::FLOATING:
        fail(source, ": joint '", uj->name, "' is floating; motiongen models fixed-base manipulators (fix the base, "
             "e.g. make the joint fixed, or remove the floating root)");
      case urdf::Joint::PLANAR:
        fail(source, ": joint '", uj->name, "' is planar, which motiongen does not support");
      default: fail(source, ": joint '", uj->name, "' has an unknown type");
    }
    if (j.type != JointType::kFixed && j.axis.norm() == 0.0)
      fail(source, ": joint '", uj->name, "' has a zero axis");
    if (uj->limits) {
      if (j.type != JointType::kContinuous) {
        j.limits.lower = uj->limits->lower;
        j.limits.upper = uj->limits->upper;
      }
      // Kept as written, zeros included: urdfdom has already rejected a missing value.
      j.limits.velocity = uj->limits->velocity;
      j.limits.effort = uj->limits->effort;
    }
    if (uj->dynamics) {
      j.dynamics.damping = uj->dynamics->damping;
      j.dynamics.friction = uj->dynamics->friction;
    }
    if (uj->mimic) j.mimic = Mimic<double>{uj->mimic->joint_name, uj->mimic->multiplier, uj->mimic->offset};
    b.add_joint(j, parent, uj->child_link_name);
  }
  try {
    return b.build();
  } catch (const Error& e) {
    fail(source, ": ", e.what());
  }
}

}  // namespace detail

/// Parses URDF text; `source_name` names it in errors, `source_directory` anchors relative meshes.
inline Model<double> load_urdf_string(const std::string& xml, const UrdfOptions& options = {},
                                      const std::string& source_name = "<URDF string>",
                                      const std::string& source_directory = "") {
  urdf::ModelInterfaceSharedPtr parsed;
  std::string errors;
  {
    std::lock_guard<std::mutex> lock(detail::urdf_parse_mutex());
    detail::UrdfMessageCapture capture;
    parsed = urdf::parseURDF(xml);
    errors = capture.errors();
  }
  if (!parsed)
    fail(source_name, ": URDF parse failed: ", errors.empty() ? std::string("urdfdom gave no reason") : errors);
  return detail::model_from_urdf(*parsed, source_name, source_directory, options);
}

/// Parses a URDF file; relative mesh paths resolve against its folder.
inline Model<double> load_urdf_file(const std::filesystem::path& path, const UrdfOptions& options = {}) {
  std::ifstream in(path);
  check(static_cast<bool>(in), "cannot open URDF file '", path.string(), "'");
  std::stringstream text;
  text << in.rdbuf();
  return load_urdf_string(text.str(), options, path.string(), std::filesystem::absolute(path).parent_path().string());
}

}  // namespace motiongen::kinematics
