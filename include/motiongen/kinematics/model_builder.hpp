// ModelBuilder<S>: the one way to make a kinematics::Model — from code, from a URDF (urdf.hpp
// feeds it), or from an existing model to derive a variant: a payload on a link, scaled
// inertials, joints locked into a reduced model, extra named frames, acceleration limits.
//
// build() validates the whole description and names what is wrong: duplicate names, unknown
// parents or children, several roots, cycles, zero axes, negative or non-finite joint dynamics,
// mimic joints whose driver is missing, fixed or itself part of a mimic cycle. Mimic chains are
// folded into the independent driver (q_c = m_c (m_b q_a + o_b) + o_c).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "motiongen/kinematics/model.hpp"

namespace motiongen::kinematics {

template <class S>
class ModelBuilder {
 public:
  explicit ModelBuilder(std::string name = "robot") : name_(std::move(name)) {}

  /// Starts from an existing model, so that variants can be derived from it.
  explicit ModelBuilder(const Model<S>& model) : name_(model.name_), gravity_(model.gravity_) {
    source_directory_ = model.source_directory_;
    package_paths_ = model.package_paths_;
    for (int i = 0; i < model.num_links(); ++i) {
      links_.push_back({model.link_names_[i], model.inertias_[i]});
      if (i > 0)
        joints_.push_back({model.joints_[i], model.link_names_[model.parent_[i]], model.link_names_[i]});
    }
    for (int f = model.num_links(); f < model.num_frames(); ++f) {
      const auto& fr = model.frames_[f];
      frames_.push_back({fr.name, model.link_names_[fr.link], fr.placement});
    }
    for (const auto& c : model.collisions_) collisions_.push_back({c, model.link_names_[c.link]});
  }

  ModelBuilder& set_name(std::string name) {
    name_ = std::move(name);
    return *this;
  }

  /// Where relative mesh paths and package:// URIs are resolved later (mesh.hpp).
  ModelBuilder& set_mesh_search(std::string source_directory, std::vector<std::string> package_paths) {
    source_directory_ = std::move(source_directory);
    package_paths_ = std::move(package_paths);
    return *this;
  }

  /// Gravitational acceleration in the root frame, m/s².
  ModelBuilder& set_gravity(const Vector3<S>& g) {
    check_finite(g, "set_gravity: g");
    gravity_ = g;
    return *this;
  }

  /// Viscous damping (N·m·s/rad) and Coulomb friction (N·m) of a joint, replacing URDF's values.
  ModelBuilder& set_friction(const std::string& joint_name, S damping, S coulomb) {
    check(damping >= S(0) && coulomb >= S(0) && std::isfinite(damping) && std::isfinite(coulomb),
          "model '", name_, "': damping and Coulomb friction of joint '", joint_name, "' must be >= 0, got ",
          damping, " and ", coulomb);
    auto& d = joint_spec(joint_name).joint.dynamics;
    d.damping = damping;
    d.friction = coulomb;
    return *this;
  }

  /// Removes every joint's damping and friction (e.g. to compare with a frictionless peer).
  ModelBuilder& clear_friction() {
    for (auto& j : joints_) j.joint.dynamics.damping = j.joint.dynamics.friction = S(0);
    return *this;
  }

  ModelBuilder& add_link(const std::string& name, const Inertia<S>& inertia = {}) {
    check(!name.empty(), "model '", name_, "': a link needs a name");
    check(inertia.mass >= S(0) && std::isfinite(inertia.mass), "model '", name_, "': link '", name,
          "' has invalid mass ", inertia.mass);
    links_.push_back({name, inertia});
    return *this;
  }

  /// Adds `joint` connecting `parent` (link name) to `child` (link name).
  ModelBuilder& add_joint(const Joint<S>& joint, const std::string& parent, const std::string& child) {
    check(!joint.name.empty(), "model '", name_, "': the joint from '", parent, "' to '", child,
          "' needs a name");
    joints_.push_back({joint, parent, child});
    return *this;
  }

  ModelBuilder& add_collision(const std::string& link, CollisionElement<S> element) {
    collisions_.push_back({std::move(element), link});
    return *this;
  }

  ModelBuilder& add_frame(const std::string& name, const std::string& link, const Pose<S>& placement = {}) {
    frames_.push_back({name, link, placement});
    return *this;
  }

  ModelBuilder& set_acceleration_limit(const std::string& joint_name, S value) {
    check(value > S(0) && !std::isnan(value), "model '", name_, "': acceleration limit of joint '",
          joint_name, "' must be positive, got ", value);
    joint_spec(joint_name).joint.limits.acceleration = value;
    return *this;
  }

  /// Rotor inertia reflected to the joint (kg·m², or kg for a prismatic joint).
  ModelBuilder& set_armature(const std::string& joint_name, S value) {
    check(value >= S(0) && std::isfinite(value), "model '", name_, "': armature of joint '", joint_name,
          "' must be >= 0, got ", value);
    joint_spec(joint_name).joint.dynamics.armature = value;
    return *this;
  }

  /// Stiffness of the joint's elastic transmission (N·m/rad, or N/m for a prismatic joint), for
  /// a flexible-joint plant; 0 (the default) is a rigid joint.
  ModelBuilder& set_stiffness(const std::string& joint_name, S value) {
    check(value >= S(0) && std::isfinite(value), "model '", name_, "': stiffness of joint '", joint_name,
          "' must be >= 0 and finite, got ", value);
    auto& j = joint_spec(joint_name).joint;
    check(j.type != JointType::kFixed, "model '", name_, "': joint '", joint_name,
          "' is fixed and cannot have a stiffness");
    j.dynamics.stiffness = value;
    return *this;
  }

  /// Rigidly attaches a point-like or extended payload to `link`: masses add, the centre of mass
  /// moves to the combined one, inertias combine by the parallel-axis theorem. `com` and
  /// `inertia` (about the payload's own centre of mass) are in the link frame.
  ModelBuilder& add_payload(const std::string& link, S mass, const Vector3<S>& com,
                            const Matrix3<S>& inertia = Matrix3<S>::Zero()) {
    check(mass > S(0) && std::isfinite(mass), "model '", name_, "': payload mass on link '", link,
          "' must be positive, got ", mass);
    check_finite(com, "payload centre of mass");
    check_finite(inertia, "payload inertia");
    auto& in = link_spec(link).inertia;
    const S total = in.mass + mass;
    const Vector3<S> c = (in.mass * in.com + mass * com) / total;
    auto shifted = [](const Matrix3<S>& I, S m, const Vector3<S>& d) -> Matrix3<S> {
      return I + m * (d.squaredNorm() * Matrix3<S>::Identity() - d * d.transpose());
    };
    in.inertia = shifted(in.inertia, in.mass, in.com - c) + shifted(inertia, mass, com - c);
    in.mass = total;
    in.com = c;
    return *this;
  }

  /// Scales every link's mass and inertia by `factor` (a heavier or lighter copy of the robot).
  ModelBuilder& scale_inertials(S factor) {
    check(factor > S(0) && std::isfinite(factor), "scale_inertials: factor must be positive, got ", factor);
    for (auto& l : links_) {
      l.inertia.mass *= factor;
      l.inertia.inertia *= factor;
    }
    return *this;
  }

  /// Scales one link's mass and inertia by `factor` (its centre of mass stays): a model with
  /// per-link mass errors, such as a controller's imperfect internal model.
  ModelBuilder& scale_link_inertial(const std::string& link, S factor) {
    check(factor > S(0) && std::isfinite(factor), "scale_link_inertial: factor for link '", link,
          "' must be positive, got ", factor);
    auto& in = link_spec(link).inertia;
    in.mass *= factor;
    in.inertia *= factor;
    return *this;
  }

  /// Locks an independent joint at `value`: it becomes fixed, its motion folded into its origin.
  /// Joints that mimic it are locked at their mimic values. A value outside the joint's limits is
  /// an error (nothing is clamped silently).
  ModelBuilder& lock_joint(const std::string& joint_name, S value) {
    auto& spec = joint_spec(joint_name);
    Joint<S>& j = spec.joint;
    check(j.type != JointType::kFixed, "lock_joint: joint '", joint_name, "' is already fixed");
    check(!j.mimic, "lock_joint: joint '", joint_name, "' mimics '", j.mimic ? j.mimic->driver : "",
          "'; lock its driver instead");
    check(std::isfinite(value), "lock_joint: value for joint '", joint_name, "' is ", value);
    if (j.type != JointType::kContinuous)
      check(value >= j.limits.lower && value <= j.limits.upper, "lock_joint: value ", value, " for joint '",
            joint_name, "' is outside its limits [", j.limits.lower, ", ", j.limits.upper, "]");
    lock_spec(spec, value);
    return *this;
  }

  /// Locks several joints: {name, value} pairs.
  ModelBuilder& lock_joints(const std::vector<std::pair<std::string, S>>& values) {
    for (const auto& [n, v] : values) lock_joint(n, v);
    return *this;
  }

  Model<S> build() const;

 private:
  struct LinkSpec {
    std::string name;
    Inertia<S> inertia;
  };
  struct JointSpec {
    Joint<S> joint;
    std::string parent, child;
  };
  struct FrameSpec {
    std::string name, link;
    Pose<S> placement;
  };
  struct CollisionSpec {
    CollisionElement<S> element;
    std::string link;
  };

  LinkSpec& link_spec(const std::string& name) {
    for (auto& l : links_)
      if (l.name == name) return l;
    fail("model '", name_, "': no link named '", name, "'");
  }
  JointSpec& joint_spec(const std::string& name) {
    for (auto& j : joints_)
      if (j.joint.name == name) return j;
    fail("model '", name_, "': no joint named '", name, "'");
  }

  static Pose<S> joint_motion(const Joint<S>& j, S value) {
    Pose<S> X;
    if (j.type == JointType::kPrismatic)
      X.p = j.axis.normalized() * value;
    else if (j.type != JointType::kFixed)
      X.R = Eigen::AngleAxis<S>(value, j.axis.normalized()).toRotationMatrix();
    return X;
  }

  void lock_spec(JointSpec& spec, S value) {
    const std::string name = spec.joint.name;
    spec.joint.origin = spec.joint.origin * joint_motion(spec.joint, value);
    spec.joint.type = JointType::kFixed;
    spec.joint.mimic.reset();
    for (auto& other : joints_)
      if (other.joint.mimic && other.joint.mimic->driver == name)
        lock_spec(other, other.joint.mimic->multiplier * value + other.joint.mimic->offset);
  }

  std::string name_;
  std::vector<LinkSpec> links_;
  std::vector<JointSpec> joints_;
  std::vector<FrameSpec> frames_;
  std::vector<CollisionSpec> collisions_;
  std::string source_directory_;
  std::vector<std::string> package_paths_;
  Vector3<S> gravity_ = Vector3<S>(S(0), S(0), S(-9.81));
};

template <class S>
Model<S> ModelBuilder<S>::build() const {
  const std::string& m = name_;
  check(!links_.empty(), "model '", m, "': no links");

  std::unordered_map<std::string, int> link_of;  // name -> builder index
  for (std::size_t i = 0; i < links_.size(); ++i)
    check(link_of.emplace(links_[i].name, static_cast<int>(i)).second, "model '", m, "': duplicate link '",
          links_[i].name, "'");
  std::unordered_map<std::string, int> joint_of;
  std::vector<int> parent_joint(links_.size(), -1);
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    const auto& js = joints_[k];
    check(joint_of.emplace(js.joint.name, static_cast<int>(k)).second, "model '", m, "': duplicate joint '",
          js.joint.name, "'");
    check(link_of.count(js.parent) == 1, "model '", m, "': joint '", js.joint.name, "' has unknown parent link '",
          js.parent, "'");
    check(link_of.count(js.child) == 1, "model '", m, "': joint '", js.joint.name, "' has unknown child link '",
          js.child, "'");
    check(js.parent != js.child, "model '", m, "': joint '", js.joint.name, "' connects link '", js.parent,
          "' to itself");
    int& pj = parent_joint[link_of[js.child]];
    check(pj < 0, "model '", m, "': link '", js.child, "' is the child of two joints, '",
          pj >= 0 ? joints_[pj].joint.name : "", "' and '", js.joint.name, "'");
    pj = static_cast<int>(k);
    check_finite(js.joint.origin.p, "joint '" + js.joint.name + "' origin");
    check_finite(js.joint.origin.R, "joint '" + js.joint.name + "' origin rotation");
    if (js.joint.type != JointType::kFixed) {
      check_finite(js.joint.axis, "joint '" + js.joint.name + "' axis");
      check(js.joint.axis.norm() > S(1e-12), "model '", m, "': joint '", js.joint.name, "' has a zero axis");
    }
    const JointDynamics<S>& dyn = js.joint.dynamics;
    for (const auto& [value, what] : {std::pair{dyn.damping, "damping"}, std::pair{dyn.friction, "Coulomb friction"},
                                      std::pair{dyn.armature, "armature"}, std::pair{dyn.stiffness, "stiffness"}})
      check(value >= S(0) && std::isfinite(value), "model '", m, "': joint '", js.joint.name, "' has ", what, " ",
            value, "; it must be >= 0 and finite");
    if (js.joint.type == JointType::kRevolute || js.joint.type == JointType::kPrismatic)
      check(js.joint.limits.lower <= js.joint.limits.upper, "model '", m, "': joint '", js.joint.name,
            "' has lower limit ", js.joint.limits.lower, " above upper limit ", js.joint.limits.upper);
  }

  // Exactly one root; then a depth-first order from it (children in insertion order).
  std::vector<int> roots;
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (parent_joint[i] < 0) roots.push_back(static_cast<int>(i));
  if (roots.size() != 1) {
    std::string names;
    for (int r : roots) names += (names.empty() ? "'" : ", '") + links_[r].name + "'";
    fail("model '", m, "': expected exactly one root link, found ", roots.size(),
         roots.empty() ? " (the joints form a cycle)" : ": ", names);
  }
  std::vector<std::vector<int>> child_joints(links_.size());
  for (std::size_t k = 0; k < joints_.size(); ++k) child_joints[link_of[joints_[k].parent]].push_back(static_cast<int>(k));
  std::vector<int> order;  // builder link indices in DFS preorder
  std::vector<int> stack{roots[0]};
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    order.push_back(l);
    const auto& cj = child_joints[l];
    for (auto it = cj.rbegin(); it != cj.rend(); ++it) stack.push_back(link_of[joints_[*it].child]);
  }
  if (order.size() != links_.size()) {
    for (std::size_t i = 0; i < links_.size(); ++i)
      if (std::find(order.begin(), order.end(), static_cast<int>(i)) == order.end())
        fail("model '", m, "': link '", links_[i].name, "' is not connected to the root '", links_[roots[0]].name,
             "' (cycle or disconnected part)");
  }

  Model<S> model;
  model.name_ = name_;
  model.source_directory_ = source_directory_;
  model.package_paths_ = package_paths_;
  model.gravity_ = gravity_;
  const int n = static_cast<int>(order.size());
  std::vector<int> new_index(links_.size());
  for (int i = 0; i < n; ++i) new_index[order[i]] = i;
  model.link_names_.resize(n);
  model.parent_.assign(n, -1);
  model.joints_.resize(n);
  model.inertias_.resize(n);
  model.q_index_.assign(n, -1);
  model.multiplier_.assign(n, S(1));
  model.offset_.assign(n, S(0));
  model.axis_kind_.assign(n, 3);
  for (int i = 0; i < n; ++i) {
    const auto& ls = links_[order[i]];
    model.link_names_[i] = ls.name;
    model.inertias_[i] = ls.inertia;
    const int pj = parent_joint[order[i]];
    if (pj < 0) {
      model.joints_[i].name = "<root>";
      continue;
    }
    model.parent_[i] = new_index[link_of[joints_[pj].parent]];
    Joint<S> j = joints_[pj].joint;
    if (j.type != JointType::kFixed) j.axis.normalize();
    if (j.type == JointType::kContinuous) {
      j.limits.lower = -std::numeric_limits<S>::infinity();
      j.limits.upper = std::numeric_limits<S>::infinity();
    }
    model.joints_[i] = j;
    for (int a = 0; a < 3; ++a)
      if (j.axis == Vector3<S>::Unit(a)) model.axis_kind_[i] = a;
  }

  // Independent joints get q indices in DFS order.
  for (int i = 1; i < n; ++i) {
    const auto& j = model.joints_[i];
    if (j.type != JointType::kFixed && !j.mimic) {
      model.q_index_[i] = static_cast<int>(model.q_links_.size());
      model.q_links_.push_back(i);
    }
  }
  // Mimic joints fold into their (transitive) independent driver.
  auto link_of_joint = [&](const std::string& jn) -> int {
    for (int i = 1; i < n; ++i)
      if (model.joints_[i].name == jn) return i;
    return -1;
  };
  for (int i = 1; i < n; ++i) {
    const auto& j = model.joints_[i];
    if (j.type == JointType::kFixed || !j.mimic) continue;
    S mult = S(1), off = S(0);
    int cur = i;
    for (int depth = 0;; ++depth) {
      check(depth <= n, "model '", m, "': mimic joints form a cycle through joint '", j.name, "'");
      const auto& mim = *model.joints_[cur].mimic;
      const int drv = link_of_joint(mim.driver);
      check(drv >= 0, "model '", m, "': mimic joint '", model.joints_[cur].name, "' names unknown driver joint '",
            mim.driver, "'");
      check(model.joints_[drv].type != JointType::kFixed, "model '", m, "': mimic joint '",
            model.joints_[cur].name, "' has fixed driver joint '", mim.driver, "'");
      check(std::isfinite(mim.multiplier) && std::isfinite(mim.offset), "model '", m, "': mimic joint '",
            model.joints_[cur].name, "' has a non-finite multiplier or offset");
      off = mult * mim.offset + off;
      mult = mult * mim.multiplier;
      cur = drv;
      if (!model.joints_[cur].mimic) break;
    }
    model.q_index_[i] = model.q_index_[cur];
    model.multiplier_[i] = mult;
    model.offset_[i] = off;
  }

  model.steps_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto& st = model.steps_[static_cast<std::size_t>(i)];
    const auto& j = model.joints_[i];
    st.R_origin = j.origin.R;
    st.p_origin = j.origin.p;
    st.axis = j.axis;
    st.multiplier = model.multiplier_[i];
    st.offset = model.offset_[i];
    st.parent = model.parent_[i];
    st.q_index = model.q_index_[i];
    st.axis_kind = model.axis_kind_[i];
    st.prismatic = j.type == JointType::kPrismatic;
  }

  // Frames: every link first (same index), then the named extra frames.
  for (int i = 0; i < n; ++i) model.frames_.push_back({model.link_names_[i], i, Pose<S>{}});
  for (const auto& fs : frames_) {
    check(!fs.name.empty(), "model '", m, "': a frame needs a name");
    check(link_of.count(fs.link) == 1, "model '", m, "': frame '", fs.name, "' is attached to unknown link '",
          fs.link, "'");
    for (const auto& f : model.frames_)
      check(f.name != fs.name, "model '", m, "': frame name '", fs.name, "' is used twice (links are frames too)");
    model.frames_.push_back({fs.name, new_index[link_of[fs.link]], fs.placement});
  }

  for (const auto& cs : collisions_) {
    check(link_of.count(cs.link) == 1, "model '", m, "': collision element '", cs.element.name,
          "' is attached to unknown link '", cs.link, "'");
    CollisionElement<S> e = cs.element;
    e.link = new_index[link_of[cs.link]];
    check_finite(e.size, "collision element '" + e.name + "' size");
    if (e.type == ShapeType::kSphere)
      check(e.size.x() > S(0), "model '", m, "': sphere '", e.name, "' on link '", cs.link,
            "' needs a positive radius, got ", e.size.x());
    if (e.type == ShapeType::kMesh)
      check(!e.mesh_uri.empty(), "model '", m, "': mesh element '", e.name, "' on link '", cs.link,
            "' has no file name");
    model.collisions_.push_back(std::move(e));
  }
  // Keep collision elements grouped by link in link order (stable within a link).
  std::stable_sort(model.collisions_.begin(), model.collisions_.end(),
                   [](const auto& a, const auto& b) { return a.link < b.link; });
  return model;
}

/// The path from link `base` to link `tip` as a model of its own, rooted at `base`: the links on
/// the path with their inertials, collision elements and frames; everything else is dropped.
/// A mimic joint on the path whose driver is off the path is an error.
template <class S>
Model<S> chain_model(const Model<S>& model, const std::string& base, const std::string& tip) {
  const int b = model.link_index(base), t = model.link_index(tip);
  check(model.is_ancestor(b, t), "chain_model: link '", base, "' is not on the path from the root to '", tip,
        "' in model '", model.name(), "'");
  std::vector<int> path;
  for (int k = t; k != b; k = model.parent(k)) path.push_back(k);
  path.push_back(b);
  std::reverse(path.begin(), path.end());
  auto on_path = [&](int link) { return std::find(path.begin(), path.end(), link) != path.end(); };
  ModelBuilder<S> out(model.name() + "[" + base + "->" + tip + "]");
  out.set_mesh_search(model.source_directory(), model.package_paths());
  out.set_gravity(model.gravity());
  for (int l : path) out.add_link(model.link_name(l), model.inertia(l));
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Joint<S>& j = model.joint(path[i]);
    if (j.mimic) {
      bool driver_on_path = false;
      for (std::size_t k = 1; k < path.size(); ++k)  // path[0]'s joint is dropped with the rest
        driver_on_path = driver_on_path || model.joint(path[k]).name == j.mimic->driver;
      check(driver_on_path, "chain_model: mimic joint '", j.name, "' is driven by '", j.mimic->driver,
            "', which is not on the path from '", base, "' to '", tip, "'");
    }
    out.add_joint(j, model.link_name(path[i - 1]), model.link_name(path[i]));
  }
  for (int f = model.num_links(); f < model.num_frames(); ++f)
    if (on_path(model.frame(f).link)) out.add_frame(model.frame(f).name, model.link_name(model.frame(f).link), model.frame(f).placement);
  for (const auto& c : model.collision_elements())
    if (on_path(c.link)) out.add_collision(model.link_name(c.link), c);
  return out.build();
}

}  // namespace motiongen::kinematics
