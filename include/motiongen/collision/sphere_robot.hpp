// The robot as spheres for planning: the PlanningRobot seam (DESIGN.md) and its URDF-backed
// implementation, SphereRobot.
//
// Thesis ch. 4.5.1: each arm and hand of Centauro is a set of overlapping spheres (112 in all);
// the torso and base are static and live in their own distance field (static_body.hpp). A
// PlanningRobot maps joint vectors to world-frame sphere centres, batched over K configurations
// (STOMP's rollouts and OMPL's motion validator call it that way), and gives a per-joint motion
// bound: no sphere centre moves more than sum_j bound_j |dq_j| along a straight joint-space segment
// of length dq, so a caller can choose a checking density that guarantees at most delta of sphere
// travel between two checks. The same pass also gives the world poses of the frames the robot
// was asked for (tip frames, an attached object's frame), so orientation and closed-chain costs
// need no second FK.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <span>
#include <string>
#include <vector>

#include "motiongen/collision/checking_density.hpp"
#include "motiongen/core/error.hpp"
#include "motiongen/kinematics/data.hpp"
#include "motiongen/kinematics/forward_kinematics.hpp"
#include "motiongen/kinematics/model.hpp"

namespace motiongen::collision {

/// What the planner needs of a robot. `Data` holds every buffer the robot's sphere computation
/// writes (one per thread). `sphere_centers(robot, data, Q, P)` writes, for the K columns of Q
/// (dof x K), the S world-frame centres of each configuration into P (3 x S*K, column k*S + s);
/// `sphere_centers(robot, data, Q, P, X)` is the same pass that also writes the poses of the
/// robot's F reported frames into X (F*K poses, entry k*F + f).
//
// The canonical signatures are
//   void sphere_centers(const R&, R::Data&, const Eigen::Ref<const MatrixX<S>>& Q, Eigen::Ref<Matrix3X<S>> P)
//   void sphere_centers(const R&, R::Data&, const Eigen::Ref<const MatrixX<S>>& Q, Eigen::Ref<Matrix3X<S>> P,
//                       std::span<Pose<S>> X)
// so that a single configuration (a VectorX) and blocks of matrices pass without copies.
template <class R>
concept PlanningRobot = requires(const R& robot, typename R::Data& data,
                                 const Eigen::Ref<const MatrixX<typename R::Scalar>>& Q,
                                 Eigen::Ref<Matrix3X<typename R::Scalar>> P, std::span<Pose<typename R::Scalar>> X) {
  typename R::Scalar;
  typename R::Data;
  { robot.dof() } -> std::convertible_to<int>;
  { robot.num_spheres() } -> std::convertible_to<Index>;
  { robot.radii() } -> std::convertible_to<const VectorX<typename R::Scalar>&>;
  // The link each sphere belongs to (an index into the robot's links; spheres on one link move
  // rigidly together, which self-collision uses).
  { robot.sphere_link(Index{}) } -> std::convertible_to<int>;
  { robot.num_links() } -> std::convertible_to<int>;
  { robot.lower_limits() } -> std::convertible_to<const VectorX<typename R::Scalar>&>;
  { robot.upper_limits() } -> std::convertible_to<const VectorX<typename R::Scalar>&>;
  // Per joint: how far (metres) any sphere centre can move per radian (or metre) of that joint.
  { robot.motion_bound() } -> std::convertible_to<const VectorX<typename R::Scalar>&>;
  { robot.make_data() } -> std::same_as<typename R::Data>;
  // How many frames the robot reports (0 is allowed), in a fixed order the implementation documents.
  { robot.num_frames() } -> std::convertible_to<int>;
  sphere_centers(robot, data, Q, P);
  sphere_centers(robot, data, Q, P, X);
};

/// 4/3 pi: the volume of a ball is kBallVolumeFactor r^3.
template <class S>
inline constexpr S kBallVolumeFactor = S(4.0 / 3.0 * 3.14159265358979323846);

/// Sum of the volumes of balls with these radii (overlaps counted twice): eq. 4.6's denominator.
template <class S>
S spheres_volume(const VectorX<S>& radii) {
  return kBallVolumeFactor<S> * radii.array().cube().sum();
}

/// Number of checks a straight joint-space segment q_a -> q_b needs so that no sphere centre
/// moves more than `delta` between consecutive checks (both ends included): the one rule of
/// checking_density.hpp, which the exact validator applies too.
template <PlanningRobot R, class Da, class Db>
Index checks_for_segment(const R& robot, const Eigen::MatrixBase<Da>& q_a, const Eigen::MatrixBase<Db>& q_b,
                         typename R::Scalar delta) {
  check_size(q_a.size(), robot.dof(), "checks_for_segment: q_a");
  check_size(q_b.size(), robot.dof(), "checks_for_segment: q_b");
  check_positive(delta, "checks_for_segment: delta");
  detail::check_motion_bound(robot.motion_bound(), robot.dof(), static_cast<double>(delta), "checks_for_segment");
  const auto dq = (q_b - q_a).eval();
  check(dq.allFinite(), "checks_for_segment: the segment's travel bound is not finite (q_a or q_b is not finite)");
  return static_cast<Index>(detail::segment_pieces_unchecked(robot.motion_bound(), dq, static_cast<double>(delta))) + 1;
}

/// Sphere model of a kinematics::Model: its sphere collision elements (URDF <sphere> elements),
/// optionally only those whose names pass a filter. Non-sphere elements (the static body's boxes
/// and cylinders) are not part of it; static_body.hpp turns them into a field.
template <class S = double>
class SphereRobot {
 public:
  using Scalar = S;

  /// Buffers of one thread: the model's kinematics data.
  struct Data {
    kinematics::Data<S> kin;
  };

  /// All sphere elements of `model`, in the model's element order; `frames` names the model frames
  /// (links or named frames) whose poses the five-argument sphere_centers reports, in that order.
  explicit SphereRobot(const kinematics::Model<S>& model, const std::vector<std::string>& frames = {})
      : SphereRobot(model, [](const kinematics::CollisionElement<S>&) { return true; }, frames) {}

  /// The sphere elements for which keep(element) is true.
  template <class Keep>
    requires std::predicate<Keep, const kinematics::CollisionElement<S>&>
  SphereRobot(const kinematics::Model<S>& model, Keep keep, const std::vector<std::string>& frames = {})
      : model_(model) {
    std::vector<S> radius;
    for (const auto& e : model.collision_elements()) {
      if (e.type != kinematics::ShapeType::kSphere || !keep(e)) continue;
      check(std::isfinite(e.radius()) && e.radius() > S(0), "SphereRobot: model '", model.name(), "': sphere '",
            e.name, "' has radius ", static_cast<double>(e.radius()), " (must be positive)");
      names_.push_back(e.name);
      link_.push_back(e.link);
      offsets_.push_back(e.origin.p);
      radius.push_back(e.radius());
    }
    check(!names_.empty(), "SphereRobot: model '", model.name(), "' has no sphere collision elements",
          " (or the filter kept none)");
    radii_ = Eigen::Map<const VectorX<S>>(radius.data(), num_spheres());
    lower_ = model.lower_limits();
    upper_ = model.upper_limits();
    for (const auto& name : frames) {
      check(model.has_frame(name), "SphereRobot: model '", model.name(), "' has no frame named '", name,
            "' (asked for in frames)");
      const int f = model.frame_index(name);
      frame_names_.push_back(name);
      frame_link_.push_back(model.frame(f).link);
      frame_placement_.push_back(model.frame(f).placement);
    }
    compute_needed_links();
    compute_motion_bound();
  }

  [[nodiscard]] const kinematics::Model<S>& model() const { return model_; }
  [[nodiscard]] int dof() const { return model_.nq(); }
  [[nodiscard]] int num_links() const { return model_.num_links(); }
  [[nodiscard]] Index num_spheres() const { return static_cast<Index>(names_.size()); }
  [[nodiscard]] const VectorX<S>& radii() const { return radii_; }
  [[nodiscard]] int sphere_link(Index s) const { return link_[checked(s)]; }
  [[nodiscard]] const std::string& sphere_name(Index s) const { return names_[checked(s)]; }
  /// Centre of sphere s in its link's frame.
  [[nodiscard]] const Vector3<S>& sphere_offset(Index s) const { return offsets_[checked(s)]; }
  [[nodiscard]] const VectorX<S>& lower_limits() const { return lower_; }
  [[nodiscard]] const VectorX<S>& upper_limits() const { return upper_; }
  [[nodiscard]] const VectorX<S>& motion_bound() const { return bound_; }
  /// The frames given at construction, whose poses the five-argument sphere_centers reports.
  [[nodiscard]] int num_frames() const { return static_cast<int>(frame_names_.size()); }
  [[nodiscard]] const std::string& frame_name(int f) const { return frame_names_[checked_frame(f)]; }
  /// Index of a reported frame by name, or an error naming it.
  [[nodiscard]] int frame_slot(const std::string& name) const {
    for (std::size_t f = 0; f < frame_names_.size(); ++f)
      if (frame_names_[f] == name) return static_cast<int>(f);
    fail("SphereRobot: frame '", name, "' was not asked for at construction (reported frames: ", num_frames(), ")");
  }
  /// Index of the sphere with this name, or an error naming it.
  [[nodiscard]] Index sphere_index(const std::string& name) const {
    for (std::size_t s = 0; s < names_.size(); ++s)
      if (names_[s] == name) return static_cast<Index>(s);
    fail("SphereRobot: model '", model_.name(), "' has no sphere named '", name, "'");
  }
  /// Total volume of the sphere model (overlaps counted twice): the denominator of eq. 4.6.
  [[nodiscard]] S total_volume() const { return spheres_volume(radii_); }
  [[nodiscard]] Data make_data() const { return Data{kinematics::Data<S>(model_)}; }

  /// World-frame centres of every sphere for the K configurations in the columns of Q (dof x K):
  /// P (3 x S*K) gets configuration k's sphere s in column k*S + s. Allocation-free. (A hidden
  /// friend, found by argument-dependent lookup, so Eigen arguments convert to the Refs.)
  friend void sphere_centers(const SphereRobot& robot, Data& data, const Eigen::Ref<const MatrixX<S>>& Q,
                             Eigen::Ref<Matrix3X<S>> P) {
    robot.check_batch(data, Q, P);
    const Index n = robot.num_spheres();
    for (Index k = 0; k < Q.cols(); ++k) {
      auto block = P.middleCols(k * n, n);
      robot.centers_unchecked(data, Q.col(k), block);
    }
  }

  /// The same pass, also writing the poses of the frames given at construction: X (F*K poses)
  /// gets configuration k's frame f at k*F + f. Allocation-free.
  friend void sphere_centers(const SphereRobot& robot, Data& data, const Eigen::Ref<const MatrixX<S>>& Q,
                             Eigen::Ref<Matrix3X<S>> P, std::span<Pose<S>> X) {
    robot.check_batch(data, Q, P);
    const auto nf = static_cast<std::size_t>(robot.num_frames());
    check(X.size() == nf * static_cast<std::size_t>(Q.cols()), "sphere_centers: X must hold frames x configurations = ",
          nf, " x ", Q.cols(), " poses, got ", X.size());
    const Index n = robot.num_spheres();
    for (Index k = 0; k < Q.cols(); ++k) {
      auto block = P.middleCols(k * n, n);
      robot.centers_unchecked(data, Q.col(k), block);
      robot.frames_unchecked(data, X.subspan(static_cast<std::size_t>(k) * nf, nf));
    }
  }

  /// Links whose poses sphere_centers computes (those carrying spheres or reported frames and their ancestors), in
  /// storage order (parents first).
  [[nodiscard]] const std::vector<int>& needed_links() const { return needed_; }

  /// Poses of the reported frames from the link poses of the last centers_unchecked call.
  void frames_unchecked(const Data& data, std::span<Pose<S>> X) const {
    for (std::size_t f = 0; f < frame_link_.size(); ++f) {
      const Pose<S>& X_W_l = data.kin.X_W_link[static_cast<std::size_t>(frame_link_[f])];
      X[f].R.noalias() = X_W_l.R * frame_placement_[f].R;
      X[f].p.noalias() = X_W_l.R * frame_placement_[f].p;
      X[f].p += X_W_l.p;
    }
  }

  /// FK over the needed links only, then the centres of one configuration into P (3 x S).
  /// Unchecked: the batched sphere_centers() validates.
  template <class Dq, class DP>
  void centers_unchecked(Data& data, const Eigen::MatrixBase<Dq>& q, DP& P) const {
    auto& kin = data.kin;
    kin.q = q;
    kin.X_W_link[0] = Pose<S>{};
    const auto& steps = model_.steps();
    for (int l : needed_) {
      if (l == 0) continue;
      kinematics::detail::update_link(steps[static_cast<std::size_t>(l)], l, kin);
    }
    for (Index s = 0; s < num_spheres(); ++s) {
      const Pose<S>& X = kin.X_W_link[static_cast<std::size_t>(link_[static_cast<std::size_t>(s)])];
      P.col(s).noalias() = X.R * offsets_[static_cast<std::size_t>(s)];
      P.col(s) += X.p;
    }
  }

 private:
  template <class DP>
  void check_batch(const Data& data, const Eigen::Ref<const MatrixX<S>>& Q, const DP& P) const {
    check_data(model_, data.kin, "sphere_centers");
    check(Q.rows() == dof(), "sphere_centers: Q must have one row per joint (", dof(), "), got ", Q.rows(), " rows");
    check_size(P.cols(), num_spheres() * Q.cols(), "sphere_centers: P (columns = spheres x configurations)");
    if (!Q.allFinite()) check_finite(Q, "sphere_centers: Q");
  }

  std::size_t checked_frame(int f) const {
    check(f >= 0 && f < num_frames(), "SphereRobot: frame slot ", f, " out of range [0, ", num_frames(), ")");
    return static_cast<std::size_t>(f);
  }

  std::size_t checked(Index s) const {
    check(s >= 0 && s < num_spheres(), "SphereRobot: sphere index ", s, " out of range [0, ", num_spheres(), ")");
    return static_cast<std::size_t>(s);
  }

  void compute_needed_links() {
    std::vector<char> need(static_cast<std::size_t>(model_.num_links()), 0);
    for (const auto* links : {&link_, &frame_link_})
      for (int l : *links)
        for (int k = l; k >= 0; k = model_.parent(k)) need[static_cast<std::size_t>(k)] = 1;
    for (int l = 0; l < model_.num_links(); ++l)
      if (need[static_cast<std::size_t>(l)]) needed_.push_back(l);
  }

  // bound_j = max over spheres s of sum over links l driven by q_j on the root-to-s path of
  // |multiplier_l| * reach(l, s), where reach(l, s) bounds |c_s - o_l| for every configuration:
  // the joint origins' offsets from l down to the sphere's link plus the sphere's offset (triangle
  // inequality; rotations preserve lengths). A revolute joint moves c_s at |w x (c_s - o_l)| <=
  // |dq| reach; a prismatic one at |dq|.
  void compute_motion_bound() {
    bound_ = VectorX<S>::Zero(model_.nq());
    const auto& steps = model_.steps();
    VectorX<S> per_sphere(model_.nq());
    for (Index s = 0; s < num_spheres(); ++s) {
      per_sphere.setZero();
      S reach = offsets_[static_cast<std::size_t>(s)].norm();
      for (int l = link_[static_cast<std::size_t>(s)]; l > 0; l = model_.parent(l)) {
        const auto& st = steps[static_cast<std::size_t>(l)];
        if (st.q_index >= 0) per_sphere(st.q_index) += std::abs(st.multiplier) * (st.prismatic ? S(1) : reach);
        reach += st.p_origin.norm();
      }
      bound_ = bound_.cwiseMax(per_sphere);
    }
  }

  kinematics::Model<S> model_;  // a copy: the robot owns its description
  std::vector<std::string> names_;
  std::vector<int> link_;
  std::vector<Vector3<S>> offsets_;
  VectorX<S> radii_, lower_, upper_, bound_;
  std::vector<int> needed_;
  std::vector<std::string> frame_names_;
  std::vector<int> frame_link_;
  std::vector<Pose<S>> frame_placement_;
};

static_assert(PlanningRobot<SphereRobot<double>>);

}  // namespace motiongen::collision
