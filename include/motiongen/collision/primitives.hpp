// Analytic signed distance fields: box, sphere, cylinder, capsule, each in its own pose, and
// their union. Exact (closed forms), so they serve as obstacles in tests, as the truth against
// which voxel fields are measured, and as the sources that voxel grids are rasterized from.
//
// Conventions follow URDF and FCL: Box(size) takes full side lengths; Cylinder(radius, length) and
// Capsule(radius, length) have their axis along the shape frame's z, centred at its origin, and
// `length` is the full length of the cylindrical part (a capsule is longer by 2 radius). Distances
// are in metres, negative inside, not squared (sdf.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <variant>
#include <vector>

#include "motiongen/collision/sdf.hpp"

namespace motiongen::collision {

/// The members every posed primitive shares; Derived provides
///   S local_distance(const Vector3<S>& q, Vector3<S>* g) const   (q, g in the shape frame)
///   Vector3<S> local_half_extents() const                       (AABB in the shape frame)
template <class Derived, class S>
class PosedPrimitive : public FieldQueries<Derived, S> {
 public:
  using Scalar = S;

  [[nodiscard]] const Pose<S>& pose() const { return X_W_S_; }

  [[nodiscard]] AlignedBox3<S> bounds() const {
    return detail::transformed_box<S>(X_W_S_, Vector3<S>::Zero(), self().local_half_extents());
  }

  /// Unchecked evaluation (the caller validated p_W); used by unions and rasterization.
  template <class D>
  S eval(const Eigen::MatrixBase<D>& p_W, Vector3<S>* grad_W) const {
    const Vector3<S> q = X_S_W_ * p_W;
    if (grad_W == nullptr) return self().local_distance(q, nullptr);
    Vector3<S> g;
    const S d = self().local_distance(q, &g);
    *grad_W = X_W_S_.R * g;
    return d;
  }

 protected:
  explicit PosedPrimitive(const Pose<S>& X_W_S) : X_W_S_(X_W_S) {
    detail::check_pose(X_W_S, Derived::kPoseName);
    X_S_W_ = X_W_S.inverse();
  }

  static S sign(S x) { return x < S(0) ? S(-1) : S(1); }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }

  Pose<S> X_W_S_;
  Pose<S> X_S_W_;
};

/// Box with full side lengths `size`, centred at its frame's origin.
template <class S = double>
class Box : public PosedPrimitive<Box<S>, S> {
 public:
  static constexpr const char* kName = "Box";
  static constexpr const char* kPoseName = "Box: pose X_W_S";

  Box(const Pose<S>& X_W_S, const Vector3<S>& size) : PosedPrimitive<Box<S>, S>(X_W_S), half_(size / S(2)) {
    check_finite(size, "Box: size");
    check(size.minCoeff() > S(0), "Box: every side length must be positive, got size = (", size.x(), ", ",
          size.y(), ", ", size.z(), ")");
  }

  [[nodiscard]] Vector3<S> size() const { return S(2) * half_; }
  [[nodiscard]] Vector3<S> local_half_extents() const { return half_; }

  S local_distance(const Vector3<S>& q, Vector3<S>* g) const {
    const Vector3<S> a = q.cwiseAbs() - half_;
    Index axis = 0;
    const S a_max = a.maxCoeff(&axis);
    if (a_max > S(0)) {  // outside: distance to the nearest point of the box
      const Vector3<S> o = a.cwiseMax(S(0));
      const S n = o.norm();
      if (g != nullptr)
        for (int k = 0; k < 3; ++k) (*g)(k) = this->sign(q(k)) * o(k) / n;
      return n;
    }
    if (g != nullptr) {  // inside: the nearest face; ties (medial planes) take the first axis
      g->setZero();
      (*g)(axis) = this->sign(q(axis));
    }
    return a_max;
  }

 private:
  Vector3<S> half_;
};

/// Sphere of `radius` centred at its frame's origin.
template <class S = double>
class Sphere : public PosedPrimitive<Sphere<S>, S> {
 public:
  static constexpr const char* kName = "Sphere";
  static constexpr const char* kPoseName = "Sphere: pose X_W_S";

  Sphere(const Pose<S>& X_W_S, S radius) : PosedPrimitive<Sphere<S>, S>(X_W_S), radius_(radius) {
    check_positive(radius, "Sphere: radius");
  }
  Sphere(const Vector3<S>& p_W_centre, S radius) : Sphere(Pose<S>{Matrix3<S>::Identity(), p_W_centre}, radius) {}

  [[nodiscard]] S radius() const { return radius_; }
  [[nodiscard]] Vector3<S> local_half_extents() const { return Vector3<S>::Constant(radius_); }

  S local_distance(const Vector3<S>& q, Vector3<S>* g) const {
    const S n = q.norm();
    if (g != nullptr) *g = n > S(0) ? Vector3<S>(q / n) : Vector3<S>::UnitZ();  // centre: any direction
    return n - radius_;
  }

 private:
  S radius_;
};

/// Cylinder of `radius` and full `length` along the frame's z axis, centred at its origin.
template <class S = double>
class Cylinder : public PosedPrimitive<Cylinder<S>, S> {
 public:
  static constexpr const char* kName = "Cylinder";
  static constexpr const char* kPoseName = "Cylinder: pose X_W_S";

  Cylinder(const Pose<S>& X_W_S, S radius, S length)
      : PosedPrimitive<Cylinder<S>, S>(X_W_S), radius_(radius), half_length_(length / S(2)) {
    check_positive(radius, "Cylinder: radius");
    check_positive(length, "Cylinder: length");
  }

  [[nodiscard]] S radius() const { return radius_; }
  [[nodiscard]] S length() const { return S(2) * half_length_; }
  [[nodiscard]] Vector3<S> local_half_extents() const { return {radius_, radius_, half_length_}; }

  S local_distance(const Vector3<S>& q, Vector3<S>* g) const {
    // 2-D box distance in (radial, axial) coordinates.
    const S rho = std::hypot(q.x(), q.y());
    const S a_r = rho - radius_, a_z = std::abs(q.z()) - half_length_;
    const S ex = rho > S(0) ? q.x() / rho : S(1), ey = rho > S(0) ? q.y() / rho : S(0);
    if (a_r > S(0) || a_z > S(0)) {
      const S o_r = std::max(a_r, S(0)), o_z = std::max(a_z, S(0));
      const S n = std::hypot(o_r, o_z);
      if (g != nullptr) *g = Vector3<S>(ex * o_r / n, ey * o_r / n, this->sign(q.z()) * o_z / n);
      return n;
    }
    if (g != nullptr) *g = a_r >= a_z ? Vector3<S>(ex, ey, S(0)) : Vector3<S>(S(0), S(0), this->sign(q.z()));
    return std::max(a_r, a_z);
  }

 private:
  S radius_, half_length_;
};

/// Capsule: the points within `radius` of the segment of full `length` along the frame's z axis.
template <class S = double>
class Capsule : public PosedPrimitive<Capsule<S>, S> {
 public:
  static constexpr const char* kName = "Capsule";
  static constexpr const char* kPoseName = "Capsule: pose X_W_S";

  Capsule(const Pose<S>& X_W_S, S radius, S length)
      : PosedPrimitive<Capsule<S>, S>(X_W_S), radius_(radius), half_length_(length / S(2)) {
    check_positive(radius, "Capsule: radius");
    check(std::isfinite(static_cast<double>(length)) && length >= S(0),
          "Capsule: length must be finite and >= 0, got ", static_cast<double>(length));
  }

  [[nodiscard]] S radius() const { return radius_; }
  [[nodiscard]] S length() const { return S(2) * half_length_; }
  [[nodiscard]] Vector3<S> local_half_extents() const { return {radius_, radius_, half_length_ + radius_}; }

  S local_distance(const Vector3<S>& q, Vector3<S>* g) const {
    const Vector3<S> v(q.x(), q.y(), q.z() - std::clamp(q.z(), -half_length_, half_length_));
    const S n = v.norm();
    if (g != nullptr) *g = n > S(0) ? Vector3<S>(v / n) : Vector3<S>::UnitX();  // on the axis: any direction
    return n - radius_;
  }

 private:
  S radius_, half_length_;
};

/// Union of primitives: the minimum of their distances, the gradient of the nearest one.
/// Exact outside and wherever the primitives do not overlap; inside an overlap the depth is that
/// of the deepest single primitive, which can be less than the union's (the sign is exact). An
/// empty union reads +infinity everywhere and has an empty bounds().
template <class S = double>
class PrimitiveUnion : public FieldQueries<PrimitiveUnion<S>, S> {
 public:
  using Scalar = S;
  using Primitive = std::variant<Box<S>, Sphere<S>, Cylinder<S>, Capsule<S>>;
  static constexpr const char* kName = "PrimitiveUnion";

  PrimitiveUnion() = default;
  explicit PrimitiveUnion(std::vector<Primitive> parts) : parts_(std::move(parts)) {
    for (const auto& part : parts_) grow(part);
  }

  void add(const Primitive& part) {
    parts_.push_back(part);
    grow(part);
  }

  [[nodiscard]] const std::vector<Primitive>& parts() const { return parts_; }
  [[nodiscard]] std::size_t size() const { return parts_.size(); }

  [[nodiscard]] AlignedBox3<S> bounds() const { return bounds_; }

  template <class D>
  S eval(const Eigen::MatrixBase<D>& p_W, Vector3<S>* grad_W) const {
    S best = std::numeric_limits<S>::infinity();
    std::size_t best_i = parts_.size();
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      const S d = std::visit([&](const auto& part) { return part.eval(p_W, nullptr); }, parts_[i]);
      if (d < best) {
        best = d;
        best_i = i;
      }
    }
    if (grad_W != nullptr) {
      if (best_i == parts_.size()) grad_W->setZero();
      else std::visit([&](const auto& part) { part.eval(p_W, grad_W); }, parts_[best_i]);
    }
    return best;
  }

 private:
  void grow(const Primitive& part) {
    bounds_.extend(std::visit([](const auto& p) { return p.bounds(); }, part));
  }

  std::vector<Primitive> parts_;
  AlignedBox3<S> bounds_;  // default-constructed AlignedBox is empty
};

static_assert(SignedDistanceField<Box<double>>);
static_assert(SignedDistanceField<Sphere<double>>);
static_assert(SignedDistanceField<Cylinder<double>>);
static_assert(SignedDistanceField<Capsule<double>>);
static_assert(SignedDistanceField<PrimitiveUnion<double>>);
static_assert(SignedDistanceField<Box<float>>);
static_assert(SignedDistanceField<PrimitiveUnion<float>>);

}  // namespace motiongen::collision
