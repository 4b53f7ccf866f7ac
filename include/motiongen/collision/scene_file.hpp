// Scene files: a Scene (scene.hpp) read from and written to JSON, format version 1. The format,
// every key and its units are in scene_format.md (beside this header); the shipped Centauro
// scenes of the thesis's experiments (ch. 4.5.2 shelf, ch. 4.5.3 closed chain) are in
// examples/scenes/.
//
// Strict on purpose: an unknown key is an error (a typo must not silently fall back to a
// default), and so are malformed JSON (with nlohmann's byte position), duplicate keys, a wrong
// format_version, unknown shapes, missing or wrong-typed fields, non-positive sizes or
// resolution, negative padding or margins, duplicate object names, numbers that overflow, an
// unreadable mesh file and an open mesh not marked as a surface. Every message names the file,
// the object (by name and index) and the field.
//
// The planner's sections "robot", "start", "goal" and "planner" are not interpreted here: they
// are kept as JSON text (key order preserved) in Scene::robot_json etc. Needs nlohmann/json
// (CMake target motiongen::scene).
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "motiongen/collision/mesh_solid.hpp"
#include "motiongen/collision/scene.hpp"
#include "motiongen/core/so3.hpp"
#include "motiongen/kinematics/mesh.hpp"

namespace motiongen::collision {

/// Reads a scene from JSON text. `source_name` names the text in messages (usually its path);
/// mesh files are resolved against `base_directory`, by default the folder of `source_name`.
Scene<double> parse_scene(const std::string& json_text, const std::string& source_name,
                          const std::filesystem::path& base_directory = {});

/// Reads a scene file; mesh files are relative to the file's folder.
Scene<double> load_scene(const std::filesystem::path& path);

/// The scene as JSON text that parse_scene reads back to the same scene (poses as xyz + rpy).
/// Mesh paths are written as stored (resolved, absolute after loading) or, when `relative_to`
/// is given, relative to that folder.
std::string to_json(const Scene<double>& scene, const std::filesystem::path& relative_to = {});

// ---- implementation ---------------------------------------------------------------------------

namespace detail {

using Json = nlohmann::ordered_json;  // keeps the key order of the reserved sections

/// Where the parser is, from its callback events, for messages about malformed text, number
/// overflow and duplicate keys (nlohmann reports only a byte position).
class JsonLocation {
 public:
  explicit JsonLocation(std::string source) : source_(std::move(source)) {}

  bool on_event(Json::parse_event_t event, const Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        count_element();
        frames_.push_back({false, "", 0, {}, ""});
        break;
      case Json::parse_event_t::array_start:
        count_element();
        frames_.push_back({true, "", 0, {}, ""});
        break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        if (!frames_.empty()) frames_.pop_back();
        break;
      case Json::parse_event_t::key: {
        Frame& top = frames_.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second)
          fail(source_, ": ", describe(),
               ": duplicate key (JSON would silently keep only the last one)");
        break;
      }
      case Json::parse_event_t::value:
        if (!frames_.empty() && !frames_.back().array && frames_.back().key == "name" &&
            parsed.is_string())
          frames_.back().name = parsed.get<std::string>();
        count_element();
        break;
    }
    return true;
  }

  /// "object 'a' (objects[2]): field 'pose.xyz'", "scene: field 'resolution'" or "field 'x'".
  [[nodiscard]] std::string describe() const {
    std::vector<std::string> parts;  // keys and "[i]"
    for (std::size_t f = 0; f < frames_.size(); ++f) {
      const Frame& fr = frames_[f];
      const bool top = f + 1 == frames_.size();
      if (fr.array)
        parts.push_back("[" + std::to_string(top ? fr.count : fr.count - 1) + "]");
      else if (!fr.key.empty())
        parts.push_back(fr.key);
    }
    auto join = [&](std::size_t from) {
      std::string s;
      for (std::size_t i = from; i < parts.size(); ++i)
        s += (parts[i][0] == '[' || s.empty() ? "" : ".") + parts[i];
      return s;
    };
    if (parts.size() >= 3 && parts[0] == "scene" && parts[1] == "objects" && parts[2][0] == '[') {
      const std::string index = "objects" + parts[2];
      const std::string& name = frames_.size() > 3 ? frames_[3].name : std::string();
      const std::string object = name.empty() ? index : "object '" + name + "' (" + index + ")";
      return parts.size() > 3 ? object + ": field '" + join(3) + "'" : object;
    }
    if (!parts.empty() && parts[0] == "scene") {
      const std::string scene = frames_.size() > 1 && !frames_[1].name.empty()
                                    ? "scene '" + frames_[1].name + "'"
                                    : "scene";
      return parts.size() > 1 ? scene + ": field '" + join(1) + "'" : scene;
    }
    return parts.empty() ? "top level" : "field '" + join(0) + "'";
  }

 private:
  struct Frame {
    bool array;
    std::string key;  // objects: the key being read
    int count;        // arrays: elements started
    std::set<std::string> keys;
    std::string name;  // objects: the value of their "name" key, once read
  };
  void count_element() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().count;
  }

  std::string source_;
  std::vector<Frame> frames_;
};

/// Reads the parsed document into a Scene, naming file, object and field in every message.
class SceneReader {
 public:
  SceneReader(std::string source, std::filesystem::path base)
      : source_(std::move(source)), base_(std::move(base)) {}

  Scene<double> read(const Json& root) {
    Scene<double> scene;
    scene.source = source_;
    if (!root.is_object())
      fail(source_, ": the top level must be a JSON object, got ", root.type_name());
    check_keys(root, {"format_version", "scene", "robot", "start", "goal", "planner"}, "");
    const Json& version = require(root, "format_version", "format_version");
    if (!version.is_number_integer())
      field_error("format_version", "must be the integer ", Scene<double>::kFormatVersion, ", got ",
                  version.dump());
    if (version.get<long long>() != Scene<double>::kFormatVersion)
      field_error("format_version", "unsupported version ", version.dump(),
                  " (this reader reads version ", Scene<double>::kFormatVersion, ")");
    const Json& s = require(root, "scene", "scene");
    if (!s.is_object()) field_error("scene", "must be an object, got ", s.type_name());
    where_ = "scene";
    scene.name = string(require(s, "name", "name"), "name");
    if (scene.name.empty()) field_error("name", "must not be empty");
    where_ = "scene '" + scene.name + "'";
    check_keys(s,
               {"name", "region", "resolution", "padding", "environment_margin",
                "static_body_margin", "objects"},
               "");
    const Json& region = require(s, "region", "region");
    if (!region.is_object())
      field_error("region", "must be an object with 'min' and 'max', got ", region.type_name());
    check_keys(region, {"min", "max"}, "region.");
    const Vector3<double> lo = vec3(require(region, "min", "region.min"), "region.min");
    const Vector3<double> hi = vec3(require(region, "max", "region.max"), "region.max");
    for (int a = 0; a < 3; ++a)
      if (!(hi(a) > lo(a)))
        field_error("region.max", "must exceed region.min on every axis; axis ", a, " has min ",
                    format(lo(a)), ", max ", format(hi(a)));
    scene.region = Eigen::AlignedBox<double, 3>(lo, hi);
    scene.resolution = positive(require(s, "resolution", "resolution"), "resolution");
    if (s.contains("padding")) scene.padding = non_negative(s.at("padding"), "padding");
    if (s.contains("environment_margin"))
      scene.environment_margin = non_negative(s.at("environment_margin"), "environment_margin");
    if (s.contains("static_body_margin"))
      scene.static_body_margin = non_negative(s.at("static_body_margin"), "static_body_margin");
    const Json& objects = require(s, "objects", "objects");
    if (!objects.is_array()) field_error("objects", "must be an array, got ", objects.type_name());
    for (std::size_t i = 0; i < objects.size(); ++i)
      scene.objects.push_back(read_object(objects[i], i, scene));
    where_.clear();
    // The planner's sections, re-serialized compactly with their key order.
    if (root.contains("robot")) scene.robot_json = root.at("robot").dump();
    if (root.contains("start")) scene.start_json = root.at("start").dump();
    if (root.contains("goal")) scene.goal_json = root.at("goal").dump();
    if (root.contains("planner")) scene.planner_json = root.at("planner").dump();
    return scene;
  }

 private:
  SceneObject<double> read_object(const Json& j, std::size_t index, const Scene<double>& scene) {
    SceneObject<double> o;
    const std::string index_label = "objects[" + std::to_string(index) + "]";
    where_ = index_label;
    if (!j.is_object()) fail(source_, ": ", where_, ": must be an object, got ", j.type_name());
    o.name = string(require(j, "name", "name"), "name");
    if (o.name.empty()) field_error("name", "must not be empty");
    where_ = "object '" + o.name + "' (" + index_label + ")";
    for (std::size_t k = 0; k < scene.objects.size(); ++k)
      if (scene.objects[k].name == o.name)
        field_error("name", "duplicate object name '", o.name, "' (also objects[", k, "])");
    const std::string shape = string(require(j, "shape", "shape"), "shape");
    std::vector<std::string> keys = {"name", "shape", "pose", "border_cut_allowed"};
    if (shape == "box") {
      o.shape = SceneShape::kBox;
      keys.push_back("size");
    } else if (shape == "sphere") {
      o.shape = SceneShape::kSphere;
      keys.push_back("radius");
    } else if (shape == "cylinder" || shape == "capsule") {
      o.shape = shape == "cylinder" ? SceneShape::kCylinder : SceneShape::kCapsule;
      keys.insert(keys.end(), {"radius", "length"});
    } else if (shape == "mesh") {
      o.shape = SceneShape::kMesh;
      keys.insert(keys.end(), {"file", "scale", "surface"});
    } else {
      field_error("shape", "unknown shape '", shape,
                  "' (expected box, sphere, cylinder, capsule or mesh)");
    }
    check_object_keys(j, keys, shape);
    switch (o.shape) {
      case SceneShape::kBox: {
        o.size = vec3(require(j, "size", "size"), "size");
        if (!(o.size.minCoeff() > 0))
          field_error("size", "every side must be positive, got ", format(o.size));
        break;
      }
      case SceneShape::kSphere:
        o.size = {positive(require(j, "radius", "radius"), "radius"), 0, 0};
        break;
      case SceneShape::kCylinder:
      case SceneShape::kCapsule: {
        const double r = positive(require(j, "radius", "radius"), "radius");
        // A capsule of length 0 is a sphere; a cylinder of length 0 is nothing.
        const double l = o.shape == SceneShape::kCylinder
                             ? positive(require(j, "length", "length"), "length")
                             : non_negative(require(j, "length", "length"), "length");
        o.size = {r, l, 0};
        break;
      }
      case SceneShape::kMesh:
        read_mesh(j, o);
        break;
    }
    if (j.contains("pose")) o.X_W_O = pose(j.at("pose"));
    if (j.contains("border_cut_allowed"))
      o.border_cut_allowed = boolean(j.at("border_cut_allowed"), "border_cut_allowed");
    return o;
  }

  void read_mesh(const Json& j, SceneObject<double>& o) {
    const std::string file = string(require(j, "file", "file"), "file");
    if (file.empty()) field_error("file", "must not be empty");
    o.size = Vector3<double>::Ones();
    if (j.contains("scale")) {
      const Json& s = j.at("scale");
      o.size = s.is_number() ? Vector3<double>::Constant(number(s, "scale")) : vec3(s, "scale");
      if (!(o.size.minCoeff() > 0))
        field_error("scale", "every entry must be positive, got ", format(o.size));
    }
    if (j.contains("surface")) o.surface = boolean(j.at("surface"), "surface");
    namespace fs = std::filesystem;
    const fs::path resolved =
        fs::absolute(fs::path(file).is_absolute() ? fs::path(file) : base_ / file)
            .lexically_normal();
    o.mesh_file = resolved.string();
    std::error_code ec;
    if (!fs::is_regular_file(resolved, ec))
      field_error("file", "cannot read mesh file '", file, "' (resolved to '", o.mesh_file, "')");
    try {
      o.mesh = kinematics::read_stl<double>(resolved, o.size);
    } catch (const Error& e) {
      field_error("file", "cannot read mesh file '", file, "': ", e.what());
    }
    try {
      check_mesh(o.mesh, "mesh '" + file + "'");
    } catch (const Error& e) {
      field_error("file", "is not a usable mesh: ", e.what());
    }
    if (!o.surface) {
      const MeshClosedness closed = mesh_closedness(o.mesh);
      if (!closed.closed)
        field_error("surface", "mesh '", file, "' is not closed (", closed.describe(),
                    "), so it cannot be filled as a solid; set \"surface\": true to use its "
                    "triangles as a surface");
    }
  }

  Pose<double> pose(const Json& p) {
    if (!p.is_object())
      field_error("pose", "must be an object with 'xyz' and 'rpy' or 'quaternion', got ",
                  p.type_name());
    check_keys(p, {"xyz", "rpy", "quaternion"}, "pose.");
    Pose<double> X;
    if (p.contains("xyz")) X.p = vec3(p.at("xyz"), "pose.xyz");
    if (p.contains("rpy") && p.contains("quaternion"))
      field_error("pose", "give either 'rpy' or 'quaternion', not both");
    if (p.contains("rpy")) {
      const Vector3<double> rpy = vec3(p.at("rpy"), "pose.rpy");
      X.R = rpy_to_matrix(rpy(0), rpy(1), rpy(2));
    }
    if (p.contains("quaternion")) {
      const Json& q = p.at("quaternion");
      if (!q.is_array() || q.size() != 4)
        field_error("pose.quaternion", "must be an array of 4 numbers [w, x, y, z], got ",
                    q.dump());
      Eigen::Vector4d wxyz;
      for (int k = 0; k < 4; ++k)
        wxyz(k) = number(q[static_cast<std::size_t>(k)], "pose.quaternion");
      // Written quaternions are rounded; accept them within 1e-3 of unit norm and normalize.
      if (std::abs(wxyz.norm() - 1) > 1e-3)
        field_error("pose.quaternion", "must have unit norm (within 1e-3), got norm ",
                    format(wxyz.norm()));
      X.R = Eigen::Quaterniond(wxyz(0), wxyz(1), wxyz(2), wxyz(3)).normalized().toRotationMatrix();
    }
    return X;
  }

  // ---- typed fields ----

  const Json& require(const Json& obj, const char* key, std::string_view field) const {
    if (!obj.contains(key)) field_error(field, "missing (required)");
    return obj.at(key);
  }

  double number(const Json& v, std::string_view field) const {
    if (!v.is_number()) field_error(field, "must be a number, got ", v.type_name(), " ", v.dump());
    const double x = v.get<double>();
    if (!std::isfinite(x)) field_error(field, "must be finite");
    return x;
  }
  double positive(const Json& v, std::string_view field) const {
    const double x = number(v, field);
    if (!(x > 0)) field_error(field, "must be positive, got ", format(x));
    return x;
  }
  double non_negative(const Json& v, std::string_view field) const {
    const double x = number(v, field);
    if (!(x >= 0)) field_error(field, "must be >= 0, got ", format(x));
    return x;
  }
  Vector3<double> vec3(const Json& v, std::string_view field) const {
    if (!v.is_array() || v.size() != 3)
      field_error(field, "must be an array of 3 numbers, got ", v.dump());
    return {number(v[0], field), number(v[1], field), number(v[2], field)};
  }
  bool boolean(const Json& v, std::string_view field) const {
    if (!v.is_boolean())
      field_error(field, "must be true or false, got ", v.type_name(), " ", v.dump());
    return v.get<bool>();
  }
  std::string string(const Json& v, std::string_view field) const {
    if (!v.is_string()) field_error(field, "must be a string, got ", v.type_name(), " ", v.dump());
    return v.get<std::string>();
  }

  void check_keys(const Json& obj, const std::vector<std::string>& allowed,
                  const std::string& prefix) const {
    for (const auto& item : obj.items())
      if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end())
        error("unknown field '", prefix + item.key(), "' (allowed here: ", list(allowed), ")");
  }
  void check_object_keys(const Json& obj, const std::vector<std::string>& allowed,
                         const std::string& shape) const {
    static const std::vector<std::string> kAnyShape = {"size", "radius", "length",
                                                       "file", "scale",  "surface"};
    for (const auto& item : obj.items()) {
      if (std::find(allowed.begin(), allowed.end(), item.key()) != allowed.end()) continue;
      if (std::find(kAnyShape.begin(), kAnyShape.end(), item.key()) != kAnyShape.end())
        field_error(item.key(), "does not apply to shape '", shape, "' (its keys: ", list(allowed),
                    ")");
      error("unknown field '", item.key(), "' (allowed for shape '", shape, "': ", list(allowed),
            ")");
    }
  }

  static std::string list(const std::vector<std::string>& keys) {
    std::string s;
    for (const auto& k : keys) s += (s.empty() ? "" : ", ") + k;
    return s;
  }
  // Numbers as JSON writes them (shortest round-trip form: 0.1, not 0.10000000000000001).
  static std::string format(const Vector3<double>& v) {
    return Json::array({v(0), v(1), v(2)}).dump();
  }
  static std::string format(double x) { return Json(x).dump(); }

  template <class... Parts>
  [[noreturn]] void error(const Parts&... parts) const {
    fail(source_, ": ", where_.empty() ? "" : where_ + ": ", parts...);
  }
  template <class... Parts>
  [[noreturn]] void field_error(std::string_view field, const Parts&... parts) const {
    fail(source_, ": ", where_.empty() ? "" : where_ + ": ", "field '", field, "': ", parts...);
  }

  std::string source_;
  std::filesystem::path base_;
  std::string where_;  // "", "scene 'name'" or "object 'name' (objects[i])"
};

inline Json vec_json(const Vector3<double>& v) {
  return Json::array({v(0), v(1), v(2)});
}

}  // namespace detail

inline Scene<double> parse_scene(const std::string& json_text, const std::string& source_name,
                                 const std::filesystem::path& base_directory) {
  using detail::Json;
  detail::JsonLocation location(source_name);
  Json root;
  try {
    root = Json::parse(json_text, [&](int, Json::parse_event_t event, Json& parsed) {
      return location.on_event(event, parsed);
    });
  } catch (const Json::parse_error& e) {
    fail(source_name, ": malformed JSON at byte ", e.byte, " (near ", location.describe(),
         "): ", e.what());
  } catch (const Json::out_of_range& e) {
    // nlohmann rejects numbers that overflow a double (e.g. 1e999) while parsing.
    fail(source_name, ": ", location.describe(),
         ": number is not finite (out of range of a double): ", e.what());
  } catch (const Json::exception& e) {
    fail(source_name, ": cannot parse JSON (near ", location.describe(), "): ", e.what());
  }
  const std::filesystem::path base =
      base_directory.empty() ? std::filesystem::path(source_name).parent_path() : base_directory;
  return detail::SceneReader(source_name, base).read(root);
}

inline Scene<double> load_scene(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  check(static_cast<bool>(in), "cannot read scene file '", path.string(), "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), path.string(), path.parent_path());
}

inline std::string to_json(const Scene<double>& scene, const std::filesystem::path& relative_to) {
  using detail::Json;
  check_scene(scene);
  const std::string label = scene_label(scene);
  Json objects = Json::array();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject<double>& o = scene.objects[i];
    const std::string what =
        motiongen::detail::concat(label, ": object '", o.name, "' (objects[", i, "])");
    check_finite(o.size, what, ": field 'size'");
    check_finite(o.X_W_O.p, what, ": field 'pose.xyz'");
    check_finite(o.X_W_O.R, what, ": field 'pose' (rotation)");
    Json j;
    j["name"] = o.name;
    j["shape"] = to_string(o.shape);
    switch (o.shape) {
      case SceneShape::kBox:
        j["size"] = detail::vec_json(o.size);
        break;
      case SceneShape::kSphere:
        j["radius"] = o.size(0);
        break;
      case SceneShape::kCylinder:
      case SceneShape::kCapsule:
        j["radius"] = o.size(0);
        j["length"] = o.size(1);
        break;
      case SceneShape::kMesh: {
        std::filesystem::path file(o.mesh_file);
        if (!relative_to.empty())
          file = file.lexically_relative(std::filesystem::absolute(relative_to));
        j["file"] = file.generic_string();
        j["scale"] = detail::vec_json(o.size);
        j["surface"] = o.surface;
        break;
      }
    }
    j["pose"] = Json{{"xyz", detail::vec_json(o.X_W_O.p)},
                     {"rpy", detail::vec_json(matrix_to_rpy(o.X_W_O.R) + Vector3<double>::Zero())}};  // + 0: no "-0.0"
    if (o.border_cut_allowed) j["border_cut_allowed"] = true;
    objects.push_back(std::move(j));
  }
  Json s;
  s["name"] = scene.name;
  s["region"] = Json{{"min", detail::vec_json(scene.region.min())},
                     {"max", detail::vec_json(scene.region.max())}};
  s["resolution"] = scene.resolution;
  s["padding"] = scene.padding;
  s["environment_margin"] = scene.environment_margin;
  s["static_body_margin"] = scene.static_body_margin;
  s["objects"] = std::move(objects);
  Json root;
  root["format_version"] = Scene<double>::kFormatVersion;
  root["scene"] = std::move(s);
  auto reserved = [&](const char* key, const std::string& text) {
    if (text.empty()) return;
    try {
      root[key] = Json::parse(text);
    } catch (const Json::exception& e) {
      fail(label, ": field '", key, "' (Scene::", key, "_json) is not valid JSON: ", e.what());
    }
  };
  reserved("robot", scene.robot_json);
  reserved("start", scene.start_json);
  reserved("goal", scene.goal_json);
  reserved("planner", scene.planner_json);
  return root.dump(2) + "\n";
}

}  // namespace motiongen::collision
