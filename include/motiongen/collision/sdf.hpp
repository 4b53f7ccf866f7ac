// The SignedDistanceField seam: what the planner's obstacle costs and validity checks query.
//
// DESIGN.md, "Signed distance field": distance(p_W) in metres, negative inside, NOT squared;
// the gradient is computed only when asked; a batched query over a 3 x N matrix of world points.
// Analytic primitives (primitives.hpp), their unions and posed voxel grids (voxel_sdf.hpp)
// satisfy it, so costs are templates over the field and make no virtual call per sphere.
// Thesis ch. 4.4.1: the environment and the static robot body are two such fields.
#pragma once

#include <concepts>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "motiongen/core/error.hpp"
#include "motiongen/core/pose.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::collision {

template <class S> using AlignedBox3 = Eigen::AlignedBox<S, 3>;

/// What a batched query reports besides the distances. `outside_count` is the number of query
/// points outside the field's domain (a voxel grid's region; always 0 for analytic fields).
/// Such points read `kOutsideDistance` and validity checks must treat them as in collision.
struct SdfQueryStats {
  Index outside_count = 0;
};

/// The value a field returns for a point outside its domain (a voxel grid's region): a large
/// negative distance, so "d < radius" style checks see a collision without a special case.
/// Its gradient is zero. It is finite, so penetration sums stay finite.
template <class S>
inline constexpr S kOutsideDistance = S(-1e6);

template <class F>
concept SignedDistanceField = requires(const F& field, const Vector3<typename F::Scalar>& p_W,
                                       Vector3<typename F::Scalar>* grad_W, const Matrix3X<typename F::Scalar>& P_W,
                                       VectorX<typename F::Scalar>& d, Matrix3X<typename F::Scalar>& G_W) {
  typename F::Scalar;  // double or float
  // Signed distance of a world point in metres: > 0 outside, < 0 inside, 0 on the surface; not
  // squared. kOutsideDistance<Scalar> outside the field's domain.
  { field.distance(p_W) } -> std::same_as<typename F::Scalar>;
  // The same value; also writes the world-frame gradient (|grad| ~ 1 away from the medial axis)
  // when grad_W is not null. Computed only when asked.
  { field.distance(p_W, grad_W) } -> std::same_as<typename F::Scalar>;
  // Batched: d(i) = distance(P_W.col(i)); d must already have P_W.cols() entries (checked). The
  // stats count the points outside the domain. Allocation-free.
  { field.distances(P_W, d) } -> std::same_as<SdfQueryStats>;
  // Batched with gradients: G_W.col(i) = gradient at P_W.col(i); G_W is 3 x N (checked).
  { field.distances(P_W, d, G_W) } -> std::same_as<SdfQueryStats>;
  // World-frame axis-aligned box that contains the zero level set (for a grid: its region, the
  // domain outside which points are reported as outside).
  { field.bounds() } -> std::same_as<AlignedBox3<typename F::Scalar>>;
};

namespace detail {

/// A pose given by the user: finite, R a rotation (orthonormal, det +1) to a tolerance that
/// float inputs meet. `what` names the argument in the message.
template <class S>
void check_pose(const Pose<S>& X, const char* what) {
  check_finite(X.R, what, ".R");
  check_finite(X.p, what, ".p");
  const S tol = S(1e3) * Eigen::NumTraits<S>::epsilon();
  const S ortho = (X.R.transpose() * X.R - Matrix3<S>::Identity()).cwiseAbs().maxCoeff();
  check(ortho <= tol && X.R.determinant() > S(0), what, ".R is not a rotation (max |R^T R - I| = ",
        static_cast<double>(ortho), ", det = ", static_cast<double>(X.R.determinant()), ")");
}

/// A query point: every entry finite (a NaN would silently read as "outside" or propagate).
template <class S>
void check_query_point(const Vector3<S>& p_W, const char* field) {
  if (!p_W.allFinite()) check_finite(p_W, field, "::distance: query point p_W");
}

/// Sizes of a batched query, and finiteness of its points.
template <class S>
void check_batch(const Eigen::Ref<const Matrix3X<S>>& P_W, Index d_size, const char* field) {
  check_size(d_size, P_W.cols(), field, "::distances: output d (one entry per column of P_W)");
  if (!P_W.allFinite()) check_finite(P_W, field, "::distances: query points P_W");
}

/// The batched queries of a field that has no "outside" (analytic fields), from its unchecked
/// eval(p_W, grad_W): checks the sizes and points once, then evaluates every column.
template <class S, class Eval>
SdfQueryStats batch_distances(const Eigen::Ref<const Matrix3X<S>>& P_W, Eigen::Ref<VectorX<S>> d, const char* field,
                              const Eval& eval) {
  check_batch<S>(P_W, d.size(), field);
  for (Index i = 0; i < P_W.cols(); ++i) d(i) = eval(P_W.col(i), nullptr);
  return {};
}

template <class S, class Eval>
SdfQueryStats batch_distances(const Eigen::Ref<const Matrix3X<S>>& P_W, Eigen::Ref<VectorX<S>> d,
                              Eigen::Ref<Matrix3X<S>> G_W, const char* field, const Eval& eval) {
  check_batch<S>(P_W, d.size(), field);
  check_size(G_W.cols(), P_W.cols(), field, "::distances: gradients G_W (columns)");
  Vector3<S> g;
  for (Index i = 0; i < P_W.cols(); ++i) {
    d(i) = eval(P_W.col(i), &g);
    G_W.col(i) = g;
  }
  return {};
}

/// World-frame AABB of a box given in frame X by its centre and half extents there.
template <class S>
AlignedBox3<S> transformed_box(const Pose<S>& X, const Vector3<S>& centre, const Vector3<S>& half) {
  const Vector3<S> c = X * centre;
  const Vector3<S> e = X.R.cwiseAbs() * half;
  return AlignedBox3<S>(c - e, c + e);
}

}  // namespace detail

/// The checked entry points of a SignedDistanceField -- distance(p_W, grad_W) and both batched
/// distances() -- from Derived's unchecked `eval(p_W, grad_W)` and its `kName` (used in messages):
/// the one implementation for the analytic and brute-force fields (primitives, unions, meshes).
template <class Derived, class S>
class FieldQueries {
 public:
  using Scalar = S;

  [[nodiscard]] S distance(const Vector3<S>& p_W, Vector3<S>* grad_W = nullptr) const {
    detail::check_query_point(p_W, Derived::kName);
    return self().eval(p_W, grad_W);
  }

  SdfQueryStats distances(const Eigen::Ref<const Matrix3X<S>>& P_W, Eigen::Ref<VectorX<S>> d) const {
    return detail::batch_distances<S>(P_W, d, Derived::kName,
                                      [this](const auto& p, Vector3<S>* g) { return self().eval(p, g); });
  }

  SdfQueryStats distances(const Eigen::Ref<const Matrix3X<S>>& P_W, Eigen::Ref<VectorX<S>> d,
                          Eigen::Ref<Matrix3X<S>> G_W) const {
    return detail::batch_distances<S>(P_W, d, G_W, Derived::kName,
                                      [this](const auto& p, Vector3<S>* g) { return self().eval(p, g); });
  }

 private:
  [[nodiscard]] const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace motiongen::collision
