// kinematics::Model<S>: the immutable description of a robot as a kinematic tree.
//
// Pinocchio's Model/Data split: the Model holds what never changes (topology, joint placements,
// axes, limits, inertials, collision elements, named frames); kinematics::Data holds every buffer
// an algorithm writes. Models are made by ModelBuilder (model_builder.hpp) — from code, from a URDF
// (urdf.hpp), or from another model (payloads, scaled inertials, locked joints).
//
// Layout. Links are stored in topological order (a parent before its children, link 0 is the
// root), so one forward sweep computes every pose. Each non-root link carries the joint that
// connects it to its parent. Mimic joints are folded into their drivers: the configuration q has
// one entry per independent joint, and every moving joint reads
//     value = multiplier * q[q_index] + offset
// with multiplier 1 and offset 0 for an independent joint. q is ordered depth-first from the root,
// children in the order the builder received them (for URDF: urdfdom's order, alphabetical by
// joint name), so each arm's joints are contiguous and root-to-tip.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "motiongen/core/error.hpp"
#include "motiongen/core/pose.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::kinematics {

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };

inline const char* to_string(JointType t) {
  switch (t) {
    case JointType::kFixed: return "fixed";
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
  }
  return "unknown";
}

/// Mass properties of a link: mass, centre of mass and rotational inertia about the centre of
/// mass, both in the link frame.
template <class S = double>
struct Inertia {
  S mass = S(0);
  Vector3<S> com = Vector3<S>::Zero();
  Matrix3<S> inertia = Matrix3<S>::Zero();

  template <class T>
  Inertia<T> cast() const {
    return Inertia<T>{static_cast<T>(mass), com.template cast<T>(), inertia.template cast<T>()};
  }
};

/// Limits of one joint. Unknown or unbounded entries are +infinity (lower: -infinity); URDF has
/// no acceleration limit, which comes from a side file or the builder.
template <class S = double>
struct JointLimits {
  S lower = -std::numeric_limits<S>::infinity();
  S upper = std::numeric_limits<S>::infinity();
  S velocity = std::numeric_limits<S>::infinity();
  S effort = std::numeric_limits<S>::infinity();
  S acceleration = std::numeric_limits<S>::infinity();

  template <class T>
  JointLimits<T> cast() const {
    return JointLimits<T>{static_cast<T>(lower), static_cast<T>(upper), static_cast<T>(velocity),
                          static_cast<T>(effort), static_cast<T>(acceleration)};
  }
};

/// Viscous damping (N·m·s/rad) and Coulomb friction (N·m) as URDF's <dynamics>, plus what URDF
/// cannot express: rotor inertia (armature, kg·m², reflected to the joint side) and the
/// stiffness of an elastic transmission between motor and link (N·m/rad, 0 = rigid). The rigid
/// algorithms (dynamics.hpp) never read the stiffness; a flexible-joint plant does, with the
/// armature as its motor inertia (DynamicsOptions::armature = false keeps it out of M).
template <class S = double>
struct JointDynamics {
  S damping = S(0);
  S friction = S(0);
  S armature = S(0);
  S stiffness = S(0);

  template <class T>
  JointDynamics<T> cast() const {
    return JointDynamics<T>{static_cast<T>(damping), static_cast<T>(friction), static_cast<T>(armature),
                            static_cast<T>(stiffness)};
  }
};

/// q_this = multiplier * q_driver + offset.
template <class S = double>
struct Mimic {
  std::string driver;
  S multiplier = S(1);
  S offset = S(0);

  template <class T>
  Mimic<T> cast() const {
    return Mimic<T>{driver, static_cast<T>(multiplier), static_cast<T>(offset)};
  }
};

/// The joint between a link and its parent, as given (before folding mimics).
template <class S = double>
struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  Pose<S> origin;                         // X_parent_jointframe
  Vector3<S> axis = Vector3<S>::UnitZ();  // unit, in the joint frame
  JointLimits<S> limits;
  JointDynamics<S> dynamics;
  std::optional<Mimic<S>> mimic;

  template <class T>
  Joint<T> cast() const {
    Joint<T> j;
    j.name = name;
    j.type = type;
    j.origin = origin.template cast<T>();
    j.axis = axis.template cast<T>();
    j.limits = limits.template cast<T>();
    j.dynamics = dynamics.template cast<T>();
    if (mimic) j.mimic = mimic->template cast<T>();
    return j;
  }
};

enum class ShapeType { kSphere, kBox, kCylinder, kMesh };

inline const char* to_string(ShapeType t) {
  switch (t) {
    case ShapeType::kSphere: return "sphere";
    case ShapeType::kBox: return "box";
    case ShapeType::kCylinder: return "cylinder";
    case ShapeType::kMesh: return "mesh";
  }
  return "unknown";
}

/// One <collision> element as plain data. Sphere elements form the planner's sphere model; the
/// others feed exact checks. `size`: sphere (radius, 0, 0); box full extents (x, y, z); cylinder
/// (radius, length, 0) along the local z axis; mesh: scale per axis, with `mesh_uri` as written in
/// the file (resolved only when the mesh is read: mesh.hpp).
template <class S = double>
struct CollisionElement {
  std::string name;  // the element's name, or "<link>_<k>" when the file gives none
  int link = 0;
  ShapeType type = ShapeType::kSphere;
  Vector3<S> size = Vector3<S>::Zero();
  Pose<S> origin;  // X_link_element
  std::string mesh_uri;

  S radius() const { return size.x(); }

  template <class T>
  CollisionElement<T> cast() const {
    return CollisionElement<T>{name, link, type, size.template cast<T>(), origin.template cast<T>(), mesh_uri};
  }
};

/// A named frame rigidly attached to a link. Every link is also a frame (same index, identity).
template <class S = double>
struct Frame {
  std::string name;
  int link = 0;
  Pose<S> placement;  // X_link_frame

  template <class T>
  Frame<T> cast() const {
    return Frame<T>{name, link, placement.template cast<T>()};
  }
};

/// One link's share of the FK sweep, stored contiguously for the hot loops (FK, Jacobians,
/// dynamics): what the Model's checked accessors give, without the checks.
template <class S = double>
struct KinematicStep {
  Matrix3<S> R_origin = Matrix3<S>::Identity();  // joint origin: X_parent_jointframe
  Vector3<S> p_origin = Vector3<S>::Zero();
  Vector3<S> axis = Vector3<S>::UnitZ();
  S multiplier = S(1), offset = S(0);
  int parent = -1;
  int q_index = -1;    // -1: fixed
  int axis_kind = 3;   // 0/1/2: +x/+y/+z, 3: general
  bool prismatic = false;

  template <class T>
  KinematicStep<T> cast() const {
    KinematicStep<T> st;
    st.R_origin = R_origin.template cast<T>();
    st.p_origin = p_origin.template cast<T>();
    st.axis = axis.template cast<T>();
    st.multiplier = static_cast<T>(multiplier);
    st.offset = static_cast<T>(offset);
    st.parent = parent;
    st.q_index = q_index;
    st.axis_kind = axis_kind;
    st.prismatic = prismatic;
    return st;
  }
};

template <class S = double>
class ModelBuilder;

template <class S = double>
class Model {
 public:
  using Scalar = S;

  const std::string& name() const { return name_; }

  /// Number of independent joints: the size of q.
  int nq() const { return static_cast<int>(q_links_.size()); }
  int num_links() const { return static_cast<int>(link_names_.size()); }
  int num_frames() const { return static_cast<int>(frames_.size()); }

  // ---- links ------------------------------------------------------------------------------
  const std::string& link_name(int link) const { return link_names_[checked_link(link)]; }
  int parent(int link) const { return parent_[checked_link(link)]; }
  /// The joint connecting `link` to its parent (the root's is a fixed placeholder).
  const Joint<S>& joint(int link) const { return joints_[checked_link(link)]; }
  const Inertia<S>& inertia(int link) const { return inertias_[checked_link(link)]; }
  /// Index into q read by the link's joint, -1 for fixed joints (and the root).
  int q_index(int link) const { return q_index_[checked_link(link)]; }
  /// Folded mimic coefficients of the link's joint (1 and 0 when independent).
  S multiplier(int link) const { return multiplier_[checked_link(link)]; }
  S offset(int link) const { return offset_[checked_link(link)]; }
  int link_index(const std::string& name) const { return find(link_names_, name, "link"); }
  bool has_link(const std::string& name) const { return contains(link_names_, name); }
  /// Children in storage order.
  std::vector<int> children(int link) const {
    std::vector<int> out;
    for (int i = link + 1; i < num_links(); ++i)
      if (parent_[i] == link) out.push_back(i);
    return out;
  }
  /// True when `ancestor` lies on the path from the root to `link` (a link is its own ancestor).
  bool is_ancestor(int ancestor, int link) const {
    for (int k = checked_link(link); k >= 0; k = parent_[k])
      if (k == ancestor) return true;
    return false;
  }

  // ---- independent joints (entries of q) -------------------------------------------------
  /// Name of q entry i.
  const std::string& joint_name(int i) const { return joints_[q_links_[checked_q(i)]].name; }
  /// The link whose parent joint is q entry i.
  int joint_link(int i) const { return q_links_[checked_q(i)]; }
  const JointLimits<S>& limits(int i) const { return joints_[q_links_[checked_q(i)]].limits; }
  JointType joint_type(int i) const { return joints_[q_links_[checked_q(i)]].type; }
  /// q index of an independent joint by name (a mimic or fixed joint name is an error).
  int joint_index(const std::string& name) const {
    for (int i = 0; i < nq(); ++i)
      if (joints_[q_links_[i]].name == name) return i;
    for (const auto& j : joints_)
      if (j.name == name)
        fail("model '", name_, "': joint '", name, "' is ", j.mimic ? "a mimic" : to_string(j.type),
             " joint, not an entry of q");
    fail("model '", name_, "': no joint named '", name, "'");
  }
  bool has_joint(const std::string& name) const {
    for (const auto& j : joints_)
      if (j.name == name) return true;
    return false;
  }
  /// Lower, upper, velocity, effort and acceleration limits as vectors over q.
  VectorX<S> lower_limits() const { return limit_vector(&JointLimits<S>::lower); }
  VectorX<S> upper_limits() const { return limit_vector(&JointLimits<S>::upper); }
  VectorX<S> velocity_limits() const { return limit_vector(&JointLimits<S>::velocity); }
  VectorX<S> effort_limits() const { return limit_vector(&JointLimits<S>::effort); }
  VectorX<S> acceleration_limits() const { return limit_vector(&JointLimits<S>::acceleration); }
  /// Transmission stiffness of each independent joint (N·m/rad; 0 = rigid), as a vector over q.
  VectorX<S> joint_stiffness() const {
    VectorX<S> k(nq());
    for (int i = 0; i < nq(); ++i) k(i) = joints_[q_links_[i]].dynamics.stiffness;
    return k;
  }
  /// Middle of each joint's range (0 for unbounded joints).
  VectorX<S> neutral_configuration() const {
    VectorX<S> q(nq());
    for (int i = 0; i < nq(); ++i) {
      const auto& l = limits(i);
      q(i) = (std::isfinite(l.lower) && std::isfinite(l.upper)) ? (l.lower + l.upper) / S(2) : S(0);
    }
    return q;
  }

  // ---- frames ------------------------------------------------------------------------------
  const Frame<S>& frame(int f) const {
    check(f >= 0 && f < num_frames(), "model '", name_, "': frame index ", f, " out of range [0, ",
          num_frames(), ")");
    return frames_[f];
  }
  int frame_index(const std::string& name) const {
    for (int f = 0; f < num_frames(); ++f)
      if (frames_[f].name == name) return f;
    fail("model '", name_, "': no frame named '", name, "' (links are frames too)");
  }
  /// Every frame (links first, then the named extra frames), unchecked access for hot loops.
  const std::vector<Frame<S>>& frames() const { return frames_; }
  bool has_frame(const std::string& name) const {
    for (const auto& f : frames_)
      if (f.name == name) return true;
    return false;
  }

  // ---- collision elements and files ----------------------------------------------------------
  const std::vector<CollisionElement<S>>& collision_elements() const { return collisions_; }
  /// Folder against which relative mesh paths are resolved (the URDF's folder, if any).
  const std::string& source_directory() const { return source_directory_; }
  /// Package roots given at load time, used for package:// URIs.
  const std::vector<std::string>& package_paths() const { return package_paths_; }

  /// Gravitational acceleration in the root frame (default (0, 0, -9.81) m/s²).
  const Vector3<S>& gravity() const { return gravity_; }
  /// True when some joint mimics another (ABA does not apply; forward_dynamics uses CRBA).
  bool has_mimic_joints() const {
    for (const auto& j : joints_)
      if (j.mimic && j.type != JointType::kFixed) return true;
    return false;
  }

  /// Total mass of all links.
  S total_mass() const {
    S m = S(0);
    for (const auto& in : inertias_) m += in.mass;
    return m;
  }

  // Axis classification used by the FK inner loop: 0/1/2 = +x/+y/+z, 3 = general.
  int axis_kind(int link) const { return axis_kind_[checked_link(link)]; }

  /// Per-link data of the FK sweep, in link order (index 0 is the root).
  const std::vector<KinematicStep<S>>& steps() const { return steps_; }

  /// The same model in scalar T (as Pinocchio's Model::cast): every number converted — joint
  /// placements, axes, limits, dynamics (damping, friction, armature, stiffness), mimic
  /// coefficients, inertials, frames, collision elements, gravity and the FK steps; names,
  /// topology, q layout and file search paths kept. E.g. a Model<float> from load_urdf_file's
  /// Model<double> for float FK and dynamics.
  template <class T>
  Model<T> cast() const {
    Model<T> m;
    m.name_ = name_;
    m.link_names_ = link_names_;
    m.parent_ = parent_;
    m.joints_.reserve(joints_.size());
    for (const auto& j : joints_) m.joints_.push_back(j.template cast<T>());
    m.inertias_.reserve(inertias_.size());
    for (const auto& in : inertias_) m.inertias_.push_back(in.template cast<T>());
    m.q_index_ = q_index_;
    for (S x : multiplier_) m.multiplier_.push_back(static_cast<T>(x));
    for (S x : offset_) m.offset_.push_back(static_cast<T>(x));
    m.axis_kind_ = axis_kind_;
    m.q_links_ = q_links_;
    m.frames_.reserve(frames_.size());
    for (const auto& f : frames_) m.frames_.push_back(f.template cast<T>());
    m.steps_.reserve(steps_.size());
    for (const auto& st : steps_) m.steps_.push_back(st.template cast<T>());
    m.collisions_.reserve(collisions_.size());
    for (const auto& c : collisions_) m.collisions_.push_back(c.template cast<T>());
    m.source_directory_ = source_directory_;
    m.package_paths_ = package_paths_;
    m.gravity_ = gravity_.template cast<T>();
    return m;
  }

 private:
  friend class ModelBuilder<S>;
  template <class>
  friend class Model;

  int checked_link(int link) const {
    check(link >= 0 && link < num_links(), "model '", name_, "': link index ", link,
          " out of range [0, ", num_links(), ")");
    return link;
  }
  int checked_q(int i) const {
    check(i >= 0 && i < nq(), "model '", name_, "': joint index ", i, " out of range [0, ", nq(), ")");
    return i;
  }
  static bool contains(const std::vector<std::string>& v, const std::string& s) {
    for (const auto& x : v)
      if (x == s) return true;
    return false;
  }
  int find(const std::vector<std::string>& v, const std::string& s, const char* what) const {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i] == s) return static_cast<int>(i);
    fail("model '", name_, "': no ", what, " named '", s, "'");
  }
  VectorX<S> limit_vector(S JointLimits<S>::*member) const {
    VectorX<S> v(nq());
    for (int i = 0; i < nq(); ++i) v(i) = joints_[q_links_[i]].limits.*member;
    return v;
  }

  std::string name_;
  std::vector<std::string> link_names_;
  std::vector<int> parent_;
  std::vector<Joint<S>> joints_;  // per link
  std::vector<Inertia<S>> inertias_;
  std::vector<int> q_index_;  // per link
  std::vector<S> multiplier_, offset_;
  std::vector<int> axis_kind_;
  std::vector<int> q_links_;  // per q entry
  std::vector<Frame<S>> frames_;
  std::vector<KinematicStep<S>> steps_;
  std::vector<CollisionElement<S>> collisions_;
  std::string source_directory_;
  std::vector<std::string> package_paths_;
  Vector3<S> gravity_ = Vector3<S>(S(0), S(0), S(-9.81));
};

}  // namespace motiongen::kinematics
