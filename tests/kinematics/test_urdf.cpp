// URDF loading: a vendor-style file (mimic joints, STL meshes behind package:// URIs, extra tags),
// the Baxter model, acceleration-limit side files, and every malformed case named in the issue.
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "motiongen/kinematics/forward_kinematics.hpp"
#include "motiongen/kinematics/limits_file.hpp"
#include "motiongen/kinematics/mesh.hpp"
#include "motiongen/kinematics/urdf.hpp"

using namespace motiongen;
using namespace motiongen::kinematics;
using ::testing::HasSubstr;

namespace {

const std::string kVendor = std::string(MOTIONGEN_TEST_DATA_DIR) + "/vendor_robot/urdf/vendor_arm.urdf";
const std::string kBaxter = std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.urdf";

Model<double> vendor() { return load_urdf_file(kVendor, UrdfOptions{{MOTIONGEN_TEST_DATA_DIR}}); }

// A one-joint robot whose <joint> body is `joint_xml`, to probe single malformations.
std::string one_joint(const std::string& joint_xml, const std::string& extra = "") {
  return R"(<robot name="probe"><link name="base"/><link name="tip"/>)" + extra + joint_xml + "</robot>";
}

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("motiongen_test_" + name);
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(Urdf, VendorRobotJointsAndMimics) {
  const auto m = vendor();
  EXPECT_EQ(m.name(), "vendor_arm");
  ASSERT_EQ(m.nq(), 5);
  const std::vector<std::string> expected{"joint1", "joint2", "joint3", "joint4", "finger_left_joint"};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(m.joint_name(i), expected[i]);
  EXPECT_EQ(m.joint_type(3), JointType::kContinuous);
  EXPECT_FALSE(std::isfinite(m.limits(3).lower));
  EXPECT_DOUBLE_EQ(m.limits(3).velocity, 3.0);
  EXPECT_EQ(m.joint_type(4), JointType::kPrismatic);
  EXPECT_DOUBLE_EQ(m.limits(0).lower, -2.9);
  EXPECT_DOUBLE_EQ(m.limits(0).effort, 40);
  // axis="0 0 2" is normalised.
  EXPECT_EQ(m.joint(m.link_index("link1")).axis, Eigen::Vector3d::UnitZ());
  EXPECT_DOUBLE_EQ(m.joint(m.link_index("link1")).dynamics.damping, 0.5);
  EXPECT_DOUBLE_EQ(m.joint(m.link_index("link1")).dynamics.friction, 0.1);
  const int l5 = m.link_index("link5"), fr = m.link_index("finger_right");
  EXPECT_EQ(m.q_index(l5), m.joint_index("joint3"));
  EXPECT_DOUBLE_EQ(m.multiplier(l5), 0.5);
  EXPECT_DOUBLE_EQ(m.offset(l5), 0.2);
  EXPECT_EQ(m.q_index(fr), m.joint_index("finger_left_joint"));
  EXPECT_DOUBLE_EQ(m.multiplier(fr), -1.0);
  EXPECT_DOUBLE_EQ(m.offset(fr), 0.01);
  EXPECT_DOUBLE_EQ(m.inertia(l5).mass, 0.25);
  EXPECT_EQ(m.inertia(l5).com, Eigen::Vector3d(0.04, 0, 0));
  // Mimic: the right finger moves opposite to the left one.
  Data<double> d(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(5);
  forward_kinematics(m, d, q);
  const Eigen::Vector3d r0 = d.X_W_link[fr].p;
  q(4) = 0.02;
  forward_kinematics(m, d, q);
  const Eigen::Vector3d y_tool = d.X_W_link[m.link_index("tool0")].R.col(1);
  EXPECT_NEAR((d.X_W_link[fr].p - r0).dot(y_tool), -0.02, 1e-15);
}

TEST(Urdf, VendorRobotMatchesIndependentlyComputedPoses) {
  // Positions from tests/data/vendor_robot/README.md, computed outside motiongen (9 digits).
  const auto m = vendor();
  Data<double> d(m);
  struct Case {
    Eigen::VectorXd q;
    Eigen::Vector3d tool0, left, right;
  };
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(5), q1(5);
  q1 << 0.3, -0.4, 0.5, 1.0, 0.02;
  const std::vector<Case> cases{
      {q0, {0.674928169, 0.053591642, 0.25}, {0.700633061, 0.072010613, 0.25}, {0.703588263, 0.062457248, 0.25}},
      {q1, {0.601689870, 0.241291842, 0.357425071}, {0.608949564, 0.269051708, 0.388677058},
       {0.635267865, 0.251953615, 0.349754028}}};
  for (const auto& c : cases) {
    forward_kinematics(m, d, c.q);
    EXPECT_LT((d.X_W_link[m.link_index("tool0")].p - c.tool0).norm(), 2e-9);
    EXPECT_LT((d.X_W_link[m.link_index("finger_left")].p - c.left).norm(), 2e-9);
    EXPECT_LT((d.X_W_link[m.link_index("finger_right")].p - c.right).norm(), 2e-9);
  }
  forward_kinematics(m, d, q0);
  Eigen::Matrix3d R;
  R << 0, -0.295520207, 0.955336489, 0, 0.955336489, 0.295520207, -1, 0, 0;
  EXPECT_LT((d.X_W_link[m.link_index("tool0")].R - R).norm(), 2e-9);
}

TEST(Urdf, CollisionElementsAreKeptAsData) {
  const auto m = vendor();
  const auto& cs = m.collision_elements();
  EXPECT_EQ(cs.size(), 12u);
  int spheres = 0, boxes = 0, cylinders = 0, meshes = 0;
  for (const auto& c : cs) {
    spheres += c.type == ShapeType::kSphere;
    boxes += c.type == ShapeType::kBox;
    cylinders += c.type == ShapeType::kCylinder;
    meshes += c.type == ShapeType::kMesh;
  }
  EXPECT_GT(spheres, 0);
  EXPECT_GT(boxes, 0);
  EXPECT_GT(cylinders, 0);
  EXPECT_EQ(meshes, 3);
  for (std::size_t i = 1; i < cs.size(); ++i) EXPECT_LE(cs[i - 1].link, cs[i].link);  // grouped by link
  const auto flange = std::find_if(cs.begin(), cs.end(), [](const auto& c) { return c.name == "link5_flange"; });
  ASSERT_NE(flange, cs.end());
  EXPECT_EQ(flange->type, ShapeType::kBox);
  EXPECT_EQ(flange->size, Eigen::Vector3d(0.06, 0.08, 0.04));
  EXPECT_EQ(flange->link, m.link_index("link5"));
  EXPECT_LT((flange->origin.p - Eigen::Vector3d(0.04, 0, 0)).norm(), 1e-15);
  EXPECT_NEAR(Eigen::AngleAxisd(flange->origin.R).angle(), 0.3, 1e-12);
}

TEST(Urdf, MeshesResolveThroughPackagePathsAndReadBinaryAndAsciiStl) {
  const auto m = vendor();
  std::vector<const CollisionElement<double>*> meshes;
  for (const auto& c : m.collision_elements())
    if (c.type == ShapeType::kMesh) meshes.push_back(&c);
  ASSERT_EQ(meshes.size(), 3u);
  for (const auto* c : meshes) {
    EXPECT_EQ(c->mesh_uri.rfind("package://vendor_robot/meshes/", 0), 0u) << c->mesh_uri;
    const TriangleMesh<double> mesh = load_collision_mesh(m, *c);
    EXPECT_EQ(mesh.faces.cols(), 12);    // a closed box
    EXPECT_EQ(mesh.vertices.cols(), 8);  // shared corners merged
    const Eigen::Vector3d extent = mesh.vertices.rowwise().maxCoeff() - mesh.vertices.rowwise().minCoeff();
    if (c->mesh_uri.find("ascii") != std::string::npos) {
      EXPECT_GT(extent.minCoeff(), 0.0);
    } else if (c->size.x() == 1.0) {
      EXPECT_LT((extent - Eigen::Vector3d(0.08, 0.08, 0.16)).norm(), 1e-6);  // binary link1.stl
    } else {
      EXPECT_DOUBLE_EQ(c->size.x(), 0.001);
      EXPECT_LT((extent - 0.001 * Eigen::Vector3d(0.08, 0.08, 0.16)).norm(), 1e-9);
    }
  }
  // Without package paths the URI cannot be resolved, and the error says so.
  const auto bare = load_urdf_file(kVendor);
  EXPECT_THAT([&] { (void)load_collision_mesh(bare, *std::find_if(bare.collision_elements().begin(), bare.collision_elements().end(), [](const auto& c) { return c.type == ShapeType::kMesh; })); },
              testing::ThrowsMessage<Error>(HasSubstr("needs a package path for package 'vendor_robot'")));
  EXPECT_THAT([&] { (void)resolve_mesh_uri("package://vendor_robot/meshes/missing.stl", "", {MOTIONGEN_TEST_DATA_DIR}); },
              testing::ThrowsMessage<Error>(HasSubstr("not found (searched: ")));
}

TEST(Urdf, TruncatedStlIsAnError) {
  const auto good = std::string(MOTIONGEN_TEST_DATA_DIR) + "/vendor_robot/meshes/link1.stl";
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto p = write_temp("truncated.stl", bytes.substr(0, bytes.size() - 10));
  EXPECT_THAT([&] { (void)read_stl<double>(p); }, testing::ThrowsMessage<Error>(HasSubstr("neither binary")));
}

TEST(Urdf, BaxterModelLoads) {
  const auto m = load_urdf_file(kBaxter);
  EXPECT_EQ(m.nq(), 14);
  for (const char* arm : {"left", "right"})
    for (const char* j : {"s0", "s1", "e0", "e1", "w0", "w1", "w2"}) {
      const int i = m.joint_index(std::string(arm) + "_" + j);
      EXPECT_TRUE(std::isfinite(m.limits(i).lower)) << arm << j;
      EXPECT_GT(m.limits(i).velocity, 0) << arm << j;
    }
  EXPECT_DOUBLE_EQ(m.limits(m.joint_index("left_s1")).effort, 100);
  int spheres = 0;
  for (const auto& c : m.collision_elements()) spheres += c.type == ShapeType::kSphere;
  EXPECT_GT(spheres, 10);
  // Acceleration limits come from the side file.
  const auto with_acc = with_acceleration_limits(m, std::string(MOTIONGEN_MODELS_DIR) + "/baxter/baxter.limits");
  for (int i = 0; i < with_acc.nq(); ++i) EXPECT_TRUE(std::isfinite(with_acc.limits(i).acceleration)) << with_acc.joint_name(i);
  EXPECT_FALSE(std::isfinite(m.limits(0).acceleration));
}

TEST(Urdf, CentauroHasTheThesisSphereModelAndAStaticBody) {
  const auto m = load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/centauro/centauro.urdf");
  // Thesis ch. 4.5.1: 18 spheres per arm, 37 on the left hand, 39 on the right, 112 in all.
  std::map<std::string, int> per_group;
  std::set<std::string> names;
  int static_elements = 0;
  for (const auto& c : m.collision_elements()) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate element name " << c.name;
    const std::string& link = m.link_name(c.link);
    if (c.type != ShapeType::kSphere || link == "torso_2" || link == "pelvis" || link == "base_link") {
      ++static_elements;
      continue;
    }
    const std::string group = link.rfind("arm1_", 0) == 0 ? "arm1" : link.rfind("arm2_", 0) == 0 ? "arm2" : link;
    ++per_group[group];
  }
  EXPECT_EQ(per_group["arm1"], 18);
  EXPECT_EQ(per_group["arm2"], 18);
  EXPECT_EQ(per_group["left_hand"], 37);
  EXPECT_EQ(per_group["right_hand"], 39);
  int total = 0;
  for (const auto& [g, n] : per_group) total += n;
  EXPECT_EQ(total, 112);
  EXPECT_GT(static_elements, 0);
  EXPECT_EQ(m.nq(), 15);  // torso yaw + 2 x 7; the planning model locks the torso
  const auto planning = ModelBuilder<double>(m).lock_joint("torso_yaw", 0.0).build();
  EXPECT_EQ(planning.nq(), 14);
  const auto with_acc = with_acceleration_limits(planning, std::string(MOTIONGEN_MODELS_DIR) + "/centauro/centauro.limits");
  for (int i = 0; i < with_acc.nq(); ++i) EXPECT_TRUE(std::isfinite(with_acc.limits(i).acceleration)) << with_acc.joint_name(i);
}

TEST(Urdf, Ur5eSihHandHasFiveActuatorsAndNamedFingerFrames) {
  const auto m = load_urdf_file(std::string(MOTIONGEN_MODELS_DIR) + "/ur5e_sih/ur5e_sih.urdf");
  EXPECT_EQ(m.nq(), 11);  // 6 arm joints + 5 hand actuators
  int hand_joints = 0, mimics = 0;
  for (int l = 1; l < m.num_links(); ++l) {
    const auto& j = m.joint(l);
    if (j.type == JointType::kFixed) continue;
    if (m.is_ancestor(m.link_index("palm"), l)) ++hand_joints;
    if (j.mimic) {
      ++mimics;
      EXPECT_DOUBLE_EQ(m.multiplier(l), 1.0) << j.name;
      EXPECT_DOUBLE_EQ(m.offset(l), 0.0) << j.name;
    }
  }
  EXPECT_EQ(hand_joints, 11);
  EXPECT_EQ(mimics, 6);
  for (const char* f : {"th", "if", "mf", "rf", "lf"}) {
    EXPECT_TRUE(m.has_frame(std::string(f) + "_tip")) << f;
    EXPECT_TRUE(m.has_frame(std::string(f) + "_middle")) << f;
  }
  EXPECT_NEAR(m.limits(m.joint_index("shoulder_pan_joint")).velocity, M_PI, 1e-12);
  EXPECT_NEAR(m.limits(m.joint_index("elbow_joint")).upper, M_PI, 1e-12);
  EXPECT_DOUBLE_EQ(m.limits(m.joint_index("shoulder_pan_joint")).effort, 150);
  EXPECT_DOUBLE_EQ(m.limits(m.joint_index("wrist_1_joint")).effort, 28);
  EXPECT_NEAR(m.inertia(m.link_index("upper_arm_link")).mass, 8.058, 1e-12);  // UR's official mass
}

TEST(Urdf, AccelerationLimitsFileErrorsNameFileLineAndJoint) {
  const auto m = vendor();
  auto load = [&](const std::string& text) {
    const auto p = write_temp("acc.limits", text);
    return with_acceleration_limits(m, p);
  };
  const auto ok = load("# comment\n\njoint1 5.0  # trailing\njoint2 2.5\n");
  EXPECT_DOUBLE_EQ(ok.limits(0).acceleration, 5.0);
  EXPECT_DOUBLE_EQ(ok.limits(1).acceleration, 2.5);
  EXPECT_THAT([&] { (void)load("joint1 5\nghost 1\n"); }, testing::ThrowsMessage<Error>(HasSubstr(":2: model 'vendor_arm' has no joint 'ghost'")));
  EXPECT_THAT([&] { (void)load("joint1 -1\n"); }, testing::ThrowsMessage<Error>(HasSubstr("must be positive")));
  EXPECT_THAT([&] { (void)load("joint1 fast\n"); }, testing::ThrowsMessage<Error>(HasSubstr("not a number: 'fast'")));
  EXPECT_THAT([&] { (void)load("joint1\n"); }, testing::ThrowsMessage<Error>(HasSubstr("has no acceleration value")));
  EXPECT_THAT([&] { (void)load("joint1 1 2\n"); }, testing::ThrowsMessage<Error>(HasSubstr("unexpected '2'")));
  EXPECT_THAT([&] { (void)load("joint1 1\njoint1 2\n"); }, testing::ThrowsMessage<Error>(HasSubstr("listed twice")));
  EXPECT_THAT([&] { (void)with_acceleration_limits(m, "/nonexistent/x.limits"); },
              testing::ThrowsMessage<Error>(HasSubstr("cannot open acceleration limits file '/nonexistent/x.limits'")));
}

TEST(Urdf, MalformedFilesGiveErrorsNamingTheElement) {
  const std::string good_limit = R"(<limit lower="-1" upper="1" effort="1" velocity="1"/>)";
  auto joint = [](const std::string& type, const std::string& body) {
    return R"(<joint name="j" type=")" + type + R"("><parent link="base"/><child link="tip"/>)" + body + "</joint>";
  };
  // Sanity: the probe itself parses.
  EXPECT_EQ(load_urdf_string(one_joint(joint("revolute", good_limit))).nq(), 1);

  auto expect_error = [](const std::string& xml, const std::string& needle1, const std::string& needle2) {
    try {
      (void)load_urdf_string(xml, {}, "probe.urdf");
      ADD_FAILURE() << "no error for: " << xml;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(needle1)) << xml;
      EXPECT_THAT(e.what(), HasSubstr(needle2)) << xml;
      EXPECT_THAT(e.what(), HasSubstr("probe.urdf"));
    }
  };
  expect_error(one_joint(joint("revolute", R"(<limit lower="-1" upper="1" velocity="1"/>)")), "effort", "URDF parse failed");
  expect_error(one_joint(joint("revolute", R"(<limit lower="-1" upper="1" effort="1"/>)")), "velocity", "URDF parse failed");
  expect_error(one_joint(joint("revolute", "")), "[j]", "limits");
  expect_error(one_joint(joint("floating", "")), "joint 'j' is floating", "fixed-base");
  expect_error(one_joint(joint("planar", good_limit)), "joint 'j' is planar", "not support");
  expect_error(one_joint(joint("revolute", R"(<axis xyz="0 0 0"/>)" + good_limit)), "joint 'j' has a zero axis", "probe");
  expect_error(one_joint(joint("revolute", R"(<mimic joint="ghost"/>)" + good_limit)), "unknown driver joint 'ghost'", "'j'");
  expect_error(R"(<robot name="probe"><link name="base"/><joint name="j" type="fixed"><parent link="base"/><child link="nowhere"/></joint></robot>)",
               "nowhere", "URDF parse failed");
  expect_error("<robot name=\"probe\"><link name=\"base\">", "URDF parse failed", "probe");
  expect_error("not xml at all", "URDF parse failed", "probe");
  EXPECT_THAT([] { (void)load_urdf_file("/nonexistent/robot.urdf"); },
              testing::ThrowsMessage<Error>(HasSubstr("cannot open URDF file '/nonexistent/robot.urdf'")));
}
