// collision_report: the one collision call the planner makes, over one configuration or a
// dof x K batch (STOMP's rollouts), folding over any list of collision parts (thesis ch. 4.4.1).
//
// Three separate types: CollisionOptions (what to compute, shared), CollisionScratch (the robot's
// buffers, one per thread) and CollisionResult (one per configuration, a PartReport per part in
// the order the parts were given). K rollouts run on T threads with T scratches and one vector of
// K results, each thread passing its slice of Q and of the results: nothing is copied.
//
//   auto parts = collision_parts(environment_part(env, 0.05), static_body_part(body, 0.01, mask),
//                                self_part(pairs, 0.0), attached_part(box, frame, X_F_O, 0.02));
//   CollisionScratch<SphereRobot<>> scratch(robot);
//   auto results = make_collision_results(robot, parts, K);
//   collision_report(robot, parts, options, Q, scratch, results);
//
// The batch is validated once (sizes, finiteness of every configuration, every part); the loop
// over configurations then runs unchecked and allocation-free (tested).
#pragma once

#include <cmath>
#include <span>
#include <tuple>
#include <utility>
#include <vector>

#include "motiongen/collision/collision_parts.hpp"

namespace motiongen::collision {

/// A list of parts, evaluated in order (a fold: no virtual call). The parts reference their
/// fields and pairs: those must outlive the list.
template <class... Parts>
struct CollisionParts {
  std::tuple<Parts...> parts;
  static constexpr std::size_t size() { return sizeof...(Parts); }
};

template <class... Parts>
CollisionParts<Parts...> collision_parts(Parts... parts) {
  return CollisionParts<Parts...>{std::tuple<Parts...>(std::move(parts)...)};
}

/// One configuration's answer: one report per part, in the order of the parts list.
template <class S = double>
struct CollisionResult {
  CollisionResult() = default;
  CollisionResult(std::size_t num_parts, Index num_spheres) : parts(num_parts) {
    for (auto& p : parts) {
      p.penetration = VectorX<S>::Zero(num_spheres);
      p.distance = VectorX<S>::Zero(num_spheres);
    }
  }
  std::vector<PartReport<S>> parts;

  [[nodiscard]] const PartReport<S>& operator[](std::size_t i) const { return parts[i]; }
  [[nodiscard]] PartReport<S>& operator[](std::size_t i) { return parts[i]; }
  /// Some part's padded spheres touch or penetrate (margins ignored), or a sphere lies outside a
  /// field's domain (a grid that reads kOutsideDistance there).
  [[nodiscard]] bool in_collision() const {
    for (const auto& p : parts)
      if (p.colliding > 0 || p.outside_count > 0) return true;
    return false;
  }
  /// The smallest clearance over the parts (+inf with none).
  [[nodiscard]] S min_clearance() const {
    S m = std::numeric_limits<S>::infinity();
    for (const auto& p : parts) m = std::min(m, p.min_clearance);
    return m;
  }
};

/// K results sized for this robot and parts list.
template <PlanningRobot R, class... Parts>
std::vector<CollisionResult<typename R::Scalar>> make_collision_results(const R& robot,
                                                                        const CollisionParts<Parts...>& parts,
                                                                        Index K = 1) {
  check(K >= 0, "make_collision_results: K must be >= 0, got ", K);
  return std::vector<CollisionResult<typename R::Scalar>>(static_cast<std::size_t>(K),
                                                          CollisionResult<typename R::Scalar>(parts.size(),
                                                                                              robot.num_spheres()));
}

/// The robot's buffers of one thread: its Data, and the centres and frame poses of the last call
/// (centre s of configuration k in column k*S + s, frame f at k*F + f). Sized for `max_batch`
/// configurations; a larger batch grows it (allocating only then).
template <PlanningRobot R>
struct CollisionScratch {
  using S = typename R::Scalar;
  explicit CollisionScratch(const R& robot, Index max_batch = 1)
      : data(robot.make_data()),
        num_spheres(robot.num_spheres()),
        num_frames(robot.num_frames()),
        part(robot.num_spheres()) {
    check(max_batch >= 1, "CollisionScratch: max_batch must be >= 1, got ", max_batch);
    reserve(max_batch);
  }
  void reserve(Index K) {
    if (centers.cols() < num_spheres * K) centers.resize(3, num_spheres * K);
    if (frames.size() < static_cast<std::size_t>(num_frames * K)) frames.resize(static_cast<std::size_t>(num_frames * K));
  }
  /// Centres of configuration k of the last call (3 x S).
  [[nodiscard]] auto centers_of(Index k) const { return centers.middleCols(k * num_spheres, num_spheres); }
  /// Reported frame poses of configuration k of the last call.
  [[nodiscard]] std::span<const Pose<S>> frames_of(Index k) const {
    return std::span<const Pose<S>>(frames).subspan(static_cast<std::size_t>(k * num_frames),
                                                    static_cast<std::size_t>(num_frames));
  }

  typename R::Data data;
  Index num_spheres;
  int num_frames;
  Matrix3X<S> centers;
  std::vector<Pose<S>> frames;
  PartScratch<S> part;
};

/// Fills results[k] for configuration Q.col(k), k < K = Q.cols(): one PartReport per part.
/// Validates once (Q's rows and finiteness, the results' and scratch's sizes, the options, each
/// part), then evaluates every configuration unchecked. Allocation-free once the scratch holds K
/// configurations and the results were used once with these options (tested).
template <PlanningRobot R, class... Parts>
void collision_report(const R& robot, const CollisionParts<Parts...>& parts,
                      const CollisionOptions<typename R::Scalar>& options,
                      const Eigen::Ref<const MatrixX<typename R::Scalar>>& Q, CollisionScratch<R>& scratch,
                      std::span<CollisionResult<typename R::Scalar>> results) {
  using S = typename R::Scalar;
  static_assert((CollisionPartFor<Parts, S> && ...), "every part must satisfy CollisionPartFor<Part, robot's Scalar>");
  const Index n = robot.num_spheres();
  const Index K = Q.cols();
  check(Q.rows() == robot.dof(), "collision_report: Q must have one row per joint (", robot.dof(), "), got ", Q.rows(),
        " rows");
  if (!Q.allFinite())
    for (Index k = 0; k < K; ++k)
      for (Index j = 0; j < Q.rows(); ++j)
        check(std::isfinite(Q(j, k)), "collision_report: Q(", j, ", ", k, ") (joint ", j, " of configuration ", k,
              ") is not finite: ", Q(j, k));
  check(static_cast<Index>(results.size()) == K, "collision_report: results has ", results.size(),
        " entries, Q has ", K, " configurations (columns)");
  check(scratch.num_spheres == n && scratch.num_frames == robot.num_frames(),
        "collision_report: the scratch was made for a robot with ", scratch.num_spheres, " spheres and ",
        scratch.num_frames, " frames, this one has ", n, " and ", robot.num_frames());
  check(std::isfinite(options.padding) && options.padding >= S(0),
        "collision_report: options.padding must be finite and >= 0, got ", options.padding);
  check(!(options.activation_distance < S(0)) && !std::isnan(options.activation_distance),
        "collision_report: options.activation_distance must be >= 0, got ", options.activation_distance);
  // Every part, once, told its position in the list (for its messages).
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (std::get<I>(parts.parts).validate(PartContext<S>{n, robot.num_frames(), options.padding, static_cast<int>(I)}),
     ...);
  }(std::index_sequence_for<Parts...>{});
  for (std::size_t k = 0; k < results.size(); ++k) {
    auto& r = results[k];
    check(r.parts.size() == parts.size(), "collision_report: results[", k, "] was made for ", r.parts.size(),
          " parts, the call has ", parts.size(), " (use make_collision_results)");
    for (auto& p : r.parts) {
      check(p.penetration.size() == n && p.distance.size() == n, "collision_report: results[", k,
            "] was made for ", p.penetration.size(), " spheres, the robot has ", n);
      if (options.gradients && p.gradient.cols() != n) p.gradient.resize(3, n);  // first use with gradients only
    }
  }
  if (K == 0) return;
  scratch.reserve(K);
  const auto nf = static_cast<std::size_t>(robot.num_frames());
  auto centers = scratch.centers.leftCols(n * K);
  sphere_centers(robot, scratch.data, Q, centers,
                 std::span<Pose<S>>(scratch.frames.data(), nf * static_cast<std::size_t>(K)));
  const S volume = spheres_volume<S>(robot.radii());
  // The unchecked loop: each configuration's centres and frames through every part, in order.
  for (Index k = 0; k < K; ++k) {
    const PartInput<S> input{scratch.centers.middleCols(k * n, n),
                             std::span<const Pose<S>>(scratch.frames.data() + static_cast<std::size_t>(k) * nf, nf),
                             robot.radii(), volume, options};
    auto& r = results[static_cast<std::size_t>(k)];
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (std::get<I>(parts.parts).evaluate(input, scratch.part, r.parts[I]), ...);
    }(std::index_sequence_for<Parts...>{});
  }
}

/// One configuration q (the K = 1 case).
template <PlanningRobot R, class... Parts>
void collision_report(const R& robot, const CollisionParts<Parts...>& parts,
                      const CollisionOptions<typename R::Scalar>& options,
                      const Eigen::Ref<const MatrixX<typename R::Scalar>>& q, CollisionScratch<R>& scratch,
                      CollisionResult<typename R::Scalar>& result) {
  check(q.cols() == 1, "collision_report: q must be one configuration (one column), got ", q.cols(), " columns");
  collision_report(robot, parts, options, q, scratch, std::span<CollisionResult<typename R::Scalar>>(&result, 1));
}

}  // namespace motiongen::collision
