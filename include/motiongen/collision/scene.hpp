// A planning scene as plain data: named obstacles (primitives and triangle meshes) with poses,
// the workspace region and resolution of the environment field, the robot-sphere padding and the
// two fields' safety margins (thesis ch. 4.4.1: one SDF for external objects, one for the robot's
// static body, each with its own margin), plus the planner's reserved sections kept verbatim.
//
// Needs Eigen only. check_scene validates a scene's own numbers and names (one rule for every
// reader and user of scenes). Reading a scene from a file is scene_file.hpp (motiongen::scene, JSON);
// turning it into distance fields is scene_field.hpp; into FCL objects, fcl_scene.hpp (CMake component
// motiongen::fcl; its types live in motiongen::collision like the rest).
#pragma once

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "motiongen/core/error.hpp"
#include "motiongen/core/pose.hpp"
#include "motiongen/core/types.hpp"
#include "motiongen/kinematics/mesh.hpp"

namespace motiongen::collision {

enum class SceneShape { kBox, kSphere, kCylinder, kCapsule, kMesh };

inline const char* to_string(SceneShape s) {
  switch (s) {
    case SceneShape::kBox: return "box";
    case SceneShape::kSphere: return "sphere";
    case SceneShape::kCylinder: return "cylinder";
    case SceneShape::kCapsule: return "capsule";
    case SceneShape::kMesh: return "mesh";
  }
  return "unknown";
}

/// One obstacle. `size` follows URDF/FCL (primitives.hpp): box (x, y, z) full sides; sphere
/// (radius, 0, 0); cylinder and capsule (radius, length, 0) along the object's z, `length` the
/// cylindrical part; mesh: the scale per axis already applied to `mesh.vertices`.
template <class S = double>
struct SceneObject {
  std::string name;
  SceneShape shape = SceneShape::kBox;
  Vector3<S> size = Vector3<S>::Zero();
  Pose<S> X_W_O = Pose<S>::identity();  // pose of the object frame O in the scene (world) frame W
  // Meshes only: the file as resolved, and the triangles in the object frame (scaled).
  std::string mesh_file;
  kinematics::TriangleMesh<S> mesh;
  // Meshes only: an open triangle set the scene marks as a surface (only the voxels the
  // triangles touch are occupied). A mesh not so marked must be closed; it is filled as a solid.
  bool surface = false;
  // The environment grid's border may cut this object (e.g. a floor or a wall that extends past
  // the workspace). Without it, a cut is an error when the fields are built.
  bool border_cut_allowed = false;
};

/// A scene. Distances in metres; the environment field covers `region` (world frame) at
/// `resolution`; robot spheres are inflated by `padding`; `environment_margin` and
/// `static_body_margin` are the two fields' safety margins (added to radius + padding when
/// penetration is measured, collision_report.hpp).
template <class S = double>
struct Scene {
  static constexpr int kFormatVersion = 1;

  std::string name;
  std::string source;  // the file it was read from, for messages ("" when built in code)
  std::vector<SceneObject<S>> objects;
  Eigen::AlignedBox<S, 3> region{Vector3<S>(-1, -1, -1), Vector3<S>(1, 1, 1)};
  S resolution = S(0.01);          // thesis: 1 cm voxels
  S padding = S(0.01);             // thesis: 1 cm padding of the sphere model
  S environment_margin = S(0.05);  // margin to external objects (larger: their poses are less certain)
  S static_body_margin = S(0.01);  // margin to the robot's static body (smaller)
  // Reserved for the planner issue, kept as the file's JSON text ("" when absent).
  std::string robot_json, start_json, goal_json, planner_json;

  /// Index of the object with this name, or an error naming the scene and the name.
  [[nodiscard]] int object_index(const std::string& object_name) const {
    for (std::size_t i = 0; i < objects.size(); ++i)
      if (objects[i].name == object_name) return static_cast<int>(i);
    fail("scene '", name, "'", source.empty() ? "" : " (" + source + ")", ": no object named '", object_name, "'");
  }
};

/// "scene 'name' (file)": how every scene message starts.
template <class S>
std::string scene_label(const Scene<S>& scene) {
  return motiongen::detail::concat("scene '", scene.name, "'", scene.source.empty() ? "" : " (" + scene.source + ")");
}

namespace detail {

template <class S>
std::string object_label(const Scene<S>& scene, std::size_t index) {
  return motiongen::detail::concat(scene_label(scene), ": object '", scene.objects[index].name, "' (objects[", index,
                                   "])");
}

template <class S>
std::string format_number(S x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

}  // namespace detail

/// The one rule for object names, used by check_scene, the scene file reader's output and
/// FclScene: every object has a non-empty name, unique in its scene (results and messages name
/// objects by it).
template <class S>
void check_object_names(const Scene<S>& scene) {
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    check(!scene.objects[i].name.empty(), scene_label(scene), ": objects[", i, "]: field 'name' is empty");
    for (std::size_t k = 0; k < i; ++k)
      check(scene.objects[k].name != scene.objects[i].name, detail::object_label(scene, i),
            ": field 'name': duplicate object name (also objects[", k, "])");
  }
}

/// Checks the scene's own numbers (region, resolution, padding, margins) and its object names.
template <class S>
void check_scene(const Scene<S>& scene) {
  const std::string label = scene_label(scene);
  check(scene.region.min().allFinite() && scene.region.max().allFinite(), label,
        ": field 'region': min and max must be finite");
  for (int a = 0; a < 3; ++a)
    check(scene.region.max()(a) > scene.region.min()(a), label,
          ": field 'region': max must exceed min on every axis; axis ", a, " has min ",
          detail::format_number(scene.region.min()(a)), ", max ", detail::format_number(scene.region.max()(a)));
  check_positive(scene.resolution, label + ": field 'resolution'");
  auto non_negative = [&](S value, const char* field) {
    check(std::isfinite(static_cast<double>(value)) && value >= S(0), label, ": field '", field,
          "' must be finite and >= 0, got ", detail::format_number(value));
  };
  non_negative(scene.padding, "padding");
  non_negative(scene.environment_margin, "environment_margin");
  non_negative(scene.static_body_margin, "static_body_margin");
  check_object_names(scene);
}

}  // namespace motiongen::collision
