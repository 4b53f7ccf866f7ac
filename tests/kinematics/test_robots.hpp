// Hand-built robots for the kinematics tests: a planar two-link arm with a closed-form FK, and a
// branching tree with every joint kind, mimic joints and general (non-coordinate) axes.
#pragma once

#include <cmath>
#include <string>

#include "motiongen/kinematics/model_builder.hpp"

namespace motiongen::test {

/// A third-party-style URDF package (tests/data/vendor_robot): package:// meshes, its own folder layout.
inline const std::string kVendorArmUrdf = std::string(MOTIONGEN_TEST_DATA_DIR) + "/vendor_robot/urdf/vendor_arm.urdf";

/// R = Rz(yaw) Ry(pitch) Rx(roll), URDF's rpy, written here independently of core/so3.hpp.
inline Matrix3<double> rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

inline kinematics::Joint<double> revolute(const std::string& name, Vector3<double> xyz, Vector3<double> axis,
                                          double lo = -3, double hi = 3) {
  kinematics::Joint<double> j;
  j.name = name;
  j.type = kinematics::JointType::kRevolute;
  j.origin.p = xyz;
  j.axis = axis;
  j.limits.lower = lo;
  j.limits.upper = hi;
  j.limits.velocity = 2;
  j.limits.effort = 10;
  return j;
}

/// Planar arm in the x-y plane: link lengths l1, l2, joints about z. Tip frame "tip".
inline kinematics::Model<double> planar_two_link(double l1 = 0.5, double l2 = 0.3) {
  kinematics::ModelBuilder<double> b("planar2");
  b.add_link("base").add_link("link1").add_link("link2");
  b.add_joint(revolute("j1", {0, 0, 0}, {0, 0, 1}), "base", "link1");
  b.add_joint(revolute("j2", {l1, 0, 0}, {0, 0, 1}), "link1", "link2");
  b.add_frame("tip", "link2", Pose<double>{Matrix3<double>::Identity(), {l2, 0, 0}});
  return b.build();
}

/// Tree: base -> a (revolute z) -> b (revolute, general axis, rotated origin) -> c (prismatic)
/// -> tool; and a second branch base -> d (continuous x) -> e (mimic of b: 0.5 q_b + 0.1)
/// -> f (mimic of e, i.e. a mimic chain: -2 q_e + 0.2) plus a fixed link.
inline kinematics::Model<double> branching_tree() {
  using kinematics::JointType;
  kinematics::ModelBuilder<double> b("tree");
  for (const char* n : {"base", "a", "b", "c", "tool", "d", "e", "f", "g"}) {
    kinematics::Inertia<double> in;
    in.mass = 1.0;
    in.com = {0.01, 0.02, 0.03};
    in.inertia = Matrix3<double>::Identity() * 0.01;
    b.add_link(n, in);
  }
  b.add_joint(revolute("ja", {0, 0, 0.2}, {0, 0, 1}), "base", "a");
  auto jb = revolute("jb", {0.1, 0.05, 0.3}, {1, 2, 3}, -2, 2);
  jb.origin.R = rpy(0.3, -0.2, 0.7);
  b.add_joint(jb, "a", "b");
  auto jc = revolute("jc", {0.0, 0.2, 0.1}, {0, 1, 1}, -0.2, 0.4);
  jc.type = JointType::kPrismatic;
  b.add_joint(jc, "b", "c");
  kinematics::Joint<double> fixed;
  fixed.name = "jtool";
  fixed.origin.p = {0.05, 0, 0.1};
  fixed.origin.R = rpy(0.0, 1.0, 0.0);
  b.add_joint(fixed, "c", "tool");
  auto jd = revolute("jd", {0, -0.3, 0.1}, {1, 0, 0});
  jd.type = JointType::kContinuous;
  b.add_joint(jd, "base", "d");
  auto je = revolute("je", {0.2, 0, 0}, {0, 1, 0});
  je.mimic = kinematics::Mimic<double>{"jb", 0.5, 0.1};
  b.add_joint(je, "d", "e");
  auto jf = revolute("jf", {0.1, 0.1, 0}, {0, 0, -1});
  jf.mimic = kinematics::Mimic<double>{"je", -2.0, 0.2};
  b.add_joint(jf, "e", "f");
  kinematics::Joint<double> fixed2;
  fixed2.name = "jg";
  fixed2.origin.p = {0, 0, 0.15};
  b.add_joint(fixed2, "f", "g");
  b.add_frame("tool_tip", "tool", Pose<double>{rpy(0.1, 0.2, 0.3), {0.02, 0.03, 0.04}});
  b.add_frame("g_point", "g", Pose<double>{Matrix3<double>::Identity(), {0.05, 0, 0}});
  return b.build();
}

}  // namespace motiongen::test
