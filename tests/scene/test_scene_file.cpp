// scene_file.hpp: parsing every field of format version 1, the round trip, one test per kind of
// malformed file (each asserting that the message names the file, the object and the field), and
// the shipped Centauro scenes of examples/scenes (they load, build their environment field
// without border errors, and have the thesis's geometry).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_message.hpp"
#include "scene_test_util.hpp"

#include "motiongen/collision/scene_field.hpp"
#include "motiongen/collision/scene_file.hpp"

namespace motiongen::collision {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using motiongen::test::error_message;
using ::testing::AllOf;
using ::testing::HasSubstr;
using Json = nlohmann::ordered_json;

const fs::path kScenesDir = fs::path(MOTIONGEN_MODELS_DIR) / ".." / "scenes";

// A valid scene with every shape and every optional field; each error test breaks one thing.
Json valid_document() {
  return Json::parse(R"({
    "format_version": 1,
    "scene": {
      "name": "unit",
      "region": {"min": [-1, -1, -0.5], "max": [1, 1, 1]},
      "resolution": 0.02,
      "padding": 0.015,
      "environment_margin": 0.06,
      "static_body_margin": 0.005,
      "objects": [
        {"name": "crate_box", "shape": "box", "size": [0.2, 0.3, 0.4],
         "pose": {"xyz": [0.5, 0, 0.2], "rpy": [0.1, 0.2, 0.3]}},
        {"name": "ball", "shape": "sphere", "radius": 0.1, "pose": {"xyz": [0.3, 0.3, 0.3]}},
        {"name": "can", "shape": "cylinder", "radius": 0.05, "length": 0.2,
         "pose": {"xyz": [0.3, -0.3, 0.3], "quaternion": [0.9238795325112867, 0, 0.3826834323650898, 0]}},
        {"name": "rail", "shape": "capsule", "radius": 0.02, "length": 0.5, "pose": {"xyz": [0.6, 0, 0.6]},
         "border_cut_allowed": true},
        {"name": "crate", "shape": "mesh", "file": "meshes/crate.stl", "scale": [1, 2, 1],
         "pose": {"xyz": [-0.5, 0.5, 0]}},
        {"name": "bowl", "shape": "mesh", "file": "meshes/bowl.stl", "scale": 0.5, "surface": true,
         "pose": {"xyz": [-0.5, -0.5, 0.2]}}
      ]
    },
    "robot": {"model": "centauro", "base": [0, 0, 0]},
    "planner": {"iterations": 10}
  })");
}

class SceneFile : public ::testing::Test {
 protected:
  SceneFile() {
    fs::create_directories(dir_.path() / "meshes");
    test::write_ascii_stl(dir_.path() / "meshes" / "crate.stl", test::box_mesh({0.1, 0.1, 0.1}));
    test::Mesh bowl = test::box_mesh({0.2, 0.2, 0.1});
    bowl = test::first_faces(bowl, 10);  // open at the top
    test::write_ascii_stl(dir_.path() / "meshes" / "bowl.stl", bowl);
  }

  [[nodiscard]] std::string source() const { return (dir_.path() / "unit_test.json").string(); }
  [[nodiscard]] Scene<double> parse(const Json& doc) const {
    return parse_scene(doc.dump(2), source());
  }
  [[nodiscard]] std::string error(const Json& doc) const {
    return error_message([&] { (void)parse(doc); });
  }
  [[nodiscard]] std::string error_text(const std::string& text) const {
    return error_message([&] { (void)parse_scene(text, source()); });
  }
  Json& object(std::size_t i) { return doc_["scene"]["objects"][i]; }

  // The message names the file, the object (or the scene) and the field.
  void expect_names(const std::string& message, const std::string& where,
                    const std::string& field) const {
    EXPECT_THAT(message,
                AllOf(HasSubstr(source()), HasSubstr(where), HasSubstr("field '" + field + "'")));
  }

  test::ScratchDir dir_;
  Json doc_ = valid_document();
};

// ---- reading ---------------------------------------------------------------------------------

TEST_F(SceneFile, ReadsEveryShapeAndField) {
  const Scene<double> s = parse(doc_);
  EXPECT_EQ(s.name, "unit");
  EXPECT_EQ(s.source, source());
  EXPECT_EQ(s.region.min(), Vector3d(-1, -1, -0.5));
  EXPECT_EQ(s.region.max(), Vector3d(1, 1, 1));
  EXPECT_EQ(s.resolution, 0.02);
  EXPECT_EQ(s.padding, 0.015);
  EXPECT_EQ(s.environment_margin, 0.06);
  EXPECT_EQ(s.static_body_margin, 0.005);
  ASSERT_EQ(s.objects.size(), 6u);

  const SceneObject<double>& box = s.objects[0];
  EXPECT_EQ(box.shape, SceneShape::kBox);
  EXPECT_EQ(box.size, Vector3d(0.2, 0.3, 0.4));
  EXPECT_EQ(box.X_W_O.p, Vector3d(0.5, 0, 0.2));
  EXPECT_TRUE(box.X_W_O.R.isApprox(rpy_to_matrix(0.1, 0.2, 0.3), 1e-15));
  EXPECT_FALSE(box.border_cut_allowed);
  EXPECT_EQ(s.objects[1].shape, SceneShape::kSphere);
  EXPECT_EQ(s.objects[1].size, Vector3d(0.1, 0, 0));
  EXPECT_TRUE(s.objects[1].X_W_O.R.isIdentity());  // no rpy, no quaternion
  // quaternion [w, x, y, z]: 45 degrees about y takes z to (sin 45, 0, cos 45).
  EXPECT_EQ(s.objects[2].shape, SceneShape::kCylinder);
  EXPECT_EQ(s.objects[2].size, Vector3d(0.05, 0.2, 0));
  EXPECT_TRUE((s.objects[2].X_W_O.R * Vector3d::UnitZ())
                  .isApprox(Vector3d(std::sqrt(0.5), 0, std::sqrt(0.5)), 1e-12));
  EXPECT_EQ(s.objects[3].shape, SceneShape::kCapsule);
  EXPECT_EQ(s.objects[3].size, Vector3d(0.02, 0.5, 0));
  EXPECT_TRUE(s.objects[3].border_cut_allowed);

  const SceneObject<double>& crate = s.objects[4];
  EXPECT_EQ(crate.shape, SceneShape::kMesh);
  EXPECT_EQ(crate.size, Vector3d(1, 2, 1));  // the scale, already applied to the vertices
  EXPECT_TRUE(fs::path(crate.mesh_file).is_absolute());
  EXPECT_TRUE(fs::equivalent(crate.mesh_file, dir_.path() / "meshes" / "crate.stl"));
  EXPECT_EQ(crate.mesh.vertices.cols(), 8);                       // STL's repeated vertices merged
  EXPECT_NEAR(crate.mesh.vertices.row(1).maxCoeff(), 0.1, 1e-7);  // 0.05 scaled by 2
  EXPECT_TRUE(mesh_closedness(crate.mesh).closed);
  EXPECT_FALSE(crate.surface);
  EXPECT_EQ(s.objects[5].size, Vector3d::Constant(0.5));  // a scalar scale
  EXPECT_TRUE(s.objects[5].surface);

  EXPECT_EQ(s.robot_json, R"({"model":"centauro","base":[0,0,0]})");  // key order kept
  EXPECT_EQ(s.planner_json, R"({"iterations":10})");
  EXPECT_EQ(s.start_json, "");
  EXPECT_EQ(s.goal_json, "");
  // The defaults of the optional scene fields.
  doc_["scene"].erase("padding");
  doc_["scene"].erase("environment_margin");
  doc_["scene"].erase("static_body_margin");
  const Scene<double> d = parse(doc_);
  EXPECT_EQ(d.padding, 0.01);
  EXPECT_EQ(d.environment_margin, 0.05);
  EXPECT_EQ(d.static_body_margin, 0.01);
}

// Scene files use core/so3.hpp's roll-pitch-yaw (the one rule): URDF's fixed axes, and at gimbal
// lock the angles the file reader and writer give back reproduce the rotation.
TEST(SceneRotation, RollPitchYawFollowsUrdfAndSurvivesGimbalLock) {
  const Vector3d rpy(0.3, -0.4, 1.1);
  const Matrix3<double> expected = Eigen::AngleAxisd(rpy(2), Vector3d::UnitZ()).toRotationMatrix() *
                                   Eigen::AngleAxisd(rpy(1), Vector3d::UnitY()).toRotationMatrix() *
                                   Eigen::AngleAxisd(rpy(0), Vector3d::UnitX()).toRotationMatrix();
  EXPECT_TRUE(rpy_to_matrix(rpy(0), rpy(1), rpy(2)).isApprox(expected, 1e-15));
  EXPECT_TRUE(matrix_to_rpy(expected).isApprox(rpy, 1e-14));
  // Gimbal lock through a file: a box posed at pitch +-pi/2 is written and read back to the same
  // rotation (the angles are not unique, the rotation is).
  for (const double pitch : {std::numbers::pi / 2, -std::numbers::pi / 2}) {
    Scene<double> scene;
    scene.name = "locked";
    SceneObject<double> box;
    box.name = "box";
    box.size = Vector3d::Constant(0.1);
    box.X_W_O.R = rpy_to_matrix(0.2, pitch, 0.5);
    scene.objects.push_back(box);
    const Scene<double> back = parse_scene(to_json(scene), "locked.json");
    EXPECT_LT((back.objects[0].X_W_O.R - box.X_W_O.R).norm(), 1e-12) << pitch;
    EXPECT_EQ(matrix_to_rpy(back.objects[0].X_W_O.R)(2), 0.0);  // so3's convention: yaw 0 at lock
  }
}

TEST_F(SceneFile, RoundTripsThroughJson) {
  const Scene<double> a = parse(doc_);
  const std::string text = to_json(a);
  const Scene<double> b = parse_scene(text, "round_trip.json");
  auto expect_same = [](const Scene<double>& x, const Scene<double>& y) {
    EXPECT_EQ(x.name, y.name);
    EXPECT_TRUE(x.region.isApprox(y.region));
    EXPECT_EQ(x.resolution, y.resolution);
    EXPECT_EQ(x.padding, y.padding);
    EXPECT_EQ(x.environment_margin, y.environment_margin);
    EXPECT_EQ(x.static_body_margin, y.static_body_margin);
    EXPECT_EQ(x.robot_json, y.robot_json);
    EXPECT_EQ(x.start_json, y.start_json);
    EXPECT_EQ(x.goal_json, y.goal_json);
    EXPECT_EQ(x.planner_json, y.planner_json);
    ASSERT_EQ(x.objects.size(), y.objects.size());
    for (std::size_t i = 0; i < x.objects.size(); ++i) {
      const SceneObject<double>&o = x.objects[i], &p = y.objects[i];
      EXPECT_EQ(o.name, p.name);
      EXPECT_EQ(o.shape, p.shape);
      EXPECT_EQ(o.size, p.size) << o.name;
      EXPECT_EQ(o.X_W_O.p, p.X_W_O.p) << o.name;
      EXPECT_LT((o.X_W_O.R - p.X_W_O.R).cwiseAbs().maxCoeff(), 1e-15) << o.name;
      EXPECT_EQ(o.surface, p.surface) << o.name;
      EXPECT_EQ(o.border_cut_allowed, p.border_cut_allowed) << o.name;
      EXPECT_EQ(o.mesh.vertices, p.mesh.vertices) << o.name;
      EXPECT_EQ(o.mesh.faces, p.mesh.faces) << o.name;
    }
  };
  expect_same(a, b);
  // Twice round: the rotation drifts by at most a few ulps (rpy -> R -> rpy is not exact).
  const Scene<double> b2 = parse_scene(to_json(b), "round_trip_2.json");
  for (std::size_t i = 0; i < a.objects.size(); ++i)
    EXPECT_LT((a.objects[i].X_W_O.R - b2.objects[i].X_W_O.R).cwiseAbs().maxCoeff(), 1e-15);
  // Written relative to a folder, the file reads back from that folder.
  const std::string relative = to_json(a, dir_.path());
  EXPECT_THAT(relative, HasSubstr("\"file\": \"meshes/crate.stl\""));
  const Scene<double> c = parse_scene(relative, "relative.json", dir_.path());
  expect_same(a, c);
  // The reserved sections must be JSON.
  Scene<double> bad = a;
  bad.goal_json = "{not json";
  EXPECT_THAT(error_message([&] { (void)to_json(bad); }),
              AllOf(HasSubstr(source()), HasSubstr("field 'goal'"), HasSubstr("not valid JSON")));
}

// ---- malformed files: each names the file, the object and the field --------------------------

TEST_F(SceneFile, MalformedJsonGivesTheBytePosition) {
  std::string text = doc_.dump(2);
  const std::size_t at = text.find("0.3,\n");  // the size of crate_box: drop the comma after 0.3
  ASSERT_NE(at, std::string::npos);
  text.erase(at + 3, 1);
  const std::string message = error_text(text);
  EXPECT_THAT(message,
              AllOf(HasSubstr(source()), HasSubstr("malformed JSON at byte "),
                    HasSubstr("object 'crate_box' (objects[0])"), HasSubstr("field 'size")));
  const std::size_t pos = message.find("at byte ") + 8;
  const long byte = std::stol(message.substr(pos));
  EXPECT_GE(byte, static_cast<long>(at) + 3);   // at or just after the missing comma
  EXPECT_LE(byte, static_cast<long>(at) + 40);  // (nlohmann reports the offending token's end)
}

TEST_F(SceneFile, TopLevelMustBeAnObject) {
  EXPECT_THAT(error_text("[1, 2]"),
              AllOf(HasSubstr(source()), HasSubstr("top level"), HasSubstr("object")));
}

TEST_F(SceneFile, WrongFormatVersion) {
  doc_["format_version"] = 2;
  const std::string m = error(doc_);
  expect_names(m, source(), "format_version");
  EXPECT_THAT(m, AllOf(HasSubstr("unsupported version 2"), HasSubstr("reads version 1")));
  doc_["format_version"] = "1";
  expect_names(error(doc_), source(), "format_version");
  doc_.erase("format_version");
  EXPECT_THAT(error(doc_),
              AllOf(HasSubstr(source()), HasSubstr("field 'format_version': missing")));
}

TEST_F(SceneFile, UnknownTopLevelKey) {
  doc_["robots"] = Json::object();
  EXPECT_THAT(error(doc_),
              AllOf(HasSubstr(source()), HasSubstr("unknown field 'robots'"), HasSubstr("robot")));
}

TEST_F(SceneFile, UnknownSceneKey) {
  doc_["scene"]["resolutoin"] = 0.01;
  EXPECT_THAT(error(doc_), AllOf(HasSubstr(source()), HasSubstr("scene"),
                                 HasSubstr("unknown field 'resolutoin'"), HasSubstr("resolution")));
}

TEST_F(SceneFile, UnknownObjectKey) {
  object(1)["colour"] = "red";
  EXPECT_THAT(error(doc_), AllOf(HasSubstr(source()), HasSubstr("object 'ball' (objects[1])"),
                                 HasSubstr("unknown field 'colour'")));
}

TEST_F(SceneFile, UnknownPoseKey) {
  object(0)["pose"]["rpy_deg"] = Json::array({0, 0, 90});
  EXPECT_THAT(error(doc_), AllOf(HasSubstr(source()), HasSubstr("object 'crate_box' (objects[0])"),
                                 HasSubstr("unknown field 'pose.rpy_deg'")));
}

TEST_F(SceneFile, FieldOfAnotherShape) {
  object(0)["radius"] = 0.1;
  const std::string m = error(doc_);
  expect_names(m, "object 'crate_box' (objects[0])", "radius");
  EXPECT_THAT(m, HasSubstr("does not apply to shape 'box'"));
}

TEST_F(SceneFile, UnknownShape) {
  object(0)["shape"] = "cube";
  const std::string m = error(doc_);
  expect_names(m, "object 'crate_box' (objects[0])", "shape");
  EXPECT_THAT(m, AllOf(HasSubstr("unknown shape 'cube'"),
                       HasSubstr("box, sphere, cylinder, capsule or mesh")));
}

TEST_F(SceneFile, MissingObjectField) {
  object(0).erase("size");
  expect_names(error(doc_), "object 'crate_box' (objects[0])", "size");
  doc_ = valid_document();
  object(2).erase("length");
  expect_names(error(doc_), "object 'can' (objects[2])", "length");
  doc_ = valid_document();
  object(4).erase("file");
  expect_names(error(doc_), "object 'crate' (objects[4])", "file");
  doc_ = valid_document();
  object(1).erase("name");
  const std::string m = error(doc_);
  expect_names(m, "objects[1]", "name");
  EXPECT_THAT(m, HasSubstr("missing (required)"));
}

TEST_F(SceneFile, MissingSceneField) {
  for (const char* key : {"name", "region", "resolution", "objects"}) {
    doc_ = valid_document();
    doc_["scene"].erase(key);
    const std::string m = error(doc_);
    expect_names(m, "scene", key);
    EXPECT_THAT(m, HasSubstr("missing (required)")) << key;
  }
  doc_ = valid_document();
  doc_["scene"]["region"].erase("max");
  expect_names(error(doc_), "scene 'unit'", "region.max");
}

TEST_F(SceneFile, WrongTypedField) {
  object(0)["size"] = "big";
  expect_names(error(doc_), "object 'crate_box' (objects[0])", "size");
  doc_ = valid_document();
  object(0)["size"] = Json::array({0.1, 0.2});
  EXPECT_THAT(error(doc_), HasSubstr("array of 3 numbers"));
  doc_ = valid_document();
  object(5)["surface"] = 1;
  expect_names(error(doc_), "object 'bowl' (objects[5])", "surface");
  doc_ = valid_document();
  object(3)["border_cut_allowed"] = "yes";
  expect_names(error(doc_), "object 'rail' (objects[3])", "border_cut_allowed");
  doc_ = valid_document();
  object(1)["pose"] = Json::array({0, 0, 0});
  expect_names(error(doc_), "object 'ball' (objects[1])", "pose");
  doc_ = valid_document();
  object(1)["name"] = 7;
  expect_names(error(doc_), "objects[1]", "name");
  doc_ = valid_document();
  doc_["scene"]["resolution"] = "0.01";
  const std::string m = error(doc_);
  expect_names(m, "scene 'unit'", "resolution");
  EXPECT_THAT(m, HasSubstr("must be a number, got string"));
}

TEST_F(SceneFile, NonPositiveSize) {
  object(0)["size"] = Json::array({0.2, 0.0, 0.4});
  expect_names(error(doc_), "object 'crate_box' (objects[0])", "size");
  doc_ = valid_document();
  object(1)["radius"] = -0.1;
  expect_names(error(doc_), "object 'ball' (objects[1])", "radius");
  doc_ = valid_document();
  object(2)["length"] = 0;
  expect_names(error(doc_), "object 'can' (objects[2])", "length");
  doc_ = valid_document();
  object(3)["length"] = 0;  // a capsule of length 0 is a sphere: allowed
  EXPECT_NO_THROW((void)parse(doc_));
  object(3)["length"] = -0.1;
  expect_names(error(doc_), "object 'rail' (objects[3])", "length");
  doc_ = valid_document();
  object(4)["scale"] = Json::array({1, 0, 1});
  expect_names(error(doc_), "object 'crate' (objects[4])", "scale");
}

TEST_F(SceneFile, NonPositiveResolution) {
  for (const double r : {0.0, -0.01}) {
    doc_["scene"]["resolution"] = r;
    const std::string m = error(doc_);
    expect_names(m, "scene 'unit'", "resolution");
    EXPECT_THAT(m, HasSubstr("must be positive"));
  }
}

TEST_F(SceneFile, NegativePaddingOrMargin) {
  for (const char* key : {"padding", "environment_margin", "static_body_margin"}) {
    doc_ = valid_document();
    doc_["scene"][key] = -0.01;
    const std::string m = error(doc_);
    expect_names(m, "scene 'unit'", key);
    EXPECT_THAT(m, HasSubstr(">= 0")) << key;
  }
  doc_ = valid_document();
  doc_["scene"]["padding"] = 0;  // zero is allowed
  EXPECT_NO_THROW((void)parse(doc_));
}

TEST_F(SceneFile, RegionMaxMustExceedMin) {
  doc_["scene"]["region"]["max"] = Json::array({1, -1, 1});
  const std::string m = error(doc_);
  expect_names(m, "scene 'unit'", "region.max");
  EXPECT_THAT(m, HasSubstr("axis 1"));
}

TEST_F(SceneFile, DuplicateObjectNames) {
  object(3)["name"] = "ball";
  const std::string m = error(doc_);
  expect_names(m, "object 'ball' (objects[3])", "name");
  EXPECT_THAT(m, AllOf(HasSubstr("duplicate object name"), HasSubstr("objects[1]")));
}

TEST_F(SceneFile, DuplicateJsonKey) {
  std::string text = doc_.dump(2);
  const std::size_t at = text.find("\"radius\": 0.1");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "\"radius\": 0.2, ");
  const std::string m = error_text(text);
  expect_names(m, "object 'ball' (objects[1])", "radius");
  EXPECT_THAT(m, HasSubstr("duplicate key"));
}

TEST_F(SceneFile, NonFiniteNumber) {
  std::string text = doc_.dump(2);
  const std::size_t at = text.find("0.3,\n");  // crate_box's size
  text.replace(at, 3, "1e999");
  const std::string m = error_text(text);
  expect_names(m, "object 'crate_box' (objects[0])", "size[1]");
  EXPECT_THAT(m, HasSubstr("not finite"));
  // At scene level too.
  text = doc_.dump(2);
  text.replace(text.find("0.02"), 4, "-1e400");
  const std::string r = error_text(text);
  expect_names(r, "scene 'unit'", "resolution");
  EXPECT_THAT(r, HasSubstr("not finite"));
}

TEST_F(SceneFile, PoseWithBothRotationsOrABadQuaternion) {
  object(2)["pose"]["rpy"] = Json::array({0, 0, 0});
  const std::string both = error(doc_);
  expect_names(both, "object 'can' (objects[2])", "pose");
  EXPECT_THAT(both, HasSubstr("not both"));
  doc_ = valid_document();
  object(2)["pose"]["quaternion"] = Json::array({2, 0, 0, 0});
  expect_names(error(doc_), "object 'can' (objects[2])", "pose.quaternion");
  object(2)["pose"]["quaternion"] = Json::array({1, 0, 0});
  expect_names(error(doc_), "object 'can' (objects[2])", "pose.quaternion");
}

TEST_F(SceneFile, UnreadableMeshFile) {
  object(4)["file"] = "meshes/missing.stl";
  const std::string m = error(doc_);
  expect_names(m, "object 'crate' (objects[4])", "file");
  EXPECT_THAT(
      m, AllOf(HasSubstr("cannot read mesh file 'meshes/missing.stl'"), HasSubstr("resolved to")));
  // A file that is there but is no STL.
  {
    std::ofstream junk(dir_.path() / "meshes" / "junk.stl");
    junk << "this is not a mesh";
  }
  object(4)["file"] = "meshes/junk.stl";
  const std::string j = error(doc_);
  expect_names(j, "object 'crate' (objects[4])", "file");
  EXPECT_THAT(j, HasSubstr("neither binary"));
}

TEST_F(SceneFile, OpenMeshNotMarkedSurface) {
  object(5).erase("surface");
  const std::string m = error(doc_);
  expect_names(m, "object 'bowl' (objects[5])", "surface");
  EXPECT_THAT(m, AllOf(HasSubstr("not closed"), HasSubstr("meshes/bowl.stl"),
                       HasSubstr("\"surface\": true")));
}

TEST_F(SceneFile, UnreadableSceneFile) {
  const fs::path missing = dir_.path() / "nothing_here.json";
  EXPECT_THAT(error_message([&] { (void)load_scene(missing); }),
              AllOf(HasSubstr(missing.string()), HasSubstr("cannot read scene file")));
}

TEST_F(SceneFile, LoadSceneResolvesMeshesAgainstTheFilesFolder) {
  const fs::path file = dir_.path() / "sub" / "scene.json";
  fs::create_directories(file.parent_path());
  object(4)["file"] = "../meshes/crate.stl";
  object(5)["file"] = (dir_.path() / "meshes" / "bowl.stl").string();  // absolute stays absolute
  {
    std::ofstream out(file);
    out << doc_.dump(2);
  }
  const Scene<double> s = load_scene(file);
  EXPECT_EQ(s.source, file.string());
  EXPECT_TRUE(fs::equivalent(s.objects[4].mesh_file, dir_.path() / "meshes" / "crate.stl"));
  EXPECT_TRUE(fs::equivalent(s.objects[5].mesh_file, dir_.path() / "meshes" / "bowl.stl"));
}

TEST(SceneFormat, TheDocumentedExampleParses) {
  // scene_format.md's example, read with its mesh path relative to examples/scenes.
  const fs::path doc = fs::path(MOTIONGEN_MODELS_DIR) / ".." / ".." / "include" / "motiongen" /
                       "collision" / "scene_format.md";
  std::ifstream in(doc);
  ASSERT_TRUE(in) << doc;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t begin = text.find("```json\n"), end = text.find("```", begin + 7);
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  const Scene<double> s =
      parse_scene(text.substr(begin + 8, end - begin - 8), doc.string(), kScenesDir);
  ASSERT_EQ(s.objects.size(), 5u);
  EXPECT_TRUE(s.objects[1].border_cut_allowed);
  EXPECT_TRUE((s.objects[3].X_W_O.R * Vector3d::UnitZ())
                  .isApprox(-Vector3d::UnitY(), 1e-6));  // 90 deg about x
  EXPECT_EQ(s.objects[4].shape, SceneShape::kMesh);
  EXPECT_NO_THROW((void)build_environment_field(s, 0.04));
}

// ---- the shipped Centauro scenes --------------------------------------------------------------

std::vector<fs::path> shipped_scenes() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kScenesDir))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ShippedScenes, AllLoadAndBuildTheirEnvironmentFieldWithoutBorderErrors) {
  std::set<std::string> names;
  for (const fs::path& file : shipped_scenes()) {
    SCOPED_TRACE(file.string());
    const Scene<double> s = load_scene(file);
    names.insert(s.name);
    EXPECT_EQ(s.name, file.stem().string());
    // The thesis's field settings (ch. 4.5.1): 1 cm voxels, 1 cm padding.
    EXPECT_EQ(s.resolution, 0.01);
    EXPECT_EQ(s.padding, 0.01);
    EXPECT_GT(s.environment_margin, s.static_body_margin);
    const Vector3d extent = s.region.sizes();
    EXPECT_NEAR(extent.x(), 2.0, 1e-12);
    EXPECT_NEAR(extent.y(), 2.0, 1e-12);
    EXPECT_NEAR(extent.z(), 2.0, 1e-12);
    EXPECT_EQ(s.robot_json, R"({"model":"centauro"})");
    // Built at 4 cm to keep the test fast; the shipped 1 cm has thinner border layers, so a
    // scene clear of the border at 4 cm is clear at 1 cm too.
    const EnvironmentField<double> field = build_environment_field(s, 0.04);
    ASSERT_EQ(field.objects().size(), s.objects.size());
    const PrimitiveUnion<double> exact = scene_primitive_union(s);
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const SceneObject<double>& o = s.objects[i];
      EXPECT_GT(field.objects()[i].marked, 0) << o.name;
      EXPECT_LT(field.distance(o.X_W_O.p), 0) << o.name;  // every object is in the field
      if (o.shape != SceneShape::kMesh) {
        EXPECT_LT(exact.distance(o.X_W_O.p), 0) << o.name;
      }
    }
    // The robot's base (pelvis origin) and its hanging hands are free, with room to spare.
    EXPECT_GT(exact.distance(Vector3d::Zero()), 0.3);
    EXPECT_GT(field.distance(Vector3d(0.302, 0.207, -0.504)), 0.1);
    EXPECT_GT(field.distance(Vector3d(0.302, -0.207, -0.504)), 0.1);
  }
  EXPECT_EQ(names,
            (std::set<std::string>{"closed_chain_left", "closed_chain_middle", "closed_chain_right",
                                   "shelf_easy", "shelf_hard", "table"}));
}

TEST(ShippedScenes, ShelvesAreTheThesisShelfAndHardIsTenCentimetresCloser) {
  const Scene<double> easy = load_scene(kScenesDir / "shelf_easy.json");
  const Scene<double> hard = load_scene(kScenesDir / "shelf_hard.json");
  ASSERT_EQ(easy.objects.size(), hard.objects.size());
  for (std::size_t i = 0; i < easy.objects.size(); ++i) {
    EXPECT_EQ(easy.objects[i].name, hard.objects[i].name);
    EXPECT_EQ(easy.objects[i].size, hard.objects[i].size);
    EXPECT_TRUE(
        (easy.objects[i].X_W_O.p - hard.objects[i].X_W_O.p).isApprox(Vector3d(0.1, 0, 0), 1e-12));
  }
  // Four 40 cm cubic cells (2 x 2) with 4 cm walls: each cell's centre is 20 cm from the walls
  // around it (bottom, top, sides and back) and the cells open towards the robot (-x).
  const PrimitiveUnion<double> shelf = scene_primitive_union(easy);
  const AlignedBox3<double> b = shelf.bounds();
  EXPECT_TRUE(b.sizes().isApprox(Vector3d(0.44, 0.92, 0.92), 1e-12));
  for (const double y : {-0.22, 0.22})
    for (const double z : {b.min().z() + 0.24, b.max().z() - 0.24}) {
      const Vector3d cell(b.min().x() + 0.2, y, z);
      EXPECT_NEAR(shelf.distance(cell), 0.2, 1e-12) << cell.transpose();
      EXPECT_GT(shelf.distance(cell - Vector3d(0.3, 0, 0)), 0.2);  // open front
    }
  // In front of the robot (shoulders at x ~0.2-0.25 m, z ~0.37 m), the rows around shoulder height.
  // Front faces 0.80 m (Easy) and 0.70 m (Hard): 48 and 38 cm ahead of the static body, so
  // the 0.9 m arms enter the cells without folding back into the chest (examples/scenes/README.md).
  EXPECT_NEAR(b.min().x(), 0.80, 1e-12);
  EXPECT_NEAR(hard.objects[0].X_W_O.p.x() - 0.42, 0.70, 1e-12);
  EXPECT_LT(b.min().z(), 0.0);
  EXPECT_GT(b.max().z(), 0.75);
}

TEST(ShippedScenes, ClosedChainObstacleIsLeftMiddleOrRight) {
  const Scene<double> left = load_scene(kScenesDir / "closed_chain_left.json");
  const Scene<double> middle = load_scene(kScenesDir / "closed_chain_middle.json");
  const Scene<double> right = load_scene(kScenesDir / "closed_chain_right.json");
  for (const Scene<double>* s : {&left, &middle, &right}) {
    ASSERT_EQ(s->objects.size(), 1u);
    EXPECT_EQ(s->objects[0].size, left.objects[0].size);  // the same obstacle, moved sideways
  }
  // Between hands held together in front of the robot at y = +-0.15 m, moving from below
  // (z ~0.05 m) to above (z ~0.55 m) at x ~0.575 m: "Left" blocks the left hand's straight path
  // only, "Right" the right hand's, "Middle" both.
  auto blocks = [](const Scene<double>& s, double y) {
    return scene_primitive_union(s).distance(Vector3d(0.575, y, 0.30)) < 0;
  };
  EXPECT_TRUE(blocks(left, 0.15) && !blocks(left, -0.15));
  EXPECT_TRUE(!blocks(right, 0.15) && blocks(right, -0.15));
  EXPECT_TRUE(blocks(middle, 0.15) && blocks(middle, -0.15));
  // The free hand passes with room for its spheres (~6 cm), padding and margin.
  EXPECT_GT(scene_primitive_union(left).distance(Vector3d(0.575, -0.15, 0.30)), 0.15);
}

TEST(ShippedScenes, TableLegsAreCutByTheRegionFloorOnPurpose) {
  Scene<double> table = load_scene(kScenesDir / "table.json");
  const EnvironmentField<double> field = build_environment_field(table, 0.04);
  int cut = 0;
  for (std::size_t i = 0; i < table.objects.size(); ++i) {
    EXPECT_EQ(field.objects()[i].touches_border, table.objects[i].border_cut_allowed)
        << table.objects[i].name;
    cut += table.objects[i].border_cut_allowed;
  }
  EXPECT_EQ(cut, 4);
  // Without the permission the build names the scene file, the leg and the field to set.
  const std::size_t leg = static_cast<std::size_t>(table.object_index("table_leg_front_left"));
  table.objects[leg].border_cut_allowed = false;
  EXPECT_THAT(error_message([&] { (void)build_environment_field(table, 0.04); }),
              AllOf(HasSubstr("table.json"), HasSubstr("object 'table_leg_front_left'"),
                    HasSubstr("border_cut_allowed")));
  // The wedge on the table is the closed STL of examples/scenes/meshes (make_wedge_stl.cpp),
  // oriented outward: winding number +1 inside, volume 0.2 x 0.16 x 0.1 / 2.
  const SceneObject<double>& wedge =
      table.objects[static_cast<std::size_t>(table.object_index("wedge"))];
  ASSERT_EQ(wedge.shape, SceneShape::kMesh);
  EXPECT_TRUE(mesh_closedness(wedge.mesh).closed);
  EXPECT_NEAR(
      winding_number<double>(wedge.mesh.vertices, wedge.mesh.faces, Vector3d(0.05, 0, 0.02)), 1.0,
      1e-9);
  double volume = 0;
  for (Index f = 0; f < wedge.mesh.faces.cols(); ++f)
    volume += wedge.mesh.vertices.col(wedge.mesh.faces(0, f))
                  .dot(wedge.mesh.vertices.col(wedge.mesh.faces(1, f))
                           .cross(wedge.mesh.vertices.col(wedge.mesh.faces(2, f)))) /
              6;
  EXPECT_NEAR(volume, 0.2 * 0.16 * 0.1 / 2, 1e-9);
  // It stands on the table top.
  EXPECT_NEAR(wedge.X_W_O.p.z(), -0.20, 1e-12);
  const SceneObject<double>& top =
      table.objects[static_cast<std::size_t>(table.object_index("table_top"))];
  EXPECT_NEAR(top.X_W_O.p.z() + top.size.z() / 2, -0.20, 1e-12);
}

}  // namespace
}  // namespace motiongen::collision
