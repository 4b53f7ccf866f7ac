// Exact collision checks with FCL 0.7 (component motiongen::fcl).
//
// Thesis ch. 4.5: a planned trajectory is validated with the UNPADDED sphere model of the robot
// against the exact scene (primitives and triangle meshes). The planner itself works on distance
// fields (sdf.hpp, voxel_sdf.hpp); this header is the referee. The validation loop is
// trajectory_validation.hpp (Eigen only, generic over ExactChecker); libccd's hulls are
// ccd_hull.hpp.
//
//   FclScene            a Scene<double> as FCL objects in a DynamicAABBTree broadphase; also
//                       answers probe queries (one posed primitive against the scene).
//   FclSphereSet        the robot's spheres (radii fixed, centres per configuration) in their own
//                       broadphase: check(centres, result) = verdict, colliding-sphere count, the
//                       first (sphere, object) pair, optional distance and depth. An ExactChecker.
//
// ---- What is exact, and the traps (shared/reference/collision-notes.md sec. 3, 4) -------------
//
// Verdicts are FCL's narrow phase: closed forms for sphere vs box, sphere, cylinder, capsule and
// sphere vs triangle (so the robot-sphere checks are exact to rounding), GJK for other pairs.
// Depths of sphere-primitive contacts are closed forms too. Distances use FCL's GST_INDEP solver:
// closed forms for sphere-primitive pairs, FCL's own GJK otherwise. Traps and their handling:
//
//  1. Meshes are surfaces in FCL: a sphere wholly inside a closed mesh is NOT in collision there.
//     Every mesh not marked `surface` must be closed by the rule the fields use (mesh_solid.hpp:
//     every edge in exactly two faces of opposite orientation; checked at construction) and, when
//     FCL reports no contact for a pair whose boxes overlap, the sphere centre (a probe's origin)
//     is tested for containment by the fields' rule too: a non-zero winding number
//     (MeshContainment, mesh_solid.hpp), so overlapping shells are inside for both (O(faces)). A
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
//   validate_trajectory, per configuration (trivial FK)                 5-9 us (before the split;
//     it now cuts segments by sphere travel, so the count differs)
//   one sphere vs a closed 19 800-triangle mesh: contained 11-40 us (measured with the parity
//     test; the winding-number test is the same loop summing signs), crossing the surface
//     4.5-5.4 us, outside with distance 28-54 us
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

#include "motiongen/collision/mesh_solid.hpp"
#include "motiongen/collision/scene.hpp"
#include "motiongen/collision/sdf.hpp"
#include "motiongen/collision/trajectory_validation.hpp"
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

/// "object 'shelf' (#3)" for messages.
inline std::string object_label(const SceneObject<double>& o, std::size_t i) {
  return ::motiongen::detail::concat("object '", o.name, "' (#", i, ")");
}

struct FclPass;

}  // namespace detail

// ---- FclScene -------------------------------------------------------------------------------

/// A Scene<double> as FCL collision objects: Boxd, Sphered, Cylinderd, Capsuled and
/// BVHModel<OBBRSSd> for meshes, in a DynamicAABBTreeCollisionManagerd. Validates the scene
/// (sizes, poses, mesh indices, closedness of non-surface meshes, object names by
/// check_object_names: the rule every scene user applies) and throws a motiongen::Error naming
/// the object. Not copyable or movable: FCL objects point at it.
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

  /// Whether the world point lies inside closed mesh `object` (winding number, trap 1).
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
    std::unique_ptr<MeshContainment<double>> inside;  // closed meshes only (mesh frame)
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

  /// The ExactChecker entry point (trajectory_validation.hpp): check() with stop_at_first =
  /// first_only, no distance or depth.
  void check_exact(const Eigen::Ref<const Eigen::MatrixXd>& centres, bool first_only, ExactCheck& out) {
    check(centres, exact_result_, FclCheckOptions{.distance = false, .depth = false, .stop_at_first = first_only});
    out.in_collision = exact_result_.in_collision;
    out.colliding_spheres = exact_result_.colliding_spheres;
    out.sphere = exact_result_.sphere;
    out.object_index = exact_result_.object_index;
    out.object = exact_result_.object;
    out.solver_failures = exact_result_.solver_failures;
  }

 private:
  const FclScene* scene_;
  Eigen::VectorXd radii_;
  std::vector<std::unique_ptr<::fcl::CollisionObjectd>> spheres_;
  std::vector<detail::FclTag> tags_;  // reserved once: FCL user data
  std::vector<char> hit_;             // per sphere: in collision in the current check
  ::fcl::DynamicAABBTreeCollisionManagerd manager_;
  FclCheckResult exact_result_;  // check_exact's buffer
};

static_assert(ExactChecker<FclSphereSet>);

/// validate_trajectory (trajectory_validation.hpp) with a sphere set built from `radii`
/// (unpadded) for this call.
template <class CentresAt>
TrajectoryCheck validate_trajectory(const FclScene& scene, CentresAt&& centres_at,
                                    const Eigen::Ref<const Eigen::VectorXd>& radii,
                                    const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                    const Eigen::Ref<const Eigen::VectorXd>& motion_bound, double delta) {
  FclSphereSet spheres(scene, radii);
  return validate_trajectory(spheres, std::forward<CentresAt>(centres_at), Q, motion_bound, delta);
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
  check_object_names(scene);  // the rule check_scene applies
  entries_.reserve(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject<double>& o = scene.objects[i];
    const std::string what = where + ": " + detail::object_label(o, i);
    detail::check_pose(o.X_W_O, (what + ": pose X_W_O").c_str());
    Entry& e = entries_.emplace_back();
    e.name = o.name;
    e.shape = o.shape;
    e.X_O_W = o.X_W_O.inverse();
    e.object = std::make_unique<::fcl::CollisionObjectd>(detail::make_fcl_geometry(o, what),
                                                         detail::to_fcl_transform(o.X_W_O));
    if (o.shape == SceneShape::kMesh && !o.surface) {
      check_closed_mesh(o.mesh, what + " (mesh)");  // the fields' rule
      e.inside = std::make_unique<MeshContainment<double>>(o.mesh.vertices, o.mesh.faces);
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
