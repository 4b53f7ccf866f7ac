// collision_parts: the parts a collision report folds over, and the concept a user's own part
// satisfies (thesis ch. 4.4.1).
//
// Every part answers, for one configuration's sphere centres (and the robot's reported frame
// poses), the same questions with its own margin: the padded spheres' minimum clearance (d_obst of
// eq. 4.7), per-sphere penetration depths and their sum (the original STOMP obstacle cost), and
// the worst-case overlap volume with the collision severity factor eta (eq. 4.5-4.6):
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
// Parts: FieldPart (any SignedDistanceField in the world: the environment, the static body, with
// an optional sphere mask), AttachedFieldPart (a field that moves with one of the robot's reported
// frames: a held object) and SelfCollisionPart. A user's part is any type satisfying
// CollisionPartFor; collision_report.hpp folds over a list of them.
//
// Speed: with a VoxelSdf a field part first reads every sphere's exact lower bound (one load
// each, in one vectorized pass), then computes the exact trilinear value of the sphere with the
// smallest bound and of every sphere whose bound is below the margin or the best clearance so far;
// the results are the same as evaluating every sphere (tested), unless all distances are asked.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "motiongen/collision/sdf.hpp"
#include "motiongen/collision/self_collision.hpp"
#include "motiongen/collision/sphere_robot.hpp"

namespace motiongen::collision {

/// Options of one collision_report call, shared by every part.
template <class S = double>
struct CollisionOptions {
  S padding = S(0);            // added to every sphere radius (>= 0; self-collision pairs must use the same)
  bool all_distances = false;  // compute every sphere's exact field distance (else only as needed)
  bool gradients = false;      // also every sphere's field gradient (implies all_distances)
  // Below this clearance the fields' min_clearance is exact; above it a part may stop at a lower
  // bound (the obstacle cost's d_max: beyond it the cost is 0 anyway). +inf: always exact.
  S activation_distance = std::numeric_limits<S>::infinity();
};

/// One part's answer for one configuration.
template <class S = double>
struct PartReport {
  S margin = S(0);
  // min_i (d_i - r_i - padding): the padded spheres' clearance; < 0 means they penetrate. For a
  // field: exact. For self: see SelfCollisionResult::min_clearance.
  S min_clearance = std::numeric_limits<S>::infinity();
  Index closest_sphere = -1;
  // False when min_clearance is a lower bound: every sphere's bound exceeded the options'
  // activation distance (it is then itself above it). Always true for self (see its doc).
  bool min_clearance_exact = true;
  VectorX<S> penetration;  // per sphere: d_p,i (>= 0, not clamped)
  S penetration_sum = S(0);
  S overlap_volume = S(0);  // sum_i v_i (m^3)
  S eta = S(0);             // overlap_volume / the model's volume, in [0, 1]
  Index colliding = 0;      // spheres (field) or pairs (self) whose padded clearance is < 0
  Index within_margin = 0;  // spheres with d_p > 0
  Index outside_count = 0;  // field: spheres whose centre lies outside the field's domain
  Index exact_queries = 0;  // field: exact evaluations made (the rest used lower bounds); self: pairs
  Index bound_queries = 0;  // field: sphere lower bounds read (the rest were exact from the start)
  // Fields: per sphere, the field distance at the centre (exact when all_distances or gradients;
  // NaN where not evaluated, +inf where masked), and with gradients the world-frame gradient.
  VectorX<S> distance;
  Matrix3X<S> gradient;
};

namespace detail {
// Scratch of the bounded path, sized on first use.
template <class S>
struct BoundScratch {
  VectorX<S> sphere_bound;       // per sphere: clearance lower bound (+inf once evaluated or masked)
  std::vector<Index> candidate;  // spheres whose bound is below the threshold
};
}  // namespace detail

/// Per-thread buffers every part may use (one per CollisionScratch).
template <class S = double>
struct PartScratch {
  explicit PartScratch(Index num_spheres = 0) : local(3, num_spheres) {}
  detail::BoundScratch<S> bounds;
  Matrix3X<S> local;  // centres in a moving field's frame (AttachedFieldPart)
  SelfCollisionResult<S> self;
};

/// What a part sees of one configuration. Built by collision_report after it validated the call.
template <class S = double>
struct PartInput {
  Eigen::Ref<const Matrix3X<S>> centers;  // 3 x S world-frame sphere centres
  std::span<const Pose<S>> frames;        // the robot's reported frames (PlanningRobot::num_frames())
  const VectorX<S>& radii;
  S total_volume;  // of the sphere model: eta's denominator
  const CollisionOptions<S>& options;
};

/// What a part is checked against once per call, before any configuration is evaluated.
template <class S = double>
struct PartContext {
  Index num_spheres = 0;
  int num_frames = 0;
  S padding = S(0);
  int index = 0;  // the part's position in the list (for messages)
};

/// A part of the collision report. `validate(context)` runs once per call and throws a
/// motiongen::Error naming what is wrong (a missing field, a bad margin, a mask of the wrong
/// size, a frame the robot does not report); `evaluate(input, scratch, report)` runs per
/// configuration, unchecked and allocation-free, and fills every field of the report.
template <class P, class S>
concept CollisionPartFor = requires(const P& part, const PartContext<S>& context, const PartInput<S>& input,
                                    PartScratch<S>& scratch, PartReport<S>& report) {
  part.validate(context);
  part.evaluate(input, scratch, report);
};

namespace detail {

inline void check_margin(double m, int index, const char* what) {
  check(std::isfinite(m) && m >= 0, "collision_report: part ", index, " (", what, "): margin must be finite and >= 0, got ",
        m);
}

inline void check_mask(const std::vector<std::uint8_t>& mask, Index num_spheres, int index, const char* what) {
  check(mask.empty() || static_cast<Index>(mask.size()) == num_spheres, "collision_report: part ", index, " (", what,
        "): the sphere mask has ", mask.size(), " entries, the robot ", num_spheres, " spheres");
}

template <class S>
S shell_volume(S r, S depth) {
  const S d = std::clamp(depth, S(0), r);
  const S inner = r - d;
  return kBallVolumeFactor<S> * (r * r * r - inner * inner * inner);
}

// A field's distance without the per-point finiteness check, where the field offers one
// (VoxelSdf::distance_unchecked, FieldQueries' eval): the report validated the batch (finite
// configurations give finite centres), so its inner loop runs unchecked.
template <class F, class P>
typename F::Scalar unchecked_distance(const F& field, const P& p, Vector3<typename F::Scalar>* g) {
  if constexpr (requires { field.distance_unchecked(p, g); })
    return field.distance_unchecked(p, g);
  else if constexpr (requires { field.eval(p, g); })
    return field.eval(p, g);
  else
    return field.distance(Vector3<typename F::Scalar>(p), g);
}

template <class F, class P>
concept HasLowerBounds = requires(const F& f, const P& p, const Matrix3X<typename F::Scalar>& C,
                                  VectorX<typename F::Scalar>& lb) {
  { f.distance_unchecked(p) } -> std::convertible_to<typename F::Scalar>;
  f.lower_bounds(C, lb);
};

// The bounded path of field_part. Every sphere's exact block lower bound comes from one batched
// pass (field.lower_bounds); the exact value is needed only below the threshold
// max(min(best exact clearance so far, activation), margin). The smallest bound is evaluated
// first, so that the threshold drops early, then every bound still below the (falling)
// threshold. The smallest bound skipped is kept: the reported minimum is the smaller of it and
// the best exact clearance, so it is exact below `activation` and a bound above it. The results
// are those of evaluating every sphere (tested).
template <class S, class F, class Account>
void bounded_field_part(const F& field, const Eigen::Ref<const Matrix3X<S>>& C, const VectorX<S>& radii, S padding, S margin,
                        const std::vector<std::uint8_t>& mask, const Account& account, S activation,
                        VectorX<S>& dist, BoundScratch<S>& scratch, PartReport<S>& part) {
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
void field_part(const F& field, const Eigen::Ref<const Matrix3X<S>>& C, const VectorX<S>& radii, S padding, S margin,
                const std::vector<std::uint8_t>& mask, S total_volume, S activation, bool all, Matrix3X<S>* G,
                VectorX<S>& dist, BoundScratch<S>& scratch, PartReport<S>& part) {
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
      account(i, unchecked_distance(field, C.col(i), &g));
      G->col(i) = g;
    } else {
      account(i, unchecked_distance(field, C.col(i), static_cast<Vector3<S>*>(nullptr)));
    }
  }
  part.eta = part.overlap_volume / total_volume;
}

}  // namespace detail

/// A field in the world frame (the environment, the robot's static body) with its margin. The
/// field is referenced, not copied: it must outlive the part. `spheres`: per sphere, 1 = tested
/// against this field; empty = every sphere (the static body masks each arm's first link).
template <SignedDistanceField F>
struct FieldPart {
  using Scalar = typename F::Scalar;
  const F* field = nullptr;
  Scalar margin = Scalar(0);
  std::vector<std::uint8_t> spheres;
  const char* label = "field";  // names the part in error messages

  void validate(const PartContext<Scalar>& c) const {
    check(field != nullptr, "collision_report: part ", c.index, " (", label, "): no field set");
    detail::check_margin(static_cast<double>(margin), c.index, label);
    detail::check_mask(spheres, c.num_spheres, c.index, label);
  }
  void evaluate(const PartInput<Scalar>& in, PartScratch<Scalar>& scratch, PartReport<Scalar>& out) const {
    const bool all = in.options.all_distances || in.options.gradients;
    detail::field_part<Scalar>(*field, in.centers, in.radii, in.options.padding, margin, spheres, in.total_volume,
                       in.options.activation_distance, all, in.options.gradients ? &out.gradient : nullptr,
                       out.distance, scratch.bounds, out);
  }
};

/// The environment field and its margin.
template <SignedDistanceField F>
FieldPart<F> environment_part(const F& field, typename F::Scalar margin) {
  return FieldPart<F>{&field, margin, {}, "environment"};
}

/// The static-body field, its margin and the sphere mask (StaticBodyField::sphere_mask).
template <SignedDistanceField F>
FieldPart<F> static_body_part(const F& field, typename F::Scalar margin, std::vector<std::uint8_t> spheres = {}) {
  return FieldPart<F>{&field, margin, std::move(spheres), "static body"};
}

/// A field that moves with one of the robot's reported frames (a held object): `field` is
/// expressed in the object frame O, placed at X_F_O in reported frame `frame` (an index into
/// the robot's frames). The centres are moved into O, queried, and gradients rotated back to the
/// world. A voxel field here should read a lower bound outside its grid
/// (OutsidePolicy::kLowerBound), since outside a held object's grid is free space. Mask out the
/// spheres of the hand that holds it.
template <SignedDistanceField F>
struct AttachedFieldPart {
  using Scalar = typename F::Scalar;
  const F* field = nullptr;
  int frame = -1;
  Pose<Scalar> X_F_O;
  Scalar margin = Scalar(0);
  std::vector<std::uint8_t> spheres;
  const char* label = "attached field";

  void validate(const PartContext<Scalar>& c) const {
    check(field != nullptr, "collision_report: part ", c.index, " (", label, "): no field set");
    check(frame >= 0 && frame < c.num_frames, "collision_report: part ", c.index, " (", label, "): frame ", frame,
          " is not one the robot reports (it reports ", c.num_frames, ")");
    detail::check_margin(static_cast<double>(margin), c.index, label);
    detail::check_mask(spheres, c.num_spheres, c.index, label);
    detail::check_pose(X_F_O, "collision_report: attached field X_F_O");
  }
  void evaluate(const PartInput<Scalar>& in, PartScratch<Scalar>& scratch, PartReport<Scalar>& out) const {
    const Pose<Scalar> X_W_O = in.frames[static_cast<std::size_t>(frame)] * X_F_O;
    auto& C_O = scratch.local;
    C_O.noalias() = X_W_O.R.transpose() * in.centers;
    C_O.colwise() -= X_W_O.R.transpose() * X_W_O.p;
    const bool all = in.options.all_distances || in.options.gradients;
    detail::field_part<Scalar>(*field, C_O, in.radii, in.options.padding, margin, spheres, in.total_volume,
                       in.options.activation_distance, all, in.options.gradients ? &out.gradient : nullptr,
                       out.distance, scratch.bounds, out);
    if (in.options.gradients)
      for (Index i = 0; i < out.gradient.cols(); ++i) out.gradient.col(i) = (X_W_O.R * out.gradient.col(i)).eval();
  }
};

template <SignedDistanceField F>
AttachedFieldPart<F> attached_part(const F& field, int frame, const Pose<typename F::Scalar>& X_F_O,
                                   typename F::Scalar margin, std::vector<std::uint8_t> spheres = {}) {
  return AttachedFieldPart<F>{&field, frame, X_F_O, margin, std::move(spheres), "attached field"};
}

/// Self-collision: the robot's sphere pairs (built with the options' padding) and their margin.
template <class S = double>
struct SelfCollisionPart {
  const SelfCollisionPairs<S>* pairs = nullptr;
  S margin = S(0);

  void validate(const PartContext<S>& c) const {
    check(pairs != nullptr, "collision_report: part ", c.index, " (self): no SelfCollisionPairs set");
    detail::check_margin(static_cast<double>(margin), c.index, "self");
    check(pairs->num_spheres() == c.num_spheres, "collision_report: part ", c.index,
          " (self): the pairs were made for ", pairs->num_spheres(), " spheres, the robot has ", c.num_spheres);
    check(pairs->padding() == c.padding, "collision_report: part ", c.index, " (self): the pairs use padding ",
          pairs->padding(), ", the options ", c.padding);
  }
  void evaluate(const PartInput<S>& in, PartScratch<S>& scratch, PartReport<S>& out) const {
    auto& sr = scratch.self;
    pairs->reserve(sr);  // sizes only (first use)
    pairs->evaluate_unchecked(in.centers, margin, sr);  // validate() checked the margin; the report, the centres
    out.margin = margin;
    out.min_clearance = sr.min_clearance;
    out.closest_sphere = sr.closest_i;
    out.min_clearance_exact = true;
    out.penetration = sr.penetration;
    out.penetration_sum = sr.penetration.sum();
    out.overlap_volume = S(0);
    out.within_margin = 0;
    for (Index i = 0; i < sr.penetration.size(); ++i)
      if (sr.penetration(i) > S(0)) {
        out.overlap_volume += detail::shell_volume(in.radii(i), sr.penetration(i));
        ++out.within_margin;
      }
    out.eta = out.overlap_volume / in.total_volume;
    out.colliding = sr.colliding_pairs;
    out.outside_count = 0;
    out.exact_queries = sr.sphere_pairs_tested;
    out.bound_queries = 0;
  }
};

template <class S>
SelfCollisionPart<S> self_part(const SelfCollisionPairs<S>& pairs, S margin = S(0)) {
  return SelfCollisionPart<S>{&pairs, margin};
}

}  // namespace motiongen::collision
