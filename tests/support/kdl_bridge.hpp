// Builds KDL chains from a urdfdom model, for cross-checks in tests and benchmarks only.
//
// Debian's kdl_parser pulls in about a hundred ROS packages and its CMake config breaks outside
// ROS, so the conversion is written here. Each URDF joint becomes a KDL segment whose joint
// origin and axis are expressed in the parent link frame; mimic joints become independent KDL
// joints (KDL has no mimic), so callers pass multiplier·q + offset for them.
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>
#include <urdf_model/model.h>

namespace motiongen::test {

inline KDL::Frame to_kdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

inline KDL::RigidBodyInertia to_kdl_inertia(const urdf::Link& link) {
  if (!link.inertial) return KDL::RigidBodyInertia::Zero();
  const auto& I = *link.inertial;
  const KDL::Frame X = to_kdl(I.origin);
  // KDL wants the rotational inertia about the centre of mass in link axes.
  const KDL::RigidBodyInertia in_com(I.mass, KDL::Vector::Zero(),
                                     KDL::RotationalInertia(I.ixx, I.iyy, I.izz, I.ixy, I.ixz, I.iyz));
  return X * in_com;
}

/// Chain from link `base` to link `tip` (base must be an ancestor of tip). `joint_names` receives
/// the names of the chain's moving joints, root to tip.
/// `armature(name)`, when given, is each moving joint's rotor inertia (KDL's Joint inertia).
inline KDL::Chain kdl_chain(const urdf::ModelInterface& model, const std::string& base, const std::string& tip,
                            std::vector<std::string>* joint_names = nullptr,
                            const std::function<double(const std::string&)>& armature = {}) {
  std::vector<urdf::JointConstSharedPtr> path;
  auto link = model.getLink(tip);
  if (!link) throw std::runtime_error("kdl_chain: no link '" + tip + "'");
  while (link->name != base) {
    if (!link->parent_joint) throw std::runtime_error("kdl_chain: '" + base + "' is not an ancestor of '" + tip + "'");
    path.push_back(link->parent_joint);
    link = model.getLink(link->parent_joint->parent_link_name);
  }
  KDL::Chain chain;
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const auto& j = **it;
    const KDL::Frame X_parent_joint = to_kdl(j.parent_to_joint_origin_transform);
    const KDL::Vector axis = X_parent_joint.M * KDL::Vector(j.axis.x, j.axis.y, j.axis.z);
    KDL::Joint kj(j.name + "_fixed", KDL::Joint::Fixed);
    switch (j.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        KDL::Vector a = axis;
        a.Normalize();
        kj = KDL::Joint(j.name, X_parent_joint.p, a, KDL::Joint::RotAxis, 1, 0, armature ? armature(j.name) : 0.0);
        if (joint_names) joint_names->push_back(j.name);
        break;
      }
      case urdf::Joint::PRISMATIC: {
        KDL::Vector a = axis;
        a.Normalize();
        kj = KDL::Joint(j.name, X_parent_joint.p, a, KDL::Joint::TransAxis, 1, 0, armature ? armature(j.name) : 0.0);
        if (joint_names) joint_names->push_back(j.name);
        break;
      }
      default: break;
    }
    chain.addSegment(KDL::Segment(j.child_link_name, kj, X_parent_joint, to_kdl_inertia(*model.getLink(j.child_link_name))));
  }
  return chain;
}

}  // namespace motiongen::test
