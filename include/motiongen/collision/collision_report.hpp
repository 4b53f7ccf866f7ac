// collision_report: everything every obstacle-cost variant needs about one configuration, the
// one collision call the planner makes per configuration.
//
// Thesis ch. 4.4.1. The environment and the robot's static body are two distance fields, each with
// its own safety margin; self-collision is sphere against sphere. For each of the three the report
// gives the minimum clearance (d_obst of eq. 4.7), per-sphere penetration depths and their sum
// (the original STOMP obstacle cost), and the worst-case overlap volume with the collision
// severity factor eta (eq. 4.5-4.6):
//
//   reference  rho_i = r_i + padding + margin           (the same reference as d_min in eq. 4.7)
//   depth      d_p,i = rho_i - d_i  (field),  max_j (rho_i + rho_j - |c_i - c_j|) (self), >= 0
//   overlap    v_i   = 4/3 pi (r_i^3 - (r_i - min(d_p,i, r_i))^3)
//   eta        = sum_i v_i / sum_i 4/3 pi r_i^3         in [0, 1]
//
// Eq. 4.5 holds for r > d_p > 0; a deeper sphere (its centre inside, or nearly) counts whole. For
// self-collision each sphere's d_p is its largest overlap with a partner; rho uses the two padded
// radii and the self margin (so "padding" applies to both spheres of a pair).
//
// Speed: with a VoxelSdf the field part first reads every sphere's exact lower bound (one load
// each, in one vectorized pass), then computes the exact trilinear value of the sphere with the
// smallest bound and of every sphere whose bound is below the margin or the best clearance so far;
// the results are the same as evaluating every sphere (tested), unless all distances are asked.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <vector>

#include "motiongen/collision/primitives.hpp"
#include "motiongen/collision/sdf.hpp"
#include "motiongen/collision/self_collision.hpp"
#include "motiongen/collision/sphere_robot.hpp"

namespace motiongen::collision {

/// The two fields, their margins, the sphere padding and the self-collision margin. A robot
/// without a static body uses `PrimitiveUnion<S>{}` (empty: +infinity everywhere). The fields are
/// referenced, not copied: they must outlive this object.
template <SignedDistanceField FE, SignedDistanceField FS>
struct CollisionFields {
  using Scalar = typename FE::Scalar;
  const FE* environment = nullptr;
  const FS* static_body = nullptr;
  Scalar environment_margin = Scalar(0);
  Scalar static_body_margin = Scalar(0);
  Scalar padding = Scalar(0);
  Scalar self_margin = Scalar(0);
  // Per sphere: 1 = tested against the static body. Empty = every sphere. Spheres on links that
  // touch the static body by construction (the first link of each arm) are masked out.
  std::vector<std::uint8_t> static_body_spheres;
};

template <SignedDistanceField FE, SignedDistanceField FS>
CollisionFields<FE, FS> make_collision_fields(const FE& environment, typename FE::Scalar environment_margin,
                                              const FS& static_body, typename FE::Scalar static_body_margin,
                                              typename FE::Scalar padding, typename FE::Scalar self_margin = 0) {
  static_assert(std::same_as<typename FE::Scalar, typename FS::Scalar>, "both fields must use one scalar");
  CollisionFields<FE, FS> f;
  f.environment = &environment;
  f.static_body = &static_body;
  f.environment_margin = environment_margin;
  f.static_body_margin = static_body_margin;
  f.padding = padding;
  f.self_margin = self_margin;
  return f;
}

/// One part of the report (environment, static body or self).
template <class S = double>
struct CollisionPart {
  S margin = S(0);
  // min_i (d_i - r_i - padding): the padded spheres' clearance; < 0 means they penetrate. For a
  // field: exact. For self: see SelfCollisionResult::min_clearance.
  S min_clearance = std::numeric_limits<S>::infinity();
  Index closest_sphere = -1;
  // False when min_clearance is a lower bound: every sphere's bound exceeded the report's
  // activation distance (it is then itself above it). Always true for self (see its doc).
  bool min_clearance_exact = true;
  VectorX<S> penetration;  // per sphere: d_p,i (>= 0, not clamped)
  S penetration_sum = S(0);
  S overlap_volume = S(0);  // sum_i v_i (m^3)
  S eta = S(0);             // overlap_volume / the model's volume, in [0, 1]
  Index colliding = 0;      // spheres (field) or pairs (self) whose padded clearance is < 0
  Index within_margin = 0;  // spheres with d_p > 0
  Index outside_count = 0;  // field: spheres whose centre lies outside the field's domain
  Index exact_queries = 0;  // field: exact trilinear evaluations made (the rest used lower bounds)
  Index bound_queries = 0;  // field: sphere lower bounds read (the rest were exact from the start)
};

namespace detail {
template <class S>
struct BoundScratch;
}  // namespace detail

/// Buffers and results of collision_report for one robot; one per thread.
template <PlanningRobot R>
struct CollisionReport {
  using S = typename R::Scalar;

  explicit CollisionReport(const R& robot)
      : data(robot.make_data()),
        centers(3, robot.num_spheres()),
        distance_env(robot.num_spheres()),
        distance_static(robot.num_spheres()) {
    for (auto* part : {&environment, &static_body, &self}) part->penetration = VectorX<S>::Zero(robot.num_spheres());
    self_result.penetration = VectorX<S>::Zero(robot.num_spheres());
  }

  // Options.
  bool all_distances = false;  // compute every sphere's exact field distance (else only as needed)
  bool gradients = false;      // also every sphere's field gradient (implies all_distances)
  // Below this clearance the fields' min_clearance is exact; above it the report may stop at a
  // lower bound (the obstacle cost's d_max: beyond it the cost is 0 anyway). +inf: always exact.
  S activation_distance = std::numeric_limits<S>::infinity();

  typename R::Data data;
  Matrix3X<S> centers;                         // world centres at q
  VectorX<S> distance_env, distance_static;    // per sphere (exact when all_distances or gradients)
  Matrix3X<S> gradient_env, gradient_static;   // per sphere, when gradients
  detail::BoundScratch<S> scratch;
  CollisionPart<S> environment, static_body, self;
  SelfCollisionResult<S> self_result;

  /// The padded sphere model touches or penetrates something (ignores margins), or a sphere lies
  /// outside the environment field's domain.
  [[nodiscard]] bool in_collision() const {
    return environment.colliding > 0 || static_body.colliding > 0 || self.colliding > 0 ||
           environment.outside_count > 0;
  }
  /// The smallest of the three clearances.
  [[nodiscard]] S min_clearance() const {
    return std::min({environment.min_clearance, static_body.min_clearance, self.min_clearance});
  }
};

namespace detail {

template <class S>
S shell_volume(S r, S depth) {
  const S d = std::clamp(depth, S(0), r);
  const S inner = r - d;
  return kBallVolumeFactor<S> * (r * r * r - inner * inner * inner);
}

template <class F, class P>
concept HasLowerBounds = requires(const F& f, const P& p, const Matrix3X<typename F::Scalar>& C,
                                  VectorX<typename F::Scalar>& lb) {
  { f.distance_unchecked(p) } -> std::convertible_to<typename F::Scalar>;
  f.lower_bounds(C, lb);
};

// Scratch of the bounded path, sized on first use.
template <class S>
struct BoundScratch {
  VectorX<S> sphere_bound;       // per sphere: clearance lower bound (+inf once evaluated or masked)
  std::vector<Index> candidate;  // spheres whose bound is below the threshold
};

// The bounded path of field_part. Every sphere's exact block lower bound comes from one batched
// pass (field.lower_bounds); the exact value is needed only below the threshold
// max(min(best exact clearance so far, activation), margin). The smallest bound is evaluated
// first, so that the threshold drops early, then every bound still below the (falling)
// threshold. The smallest bound skipped is kept: the reported minimum is the smaller of it and
// the best exact clearance, so it is exact below `activation` and a bound above it. The results
// are those of evaluating every sphere (tested).
template <class S, class F, class Account>
void bounded_field_part(const F& field, const Matrix3X<S>& C, const VectorX<S>& radii, S padding, S margin,
                        const std::vector<std::uint8_t>& mask, const Account& account, S activation,
                        VectorX<S>& dist, BoundScratch<S>& scratch, CollisionPart<S>& part) {
  const Index n = C.cols();
  const S inf = std::numeric_limits<S>::infinity();
  const auto threshold = [&] { return std::max(std::min(part.min_clearance, activation), margin); };
  if (scratch.sphere_bound.size() != n) scratch.sphere_bound.resize(n);  // first use only
  if (scratch.candidate.size() != static_cast<std::size_t>(n)) scratch.candidate.resize(static_cast<std::size_t>(n));
  dist.setConstant(std::numeric_limits<S>::quiet_NaN());  // not evaluated
  part.bound_queries = n;
  if (n == 0) return;
  // Clearance bounds, +inf for masked spheres, in branch-free loops the compiler vectorizes.
  field.lower_bounds(C, scratch.sphere_bound);
  S* cb = scratch.sphere_bound.data();
  const S* r = radii.data();
  if (mask.empty()) {
    for (Index i = 0; i < n; ++i) cb[i] -= r[i] + padding;
  } else {
    const std::uint8_t* use = mask.data();
    for (Index i = 0; i < n; ++i) cb[i] = use[i] != 0 ? cb[i] - r[i] - padding : inf;
  }
  const auto evaluate = [&](Index i) {
    account(i, field.distance_unchecked(C.col(i)));
    cb[i] = inf;
  };
  // The smallest bound first: a vectorized minimum, then its index.
  const S lowest = scratch.sphere_bound.minCoeff();
  if (lowest < threshold()) {
    Index i = 0;
    while (!(cb[i] == lowest)) ++i;
    evaluate(i);
  }
  // Then every bound below the falling threshold. Few are: they are gathered 8 at a time after a
  // vectorized count, their samples fetched ahead (they overlap their cache misses), then evaluated
  // while their bound is still below the threshold.
  S t = threshold();
  Index* cand = scratch.candidate.data();
  Index m = 0;
  constexpr Index kChunk = 8;
  Index i0 = 0;
  for (; i0 + kChunk <= n; i0 += kChunk) {
    // The chunk's minimum (vectorized): usually the whole chunk is above.
    if (scratch.sphere_bound.template segment<kChunk>(i0).minCoeff() < t)
      for (Index i = i0; i < i0 + kChunk; ++i)
        if (cb[i] < t) cand[m++] = i;
  }
  for (Index i = i0; i < n; ++i)
    if (cb[i] < t) cand[m++] = i;
  if constexpr (requires { field.prefetch(C.col(0)); })
    for (Index k = 0; k < m; ++k) field.prefetch(C.col(cand[k]));
  for (Index k = 0; k < m; ++k)
    if (cb[cand[k]] < t) {
      evaluate(cand[k]);
      t = threshold();
    }
  const S skipped = scratch.sphere_bound.minCoeff();
  if (skipped < part.min_clearance) {
    part.min_clearance = skipped;
    part.min_clearance_exact = false;
  }
}

// One field's part. `mask` empty = every sphere. With a field that has lower bounds it computes
// the exact value only where a sphere may penetrate (bound below the margin) or be the closest
// below `activation` (bound below the best exact clearance so far); otherwise every sphere exactly.
template <class S, SignedDistanceField F>
void field_part(const F& field, const Matrix3X<S>& C, const VectorX<S>& radii, S padding, S margin,
                const std::vector<std::uint8_t>& mask, S total_volume, S activation, bool all, Matrix3X<S>* G,
                VectorX<S>& dist, BoundScratch<S>& scratch, CollisionPart<S>& part) {
  const Index n = C.cols();
  part.margin = margin;
  part.min_clearance = std::numeric_limits<S>::infinity();
  part.closest_sphere = -1;
  part.min_clearance_exact = true;
  part.penetration.setZero();
  part.penetration_sum = part.overlap_volume = part.eta = S(0);
  part.colliding = part.within_margin = part.outside_count = part.exact_queries = part.bound_queries = 0;
  auto use = [&](Index i) { return mask.empty() || mask[static_cast<std::size_t>(i)] != 0; };
  auto account = [&](Index i, S d) {
    ++part.exact_queries;
    dist(i) = d;
    if (d == kOutsideDistance<S>) ++part.outside_count;
    const S clearance = d - radii(i) - padding;
    if (clearance < part.min_clearance) {
      part.min_clearance = clearance;
      part.closest_sphere = i;
    }
    if (clearance < S(0)) ++part.colliding;
    const S depth = margin - clearance;
    if (depth > S(0)) {
      part.penetration(i) = depth;
      part.penetration_sum += depth;
      part.overlap_volume += shell_volume(radii(i), depth);
      ++part.within_margin;
    }
  };
  if constexpr (HasLowerBounds<F, decltype(C.col(0))>) {
    if (!all && G == nullptr) {
      bounded_field_part(field, C, radii, padding, margin, mask, account, activation, dist, scratch, part);
      part.eta = part.overlap_volume / total_volume;
      return;
    }
  }
  Vector3<S> g;
  for (Index i = 0; i < n; ++i) {
    if (!use(i)) {
      dist(i) = std::numeric_limits<S>::infinity();
      if (G != nullptr) G->col(i).setZero();
      continue;
    }
    if (G != nullptr) {
      account(i, field.distance(C.col(i), &g));
      G->col(i) = g;
    } else {
      account(i, field.distance(C.col(i)));
    }
  }
  part.eta = part.overlap_volume / total_volume;
}

}  // namespace detail

/// Fills `report` for configuration q: sphere centres, the environment part, the static-body part
/// and the self-collision part. Allocation-free once `report` exists (tested).
template <PlanningRobot R, SignedDistanceField FE, SignedDistanceField FS, class Dq>
void collision_report(const R& robot, const CollisionFields<FE, FS>& fields,
                      const SelfCollisionPairs<typename R::Scalar>& self_pairs, const Eigen::MatrixBase<Dq>& q,
                      CollisionReport<R>& report) {
  using S = typename R::Scalar;
  static_assert(std::same_as<typename FE::Scalar, S> && std::same_as<typename FS::Scalar, S>,
                "fields and robot must use one scalar");
  check(fields.environment != nullptr && fields.static_body != nullptr,
        "collision_report: fields.environment and fields.static_body must be set (use an empty PrimitiveUnion "
        "for a robot without a static body)");
  for (S m : {fields.environment_margin, fields.static_body_margin, fields.padding, fields.self_margin})
    check(std::isfinite(m) && m >= S(0), "collision_report: margins and padding must be finite and >= 0, got ", m);
  check(fields.static_body_spheres.empty() || static_cast<Index>(fields.static_body_spheres.size()) == robot.num_spheres(),
        "collision_report: fields.static_body_spheres has ", fields.static_body_spheres.size(),
        " entries, the robot ", robot.num_spheres(), " spheres");
  check(self_pairs.num_spheres() == robot.num_spheres(), "collision_report: self_pairs were made for ",
        self_pairs.num_spheres(), " spheres, the robot has ", robot.num_spheres());
  check(self_pairs.padding() == fields.padding, "collision_report: self_pairs use padding ", self_pairs.padding(),
        ", the fields ", fields.padding);
  check_size(q.size(), robot.dof(), "collision_report: q");
  check_size(report.centers.cols(), robot.num_spheres(), "collision_report: report (made for another robot)");
  if (report.gradients && report.gradient_env.cols() != robot.num_spheres()) {
    report.gradient_env.resize(3, robot.num_spheres());  // first use with gradients only
    report.gradient_static.resize(3, robot.num_spheres());
  }
  sphere_centers(robot, report.data, q, report.centers);
  const S volume = spheres_volume<S>(robot.radii());
  const bool all = report.all_distances || report.gradients;
  check(!(report.activation_distance < S(0)), "collision_report: report.activation_distance must be >= 0, got ",
        report.activation_distance);
  self_pairs.evaluate(report.centers, fields.self_margin, report.self_result);
  static const std::vector<std::uint8_t> kEveryone;
  detail::field_part(*fields.environment, report.centers, robot.radii(), fields.padding, fields.environment_margin,
                     kEveryone, volume, report.activation_distance, all,
                     report.gradients ? &report.gradient_env : nullptr, report.distance_env, report.scratch,
                     report.environment);
  detail::field_part(*fields.static_body, report.centers, robot.radii(), fields.padding, fields.static_body_margin,
                     fields.static_body_spheres, volume, report.activation_distance, all,
                     report.gradients ? &report.gradient_static : nullptr, report.distance_static, report.scratch,
                     report.static_body);
  auto& self = report.self;
  const auto& sr = report.self_result;
  self.margin = fields.self_margin;
  self.min_clearance = sr.min_clearance;
  self.closest_sphere = sr.closest_i;
  self.penetration = sr.penetration;
  self.penetration_sum = sr.penetration.sum();
  self.overlap_volume = S(0);
  self.within_margin = 0;
  for (Index i = 0; i < robot.num_spheres(); ++i)
    if (sr.penetration(i) > S(0)) {
      self.overlap_volume += detail::shell_volume(robot.radii()(i), sr.penetration(i));
      ++self.within_margin;
    }
  self.eta = self.overlap_volume / volume;
  self.colliding = sr.colliding_pairs;
  self.outside_count = 0;
  self.exact_queries = sr.sphere_pairs_tested;
}

}  // namespace motiongen::collision
