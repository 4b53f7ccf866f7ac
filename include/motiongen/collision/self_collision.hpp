// Self-collision between the moving spheres of a PlanningRobot, with an allowed-collision matrix
// and a link-level bounding-sphere pre-test.
//
// Thesis ch. 4.4.1: the overlap volume of self-collisions is estimated per colliding sphere, like
// the environment's. 112 spheres give 6,216 sphere pairs; testing them all costs 15-60 us here
// (collision-notes.md sec. 3.4). Pairs on links that can never collide meaningfully are excluded
// once (the same link, links rigidly joined, links joined by one moving joint, and pairs the user
// lists), and each remaining link pair is tested first by the bounding spheres of its two sphere
// groups, so only link pairs that may touch reach the sphere-pair loop.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "motiongen/collision/sphere_robot.hpp"

namespace motiongen::collision {

/// Which link pairs are never tested. Symmetric; a link is always allowed to touch itself.
class AllowedCollisionMatrix {
 public:
  explicit AllowedCollisionMatrix(int num_links) : n_(num_links), allowed_(static_cast<std::size_t>(n_ * n_), 0) {
    check(num_links > 0, "AllowedCollisionMatrix: num_links must be positive, got ", num_links);
  }

  /// The default for a kinematic tree: besides each link with itself, links rigidly joined (no
  /// moving joint between them: their relative pose never changes, so a check says nothing the
  /// model's author did not decide) and links whose rigid groups are joined by one moving joint
  /// (neighbours overlap at the joint by construction).
  template <class S>
  static AllowedCollisionMatrix adjacent_and_rigid(const kinematics::Model<S>& model) {
    AllowedCollisionMatrix acm(model.num_links());
    // Rigid group of each link: the nearest ancestor (or itself) whose joint moves, or the root.
    std::vector<int> group(static_cast<std::size_t>(model.num_links()), 0);
    for (int l = 1; l < model.num_links(); ++l)
      group[static_cast<std::size_t>(l)] =
          model.q_index(l) >= 0 ? l : group[static_cast<std::size_t>(model.parent(l))];
    for (int a = 0; a < model.num_links(); ++a)
      for (int b = 0; b < model.num_links(); ++b) {
        const int ga = group[static_cast<std::size_t>(a)], gb = group[static_cast<std::size_t>(b)];
        const bool rigid = ga == gb;
        // Groups are joined by one moving joint when one group's head has its parent in the other.
        const bool adjacent = (ga > 0 && group[static_cast<std::size_t>(model.parent(ga))] == gb) ||
                              (gb > 0 && group[static_cast<std::size_t>(model.parent(gb))] == ga);
        if (rigid || adjacent) acm.allow(a, b);
      }
    return acm;
  }

  /// Also allows every link pair whose padded spheres overlap at configuration q (MoveIt's
  /// "default" rule: pairs in contact at the robot's home pose are part of its design, e.g. the
  /// wrist links of a sphere model, which otherwise report self-collision everywhere). Returns the
  /// number of link pairs added.
  template <PlanningRobot R, class Dq>
  int allow_overlapping_at(const R& robot, const Eigen::MatrixBase<Dq>& q, typename R::Scalar padding) {
    using S = typename R::Scalar;
    check(robot.num_links() == n_, "AllowedCollisionMatrix::allow_overlapping_at: the matrix has ", n_,
          " links, the robot ", robot.num_links());
    check_size(q.size(), robot.dof(), "AllowedCollisionMatrix::allow_overlapping_at: q");
    auto data = robot.make_data();
    Matrix3X<S> P(3, robot.num_spheres());
    const VectorX<S> qv = q;
    sphere_centers(robot, data, qv, P);
    int added = 0;
    for (Index i = 0; i < robot.num_spheres(); ++i)
      for (Index j = i + 1; j < robot.num_spheres(); ++j) {
        const int a = robot.sphere_link(i), b = robot.sphere_link(j);
        if (allowed(a, b)) continue;
        if ((P.col(i) - P.col(j)).norm() < robot.radii()(i) + robot.radii()(j) + 2 * padding) {
          allow(a, b);
          ++added;
        }
      }
    return added;
  }

  [[nodiscard]] int num_links() const { return n_; }
  void allow(int a, int b) {
    check_link(a);
    check_link(b);
    allowed_[static_cast<std::size_t>(a * n_ + b)] = 1;
    allowed_[static_cast<std::size_t>(b * n_ + a)] = 1;
  }
  /// The same by link names, e.g. two fingers known never to meet.
  template <class S>
  void allow(const kinematics::Model<S>& model, const std::string& a, const std::string& b) {
    check(model.num_links() == n_, "AllowedCollisionMatrix::allow: the matrix has ", n_, " links, model '",
          model.name(), "' has ", model.num_links());
    allow(model.link_index(a), model.link_index(b));
  }
  [[nodiscard]] bool allowed(int a, int b) const {
    check_link(a);
    check_link(b);
    return a == b || allowed_[static_cast<std::size_t>(a * n_ + b)] != 0;
  }

 private:
  void check_link(int l) const {
    check(l >= 0 && l < n_, "AllowedCollisionMatrix: link index ", l, " out of range [0, ", n_, ")");
  }
  int n_;
  std::vector<char> allowed_;
};

/// The spheres of one link (or a cluster of a link's spheres), with a ball about their mean
/// centre that contains them (padded): one test of two balls clears a whole group pair.
template <class S = double>
struct SphereGroup {
  int link = 0;
  std::vector<Index> spheres;
  S bound = S(0);       // radius about the mean centre containing every padded sphere
  S max_radius = S(0);  // largest padded radius in the group
};

/// What one self-collision query found. Penetration of a sphere pair is measured against the two
/// padded radii plus `margin`: o_ij = (r_i + p) + (r_j + p) + margin - |c_i - c_j|.
template <class S = double>
struct SelfCollisionResult {
  VectorX<S> penetration;     // per sphere: max over its partners of o_ij, >= 0 (0: none)
  // Smallest clearance |c_i - c_j| - (r_i + p) - (r_j + p) over the tested pairs: exact when it is
  // below the activation distance; otherwise a lower bound that is itself above it.
  S min_clearance = std::numeric_limits<S>::infinity();
  Index closest_i = -1, closest_j = -1;
  Index link_pairs_tested = 0;    // group (link or cluster) pairs whose bounding balls passed
  Index sphere_pairs_tested = 0;  // sphere pairs whose distance was computed
  Index colliding_pairs = 0;      // pairs with clearance < 0 (padded spheres overlap)
  Matrix3X<S> group_mean;         // scratch: each group's mean centre (kept for reuse)
};

/// The sphere pairs of a robot that self-collision tests, grouped by link pair, with the link
/// groups' bounding spheres. Built once per robot and ACM.
template <class S = double>
class SelfCollisionPairs {
 public:
  using Scalar = S;

  /// `padding` inflates every radius (the scene's padding); `activation_distance` is how far
  /// apart two padded spheres may be and still be computed exactly (use the obstacle cost's
  /// d_max; with 0 only overlaps and contacts are exact).
  template <PlanningRobot R>
    requires std::same_as<typename R::Scalar, S>
  SelfCollisionPairs(const R& robot, const AllowedCollisionMatrix& acm, S padding, S activation_distance = S(0))
      : padding_(padding), activation_(activation_distance) {
    check(robot.num_links() == acm.num_links(), "SelfCollisionPairs: the ACM has ", acm.num_links(),
          " links, the robot ", robot.num_links());
    check(std::isfinite(padding) && padding >= S(0), "SelfCollisionPairs: padding must be >= 0, got ", padding);
    check(std::isfinite(activation_distance) && activation_distance >= S(0),
          "SelfCollisionPairs: activation_distance must be >= 0, got ", activation_distance);
    const Index n = robot.num_spheres();
    radius_ = robot.radii().array() + padding;
    // Group the spheres by link, keeping the robot's order inside each group.
    std::vector<int> group_of_link(static_cast<std::size_t>(robot.num_links()), -1);
    for (Index s = 0; s < n; ++s) {
      const int l = robot.sphere_link(s);
      if (group_of_link[static_cast<std::size_t>(l)] < 0) {
        group_of_link[static_cast<std::size_t>(l)] = static_cast<int>(groups_.size());
        groups_.push_back(SphereGroup<S>{l, {}, S(0), S(0)});
      }
      groups_[static_cast<std::size_t>(group_of_link[static_cast<std::size_t>(l)])].spheres.push_back(s);
    }
    // Centres at one configuration: distances between points of one rigid link do not depend on
    // the configuration, so bounding radii and the split below hold everywhere.
    auto data = robot.make_data();
    const VectorX<S> q0 = (S(0.5) * (robot.lower_limits() + robot.upper_limits())).unaryExpr([](S v) {
      return std::isfinite(v) ? v : S(0);
    });
    Matrix3X<S> P(3, n);
    sphere_centers(robot, data, q0, P);
    // Links with many spheres (a hand: 37) are split into clusters of at most kMaxCluster by
    // halving along the widest axis, so a ball test can clear part of a link near an obstacle.
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      while (groups_[g].spheres.size() > kMaxCluster) {
        auto& sp = groups_[g].spheres;
        Vector3<S> lo = P.col(sp[0]), hi = lo;
        for (Index s : sp) {
          lo = lo.cwiseMin(P.col(s));
          hi = hi.cwiseMax(P.col(s));
        }
        Index axis = 0;
        (hi - lo).maxCoeff(&axis);
        std::sort(sp.begin(), sp.end(), [&](Index x, Index y) { return P(axis, x) < P(axis, y) || (P(axis, x) == P(axis, y) && x < y); });
        SphereGroup<S> upper{groups_[g].link, std::vector<Index>(sp.begin() + static_cast<std::ptrdiff_t>(sp.size() / 2), sp.end()), S(0), S(0)};
        sp.resize(sp.size() / 2);
        std::sort(sp.begin(), sp.end());
        std::sort(upper.spheres.begin(), upper.spheres.end());
        groups_.push_back(std::move(upper));
      }
    }
    for (auto& g : groups_) {
      Vector3<S> m = Vector3<S>::Zero();
      for (Index s : g.spheres) m += P.col(s);
      m /= S(static_cast<double>(g.spheres.size()));
      for (Index s : g.spheres) {
        g.bound = std::max(g.bound, (P.col(s) - m).norm() + radius_(s));
        g.max_radius = std::max(g.max_radius, radius_(s));
      }
    }
    for (std::size_t a = 0; a < groups_.size(); ++a)
      for (std::size_t b = a + 1; b < groups_.size(); ++b) {
        if (acm.allowed(groups_[a].link, groups_[b].link)) continue;  // also clusters of one link
        pairs_.emplace_back(static_cast<int>(a), static_cast<int>(b));
        sphere_pairs_ += static_cast<Index>(groups_[a].spheres.size() * groups_[b].spheres.size());
      }
  }

  /// Largest number of spheres in one group (a link with more is split into clusters).
  static constexpr std::size_t kMaxCluster = 8;

  [[nodiscard]] S padding() const { return padding_; }
  [[nodiscard]] S activation_distance() const { return activation_; }
  [[nodiscard]] Index num_spheres() const { return radius_.size(); }
  /// The spheres grouped by link (in order of first appearance; links with more than kMaxCluster
  /// spheres split into clusters appended at the end), with their bounding balls.
  [[nodiscard]] const std::vector<SphereGroup<S>>& groups() const { return groups_; }
  /// Group pairs (link or cluster pairs) and sphere pairs that may be tested (after the ACM).
  [[nodiscard]] Index num_link_pairs() const { return static_cast<Index>(pairs_.size()); }
  [[nodiscard]] Index num_sphere_pairs() const { return sphere_pairs_; }
  /// All sphere pairs of different links (what brute force without an ACM tests).
  [[nodiscard]] Index num_all_pairs() const {
    const Index n = num_spheres();
    Index same = 0;
    std::vector<Index> per_link;
    for (const auto& g : groups_) {
      if (static_cast<std::size_t>(g.link) >= per_link.size()) per_link.resize(static_cast<std::size_t>(g.link) + 1, 0);
      per_link[static_cast<std::size_t>(g.link)] += static_cast<Index>(g.spheres.size());
    }
    for (Index c : per_link) same += c * (c - 1) / 2;
    return n * (n - 1) / 2 - same;
  }

  /// Sizes `out`'s buffers for this object (what evaluate() does on first use).
  void reserve(SelfCollisionResult<S>& out) const {
    if (out.penetration.size() != num_spheres()) out.penetration.resize(num_spheres());
    if (out.group_mean.cols() != static_cast<Index>(groups_.size())) out.group_mean.resize(3, static_cast<Index>(groups_.size()));
  }

  /// Self-collision of one configuration's centres P (3 x S). `margin` is added to every pair's
  /// reference distance. Allocation-free once `out` has been used with this object (its buffers are sized on first use);
  /// const and thread-safe, one result per thread.
  void evaluate(const Eigen::Ref<const Matrix3X<S>>& P, S margin, SelfCollisionResult<S>& out) const {
    check_size(P.cols(), num_spheres(), "SelfCollisionPairs::evaluate: centres P (one column per sphere)");
    check(std::isfinite(margin) && margin >= S(0), "SelfCollisionPairs::evaluate: margin must be >= 0, got ", margin);
    if (out.penetration.size() != num_spheres()) out.penetration.resize(num_spheres());
    if (out.group_mean.cols() != static_cast<Index>(groups_.size())) out.group_mean.resize(3, static_cast<Index>(groups_.size()));
    evaluate_unchecked(P, margin, out);
  }

  /// evaluate() without its checks, for batched callers that validated P's size, the margin and
  /// sized `out` (reserve) once: P has num_spheres() columns, margin is finite and >= 0.
  void evaluate_unchecked(const Eigen::Ref<const Matrix3X<S>>& P, S margin, SelfCollisionResult<S>& out) const {
    auto& mean = out.group_mean;
    out.penetration.setZero();
    out.min_clearance = std::numeric_limits<S>::infinity();
    out.closest_i = out.closest_j = -1;
    out.link_pairs_tested = out.sphere_pairs_tested = out.colliding_pairs = 0;
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      Vector3<S> m = Vector3<S>::Zero();
      for (Index s : groups_[g].spheres) m += P.col(s);
      mean.col(static_cast<Index>(g)) = m / S(static_cast<double>(groups_[g].spheres.size()));
    }
    const S reach = std::max(activation_, margin);
    for (const auto& [a, b] : pairs_) {
      const SphereGroup<S>& ga = groups_[static_cast<std::size_t>(a)];
      const SphereGroup<S>& gb = groups_[static_cast<std::size_t>(b)];
      const S link_clearance = (mean.col(a) - mean.col(b)).norm() - ga.bound - gb.bound;
      if (link_clearance > reach) {
        if (link_clearance < out.min_clearance) out.min_clearance = link_clearance;  // a lower bound
        continue;
      }
      ++out.link_pairs_tested;
      for (Index i : ga.spheres)
        for (Index j : gb.spheres) {
          ++out.sphere_pairs_tested;
          const S clearance = (P.col(i) - P.col(j)).norm() - radius_(i) - radius_(j);
          if (clearance < out.min_clearance) {
            out.min_clearance = clearance;
            out.closest_i = i;
            out.closest_j = j;
          }
          if (clearance < S(0)) ++out.colliding_pairs;
          const S overlap = margin - clearance;
          if (overlap > S(0)) {
            out.penetration(i) = std::max(out.penetration(i), overlap);
            out.penetration(j) = std::max(out.penetration(j), overlap);
          }
        }
    }
  }

 private:
  S padding_, activation_;
  VectorX<S> radius_;  // padded radii
  std::vector<SphereGroup<S>> groups_;
  std::vector<std::pair<int, int>> pairs_;
  Index sphere_pairs_ = 0;
};

}  // namespace motiongen::collision
