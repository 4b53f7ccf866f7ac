// Exact collision checks with FCL 0.7 and libccd 2.1 (component motiongen::fcl).
//
// Thesis ch. 4.5: a planned trajectory is validated with the UNPADDED sphere model of the robot
// against the exact scene (primitives and triangle meshes), densely enough that no sphere moves
// more than a chosen distance between two checks. The planner itself works on distance fields
// (sdf.hpp, voxel_sdf.hpp); this header is the referee.
//
//   FclScene            a Scene<double> as FCL objects in a DynamicAABBTree broadphase; also
//                       answers probe queries (one posed primitive against the scene).
//   FclSphereSet        the robot's spheres (radii fixed, centres per configuration) in their own
//                       broadphase: check(centres, result) = verdict, colliding-sphere count, the
//                       first (sphere, object) pair, optional distance and depth.
//   validate_trajectory every segment of a waypoint matrix, linearly interpolated so that no joint
//                       moves more than max_step between checks.
//   ConvexHull, hulls_intersect, hull_penetration
//                       libccd 2.1 on posed vertex sets (GJK, MPR; GJK+EPA and MPR depth).
//
// ---- What is exact, and the traps (shared/reference/collision-notes.md sec. 3, 4) -------------
//
// Verdicts are FCL's narrow phase: closed forms for sphere vs box, sphere, cylinder, capsule and
// sphere vs triangle (so the robot-sphere checks are exact to rounding), GJK for other pairs.
// Depths of sphere-primitive contacts are closed forms too. Distances use FCL's GST_INDEP solver:
// closed forms for sphere-primitive pairs, FCL's own GJK otherwise. Traps and their handling:
//
//  1. Meshes are surfaces in FCL: a sphere wholly inside a closed mesh is NOT in collision there.
//     Every mesh not marked `surface` must be closed (each edge in an even number of faces,
//     checked at construction) and, when FCL reports no contact for a pair whose boxes overlap,
//     the sphere centre (a probe's origin) is tested for containment by ray parity along the
//     mesh's z axis, with a symbolic perturbation of the point so that rays through edges and
//     vertices count once (each triangle's xy box is scanned: O(faces), 0.5-2 ns a face). A
//     shape that does not cross the surface and has one point inside is wholly inside.
//     Primitives are solids in FCL; no such issue.
//  2. Box-box and convex distance with FCL's default GST_LIBCCD is wrong for parallel faces
//     (fcl#508, measured here: unit cubes 4 apart along y or z give sqrt(10) = 3.162 instead of 3;
//     along x it is right). Every distance here uses GST_INDEP (3.0, tested).
//  3. Signed distance. GST_INDEP has none (FCL 0.7 returns the unsigned GJK result, -1 when
//     penetrating) and for touching shapes it trips an assert() inside libfcl.so ("Assertion
//     `collision_result.isCollision()' failed", measured on fcl#493's boxes): an abort that no
//     try/catch can stop. GST_LIBCCD's signed distance (EPA) can throw std::logic_error for
//     nearly touching shapes (fcl#319, #390, #493; not reproduced in 2e5 near-touching box pairs
//     with Debian's 0.7.0). So this header never asks FCL for a signed distance: depths come
//     from collide() contacts (closed forms for sphere-primitive pairs, box-box by SAT), and
//     every FCL narrow-phase call is wrapped in try/catch: a failure is counted in
//     `solver_failures`, its message kept in `solver_error`, and the pair is taken as colliding
//     (a validator must not pass what it could not check).
//  4. Mesh penetration depth is unavailable from FCL: signed distance returns 0 (fcl#491) and a
//     contact's depth is one triangle's, with the opposite sign (measured: -0.05). For a sphere
//     whose centre is inside a closed mesh and which does not cross its surface, the depth is
//     exact (distance from the centre to the surface plus the radius); for a shape that crosses a
//     mesh surface, `depth_unavailable` is set and that pair adds nothing to `max_depth`.
//  5. Meshes are BVHModel<OBBRSS>: mesh-shape distance is not implemented for AABB/OBB/KDOP
//     (a stderr warning and DBL_MAX), and BVHModel<AABB> deep-copies the mesh on every collide.
//  6. Results accumulate (DistanceResult keeps its minimum, CollisionResult its contacts): both
//     are cleared before every narrow-phase call (tested with a far query after a hit).
//  7. Setters do not refresh an object's AABB: centres are set, computeAABB() called per sphere,
//     then the broadphase update()d.
//  8. FCL's unsigned distance of penetrating shapes is a sentinel (-1 for sphere-box), not a
//     depth: distances here are >= 0; in collision `min_distance` is 0 and the depth is
//     `max_depth` (when asked for).
//  9. libccd 2.1 has no separation-distance call (only intersection, GJK separation vector and
//     penetration); convex distance must come from FCL (GST_INDEP) or a GJK of our own. Its
//     default iteration cap is unbounded (degenerate input can hang, fcl#578): CcdOptions caps it.
//
// Threads: FCL makes no thread-safety promise (fcl#224; a maintainer's "probably safe" for
// concurrent collide on shared objects). An FclScene is not modified after construction and may
// be shared (not tested concurrently); give each thread its own FclSphereSet (it holds mutable
// objects, a broadphase and the request/result buffers).
//
// Measured per-call times (throwaway program, Release -O3 -march=native, 2-core shared VM at load
// 1.9-4.1, best of 7 rounds, range over 4 runs; re-measure before quoting):
//   check(), 112 spheres (two chains) vs 20 rotated boxes, verdict      6-13 us (coherent motion
//     6-8 us, unrelated random configurations 9-19 us)
//   the same with options.distance (collision-free)                    27-56 us
//   probe box vs the 20 boxes, with distance                            6-10 us
//   validate_trajectory, per configuration (trivial FK)                 5-9 us
//   one sphere vs a closed 19 800-triangle mesh: contained (ray parity) 11-40 us, crossing the
//     surface 4.5-5.4 us, outside with distance 28-54 us
//   libccd box-box, intersecting: GJK 0.50-0.56 us, MPR 0.31-0.51 us, GJK+EPA 1.9-3.3 us,
//     MPR penetration 0.50-0.89 us
//
// FCL's headers live in /usr/include, a system directory, so they raise no warnings under
// -Wall -Wextra -Wpedantic -Werror; no pragmas needed.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <ccd/ccd.h>
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include "motiongen/collision/scene.hpp"
#include "motiongen/collision/sdf.hpp"
#include "motiongen/core/error.hpp"
#include "motiongen/core/pose.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen::collision {

/// What a check computes beyond the verdict.
struct FclCheckOptions {
  // Minimum distance between the query (sphere set or probe) and the scene, when collision-free.
  bool distance = false;
  // The deepest penetration over the colliding pairs (collide() contacts; trap 4 for meshes).
  bool depth = false;
  // Stop at the first colliding pair found: the verdict only. The count is then a lower bound and
  // the pair is the first found, not the lowest-index one.
  bool stop_at_first = false;
};

/// The answer of FclSphereSet::check and FclScene::check (a probe is "sphere" 0). Names are views
/// of the FclScene's names: valid while it lives.
struct FclCheckResult {
  bool in_collision = false;
  int colliding_spheres = 0;  // spheres in collision with at least one object
  int sphere = -1;            // first colliding pair: the lowest colliding sphere index ...
  int object_index = -1;      // ... and the lowest scene object index it collides with
  std::string_view object;    // that object's name
  // options.distance: exact minimum separation (metres, >= 0) when collision-free, 0 when in
  // collision, +inf against an empty scene or when not asked.
  double min_distance = std::numeric_limits<double>::infinity();
  int nearest_sphere = -1, nearest_object_index = -1;
  std::string_view nearest_object;
  // options.depth: the deepest penetration (metres, >= 0) over colliding pairs whose depth is
  // known; depth_unavailable when some colliding pair crosses a mesh surface (trap 4).
  double max_depth = 0;
  bool depth_unavailable = false;
  // FCL narrow-phase calls that threw (trap 3): such a pair counts as colliding.
  int solver_failures = 0;
  std::string solver_error;  // the first failure's message
};

class FclSphereSet;

namespace detail {

/// The user data of every FCL object this header creates: what it is and its index.
struct FclTag {
  enum class Kind { kObstacle, kSphere, kProbe };
  Kind kind = Kind::kObstacle;
  int index = -1;
};

inline ::fcl::Transform3d to_fcl_transform(const Pose<double>& X) {
  ::fcl::Transform3d T = ::fcl::Transform3d::Identity();
  T.linear() = X.R;
  T.translation() = X.p;
  return T;
}

/// Point-in-closed-mesh by ray parity (trap 1). The ray leaves the point along the mesh frame's
/// +z. In projection, each edge's side test is evaluated with its endpoints in a canonical order
/// (lower vertex index first) and ties broken by the perturbation p + (eps, eps^2), so that a
/// point on a shared edge or vertex lies in exactly one of the triangles on each sheet, and in
/// both or neither at a silhouette fold: the parity is right without exact arithmetic.
class MeshInside {
 public:
  explicit MeshInside(const kinematics::TriangleMesh<double>& mesh)
      : v_(mesh.vertices), f_(mesh.faces) {
    xy_box_.resize(4, f_.cols());
    for (Index t = 0; t < f_.cols(); ++t) {
      const Vector3<double> a = v_.col(f_(0, t)), b = v_.col(f_(1, t)), c = v_.col(f_(2, t));
      xy_box_.col(t) << std::min({a.x(), b.x(), c.x()}), std::max({a.x(), b.x(), c.x()}),
          std::min({a.y(), b.y(), c.y()}), std::max({a.y(), b.y(), c.y()});
      box_.extend(a);
      box_.extend(b);
      box_.extend(c);
    }
  }

  /// Whether p_O (mesh frame) is inside the solid the closed mesh bounds.
  [[nodiscard]] bool contains(const Vector3<double>& p) const {
    if (!box_.contains(p)) return false;
    int crossings = 0;
    for (Index t = 0; t < f_.cols(); ++t) {
      // Inclusive: a point on the box's edge may still be inside after the perturbation.
      if (p.x() < xy_box_(0, t) || p.x() > xy_box_(1, t) || p.y() < xy_box_(2, t) ||
          p.y() > xy_box_(3, t))
        continue;
      const int i0 = f_(0, t), i1 = f_(1, t), i2 = f_(2, t);
      const double e0 = side(i1, i2, p), e1 = side(i2, i0, p), e2 = side(i0, i1, p);
      const bool inside = (e0 > 0 && e1 > 0 && e2 > 0) || (e0 < 0 && e1 < 0 && e2 < 0);
      if (!inside) continue;
      // Height of the triangle's plane above p (a vertical triangle has no interior in projection).
      const Vector3<double> a = v_.col(i0);
      const Vector3<double> n = (v_.col(i1) - a).cross(v_.col(i2) - a);
      if (n.z() == 0) continue;
      const double z = a.z() - (n.x() * (p.x() - a.x()) + n.y() * (p.y() - a.y())) / n.z();
      if (z > p.z()) ++crossings;
    }
    return (crossings & 1) != 0;
  }

 private:
  // Side of p relative to the projected edge ia -> ib; 0 only if the edge projects to a point.
  [[nodiscard]] double side(int ia, int ib, const Vector3<double>& p) const {
    double sign = 1;
    if (ia > ib) {
      std::swap(ia, ib);
      sign = -1;
    }
    const double ax = v_(0, ia), ay = v_(1, ia), dx = v_(0, ib) - ax, dy = v_(1, ib) - ay;
    double w = dx * (p.y() - ay) - dy * (p.x() - ax);
    if (w == 0) w = dy != 0 ? -dy : dx;  // the sign of the eps term, else of the eps^2 term
    return sign * w;
  }

  Matrix3X<double> v_;
  Eigen::Matrix<int, 3, Eigen::Dynamic> f_;
  Eigen::Matrix<double, 4, Eigen::Dynamic> xy_box_;  // per face: min x, max x, min y, max y
  AlignedBox3<double> box_;
};

/// "object 'shelf' (#3)" for messages.
inline std::string object_label(const SceneObject<double>& o, std::size_t i) {
  return ::motiongen::detail::concat("object '", o.name, "' (#", i, ")");
}

struct FclPass;

}  // namespace detail

// ---- FclScene -------------------------------------------------------------------------------

/// A Scene<double> as FCL collision objects: Boxd, Sphered, Cylinderd, Capsuled and
/// BVHModel<OBBRSSd> for meshes, in a DynamicAABBTreeCollisionManagerd. Validates the scene
/// (sizes, poses, mesh indices, closedness of non-surface meshes, unique names) and throws a
/// motiongen::Error naming the object. Not copyable or movable: FCL objects point at it.
class FclScene {
 public:
  explicit FclScene(const Scene<double>& scene);
  FclScene(const FclScene&) = delete;
  FclScene& operator=(const FclScene&) = delete;
  FclScene(FclScene&&) = delete;
  FclScene& operator=(FclScene&&) = delete;
  ~FclScene() { manager_.clear(); }

  [[nodiscard]] int size() const { return static_cast<int>(entries_.size()); }
  [[nodiscard]] const std::string& name(int object) const { return entry(object).name; }
  [[nodiscard]] SceneShape shape(int object) const { return entry(object).shape; }
  /// A mesh not marked `surface`: tested for containment as well (trap 1).
  [[nodiscard]] bool is_closed_mesh(int object) const { return entry(object).inside != nullptr; }
  [[nodiscard]] const ::fcl::CollisionObjectd& fcl_object(int object) const {
    return *entry(object).object;
  }

  /// Whether the world point lies inside closed mesh `object` (ray parity, trap 1).
  [[nodiscard]] bool mesh_contains(int object, const Vector3<double>& p_W) const {
    const Entry& e = entry(object);
    motiongen::check(e.inside != nullptr, "FclScene::mesh_contains: object '", e.name,
                     "' is not a closed mesh");
    check_finite(p_W, "FclScene::mesh_contains: p_W");
    return e.inside->contains(e.X_O_W * p_W);
  }

  /// One posed primitive (box, sphere, cylinder or capsule; a mesh probe would need containment
  /// tests both ways) against the scene. Allocates its FCL object per call.
  void check(const SceneObject<double>& probe, FclCheckResult& result,
             const FclCheckOptions& options = {}) const;

 private:
  friend class FclSphereSet;
  friend struct detail::FclPass;

  struct Entry {
    std::unique_ptr<::fcl::CollisionObjectd> object;
    detail::FclTag tag;
    std::string name;
    SceneShape shape = SceneShape::kBox;
    Pose<double> X_O_W;
    std::unique_ptr<detail::MeshInside> inside;  // closed meshes only
  };

  [[nodiscard]] const Entry& entry(int object) const {
    motiongen::check(object >= 0 && object < size(), "FclScene: object index ", object,
                     " out of range [0, ", size(), ")");
    return entries_[static_cast<std::size_t>(object)];
  }

  std::vector<Entry> entries_;  // reserved once: the tags' addresses are FCL user data
  // mutable: FCL's collide/distance against another manager are const but take it by pointer.
  mutable ::fcl::DynamicAABBTreeCollisionManagerd manager_;
};

// ---- FclSphereSet ---------------------------------------------------------------------------

/// The robot's spheres against an FclScene. Radii are fixed here: pass the UNPADDED radii
/// (thesis ch. 4.5; Scene::padding is not added). The scene must outlive the set. One per thread.
class FclSphereSet {
 public:
  FclSphereSet(const FclScene& scene, const Eigen::Ref<const Eigen::VectorXd>& radii);
  FclSphereSet(const FclSphereSet&) = delete;
  FclSphereSet& operator=(const FclSphereSet&) = delete;
  FclSphereSet(FclSphereSet&&) = delete;
  FclSphereSet& operator=(FclSphereSet&&) = delete;
  ~FclSphereSet() { manager_.clear(); }

  [[nodiscard]] int size() const { return static_cast<int>(radii_.size()); }
  [[nodiscard]] const Eigen::VectorXd& radii() const { return radii_; }
  [[nodiscard]] const FclScene& scene() const { return *scene_; }

  /// Moves the spheres to `centres` (3 x size(), world frame, finite) and checks them against the
  /// scene. `result` is overwritten.
  void check(const Eigen::Ref<const Eigen::MatrixXd>& centres, FclCheckResult& result,
             const FclCheckOptions& options = {});

 private:
  const FclScene* scene_;
  Eigen::VectorXd radii_;
  std::vector<std::unique_ptr<::fcl::CollisionObjectd>> spheres_;
  std::vector<detail::FclTag> tags_;  // reserved once: FCL user data
  std::vector<char> hit_;             // per sphere: in collision in the current check
  ::fcl::DynamicAABBTreeCollisionManagerd manager_;
};

// ---- Trajectory validation ------------------------------------------------------------------

/// The answer of validate_trajectory. `segment` k runs from waypoint k to k + 1 and `t` in [0, 1]
/// along it; a colliding waypoint k reads (k, 0), the last one (N - 2, 1) and a lone waypoint
/// (0, 0).
struct TrajectoryCheck {
  bool valid = true;
  Index segment = -1;
  double t = 0;
  Eigen::VectorXd q;  // the first colliding configuration (empty when valid)
  int sphere = -1;    // its lowest colliding sphere and that sphere's lowest colliding object
  int object_index = -1;
  std::string object;
  int colliding_spheres = 0;
  int solver_failures = 0;
  Index configurations_checked = 0;
};

namespace detail {
inline void check_max_step(const Eigen::Ref<const Eigen::VectorXd>& max_step, Index dof) {
  check_size(max_step.size(), dof,
             "validate_trajectory: max_step (one entry per joint, rows of Q)");
  for (Index j = 0; j < dof; ++j)
    motiongen::check(max_step(j) > 0 && std::isfinite(max_step(j)),
                     "validate_trajectory: max_step entry ", j,
                     " must be positive and finite, got ", max_step(j));
}
}  // namespace detail

/// Checks the configurations of the piecewise-linear joint path through the columns of Q
/// (dof x N, N >= 1) with `spheres`, in order, stopping at the first collision. Each segment is
/// cut into n = max(1, ceil(max_j |dq_j| / max_step_j)) equal steps, so no joint moves more than
/// max_step_j between checks (the caller derives max_step from a per-joint bound on how far any
/// sphere moves per radian, so no sphere moves more than its chosen delta). `centres_at(q, P)`
/// writes the sphere centres (3 x spheres.size(), world) of configuration q into P.
template <class CentresAt>
TrajectoryCheck validate_trajectory(FclSphereSet& spheres, CentresAt&& centres_at,
                                    const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                    const Eigen::Ref<const Eigen::VectorXd>& max_step) {
  motiongen::check(Q.rows() > 0 && Q.cols() > 0,
                   "validate_trajectory: Q (dof x N waypoints) must not be empty, got ", Q.rows(),
                   "x", Q.cols());
  check_finite(Q, "validate_trajectory: Q");
  detail::check_max_step(max_step, Q.rows());
  constexpr double kMaxStepsPerSegment = 1e8;  // beyond this the step is a mistake, not a choice
  TrajectoryCheck out;
  Eigen::VectorXd q(Q.rows()), dq(Q.rows());
  Eigen::Matrix3Xd P(3, spheres.size());
  FclCheckResult r;
  const FclCheckOptions scan{.distance = false, .depth = false, .stop_at_first = true};
  // One configuration; true when it collides.
  auto collides = [&](Index segment, double t) {
    centres_at(static_cast<const Eigen::VectorXd&>(q), P);
    check_shape(P.rows(), P.cols(), 3, spheres.size(),
                "validate_trajectory: centres_at(q, P) output P");
    if (!P.allFinite())
      check_finite(P, "validate_trajectory: centres_at(q, P) at segment ", segment, ", t = ", t,
                   ": P");
    spheres.check(P, r, scan);
    ++out.configurations_checked;
    out.solver_failures += r.solver_failures;
    if (!r.in_collision) return false;
    // Report the deterministic (lowest-index) pair, which the early-stopping scan does not give.
    spheres.check(P, r, {});
    out.valid = false;
    out.segment = segment;
    out.t = t;
    out.q = q;
    out.sphere = r.sphere;
    out.object_index = r.object_index;
    out.object = std::string(r.object);
    out.colliding_spheres = r.colliding_spheres;
    return true;
  };
  q = Q.col(0);
  if (collides(0, 0.0)) return out;
  for (Index k = 0; k + 1 < Q.cols(); ++k) {
    dq = Q.col(k + 1) - Q.col(k);
    // A plain loop: Eigen's AVX-512 max reduction trips a GCC 12 maybe-uninitialized warning.
    double steps = 1;
    for (Index j = 0; j < dq.size(); ++j)
      steps = std::max(steps, std::ceil(std::abs(dq(j)) / max_step(j)));
    motiongen::check(steps <= kMaxStepsPerSegment, "validate_trajectory: segment ", k, " needs ",
                     steps, " checks at this max_step (more than ", kMaxStepsPerSegment,
                     "); is max_step in radians?");
    const auto n = static_cast<Index>(steps);
    for (Index i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / static_cast<double>(n);
      if (i == n)
        q = Q.col(k + 1);  // land exactly on the waypoint
      else
        q = Q.col(k) + t * dq;
      if (collides(k, t)) return out;
    }
  }
  return out;
}

/// The same with one step bound for every joint (radians).
template <class CentresAt>
TrajectoryCheck validate_trajectory(FclSphereSet& spheres, CentresAt&& centres_at,
                                    const Eigen::Ref<const Eigen::MatrixXd>& Q, double max_step) {
  check_positive(max_step, "validate_trajectory: max_step");
  return validate_trajectory(spheres, std::forward<CentresAt>(centres_at), Q,
                             Eigen::VectorXd::Constant(std::max<Index>(Q.rows(), 1), max_step));
}

/// The same, building the sphere set from `radii` (unpadded) for this call.
template <class CentresAt>
TrajectoryCheck validate_trajectory(const FclScene& scene, CentresAt&& centres_at,
                                    const Eigen::Ref<const Eigen::VectorXd>& radii,
                                    const Eigen::Ref<const Eigen::MatrixXd>& Q, double max_step) {
  FclSphereSet spheres(scene, radii);
  return validate_trajectory(spheres, std::forward<CentresAt>(centres_at), Q, max_step);
}

// ---- libccd: posed convex hulls -------------------------------------------------------------

/// A convex hull given by its vertex set (3 x V, hull frame H; interior points are harmless) and
/// a pose. libccd only needs the support mapping: the furthest vertex in a world direction.
class ConvexHull {
 public:
  explicit ConvexHull(const Eigen::Ref<const Eigen::MatrixXd>& vertices_H,
                      const Pose<double>& X_W_H = Pose<double>::identity()) {
    motiongen::check(vertices_H.rows() == 3 && vertices_H.cols() > 0,
                     "ConvexHull: vertices_H must be 3 x V with V >= 1, got ", vertices_H.rows(),
                     "x", vertices_H.cols());
    check_finite(vertices_H, "ConvexHull: vertices_H");
    vertices_H_ = vertices_H;
    centroid_H_ = vertices_H_.rowwise().mean();
    set_pose(X_W_H);
  }

  void set_pose(const Pose<double>& X_W_H) {
    detail::check_pose(X_W_H, "ConvexHull: pose X_W_H");
    X_W_H_ = X_W_H;
  }
  [[nodiscard]] const Pose<double>& pose() const { return X_W_H_; }
  [[nodiscard]] const Matrix3X<double>& vertices() const { return vertices_H_; }

  /// The vertex furthest along `direction_W`, in world coordinates.
  [[nodiscard]] Vector3<double> support_W(const Vector3<double>& direction_W) const {
    const Vector3<double> d_H = X_W_H_.R.transpose() * direction_W;
    Index best = 0;
    (d_H.transpose() * vertices_H_).maxCoeff(&best);
    return X_W_H_ * vertices_H_.col(best);
  }
  /// The vertex centroid in world coordinates: an interior point, as MPR needs.
  [[nodiscard]] Vector3<double> centre_W() const { return X_W_H_ * centroid_H_; }

 private:
  Matrix3X<double> vertices_H_;
  Vector3<double> centroid_H_;
  Pose<double> X_W_H_;
};

enum class CcdMethod { kGjk, kMpr };  // penetration: kGjk is GJK + EPA

struct CcdOptions {
  // libccd's default is unbounded; degenerate input can then loop forever (fcl#578).
  unsigned long max_iterations = 500;
  double epa_tolerance = 1e-6;  // libccd's default 1e-4 m is coarse for robot parts
  double mpr_tolerance = 1e-6;
};

/// Penetration of b into a: translating b by depth * direction_W brings them to touching contact;
/// point_W is libccd's contact position (world). Zero when not intersecting.
struct HullPenetration {
  bool intersecting = false;
  double depth = 0;
  Vector3<double> direction_W = Vector3<double>::Zero();
  Vector3<double> point_W = Vector3<double>::Zero();
};

namespace detail {

inline void ccd_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const Vector3<double> s = static_cast<const ConvexHull*>(obj)->support_W(
      Vector3<double>(dir->v[0], dir->v[1], dir->v[2]));
  ccdVec3Set(out, s.x(), s.y(), s.z());
}

inline void ccd_centre(const void* obj, ccd_vec3_t* out) {
  const Vector3<double> c = static_cast<const ConvexHull*>(obj)->centre_W();
  ccdVec3Set(out, c.x(), c.y(), c.z());
}

inline ccd_t make_ccd(const CcdOptions& options) {
  motiongen::check(options.max_iterations > 0, "CcdOptions: max_iterations must be positive");
  check_positive(options.epa_tolerance, "CcdOptions: epa_tolerance");
  check_positive(options.mpr_tolerance, "CcdOptions: mpr_tolerance");
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = ccd_support;
  ccd.support2 = ccd_support;
  ccd.center1 = ccd_centre;
  ccd.center2 = ccd_centre;
  ccd.max_iterations = options.max_iterations;
  ccd.epa_tolerance = options.epa_tolerance;
  ccd.mpr_tolerance = options.mpr_tolerance;
  return ccd;
}

}  // namespace detail

/// Whether two posed hulls intersect (touching counts), by GJK or MPR.
inline bool hulls_intersect(const ConvexHull& a, const ConvexHull& b,
                            CcdMethod method = CcdMethod::kGjk, const CcdOptions& options = {}) {
  const ccd_t ccd = detail::make_ccd(options);
  return method == CcdMethod::kGjk ? ccdGJKIntersect(&a, &b, &ccd) != 0
                                   : ccdMPRIntersect(&a, &b, &ccd) != 0;
}

/// Penetration depth, direction and point of two posed hulls, by GJK + EPA or by MPR (MPR's depth
/// is an estimate along the centre-to-centre portal, exact only in symmetric cases).
inline HullPenetration hull_penetration(const ConvexHull& a, const ConvexHull& b,
                                        CcdMethod method = CcdMethod::kGjk,
                                        const CcdOptions& options = {}) {
  const ccd_t ccd = detail::make_ccd(options);
  ccd_real_t depth = 0;
  ccd_vec3_t dir, pos;
  ccdVec3Set(&dir, 0, 0, 0);
  ccdVec3Set(&pos, 0, 0, 0);
  const int status = method == CcdMethod::kGjk
                         ? ccdGJKPenetration(&a, &b, &ccd, &depth, &dir, &pos)
                         : ccdMPRPenetration(&a, &b, &ccd, &depth, &dir, &pos);
  motiongen::check(status != -2, "hull_penetration: libccd could not allocate its polytope");
  HullPenetration out;
  if (status != 0) return out;
  out.intersecting = true;
  out.depth = depth;
  out.direction_W = Vector3<double>(dir.v[0], dir.v[1], dir.v[2]);
  out.point_W = Vector3<double>(pos.v[0], pos.v[1], pos.v[2]);
  return out;
}

// ==== Implementation ==========================================================================

namespace detail {

inline std::shared_ptr<::fcl::CollisionGeometryd> make_fcl_geometry(const SceneObject<double>& o,
                                                                    const std::string& what) {
  const Vector3<double>& s = o.size;
  auto positive = [&](double v, const char* field) {
    motiongen::check(v > 0 && std::isfinite(v), what, " (", to_string(o.shape), "): ", field,
                     " must be positive and finite, got ", v);
  };
  switch (o.shape) {
    case SceneShape::kBox:
      positive(s.x(), "size.x");
      positive(s.y(), "size.y");
      positive(s.z(), "size.z");
      return std::make_shared<::fcl::Boxd>(s.x(), s.y(), s.z());
    case SceneShape::kSphere:
      positive(s.x(), "radius (size.x)");
      return std::make_shared<::fcl::Sphered>(s.x());
    case SceneShape::kCylinder:
      positive(s.x(), "radius (size.x)");
      positive(s.y(), "length (size.y)");
      return std::make_shared<::fcl::Cylinderd>(s.x(), s.y());
    case SceneShape::kCapsule:
      positive(s.x(), "radius (size.x)");
      motiongen::check(s.y() >= 0 && std::isfinite(s.y()), what,
                       " (capsule): length (size.y) must be finite and >= 0, got ", s.y());
      return std::make_shared<::fcl::Capsuled>(s.x(), s.y());
    case SceneShape::kMesh: {
      const auto& m = o.mesh;
      motiongen::check(m.vertices.cols() > 0 && m.faces.cols() > 0, what, " (mesh): no triangles (",
                       m.vertices.cols(), " vertices, ", m.faces.cols(), " faces)");
      check_finite(m.vertices, what, " (mesh): vertices");
      const int nv = static_cast<int>(m.vertices.cols());
      for (Index t = 0; t < m.faces.cols(); ++t)
        for (int c = 0; c < 3; ++c)
          motiongen::check(m.faces(c, t) >= 0 && m.faces(c, t) < nv, what, " (mesh): face ", t,
                           " has vertex index ", m.faces(c, t), ", outside [0, ", nv, ")");
      std::vector<::fcl::Vector3d> points(static_cast<std::size_t>(nv));
      for (int i = 0; i < nv; ++i) points[static_cast<std::size_t>(i)] = m.vertices.col(i);
      std::vector<::fcl::Triangle> tris(static_cast<std::size_t>(m.faces.cols()));
      for (Index t = 0; t < m.faces.cols(); ++t)
        tris[static_cast<std::size_t>(t)] = ::fcl::Triangle(
            static_cast<std::size_t>(m.faces(0, t)), static_cast<std::size_t>(m.faces(1, t)),
            static_cast<std::size_t>(m.faces(2, t)));
      // OBBRSS, never AABB/OBB/KDOP (trap 5).
      auto model = std::make_shared<::fcl::BVHModel<::fcl::OBBRSSd>>();
      motiongen::check(model->beginModel(static_cast<int>(tris.size()), nv) == ::fcl::BVH_OK &&
                           model->addSubModel(points, tris) == ::fcl::BVH_OK &&
                           model->endModel() == ::fcl::BVH_OK,
                       what, " (mesh): FCL could not build its BVH");
      return model;
    }
  }
  fail(what, ": unknown shape");
}

/// Every edge of a closed mesh is shared by an even number of faces (two for a manifold); the
/// first edge that is not, or (-1, -1) and 0. Faces with a repeated index are ignored.
inline std::pair<std::pair<int, int>, int> first_open_edge(
    const kinematics::TriangleMesh<double>& m) {
  std::vector<std::uint64_t> edges;
  edges.reserve(static_cast<std::size_t>(3 * m.faces.cols()));
  for (Index t = 0; t < m.faces.cols(); ++t) {
    const int a = m.faces(0, t), b = m.faces(1, t), c = m.faces(2, t);
    if (a == b || b == c || c == a) continue;
    for (auto [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      if (u > v) std::swap(u, v);
      edges.push_back((static_cast<std::uint64_t>(u) << 32) | static_cast<std::uint32_t>(v));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if ((j - i) % 2 != 0)
      return {{static_cast<int>(edges[i] >> 32), static_cast<int>(edges[i] & 0xffffffffu)},
              static_cast<int>(j - i)};
    i = j;
  }
  return {{-1, -1}, 0};
}

}  // namespace detail

namespace detail {

/// The two broadphase passes shared by sphere sets and probes: collide (all pairs, or until the
/// first hit), then, when collision-free and asked for, distance.
struct FclPass {
  const FclScene* scene = nullptr;
  const FclCheckOptions* options = nullptr;
  FclCheckResult* out = nullptr;
  const Eigen::VectorXd* radii = nullptr;  // sphere sets: radii (exact depth inside closed meshes)
  std::vector<char>* hit = nullptr;        // sphere sets: per-sphere flags; probes: none
  ::fcl::CollisionRequestd collide_request;
  ::fcl::CollisionResultd collide_result;
  ::fcl::DistanceRequestd distance_request;
  ::fcl::DistanceResultd distance_result;

  FclPass(const FclScene& s, const FclCheckOptions& o, FclCheckResult& r)
      : scene(&s), options(&o), out(&r) {
    // FCL's default GST_LIBCCD: closed forms for the sphere pairs and box-box (SAT), MPR else.
    collide_request.num_max_contacts = 1;
    collide_request.enable_contact = o.depth;
    distance_request.enable_nearest_points = false;
    distance_request.enable_signed_distance = false;      // never signed (trap 3)
    distance_request.gjk_solver_type = ::fcl::GST_INDEP;  // fcl#508 (trap 2)
  }

  // The (query, obstacle) objects of a broadphase pair, in either order.
  static std::pair<::fcl::CollisionObjectd*, ::fcl::CollisionObjectd*> split(
      ::fcl::CollisionObjectd* o1, ::fcl::CollisionObjectd* o2) {
    const auto* t1 = static_cast<const detail::FclTag*>(o1->getUserData());
    return t1->kind == detail::FclTag::Kind::kObstacle ? std::pair{o2, o1} : std::pair{o1, o2};
  }
  static int index_of(const ::fcl::CollisionObjectd* o) {
    return static_cast<const detail::FclTag*>(o->getUserData())->index;
  }

  void record_failure(const std::exception& e) {
    if (out->solver_failures++ == 0) out->solver_error = e.what();
  }

  static bool collide_callback(::fcl::CollisionObjectd* o1, ::fcl::CollisionObjectd* o2,
                               void* data) {
    auto& pass = *static_cast<FclPass*>(data);
    return pass.on_collide_pair(o1, o2);
  }

  static bool distance_callback(::fcl::CollisionObjectd* o1, ::fcl::CollisionObjectd* o2,
                                void* data, double& dist) {
    auto& pass = *static_cast<FclPass*>(data);
    const bool stop = pass.on_distance_pair(o1, o2);
    dist = pass.out->min_distance;  // the manager prunes boxes farther than this
    return stop;
  }

  bool on_collide_pair(::fcl::CollisionObjectd* a, ::fcl::CollisionObjectd* b) {
    auto [query, obstacle] = split(a, b);
    const int q = index_of(query), k = index_of(obstacle);
    FclCheckResult& r = *out;
    // Probes are one query: "known" once anything collides.
    const bool known = hit != nullptr ? (*hit)[static_cast<std::size_t>(q)] != 0 : r.in_collision;
    // A sphere already in collision needs no more narrow phase unless a depth is wanted or this
    // pair would become the first (lowest-index) pair.
    if (known && !options->depth && !(q == r.sphere && k < r.object_index)) return false;
    const FclScene::Entry& e = scene->entries_[static_cast<std::size_t>(k)];
    bool colliding = false;
    double depth = 0;
    bool depth_known = true;
    try {
      collide_result.clear();  // results accumulate (trap 6)
      colliding = ::fcl::collide(query, obstacle, collide_request, collide_result) > 0;
      if (colliding && options->depth) {
        if (e.shape == SceneShape::kMesh)
          depth_known = false;  // trap 4: a triangle's depth, not the solid's
        else
          depth = collide_result.getContact(0).penetration_depth;
      } else if (!colliding && e.inside != nullptr) {
        // Trap 1: no surface contact, so the query is wholly inside or wholly outside.
        colliding = e.inside->contains(e.X_O_W * query->getTranslation());
        if (colliding && options->depth) {
          if (radii != nullptr) {
            // The sphere's gap to the surface from inside, plus its diameter, is its depth.
            distance_result.clear();
            const double gap = ::fcl::distance(query, obstacle, distance_request, distance_result);
            depth = gap + 2 * (*radii)(q);
          } else {
            depth_known = false;
          }
        }
      }
    } catch (const std::exception& ex) {
      record_failure(ex);
      colliding = true;  // unchecked counts as colliding
      depth_known = false;
    }
    if (!colliding) return false;
    if (!known) {
      ++r.colliding_spheres;
      if (hit != nullptr) (*hit)[static_cast<std::size_t>(q)] = 1;
    }
    r.in_collision = true;
    if (r.sphere < 0 || q < r.sphere || (q == r.sphere && k < r.object_index)) {
      r.sphere = q;
      r.object_index = k;
      r.object = e.name;
    }
    if (options->depth) {
      if (depth_known)
        r.max_depth = std::max(r.max_depth, depth);
      else
        r.depth_unavailable = true;
    }
    return options->stop_at_first;
  }

  bool on_distance_pair(::fcl::CollisionObjectd* a, ::fcl::CollisionObjectd* b) {
    auto [query, obstacle] = split(a, b);
    double d = 0;
    try {
      distance_result.clear();  // it keeps its minimum otherwise (trap 6)
      d = ::fcl::distance(query, obstacle, distance_request, distance_result);
    } catch (const std::exception& ex) {
      record_failure(ex);
      d = 0;  // unknown: the conservative answer
    }
    d = std::max(d, 0.0);  // -1 is a sentinel for penetration (trap 8); touching within tolerance
    FclCheckResult& r = *out;
    if (d < r.min_distance) {
      r.min_distance = d;
      r.nearest_sphere = index_of(query);
      r.nearest_object_index = index_of(obstacle);
      r.nearest_object = scene->entries_[static_cast<std::size_t>(r.nearest_object_index)].name;
    }
    return r.min_distance <= 0;
  }
};

}  // namespace detail

inline FclScene::FclScene(const Scene<double>& scene) {
  const std::string where = ::motiongen::detail::concat(
      "FclScene (scene '", scene.name, "'", scene.source.empty() ? "" : ", " + scene.source, ")");
  entries_.reserve(scene.objects.size());
  std::vector<std::string> names;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject<double>& o = scene.objects[i];
    const std::string what = where + ": " + detail::object_label(o, i);
    if (!o.name.empty()) {
      for (std::size_t j = 0; j < i; ++j)
        motiongen::check(scene.objects[j].name != o.name, what,
                         ": the name is also used by object #", j);
    }
    detail::check_pose(o.X_W_O, (what + ": pose X_W_O").c_str());
    Entry& e = entries_.emplace_back();
    e.name = o.name;
    e.shape = o.shape;
    e.X_O_W = o.X_W_O.inverse();
    e.object = std::make_unique<::fcl::CollisionObjectd>(detail::make_fcl_geometry(o, what),
                                                         detail::to_fcl_transform(o.X_W_O));
    if (o.shape == SceneShape::kMesh && !o.surface) {
      const auto [edge, count] = detail::first_open_edge(o.mesh);
      motiongen::check(
          count == 0, what, " (mesh): not closed: edge (", edge.first, ", ", edge.second,
          ") is in ", count,
          " face(s), a closed mesh needs an even number; mark an open triangle set `surface`");
      e.inside = std::make_unique<detail::MeshInside>(o.mesh);
    }
    e.tag = {detail::FclTag::Kind::kObstacle, static_cast<int>(i)};
    e.object->setUserData(&e.tag);
    e.object->computeAABB();
  }
  for (Entry& e : entries_) manager_.registerObject(e.object.get());
  manager_.setup();
}

inline void FclScene::check(const SceneObject<double>& probe, FclCheckResult& result,
                            const FclCheckOptions& options) const {
  const std::string what = ::motiongen::detail::concat("FclScene::check: probe '", probe.name, "'");
  motiongen::check(probe.shape != SceneShape::kMesh, what,
                   ": a probe must be a primitive (box, sphere, cylinder, capsule)");
  detail::check_pose(probe.X_W_O, (what + ": pose X_W_O").c_str());
  ::fcl::CollisionObjectd object(detail::make_fcl_geometry(probe, what),
                                 detail::to_fcl_transform(probe.X_W_O));
  detail::FclTag tag{detail::FclTag::Kind::kProbe, 0};
  object.setUserData(&tag);
  object.computeAABB();
  result = FclCheckResult{};
  detail::FclPass pass(*this, options, result);
  manager_.collide(&object, &pass, detail::FclPass::collide_callback);
  if (result.in_collision) {
    if (options.distance) result.min_distance = 0;
    return;
  }
  if (options.distance) manager_.distance(&object, &pass, detail::FclPass::distance_callback);
}

inline FclSphereSet::FclSphereSet(const FclScene& scene,
                                  const Eigen::Ref<const Eigen::VectorXd>& radii)
    : scene_(&scene), radii_(radii) {
  motiongen::check(radii_.size() > 0, "FclSphereSet: radii must hold at least one sphere");
  for (Index i = 0; i < radii_.size(); ++i)
    motiongen::check(radii_(i) > 0 && std::isfinite(radii_(i)), "FclSphereSet: radii entry ", i,
                     " must be positive and finite, got ", radii_(i));
  const auto n = static_cast<std::size_t>(radii_.size());
  spheres_.reserve(n);
  tags_.reserve(n);
  hit_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    spheres_.push_back(std::make_unique<::fcl::CollisionObjectd>(
        std::make_shared<::fcl::Sphered>(radii_(static_cast<Index>(i))),
        ::fcl::Transform3d::Identity()));
    tags_.push_back({detail::FclTag::Kind::kSphere, static_cast<int>(i)});
    spheres_.back()->setUserData(&tags_.back());
    manager_.registerObject(spheres_.back().get());
  }
  manager_.setup();
}

inline void FclSphereSet::check(const Eigen::Ref<const Eigen::MatrixXd>& centres,
                                FclCheckResult& result, const FclCheckOptions& options) {
  check_shape(centres.rows(), centres.cols(), 3, size(),
              "FclSphereSet::check: centres (3 x spheres)");
  if (!centres.allFinite()) check_finite(centres, "FclSphereSet::check: centres");
  // Setters do not refresh AABBs (trap 7).
  for (std::size_t i = 0; i < spheres_.size(); ++i) {
    spheres_[i]->setTranslation(centres.col(static_cast<Index>(i)));
    spheres_[i]->computeAABB();
  }
  manager_.update();
  std::fill(hit_.begin(), hit_.end(), 0);
  result = FclCheckResult{};
  detail::FclPass pass(*scene_, options, result);
  pass.radii = &radii_;
  pass.hit = &hit_;
  scene_->manager_.collide(&manager_, &pass, detail::FclPass::collide_callback);
  if (result.in_collision) {
    if (options.distance) result.min_distance = 0;
    return;
  }
  if (options.distance)
    scene_->manager_.distance(&manager_, &pass, detail::FclPass::distance_callback);
}

}  // namespace motiongen::collision
