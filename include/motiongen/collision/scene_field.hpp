// The environment distance field of a Scene (thesis ch. 4.4.1: one SDF for the external objects,
// with its own safety margin; the robot's static body gets a second field elsewhere).
//
// build_environment_field rasterizes every object of the scene into one occupancy grid over
// scene.region (world frame, grid pose identity) at scene.resolution -- primitives through their
// analytic fields and OccupancyGrid::add, meshes through add_mesh (mesh_fill.hpp), both
// conservative -- and runs the signed EDT (VoxelSdf). Building fails, naming the scene, its
// file and the object, when an object reaches the grid's outer voxel layer (the border would cut
// it and the field would not see the rest) unless the object says `border_cut_allowed`, and when
// an object lies entirely outside the region. scene_primitive_union gives the exact analytic
// union of the primitive objects, the truth the voxel field is compared with.
//
// Needs Eigen only. Timings (rasterization and EDT separately) use std::chrono::steady_clock.
#pragma once

#include <chrono>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "motiongen/collision/mesh_fill.hpp"
#include "motiongen/collision/primitives.hpp"
#include "motiongen/collision/scene.hpp"
#include "motiongen/collision/voxel_sdf.hpp"

namespace motiongen::collision {

/// How long a field took to build, and how big it is.
struct FieldBuildStats {
  double rasterize_ms = 0;  // occupancy of all objects
  double edt_ms = 0;        // signed EDT (VoxelSdf construction, with its lower-bound table)
  int threads = 1;          // FieldBuildOptions::threads the field was built with
  Index voxels = 0;
  Index occupied = 0;
};

/// What the rasterization of one object did (in scene order).
struct ObjectRasterStats {
  std::string name;
  Index marked = 0;  // voxels newly marked by this object (earlier objects may have marked some)
  bool touches_border = false;
};

/// The environment field: a VoxelSdf of every scene object with the scene's environment margin.
/// It is itself a SignedDistanceField (queries forward to the grid; the margin is NOT subtracted,
/// it is added to sphere radius + padding where penetration is measured).
template <class S = double>
class EnvironmentField {
 public:
  using Scalar = S;
  static constexpr const char* kName = "environment";

  EnvironmentField(VoxelSdf<S> sdf, S margin, FieldBuildStats stats,
                   std::vector<ObjectRasterStats> objects)
      : sdf_(std::move(sdf)), margin_(margin), stats_(stats), objects_(std::move(objects)) {}

  [[nodiscard]] static const char* name() { return kName; }
  [[nodiscard]] const VoxelSdf<S>& sdf() const { return sdf_; }
  [[nodiscard]] S margin() const { return margin_; }
  [[nodiscard]] const FieldBuildStats& stats() const { return stats_; }
  [[nodiscard]] const std::vector<ObjectRasterStats>& objects() const { return objects_; }

  [[nodiscard]] S distance(const Vector3<S>& p_W, Vector3<S>* grad_W = nullptr) const {
    return sdf_.distance(p_W, grad_W);
  }
  SdfQueryStats distances(const Eigen::Ref<const Matrix3X<S>>& P_W,
                          Eigen::Ref<VectorX<S>> d) const {
    return sdf_.distances(P_W, d);
  }
  SdfQueryStats distances(const Eigen::Ref<const Matrix3X<S>>& P_W, Eigen::Ref<VectorX<S>> d,
                          Eigen::Ref<Matrix3X<S>> G_W) const {
    return sdf_.distances(P_W, d, G_W);
  }
  [[nodiscard]] AlignedBox3<S> bounds() const { return sdf_.bounds(); }

  /// The grid's exact lower bounds and unchecked query (the collision report's fast path).
  template <class D>
  [[nodiscard]] S lower_bound(const Eigen::MatrixBase<D>& p_W) const {
    return sdf_.lower_bound(p_W);
  }
  void lower_bounds(const Eigen::Ref<const Matrix3X<S>>& P_W, Eigen::Ref<VectorX<S>> lb) const {
    sdf_.lower_bounds(P_W, lb);
  }
  template <class D>
  void prefetch(const Eigen::MatrixBase<D>& p_W) const {
    sdf_.prefetch(p_W);
  }
  template <class D>
  [[nodiscard]] S distance_unchecked(const Eigen::MatrixBase<D>& p_W, Vector3<S>* grad_W = nullptr) const {
    return sdf_.distance_unchecked(p_W, grad_W);
  }

 private:
  VoxelSdf<S> sdf_;
  S margin_;
  FieldBuildStats stats_;
  std::vector<ObjectRasterStats> objects_;
};

static_assert(SignedDistanceField<EnvironmentField<double>>);

/// The analytic primitive of a non-mesh object (an Error naming scene and object otherwise).
template <class S>
typename PrimitiveUnion<S>::Primitive scene_primitive(const Scene<S>& scene, std::size_t index);

/// Exact union of the scene's primitive objects, in scene order; mesh objects are left out.
template <class S>
PrimitiveUnion<S> scene_primitive_union(const Scene<S>& scene);

/// The occupancy of every object of `scene` over scene.region at `resolution` (default: the
/// scene's). Fails on a border cut not allowed and on objects outside the region (see header).
template <class S>
OccupancyGrid<S> rasterize_scene(const Scene<S>& scene,
                                 std::optional<std::type_identity_t<S>> resolution = std::nullopt,
                                 std::vector<ObjectRasterStats>* per_object = nullptr);

/// The environment field (rasterize_scene + signed EDT), with build timings. `options.threads`
/// threads run the EDT (the field is the same for any count; 1 runs it on the calling thread).
template <class S>
EnvironmentField<S> build_environment_field(
    const Scene<S>& scene, std::optional<std::type_identity_t<S>> resolution = std::nullopt,
    const FieldBuildOptions& options = {});

/// The same at the scene's resolution.
template <class S>
EnvironmentField<S> build_environment_field(const Scene<S>& scene, const FieldBuildOptions& options) {
  return build_environment_field(scene, std::nullopt, options);
}

// ---- implementation ---------------------------------------------------------------------------

namespace detail {

/// World AABB of an object's geometry (its primitive's bounds, or its posed vertices).
template <class S>
AlignedBox3<S> object_bounds(const Scene<S>& scene, std::size_t index) {
  const SceneObject<S>& o = scene.objects[index];
  if (o.shape != SceneShape::kMesh)
    return std::visit([](const auto& p) { return p.bounds(); }, scene_primitive(scene, index));
  AlignedBox3<S> box;
  for (Index v = 0; v < o.mesh.vertices.cols(); ++v)
    box.extend(Vector3<S>(o.X_W_O * o.mesh.vertices.col(v)));
  return box;
}

/// "[x y z] .. [x y z]" with 6 significant digits (messages, not data).
template <class S>
std::string format_box(const AlignedBox3<S>& box) {
  std::ostringstream os;
  os << "[" << box.min().transpose() << "] .. [" << box.max().transpose() << "]";
  return os.str();
}

inline double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace detail

template <class S>
typename PrimitiveUnion<S>::Primitive scene_primitive(const Scene<S>& scene, std::size_t index) {
  check(index < scene.objects.size(), scene_label(scene), ": no object at index ", index);
  const SceneObject<S>& o = scene.objects[index];
  using Primitive = typename PrimitiveUnion<S>::Primitive;
  // The primitives validate sizes and the pose; their messages get the scene and object prefixed.
  try {
    switch (o.shape) {
      case SceneShape::kBox:
        return Primitive(Box<S>(o.X_W_O, o.size));
      case SceneShape::kSphere:
        return Primitive(Sphere<S>(o.X_W_O, o.size(0)));
      case SceneShape::kCylinder:
        return Primitive(Cylinder<S>(o.X_W_O, o.size(0), o.size(1)));
      case SceneShape::kCapsule:
        return Primitive(Capsule<S>(o.X_W_O, o.size(0), o.size(1)));
      case SceneShape::kMesh:
        break;
    }
  } catch (const Error& e) {
    fail(detail::object_label(scene, index), ": ", e.what());
  }
  fail(detail::object_label(scene, index), ": field 'shape': a ", to_string(o.shape),
       " has no analytic primitive");
}

template <class S>
PrimitiveUnion<S> scene_primitive_union(const Scene<S>& scene) {
  PrimitiveUnion<S> result;
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].shape != SceneShape::kMesh) result.add(scene_primitive(scene, i));
  return result;
}

template <class S>
OccupancyGrid<S> rasterize_scene(const Scene<S>& scene,
                                 std::optional<std::type_identity_t<S>> resolution,
                                 std::vector<ObjectRasterStats>* per_object) {
  check_scene(scene);
  const S h = resolution.value_or(scene.resolution);
  check_positive(h, scene_label(scene) + ": rasterize_scene: resolution");
  // GridSpec's own checks (e.g. too many voxels) get the scene prefixed.
  std::optional<OccupancyGrid<S>> built;
  try {
    built.emplace(GridSpec<S>{Pose<S>::identity(), scene.region.min(), scene.region.max(), h});
  } catch (const Error& e) {
    fail(scene_label(scene), ": fields 'region' and 'resolution': ", e.what());
  }
  OccupancyGrid<S>& grid = *built;
  const AlignedBox3<S> region_W = grid.geometry().bounds();
  if (per_object != nullptr) per_object->clear();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject<S>& o = scene.objects[i];
    const std::string mesh_what = detail::object_label(scene, i) + ": mesh '" + o.mesh_file + "'";
    if (o.shape == SceneShape::kMesh) check_mesh(o.mesh, mesh_what);
    const AlignedBox3<S> box_W = detail::object_bounds(scene, i);
    check(!box_W.isEmpty() && box_W.intersects(region_W), detail::object_label(scene, i),
          " lies entirely outside the region ", detail::format_box(region_W),
          " (its bounds: ", detail::format_box(box_W), ")");
    RasterStats stats;
    if (o.shape == SceneShape::kMesh) {
      stats = add_mesh(grid, o.mesh, o.X_W_O, o.surface ? MeshFill::kSurface : MeshFill::kSolid,
                       mesh_what);
    } else {
      stats = std::visit([&](const auto& p) { return grid.add(p); }, scene_primitive(scene, i));
    }
    // The outer voxel layer is where a cut shows: the field cannot see what lies beyond it.
    check(!stats.touches_border || o.border_cut_allowed, detail::object_label(scene, i),
          " reaches the border of the environment grid (region ", detail::format_box(region_W),
          " at resolution ", detail::format_number(h),
          " m), so the border cuts it; enlarge 'region', or set field 'border_cut_allowed' to "
          "true on the object if the cut is intended");
    if (per_object != nullptr) per_object->push_back({o.name, stats.marked, stats.touches_border});
  }
  return std::move(*built);
}

template <class S>
EnvironmentField<S> build_environment_field(const Scene<S>& scene,
                                            std::optional<std::type_identity_t<S>> resolution,
                                            const FieldBuildOptions& options) {
  check_build_options(options, scene_label(scene), ": build_environment_field: options");
  FieldBuildStats stats;
  stats.threads = options.threads;
  std::vector<ObjectRasterStats> objects;
  auto start = std::chrono::steady_clock::now();
  const OccupancyGrid<S> grid = rasterize_scene(scene, resolution, &objects);
  stats.rasterize_ms = detail::milliseconds_since(start);
  stats.voxels = grid.geometry().voxel_count();
  stats.occupied = grid.occupied_count();
  start = std::chrono::steady_clock::now();
  VoxelSdf<S> sdf(grid, options);
  stats.edt_ms = detail::milliseconds_since(start);
  return EnvironmentField<S>(std::move(sdf), scene.environment_margin, stats, std::move(objects));
}

}  // namespace motiongen::collision
